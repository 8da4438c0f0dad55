"""The generated site: complete, without dead links, deterministic; pages have what they promise."""
from __future__ import annotations

import json
import re
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import docs_gen
from docs_gen.site import build_site


class _Walk(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids: set[str] = set()
        self.links: list[str] = []

    def handle_starttag(self, tag, attrs):
        for key, value in attrs:
            if key == "id" or (key == "name" and tag == "a"):
                self.ids.add(value)
            if key in ("href", "src", "xlink:href") and value:
                self.links.append(value)


def walk_site(out: Path) -> tuple[list[str], int]:
    """Independent of docs_gen.linkcheck: every href/src/xlink:href of every page must resolve to
    a file of the site, and every fragment to an id on the target page."""
    pages = {}
    for page in sorted(out.rglob("*.html")):
        walker = _Walk()
        walker.feed(page.read_text(encoding="utf-8"))
        pages[page.resolve()] = walker
    problems, count = [], 0
    for page, walker in pages.items():
        for link in walker.links:
            parts = urlsplit(link)
            assert not parts.scheme and not link.startswith("//"), f"{page}: external link {link}"
            count += 1
            target = (page.parent / unquote(parts.path)).resolve() if parts.path else page
            if not str(target).startswith(str(out.resolve())) or not target.is_file():
                problems.append(f"{page.relative_to(out.resolve())}: {link}: missing file")
            elif parts.fragment and unquote(parts.fragment) not in pages[target].ids:
                problems.append(f"{page.relative_to(out.resolve())}: {link}: missing anchor")
    return problems, count


def test_site_has_no_dead_links(site):
    out = site.out
    problems, count = walk_site(out)
    assert problems == []
    assert count > 500
    broken, checked = docs_gen.check_links(out)
    assert broken == [] and checked == count


def test_a_page_per_option_with_one_state_node_per_state(site):
    result, out = site, site.out
    assert result.model.options
    for option in result.model.options.values():
        html = (out / "options" / f"{option.name}.html").read_text(encoding="utf-8")
        machine = html[html.index('<section class="state-machine">'):]
        machine = machine[:machine.index("</svg>")]
        state_nodes = re.findall(r'<g id="state_([^"]+)" class="node">', machine)
        assert sorted(state_nodes) == sorted(s.name for s in option.states), option.name
        for state in option.states:
            assert f'id="state-{state.name}"' in html               # a section per state
            assert f'id="decision_graph_{state.name}"' in html      # its decision-tree graph
        for param in option.params:
            assert f'id="param-{param.name}"' in html


def test_pages_for_agents_symbols_behaviors_sources(site):
    result, out = site, site.out
    model = result.model
    for agent in model.agents:
        html = (out / "agents" / f"{agent.name}.html").read_text(encoding="utf-8")
        assert f'id="option_{agent.root.name}"' in html            # option tree contains the root
    symbols = "".join(p.read_text(encoding="utf-8") for p in (out / "symbols").glob("*.html"))
    for symbol in model.input_symbols:
        assert f'id="input-{symbol.name}"' in symbols
    for symbol in model.output_symbols:
        assert f'id="{"internal" if symbol.internal else "output"}-{symbol.name}"' in symbols
    for constant in model.constants.values():
        assert f'id="const-{constant.name}"' in symbols
    for enumeration in model.enumerations.values():
        assert f'id="enum-{enumeration.name}"' in symbols
    behaviors = "".join(p.read_text(encoding="utf-8") for p in (out / "behaviors").glob("*.html"))
    for behavior in model.basic_behaviors.values():
        assert f'id="behavior-{behavior.name}"' in behaviors
    listings = list((out / "source").rglob("*.html"))
    assert len(listings) == len(result.sources)
    assert 'id="L-1"' in listings[0].read_text(encoding="utf-8")
    for page in ("index.html", "all-options.html", "all-names.html", "call-graph.html", "search.html"):
        assert (out / page).is_file()
    assert (out / docs_gen.MARKER).is_file()


def test_menu_on_every_page(site):
    pages = list(site.out.rglob("*.html"))
    assert len(pages) > len(site.model.options)
    for page in pages:
        assert '<nav class="menu"' in page.read_text(encoding="utf-8"), page


def test_tiny_soccer_cross_references_and_pseudo_code(tiny_soccer, tmp_path):
    files = build_site(tiny_soccer.model, tiny_soccer.sources)
    kick = files["options/kick_ball.html"].decode()
    # used by: kick_ball is called by play_striker in state kick
    used = kick[kick.index("Called by"):]
    used = used[:used.index("</div>")]
    assert 'href="play_striker.html"' in used and 'href="play_striker.html#state-kick"' in used
    # pseudo code links parameters, symbols, constants and enum elements to their definitions
    assert '<a class="ref ref-parameter" href="#param-foot"' in kick
    assert 'href="../symbols/soccer_symbols.html#input-ball.reachable_with"' in kick
    assert 'href="../symbols/soccer_symbols.html#const-field.length"' in kick
    assert 'href="../symbols/soccer_symbols.html#enum-foot-left"' in kick
    # per state: the basic behavior call with its arguments, linked to the parameter
    assert 'href="../behaviors/soccer_behaviors.html#behavior-shoot-strong"' in kick
    symbols = files["symbols/soccer_symbols.html"].decode()
    ball_seen = symbols[symbols.index('id="input-ball.seen"'):]
    ball_seen = ball_seen[:ball_seen.index('<div class="decl"')]
    for option in ("play_soccer", "go_to_ball"):
        assert f'href="../options/{option}.html"' in ball_seen
    behaviors = files["behaviors/soccer_behaviors.html"].decode()
    stand = behaviors[behaviors.index('id="behavior-stand_still"'):]
    assert 'href="../options/kick_ball.html#state-done"' in stand
    play = files["options/play_soccer.html"].decode()
    assert "Root option of" in play and 'href="../agents/soccer.html"' in play


def test_search_index(tiny_soccer):
    files = build_site(tiny_soccer.model, tiny_soccer.sources)
    entries = json.loads(files["search.json"])
    names = {(e["k"], e["n"]) for e in entries}
    assert ("option", "go_to_ball") in names and ("input", "ball.distance") in names
    assert ("behavior", "walk") in names and ("state", "approach") in names
    for entry in entries:
        page, _, anchor = entry["u"].partition("#")
        assert page.encode() and page in files
        if anchor:
            assert f'id="{anchor}"'.encode() in files[page]
    assert files["search-index.js"].startswith(b"window.XABSL_SEARCH_INDEX = ")


def test_output_is_deterministic(behavior, tmp_path):
    result = behavior
    first = build_site(result.model, result.sources)
    second = build_site(result.model, result.sources, jobs=1)
    assert first == second
    docs_gen.generate_site(result.model, tmp_path / "a", result.sources)
    docs_gen.generate_site(result.model, tmp_path / "b", result.sources)
    tree = lambda root: {p.relative_to(root).as_posix(): p.read_bytes() for p in root.rglob("*") if p.is_file()}
    assert tree(tmp_path / "a") == tree(tmp_path / "b")
    assert not any(re.search(rb"20\d\d-\d\d-\d\d", data) for data in first.values())


def test_option_preview_fragment(tiny_soccer):
    html = docs_gen.render_option_preview(tiny_soccer.model, "go_to_ball")
    assert html.startswith('<div class="xabsl-doc-preview doc">') and "<style>" in html
    assert ":root" not in html
    assert "<html" not in html and "<nav" not in html
    assert sorted(re.findall(r'<g id="state_([^"]+)" class="node">', html[:html.index("</svg>")])) == \
        ["approach", "arrived", "search"]
    assert 'data-ref="input:ball.seen"' in html
    assert 'xlink:href="#state-approach"' in html
    assert 'href="../' not in html
    # a called option is an option (calls hold the option's header)
    striker = docs_gen.render_option_preview(tiny_soccer.model, "play_striker")
    assert 'data-ref="option:go_to_ball" class="ref ref-option"' in striker
    assert "ref-name" not in striker
    calls = re.findall(r'<a data-ref="option:go_to_ball" class="ref ref-option"[^>]*>', striker)
    assert calls and all('title="Walks to the ball' in a for a in calls)   # the option's description



def test_markup_in_names_and_descriptions_is_escaped(tmp_path):
    from doc_factory import demo_model
    model = demo_model()
    model.options["demo"].description = "Uses <script>alert(1)</script> & more."
    docs_gen.generate_site(model, tmp_path / "site")
    page = (tmp_path / "site" / "options" / "demo.html").read_text(encoding="utf-8")
    assert "<script>alert" not in page and "&lt;script&gt;alert(1)&lt;/script&gt; &amp; more." in page
    assert "a &lt;quoted&gt; &#34;case&#34;" in page or "a &lt;quoted&gt; &quot;case&quot;" in page
    problems, _count = walk_site(tmp_path / "site")
    assert problems == []
    assert docs_gen.check_links(tmp_path / "site")[0] == []
