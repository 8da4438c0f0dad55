"""The IDE defects found by trying it as a new user would, each tried again in Debian chromium."""
from __future__ import annotations

import re

import pytest

from test_e2e import OPTION_FILE, editor_text, open_file, set_cursor, states_of, wait_for_graph

pytestmark = pytest.mark.browser


def with_syntax_error(text: str) -> str:
    """One line of the last state's action broken; the parser recovers everything else."""
    at = text.rindex("motion.walk_speed.y = ")
    return text[:at] + "motion.walk_speed.y = ;" + text[text.index("\n", at):]


@pytest.fixture
def broken_on_disk(behavior_copy):
    path = behavior_copy / OPTION_FILE
    text = path.read_text()
    path.write_text(with_syntax_error(text))
    return states_of(text)


def expect_recovered_views(page, states: list[str]) -> None:
    for state in states:
        wait_for_graph(page, state)
    assert "drawn from what the parser recovered" in page.locator("#graph-banner").inner_text()
    assert not page.locator("#option-graph").evaluate("e => e.classList.contains('stale')")
    page.wait_for_function("n => document.querySelectorAll('#outline li.state').length === n", arg=len(states))
    assert page.locator("#outline li.state").all_inner_texts()[0].startswith(states[0])


def test_a_file_broken_on_disk_shows_graph_outline_and_decision_tree(broken_on_disk, ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    expect_recovered_views(page, broken_on_disk)
    text = editor_text(page)
    page.click('.graph-toolbar button[data-view="decision"]')
    set_cursor(page, text.index("decision {", text.index(f"state {broken_on_disk[0]}")) + 3)
    page.wait_for_selector("#decision-graph g.node", timeout=10000)


def test_an_unsaved_erroneous_draft_after_a_reload_shows_its_graph(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    states = states_of(text)
    wait_for_graph(page, states[0])
    page.evaluate("t => { const v = window.xabslIde.pane.view; v.dispatch({changes: {from: 0, to: v.state.doc.length, insert: t}}); }",
                  with_syntax_error(text))
    page.wait_for_selector("#option-graph.stale")  # the last good graph, dimmed, while typing
    page.wait_for_timeout(300)  # the draft reaches localStorage
    page.reload()
    page.wait_for_selector("body[data-ready=true]", timeout=15000)
    page.wait_for_function("p => window.xabslIde.pane.path === p", arg=OPTION_FILE)
    assert re.search(r"motion\.walk_speed\.y = ;", editor_text(page))
    expect_recovered_views(page, states)
