"""The IDE defects found by trying it as a new user would, each tried again in Debian chromium."""
from __future__ import annotations

import re

import pytest

from test_e2e import OPTION_FILE, cursor_line, editor_text, open_file, select, set_cursor, states_of, wait_for_graph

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


def type_in_box(page, text: str) -> None:
    box = page.locator(".inline-box .box-input")
    box.wait_for(timeout=5000)
    box.fill(text)


def test_rename_refuses_a_clash_then_previews_and_applies(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    first, second = states_of(text)[:2]
    wait_for_graph(page, first)
    set_cursor(page, text.index(f"state {first}") + len("state ") + 1)
    page.keyboard.press("F2")
    type_in_box(page, second)
    refused = page.locator(".inline-box .box-message.refused", has_text=f"state `{second}` already exists")
    refused.wait_for(timeout=5000)
    assert page.locator(".inline-box .box-apply").is_disabled()
    type_in_box(page, "walking_up")
    page.wait_for_function("() => document.querySelectorAll('.inline-box .box-edit').length > 0")
    uses = len(re.findall(rf"\b(?:state|goto)\s+{first}\b", text))
    assert page.locator(".inline-box .box-edit").count() == uses
    assert "walking_up" in page.locator(".inline-box .box-edit .after").first.inner_text()
    page.keyboard.press("Enter")
    page.wait_for_selector(".inline-box", state="detached")
    renamed = editor_text(page)
    assert f"state {first}" not in renamed and "state walking_up" in renamed
    assert len(re.findall(r"\b(?:state|goto)\s+walking_up\b", renamed)) == uses
    wait_for_graph(page, "walking_up")
    assert page.evaluate("() => window.prompt.toString()").find("native") >= 0  # no prompt replaced, none used


def _rename_go_to_ball(page) -> str:
    """Opens the option file and presses F2 on the option's name; returns the file's text."""
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, states_of(text)[0])
    set_cursor(page, text.index("option go_to_ball") + len("option go_"))
    page.keyboard.press("F2")
    return text


def test_an_option_rename_moves_the_file_and_changes_the_include(ide_page):
    page = ide_page
    text = _rename_go_to_ball(page)
    type_in_box(page, "walk_to_ball")
    page.wait_for_selector(".inline-box .box-edit.file")
    page.keyboard.press("Enter")
    new_file = "Options/walk_to_ball.xabsl"
    page.wait_for_selector(f'.tab.active[data-path="{new_file}"]', timeout=10000)
    assert page.locator(f'.tab[data-path="{OPTION_FILE}"]').count() == 0
    page.wait_for_selector(f'li.file[data-path="{new_file}"]')
    assert page.locator(f'li.file[data-path="{OPTION_FILE}"]').count() == 0
    assert editor_text(page).startswith(text[:text.index("option go_to_ball")] + "option walk_to_ball")
    agents = page.evaluate("() => window.xabslIde.pane.text('agents.xabsl')")
    assert 'include "Options/walk_to_ball.xabsl";' in agents and "go_to_ball.xabsl" not in agents
    striker = page.evaluate("() => window.xabslIde.pane.text('Options/playing_striker.xabsl')")
    assert "walk_to_ball(distance = 200" in striker
    # everything analyses cleanly with the unsaved buffers
    page.wait_for_function("() => !document.querySelector('#panel-problems li.problem.error')")


def test_an_option_rename_can_keep_the_file(ide_page):
    page = ide_page
    _rename_go_to_ball(page)
    toggle = page.locator(".inline-box input.box-option")
    assert toggle.is_checked() and f"also rename {OPTION_FILE}" in page.inner_text(".inline-box .box-option-label")
    type_in_box(page, "walk_to_ball")
    page.wait_for_selector(".inline-box .box-edit.file")
    toggle.uncheck()                                     # the plan is asked for again, without the file
    page.wait_for_function("() => document.querySelectorAll('.inline-box .box-edit').length > 0"
                           " && !document.querySelector('.inline-box .box-edit.file')")
    page.keyboard.press("Enter")
    page.wait_for_function("() => window.xabslIde.pane.text('Options/go_to_ball.xabsl')?.includes('option walk_to_ball')")
    assert page.locator(f'.tab[data-path="{OPTION_FILE}"]').count() == 1
    agents = page.evaluate("() => window.xabslIde.pane.text('agents.xabsl')")
    assert agents is None or "go_to_ball.xabsl" in agents   # the include still names the kept file


def test_clicking_a_called_option_in_the_option_graph_opens_it(ide_page):
    page = ide_page
    open_file(page, "Options/playing_striker.xabsl")
    page.wait_for_selector('#option-graph g.node[id="option_go_to_ball"]', timeout=10000)
    page.click('#option-graph g.node[id="option_go_to_ball"]')
    page.wait_for_selector(f'.tab.active[data-path="{OPTION_FILE}"]', timeout=10000)
    assert cursor_line(page) == 2  # the option's declaration


