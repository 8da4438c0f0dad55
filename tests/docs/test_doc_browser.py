"""The generated pages in a real browser (Debian chromium through Playwright)."""
from __future__ import annotations

import pytest

pytestmark = pytest.mark.browser


@pytest.fixture
def page(chromium):
    context = chromium.new_context(viewport={"width": 1300, "height": 900})
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    yield page
    context.close()
    assert errors == []


def test_option_page_svg_has_size_and_nodes_link_to_states(page, site):
    option = next(iter(site.model.options.values()))
    page.goto((site.out / "options" / f"{option.name}.html").as_uri())
    svg = page.locator(".state-machine svg").locator("visible=true")
    box = svg.bounding_box()
    assert box is not None and box["width"] > 0 and box["height"] > 0
    state = option.states[-1]
    node = page.locator(f'.state-machine g[id="state_{state.name}"]')
    assert node.bounding_box()["width"] > 0
    node.locator("a").first.click()
    page.wait_for_function(f"location.hash === '#state-{state.name}'")
    assert page.locator(f'section[id="state-{state.name}"]').is_visible()
    # every decision-tree graph is drawn too
    graphs = page.locator(".decision-graph svg").all()
    assert len(graphs) >= len(option.states)
    for graph in graphs:
        assert graph.bounding_box()["height"] > 0


def test_the_common_decision_is_one_node_and_the_switch_draws_it_from_every_state(page, site):
    option = next(o for o in site.model.options.values() if o.common_decision is not None)
    page.goto((site.out / "options" / f"{option.name}.html").as_uri())
    once = page.locator('.state-machine .graph-common g[id="common_decision"]')
    expanded = page.locator(".state-machine .graph-expanded svg")
    assert once.bounding_box()["width"] > 0 and not expanded.is_visible()
    page.click(f'label[for="expand-common-{option.name}"]')
    assert expanded.bounding_box()["width"] > 0 and not once.is_visible()
    assert page.locator('.graph-expanded g[id="expanded-common_decision"]').count() == 0


def test_search_box_finds_options(page, site):
    option = next(iter(site.model.options.values()))
    page.goto((site.out / "index.html").as_uri())
    page.fill("#search-box", option.name)
    results = page.locator("#search-results li a")
    results.first.wait_for()
    assert option.name in results.first.inner_text()
    page.keyboard.press("Enter")
    page.wait_for_url(f"**/options/{option.name}.html")
    assert option.name in page.locator("h1").inner_text()
    assert page.locator(".menu li.current").count() >= 1