def test_quick_fixes_from_the_problem_and_from_the_squiggle(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, "arrived")
    at = text.index("goto arrived;") + len("goto ")
    select(page, at, at + len("arrived"))
    page.keyboard.type("arived")
    problem = page.locator("#panel-problems li.problem.error", has_text="has no state `arived`")
    problem.wait_for(timeout=10000)
    assert problem.locator(".hint").inner_text() == "did you mean `arrived`?"
    problem.locator("button.quick-fix", has_text="Change to arrived").click()
    page.wait_for_function("() => window.xabslIde.pane.view.state.doc.toString().includes('goto arrived;')")
    page.wait_for_function("() => !document.querySelector('#panel-problems li.problem.error')")
    # the squiggle offers the same: here, create the state the goto names
    at = editor_text(page).index("goto arrived;") + len("goto ")
    select(page, at, at + len("arrived"))
    page.keyboard.type("kicking")
    page.wait_for_selector(".cm-lintRange-error", timeout=10000)
    page.hover(".cm-lintRange-error")
    page.locator(".cm-diagnosticAction", has_text="Create state kicking").click()
    page.wait_for_function("() => /\\bstate kicking \\{/.test(window.xabslIde.pane.view.state.doc.toString())")
    wait_for_graph(page, "kicking")
    page.wait_for_function("() => !document.querySelector('#panel-problems li.problem.error')")


def test_a_state_and_a_transition_are_added_from_the_graph(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    first = states_of(editor_text(page))[0]
    wait_for_graph(page, first)
    page.click("#add-state")
    type_in_box(page, "waiting")
    page.wait_for_function("() => document.querySelectorAll('.inline-box .box-edit').length === 1")
    page.keyboard.press("Enter")
    wait_for_graph(page, "waiting")
    assert "state waiting {" in editor_text(page)
    page.click("#add-transition")
    page.click(f'#option-graph g.node[id="state_{first}"]')
    assert "now click its target" in page.locator("#graph-banner").inner_text()
    page.click('#option-graph g.node[id="state_waiting"]')
    page.wait_for_selector(f'#option-graph g.edge[id="transition_{first}__waiting"]', timeout=10000)
    assert "goto waiting;" in editor_text(page)


def test_project_tree_new_option_rename_and_delete_file(ide_page):
    page = ide_page
    page.click("#new-option")
    type_in_box(page, "dribble")
    page.wait_for_selector(".inline-box .box-edit")
    page.keyboard.press("Enter")
    page.wait_for_selector('.tab.active[data-path="Options/dribble.xabsl"]', timeout=10000)
    assert "option dribble" in editor_text(page)
    page.wait_for_selector('li.file[data-path="Options/dribble.xabsl"]:not(.outside)', timeout=10000)
    assert 'include "Options/dribble.xabsl";' in page.evaluate("() => window.xabslIde.pane.text('agents.xabsl')")
    item = page.locator('li.file[data-path="Options/dribble.xabsl"]')
    item.hover()
    item.locator("button.file-rename").click()
    type_in_box(page, "Options/dribbling.xabsl")
    page.wait_for_selector(".inline-box .box-edit")
    page.keyboard.press("Enter")
    page.wait_for_selector('.tab.active[data-path="Options/dribbling.xabsl"]', timeout=10000)
    assert 'include "Options/dribbling.xabsl";' in page.evaluate("() => window.xabslIde.pane.text('agents.xabsl')")
    item = page.locator('li.file[data-path="Options/dribbling.xabsl"]')
    item.hover()
    item.locator("button.file-delete").click()
    page.wait_for_selector(".inline-box .box-edit")
    page.click(".inline-box .box-apply")
    page.wait_for_selector('li.file[data-path="Options/dribbling.xabsl"]', state="detached", timeout=10000)
    assert page.locator('.tab[data-path="Options/dribbling.xabsl"]').count() == 0
    assert "dribbling" not in page.evaluate("() => window.xabslIde.pane.text('agents.xabsl')")
    page.wait_for_function("() => !document.querySelector('#panel-problems li.problem.error')")


def test_the_diff_panel_lists_removed_lines_before_added_ones(ide_page, behavior_copy):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    at = text.index("goto arrived;")
    select(page, at, at + len("goto arrived;"))
    page.keyboard.type("goto approach;")
    page.wait_for_selector(f'.tab.dirty[data-path="{OPTION_FILE}"]')
    target = behavior_copy / OPTION_FILE
    target.write_text(target.read_text().replace("math.abs(value = ball.angle) < 15", "math.abs(value = ball.angle) < 20"))
    bar = page.locator("#conflict-bar")
    bar.wait_for(state="visible", timeout=10000)
    bar.locator("button.diff").click()
    page.wait_for_selector("#panel-diff pre.diff")
    ops = page.eval_on_selector_all("#panel-diff pre.diff span", "els => els.map(e => e.className)")
    changed = [op for op in ops if op in ("add", "del")]
    assert changed == ["del", "del", "add", "add"], changed  # two neighbouring lines: one change


def test_references_panel_shows_each_line_of_code(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, "arrived")
    set_cursor(page, text.index("state arrived") + len("state ar"))
    page.keyboard.press("Shift+F12")
    locations = page.locator("#panel-references li.location")
    locations.first.wait_for(timeout=10000)
    lines = locations.locator(".text").all_inner_texts()
    assert lines[0] == "target state arrived {"
    assert "goto arrived;" in lines


def test_else_dedents_to_its_if(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    end = text.index("goto arrived;") + len("goto arrived;")
    set_cursor(page, end)
    page.keyboard.press("End")
    page.keyboard.press("Enter")
    page.keyboard.type("else")
    typed = editor_text(page)
    line = typed[typed.rindex("\n", 0, typed.index("else", end)) + 1:typed.index("else", end) + 4]
    if_line = text[text.rindex("\n", 0, text.index("if (ball.distance < @distance")) + 1:]
    assert line == " " * (len(if_line) - len(if_line.lstrip())) + "else"
    page.keyboard.press("Enter")
    page.keyboard.type("stay;")
    typed = editor_text(page)
    stay = typed[typed.rindex("\n", 0, typed.index("stay;", end)) + 1:typed.index("stay;", end)]
    assert len(stay) == len(line) - len("else") + 2  # the statement of the else: one level more


def test_offline_marker_while_the_server_is_gone(ide_page, ide):
    page = ide_page
    open_file(page, OPTION_FILE)
    assert page.locator("#connection").inner_text() == ""
    ide.stop()
    page.wait_for_selector("body.offline", timeout=10000)
    assert "offline" in page.locator("#connection.offline").inner_text()


def test_graph_title_is_whole_at_1600_px(chromium, ide):
    context = chromium.new_context(viewport={"width": 1600, "height": 900})
    page = context.new_page()
    try:
        page.goto(ide.url)
        page.wait_for_selector("body[data-ready=true]", timeout=15000)
        open_file(page, "Options/playing_supporter.xabsl")
        page.wait_for_function("() => document.querySelector('#graph-title').textContent.startsWith('option ')")
        for view in ("option", "decision"):
            page.click(f'.graph-toolbar button[data-view="{view}"]')
            # once the view is drawn (a cut-off title stays cut off: the wait then fails)
            page.wait_for_function("v => document.querySelector(`.graph-toolbar button[data-view='${v}']`)"
                                   ".classList.contains('active')", arg=view, timeout=10000)
            page.wait_for_function("() => { const e = document.querySelector('#graph-title');"
                                   " return e.clientWidth > 0 && e.scrollWidth <= e.clientWidth; }", timeout=5000)
    finally:
        context.close()


def test_doc_preview_legend_names_shapes_and_long_lines_wrap(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    wait_for_graph(page, "arrived")
    page.click('.graph-toolbar button[data-view="doc"]')
    frame = page.frame_locator("#doc-frame")
    legend = frame.locator(".state-machine .legend")
    legend.wait_for(timeout=15000)
    assert "Mcircle" not in legend.inner_text() and "circle" in legend.inner_text()
    blocks = frame.locator("pre.pseudocode")
    blocks.first.wait_for()
    longest = max(len(line) for line in editor_text(page).splitlines())
    assert longest > 100  # the option has an action line longer than the preview is wide
    assert blocks.evaluate_all("els => els.every(e => e.scrollWidth <= e.clientWidth)")


def test_typing_in_a_condition_description_updates_the_shown_label_at_once(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, "arrived")
    at = text.index("/** the ball moved away") + len("/** the ball moved away")
    set_cursor(page, at)
    page.keyboard.type(" quickly")
    edge = page.locator('#option-graph g.edge[id="transition_arrived__approach"]')
    page.wait_for_function("() => document.querySelector('#option-graph g.edge[id=\"transition_arrived__approach\"]')"
                           ".textContent.includes('away quickly')", timeout=10000)
    # the text was written into the shown graph, then the new layout followed with the same text
    assert page.evaluate("() => performance.getEntriesByName('xabsl:labels-patched').length") >= 1
    page.wait_for_function("() => performance.getEntriesByName('xabsl:graph-shown').length > 0", timeout=10000)
    assert "away quickly" in edge.text_content()


def test_a_problem_names_its_related_place_and_jumps_there(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, "arrived")
    first = text.index("state approach")
    at = text.index("target state arrived") + len("target state ")
    select(page, at, at + len("arrived"))
    page.keyboard.type("approach")                       # a second state `approach`
    problem = page.locator("#panel-problems li.problem.error", has_text="is declared twice")
    problem.wait_for(timeout=10000)
    place = problem.locator(".related-place")
    line = text[:first].count("\n") + 1
    assert place.text_content() == f"first declared here: {OPTION_FILE}:{line}:{first - text.rfind(chr(10), 0, first) + 6}"
    page.locator(".cm-lintRange-error", has_text="approach").first.hover()   # the squiggle says it too
    page.wait_for_selector(".cm-tooltip-lint", timeout=10000)
    assert f"first declared here: {OPTION_FILE}:{line}:" in page.inner_text(".cm-tooltip-lint")
    set_cursor(page, 0)
    place.click()
    page.wait_for_function(f"() => window.xabslIde.pane.view.state.doc.lineAt("
                           f"window.xabslIde.pane.view.state.selection.main.head).number === {line}")
