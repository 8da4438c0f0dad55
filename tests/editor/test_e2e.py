"""The IDE in a real browser: Debian chromium, headless, against `xabsl edit` on a free loopback
port serving a copy of the example behavior."""
from __future__ import annotations

import re

import pytest

pytestmark = pytest.mark.browser

OPTION_FILE = "Options/go_to_ball.xabsl"


def open_file(page, path: str) -> None:
    page.click(f'li.file[data-path="{path}"]')
    page.wait_for_selector(f'.tab.active[data-path="{path}"]')
    page.wait_for_function("p => window.xabslIde.pane.path === p", arg=path)


def editor_text(page) -> str:
    return page.evaluate("() => window.xabslIde.pane.view.state.doc.toString()")


def set_cursor(page, offset: int) -> None:
    page.evaluate("o => { const v = window.xabslIde.pane.view; v.focus(); v.dispatch({selection: {anchor: o}}); }", offset)


def select(page, start: int, end: int) -> None:
    page.evaluate("([a, b]) => { const v = window.xabslIde.pane.view; v.focus(); v.dispatch({selection: {anchor: a, head: b}}); }",
                  [start, end])


def cursor_line(page) -> int:
    return page.evaluate("() => { const s = window.xabslIde.pane.view.state; return s.doc.lineAt(s.selection.main.head).number; }")


def wait_for_cursor_line(page, line: int) -> None:
    page.wait_for_function("l => { const s = window.xabslIde.pane.view.state; return s.doc.lineAt(s.selection.main.head).number === l; }",
                           arg=line)


def wait_for_breadcrumb_state(page, state: str, **wait) -> None:
    page.wait_for_function("s => document.getElementById('breadcrumbs').textContent.includes('state ' + s)",
                           arg=state, **wait)


def states_of(text: str) -> list[str]:
    return re.findall(r"\bstate\s+([A-Za-z_][\w.]*)", text)


def wait_for_graph(page, state: str, timeout: float = 10000) -> None:
    page.wait_for_selector(f'#option-graph g.node[id="state_{state}"]', timeout=timeout)


def test_adding_a_state_adds_its_node_to_the_graph(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    first = states_of(text)[0]
    wait_for_graph(page, first)
    assert page.locator("#option-graph g.node[id=state_brand_new]").count() == 0
    set_cursor(page, text.rstrip().rfind("}"))
    page.keyboard.insert_text("\n  state brand_new {\n    action {\n    }\n  }\n")
    wait_for_graph(page, "brand_new")
    assert not page.locator("#option-graph").evaluate("e => e.classList.contains('stale')")
    for state in states_of(text):
        assert page.locator(f'#option-graph g.node[id="state_{state}"]').count() == 1


def test_an_error_is_shown_at_its_line_and_the_graph_dims(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, states_of(text)[0])
    match = re.search(r"goto\s+([A-Za-z_][\w.]*)\s*;", text)
    start, end = match.span(1)
    line = text[:start].count("\n") + 1
    select(page, start, end)
    page.keyboard.type("nowhere")
    error = page.locator(f'#panel-problems li.problem.error[data-path="{OPTION_FILE}"]', has_text="nowhere").first
    error.wait_for(timeout=10000)
    assert error.get_attribute("data-line") == str(line)
    page.wait_for_function("() => [...document.querySelectorAll('.cm-lintRange-error')].some(e => e.textContent === 'nowhere')")
    page.wait_for_selector("#option-graph.stale")
    assert page.locator("#graph-banner").is_visible()
    # the last good graph is still there
    assert page.locator(f'#option-graph g.node[id="state_{states_of(text)[0]}"]').count() == 1
    # a problem jumps to its source
    set_cursor(page, 0)
    error.click()
    assert cursor_line(page) == line


def test_completion_after_goto_offers_the_states_of_the_option(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, states_of(text)[0])
    match = re.search(r"goto\s+([A-Za-z_][\w.]*)\s*;", text)
    select(page, match.start(1), match.end(1))
    page.keyboard.press("Backspace")
    page.keyboard.press("Control+Space")
    popup = page.locator(".cm-tooltip-autocomplete")
    popup.wait_for(timeout=10000)
    labels = popup.locator(".cm-completionLabel").all_inner_texts()
    for state in states_of(text):
        assert state in labels, labels


def test_clicking_a_graph_node_moves_the_cursor_to_its_state(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    last = states_of(text)[-1]
    wait_for_graph(page, last)
    set_cursor(page, 0)
    page.click(f'#option-graph g.node[id="state_{last}"]')
    expected = text[:re.search(rf"\bstate\s+{re.escape(last)}\b", text).start()].count("\n") + 1
    wait_for_cursor_line(page, expected)
    # and the state under the cursor is highlighted in the graph (visibly: its shape is filled)
    page.wait_for_selector(f'#option-graph g.node.current[id="state_{last}"]')
    fills = page.evaluate("id => [...document.querySelectorAll(`#option-graph g.node[id=\"${id}\"] ellipse`)].map(e => getComputedStyle(e).fill)",
                          f"state_{last}")
    assert "rgb(255, 179, 0)" in fills, fills


def test_an_unsaved_edit_survives_a_page_reload(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    set_cursor(page, 0)
    page.keyboard.type("// not saved yet\n")
    page.wait_for_selector(f'.tab.dirty[data-path="{OPTION_FILE}"]')
    page.reload()
    page.wait_for_selector("body[data-ready=true]")
    page.wait_for_function("p => window.xabslIde.pane.path === p", arg=OPTION_FILE)
    assert editor_text(page).startswith("// not saved yet\n")
    assert page.locator(f'.tab.dirty[data-path="{OPTION_FILE}"]').count() == 1


def test_save_writes_the_file_and_clears_the_draft(ide_page, behavior_copy):
    page = ide_page
    open_file(page, OPTION_FILE)
    set_cursor(page, 0)
    page.keyboard.type("// saved\n")
    page.keyboard.press("Control+s")
    page.wait_for_selector(f'.tab:not(.dirty)[data-path="{OPTION_FILE}"]')
    assert (behavior_copy / OPTION_FILE).read_text().startswith("// saved\n")
    page.reload()
    page.wait_for_selector("body[data-ready=true]")
    page.wait_for_function("p => window.xabslIde.pane.path === p", arg=OPTION_FILE)
    assert page.locator(f'.tab.dirty[data-path="{OPTION_FILE}"]').count() == 0


def test_a_file_changed_on_disk_offers_reload_or_keep_mine(ide_page, behavior_copy):
    page = ide_page
    open_file(page, OPTION_FILE)
    set_cursor(page, 0)
    page.keyboard.type("// mine\n")
    page.wait_for_selector(f'.tab.dirty[data-path="{OPTION_FILE}"]')
    target = behavior_copy / OPTION_FILE
    target.write_text("// theirs\n" + target.read_text())
    bar = page.locator("#conflict-bar")
    bar.wait_for(state="visible", timeout=10000)
    bar.locator("button.diff").click()
    page.wait_for_selector("#panel-diff pre.diff")
    assert page.locator("#panel-diff .add").first.inner_text().strip() == "+ // mine"
    assert page.locator("#panel-diff .del").first.inner_text().strip() == "- // theirs"
    bar.locator("button.reload").click()
    page.wait_for_function("() => window.xabslIde.pane.view.state.doc.toString().startsWith('// theirs')")
    assert page.locator(f'.tab.dirty[data-path="{OPTION_FILE}"]').count() == 0


def test_hover_shows_the_doc_comment_and_f12_goes_to_the_definition(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, states_of(text)[0])
    match = re.search(r"goto\s+([A-Za-z_][\w.]*)\s*;", text)
    x, y = page.evaluate("o => { const r = window.xabslIde.pane.view.coordsAtPos(o); return [r.left, (r.top + r.bottom) / 2]; }",
                         match.start(1) + 2)
    page.mouse.move(x - 30, y)
    page.mouse.move(x, y, steps=4)
    tooltip = page.locator(".cm-tooltip-hover .xabsl-hover")
    tooltip.wait_for(timeout=10000)
    assert f"state {match.group(1)}" in tooltip.inner_text()
    set_cursor(page, match.start(1) + 1)
    page.keyboard.press("F12")
    expected = text[:re.search(rf"\bstate\s+{re.escape(match.group(1))}\b", text).start()].count("\n") + 1
    wait_for_cursor_line(page, expected)


def test_an_edit_that_keeps_the_graph_does_not_redraw_it(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, states_of(text)[0])
    page.wait_for_function("() => document.querySelectorAll('.cm-lintRange').length >= 0")
    renders = page.locator("#option-graph").get_attribute("data-renders")
    before = page.locator(f'#option-graph g.node[id="state_{states_of(text)[0]}"]').bounding_box()
    action = text.index("action {") + len("action {")
    set_cursor(page, action)
    page.keyboard.type(" ")
    page.wait_for_function("v => window.xabslIde.store.getState().graph.version === v",
                           arg=page.evaluate("() => window.xabslIde.store.getState().tabs.find(t => t.path === window.xabslIde.pane.path).version"))
    assert page.locator("#option-graph").get_attribute("data-renders") == renders
    after = page.locator(f'#option-graph g.node[id="state_{states_of(text)[0]}"]').bounding_box()
    assert before == after


def wait_for_analysis(page, path: str) -> None:
    """Until the analysis of the buffer's current version has arrived."""
    page.wait_for_function("""p => { const s = window.xabslIde.store.getState();
        return s.versions[p] === s.tabs.find(t => t.path === p).version; }""", arg=path, timeout=10000)


def test_the_project_tree_keeps_its_items_while_an_edit_changes_nothing_it_shows(ide_page):
    # The tree is rendered again on every analysis result; an item replaced between the press
    # and the release of the mouse button gets no click, so the click on it would be lost.
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    set_cursor(page, text.index("action {") + len("action {"))
    page.keyboard.type(" ")  # the file turns dirty: its item shows a dot
    page.wait_for_selector(f'li.file[data-path="{OPTION_FILE}"] .dirty-dot')
    wait_for_analysis(page, OPTION_FILE)
    agents = page.locator("li.file.agents").element_handle()
    mine = page.locator(f'li.file[data-path="{OPTION_FILE}"]').element_handle()
    for _ in range(3):  # analysis results that change nothing the tree shows
        page.keyboard.type(" ")
        wait_for_analysis(page, OPTION_FILE)
    assert agents.evaluate("e => e.isConnected") and mine.evaluate("e => e.isConnected")
    page.keyboard.type("}")  # an error: the tree shows its count
    page.wait_for_selector(f'li.file[data-path="{OPTION_FILE}"] .count.errors', timeout=10000)
    assert not mine.evaluate("e => e.isConnected")
    page.click("li.file.agents")  # the new items take clicks
    page.wait_for_selector(".tab.active[data-path$='agents.xabsl']")


def test_outline_and_breadcrumbs_keep_their_items_and_jump_to_where_a_state_moved(ide_page):
    # Like the tree, both are rendered again on every analysis result. An edit above the option
    # moves every state but changes nothing they show: the items stay, and jump to the new place.
    page = ide_page
    open_file(page, OPTION_FILE)
    last = states_of(editor_text(page))[-1]
    wait_for_graph(page, last)
    set_cursor(page, 0)  # above the option: no state is the current one, before and after the edit
    page.wait_for_selector("#breadcrumbs .crumb")
    item = page.locator(f'#outline li.state[data-state="{last}"]').element_handle()
    crumb = page.locator("#breadcrumbs .crumb").element_handle()
    option_line = page.evaluate("() => window.xabslIde.store.getState().options.go_to_ball.line")  # its doc comment's
    page.evaluate("() => window.xabslIde.pane.view.dispatch({changes: {from: 0, insert: '// moved\\n// down\\n'}})")
    wait_for_analysis(page, OPTION_FILE)
    moved = editor_text(page)
    assert moved.startswith("// moved\n// down\n") and cursor_line(page) == 1
    assert item.evaluate("e => e.isConnected") and crumb.evaluate("e => e.isConnected")

    def line_of(pattern: str) -> int:
        return moved[:re.search(pattern, moved, re.MULTILINE).start()].count("\n") + 1

    item.click()  # to the state where it is now, two lines further down
    wait_for_cursor_line(page, line_of(rf"\bstate\s+{re.escape(last)}\b"))
    page.locator("#breadcrumbs .crumb").first.click()  # the option crumb: to the option, moved down too
    wait_for_cursor_line(page, option_line + 2)


def test_the_state_under_the_cursor_follows_the_graph_of_an_edit(ide_page):
    # An edit at the end of a state puts the cursor past where that state ended in the graph the
    # edit was made against; when the graph of the edited text arrives, the cursor is in it again.
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    last = states_of(text)[-1]
    wait_for_graph(page, last)
    end = len(text.rstrip()[:-1].rstrip()) - 1  # just before the last state's closing brace
    set_cursor(page, end)
    wait_for_breadcrumb_state(page, last)
    note = "\n    // a note long enough to move the end of the state\n  "
    page.evaluate("([at, note]) => { const v = window.xabslIde.pane.view; v.dispatch({changes: {from: at, insert: note}, selection: {anchor: at + note.length}}); }",
                  [end, note])
    wait_for_analysis(page, OPTION_FILE)
    wait_for_breadcrumb_state(page, last, timeout=10000)
    assert page.locator(f'#outline li.state.current[data-state="{last}"]').count() == 1


def test_agents_view_colours_the_current_option_and_its_nodes_open_options(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    wait_for_graph(page, states_of(editor_text(page))[0])
    page.click("button[data-view=agents]")
    node = page.locator('#call-graph g.node[id="option_go_to_ball"]')
    node.wait_for(timeout=10000)
    fill = node.locator("polygon").first.get_attribute("fill")
    plain = page.locator('#call-graph g.node[id^="option_"]:not([id="option_go_to_ball"]) polygon').first.get_attribute("fill")
    assert fill != plain
    callers = page.evaluate("() => [...document.querySelectorAll('#call-graph g.edge title')].map(t => t.textContent)")
    caller = next(t.split("->")[0] for t in callers if t.endswith("->option_go_to_ball"))
    page.click(f'#call-graph g.node[id="{caller}"]')
    option = caller[len("option_"):]
    page.wait_for_function("o => window.xabslIde.store.getState().graph.option === o", arg=option)
    assert re.search(rf"^option\s+{option}\b", editor_text(page), re.MULTILINE)


def test_find_references_and_project_search_list_locations_that_jump(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, states_of(text)[0])
    first = states_of(text)[0]
    set_cursor(page, re.search(rf"\bstate\s+{first}\b", text).end() - 1)
    page.keyboard.press("Shift+F12")
    locations = page.locator("#panel-references li.location")
    locations.first.wait_for(timeout=10000)
    assert locations.count() >= 2  # the declaration and at least one goto
    page.fill("#search-query", "option_time")
    page.press("#search-query", "Enter")
    matches = page.locator("#panel-search li.location")
    matches.first.wait_for(timeout=10000)
    where = matches.first.locator(".where").inner_text()
    path, line, _ = where.rsplit(":", 2)
    matches.first.click()
    page.wait_for_function("p => window.xabslIde.pane.path === p", arg=path)
    assert cursor_line(page) == int(line)


def test_a_crlf_file_opens_clean_and_keeps_its_line_ends(ide_page, behavior_copy):
    page = ide_page
    target = behavior_copy / OPTION_FILE
    target.write_bytes(target.read_bytes().replace(b"\r\n", b"\n").replace(b"\n", b"\r\n"))
    open_file(page, OPTION_FILE)
    assert page.locator(f'.tab.dirty[data-path="{OPTION_FILE}"]').count() == 0
    set_cursor(page, 0)
    page.keyboard.type("// crlf\n")
    page.keyboard.press("Control+s")
    page.wait_for_selector(f'.tab:not(.dirty)[data-path="{OPTION_FILE}"]')
    data = target.read_bytes()
    assert data.startswith(b"// crlf\r\n")
    assert data.count(b"\n") == data.count(b"\r\n")


def test_decision_view_shows_the_tree_of_the_state_under_the_cursor(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, states_of(text)[0])
    page.click("button[data-view=decision]")
    last = states_of(text)[-1]
    set_cursor(page, re.search(rf"\bstate\s+{re.escape(last)}\b", text).end())
    page.wait_for_function("s => window.xabslIde.store.getState().graph.decisionState === s", arg=last)
    page.wait_for_selector("#decision-graph g.node")
    labels = " ".join(page.locator("#decision-graph g.node text").all_text_contents())
    assert "goto" in labels or "stay" in labels


def cursor(page) -> int:
    return page.evaluate("() => window.xabslIde.pane.cursor")


def test_clicks_on_the_decision_tree_show_the_source_of_conditions_and_leaves(ide_page):
    """A condition shows its expression, a leaf its goto, a shift+click on a leaf the state it
    selects; the server's node map says what each node is."""
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, "approach")
    page.click("button[data-view=decision]")
    set_cursor(page, re.search(r"\bstate\s+approach\b", text).end())
    page.wait_for_selector('#decision-graph g.node[id="dt_approach_st"]')
    nodes = page.evaluate("() => window.xabslIde.store.getState().graph.nodeMap")
    assert nodes["dt_approach_s"]["kind"] == "condition" and nodes["dt_approach_st"]["kind"] == "leaf"
    leaf = nodes["dt_approach_st"]["decision"]
    assert (leaf["leaf_index"], leaf["target"], leaf["target_node"]) == (0, "arrived", "state_arrived")
    assert nodes["state_arrived"]["kind"] == "state"
    own = text.index("initial state approach")
    page.click('#decision-graph g.node[id="dt_approach_s"]')
    condition = text.index("ball.distance < @distance + 50", own)
    page.wait_for_function("o => window.xabslIde.pane.cursor === o", arg=condition)
    set_cursor(page, 0)
    page.click('#decision-graph g.node[id="dt_approach_st"]')
    page.wait_for_function("o => window.xabslIde.pane.cursor === o", arg=text.index("goto arrived", own))
    page.click('#decision-graph g.node[id="dt_approach_se"]')
    page.wait_for_function("o => window.xabslIde.pane.cursor === o", arg=text.index("stay", own))
    page.click('#decision-graph g.node[id="dt_approach_st"]', modifiers=["Shift"])
    page.wait_for_function("o => window.xabslIde.pane.cursor === o", arg=text.index("target state arrived"))


def test_a_click_on_any_state_shows_the_common_decision(ide_page):
    page = ide_page
    open_file(page, "Options/head_control.xabsl")
    text = editor_text(page)
    page.wait_for_selector('#option-graph g.node[id="common_decision"]', timeout=10000)
    page.click('#option-graph g.node[id="common_decision"]')
    start = text.index("/** the body options want to see the field ahead */")   # the tree, from its first if's doc comment
    page.wait_for_function("o => window.xabslIde.pane.cursor === o", arg=start)


def test_alt_left_goes_back_after_go_to_definition(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, states_of(text)[0])
    match = re.search(r"goto\s+([A-Za-z_][\w.]*)\s*;", text)
    start_line = text[:match.start(1)].count("\n") + 1
    set_cursor(page, match.start(1) + 1)
    page.keyboard.press("F12")
    page.wait_for_function("l => { const s = window.xabslIde.pane.view.state; return s.doc.lineAt(s.selection.main.head).number !== l; }",
                           arg=start_line)
    page.keyboard.press("Alt+ArrowLeft")
    wait_for_cursor_line(page, start_line)
    page.keyboard.press("Alt+ArrowRight")
    page.wait_for_function("l => { const s = window.xabslIde.pane.view.state; return s.doc.lineAt(s.selection.main.head).number !== l; }",
                           arg=start_line)


def test_a_syntax_error_keeps_the_last_good_graph_dimmed(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    first = states_of(text)[0]
    wait_for_graph(page, first)
    at = text.index("decision {") + len("decision")
    select(page, at, at + 2)  # " {" -> the decision block no longer opens
    page.keyboard.type(" ((( ")
    page.wait_for_selector("#panel-problems li.problem.error")
    page.wait_for_selector("#option-graph.stale")
    assert page.locator(f'#option-graph g.node[id="state_{first}"]').count() == 1
    page.keyboard.press("Control+z")
    page.wait_for_function("() => !document.querySelector('#option-graph').classList.contains('stale')")


def test_signature_help_inside_a_call(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, states_of(text)[0])
    match = re.search(r"\b([A-Za-z_][\w.]*)\(\s*[A-Za-z_]\w*\s*=", text[text.index("action {"):])
    assert match, "the option file has a call with arguments"
    at = text.index("action {") + match.end(1) + 1  # just after "("
    set_cursor(page, at)
    page.keyboard.type(" ")
    tooltip = page.locator(".xabsl-signature")
    tooltip.wait_for(timeout=10000)
    assert match.group(1) in tooltip.inner_text()
    set_cursor(page, text.index("action {") - 2)
    page.keyboard.type(" ")
    tooltip.wait_for(state="detached", timeout=10000)


def rename_in_box(page, name: str) -> None:
    """Types the new name into the rename box and applies it once the box lists its edits."""
    box = page.locator(".inline-box .box-input")
    box.wait_for(timeout=5000)
    box.fill(name)
    page.wait_for_selector(".inline-box .box-edit", timeout=10000)
    page.keyboard.press("Enter")
    page.wait_for_selector(".inline-box", state="detached")


def test_f2_renames_a_state_everywhere_in_the_option(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    old = states_of(text)[-1]
    wait_for_graph(page, old)
    uses = len(re.findall(rf"\bgoto\s+{re.escape(old)}\b", text))
    assert uses >= 1
    # F2 on a keyword: the server finds nothing to rename there, and no box opens
    set_cursor(page, re.search(r"\bdecision\b", text).start() + 2)
    page.keyboard.press("F2")
    page.wait_for_function("() => document.querySelector('#notice').textContent.includes('nothing to rename here')")
    assert page.locator(".inline-box").count() == 0
    # on a `goto` of the state: the box names the state the server found there (not a word guessed)
    set_cursor(page, re.search(rf"\bgoto\s+{re.escape(old)}\b", text).end() - 1)
    page.keyboard.press("F2")
    page.wait_for_selector(".inline-box .box-input")
    assert page.locator(".inline-box .box-title").inner_text() == f"Rename state {old}"
    assert page.input_value(".inline-box .box-input") == old
    page.keyboard.press("Escape")
    page.wait_for_selector(".inline-box", state="detached")
    set_cursor(page, re.search(rf"\bstate\s+{re.escape(old)}\b", text).end() - 1)
    page.keyboard.press("F2")
    rename_in_box(page, "renamed_state")
    page.wait_for_function("() => window.xabslIde.pane.view.state.doc.toString().includes('state renamed_state')")
    new_text = editor_text(page)
    assert len(re.findall(r"\bgoto\s+renamed_state\b", new_text)) == uses
    assert not re.search(rf"\b(goto|state)\s+{re.escape(old)}\b", new_text)
    wait_for_graph(page, "renamed_state")
    assert page.locator(f'.tab.dirty[data-path="{OPTION_FILE}"]').count() == 1


def test_f2_renames_an_option_across_files_without_saving(ide_page, behavior_copy):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, states_of(text)[0])
    name = re.search(r"^option\s+(\w+)", text, re.MULTILINE)
    callers = [p for p in (behavior_copy / "Options").glob("*.xabsl")
               if p.name != "go_to_ball.xabsl" and re.search(rf"\b{name.group(1)}\s*(option\s*)?\(", p.read_text())]
    assert callers, "some option calls go_to_ball"
    set_cursor(page, name.start(1) + 1)
    page.keyboard.press("F2")
    rename_in_box(page, "walk_to_ball")
    caller = f"Options/{callers[0].name}"
    page.wait_for_selector(f'.tab.dirty[data-path="{caller}"]', timeout=10000)
    assert "walk_to_ball" in page.evaluate("p => window.xabslIde.pane.text(p)", caller)
    assert "go_to_ball" in callers[0].read_text()  # nothing saved


def test_completion_pops_up_in_code_but_not_in_comments(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, states_of(text)[0])
    comment = text.index("/**", text.index("state ")) + 3
    set_cursor(page, comment)
    page.keyboard.type(" go_to")
    page.wait_for_timeout(700)
    assert page.locator(".cm-tooltip-autocomplete").count() == 0
    page.keyboard.press("Escape")
    text = editor_text(page)
    action = text.index("action {") + len("action {")
    set_cursor(page, action)
    page.keyboard.press("Enter")
    page.keyboard.type("motion")
    page.locator(".cm-tooltip-autocomplete").wait_for(timeout=10000)


def test_diagnostics_land_on_the_right_text_after_characters_beyond_the_bmp(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    set_cursor(page, 0)
    page.keyboard.insert_text("// \U0001F600 \U0001F600 wide characters\n")
    text = editor_text(page)
    match = re.search(r"goto\s+([A-Za-z_][\w.]*)\s*;", text)

    def utf16(offset: int) -> int:  # CodeMirror counts UTF-16 code units, Python code points
        return len(text[:offset].encode("utf-16-le")) // 2
    assert utf16(match.start(1)) == match.start(1) + 2
    select(page, utf16(match.start(1)), utf16(match.end(1)))
    page.keyboard.type("nowhere")
    page.wait_for_function("() => [...document.querySelectorAll('.cm-lintRange-error')].some(e => e.textContent === 'nowhere')")


def test_breadcrumbs_follow_the_cursor_and_find_marks_graph_nodes(ide_page):
    page = ide_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    last = states_of(text)[-1]
    wait_for_graph(page, last)
    set_cursor(page, re.search(rf"\bstate\s+{re.escape(last)}\b", text).end())
    wait_for_breadcrumb_state(page, last)
    assert "option go_to_ball" in page.locator("#breadcrumbs").inner_text()
    page.fill("#graph-find", last)
    assert page.locator(f'#option-graph g.node.found[id="state_{last}"]').count() == 1
    page.fill("#graph-find", "")
    assert page.locator("#option-graph g.node.found").count() == 0


def test_compile_on_save_is_remembered_and_compiles_once_all_is_saved(ide_page, behavior_copy):
    """The switch survives a reload; a save then compiles, unless another file is unsaved; a
    compile saves every file first without those saves compiling again."""
    page = ide_page
    compiles = []
    page.on("websocket", lambda ws: ws.on("framesent", lambda frame: compiles.append(frame)
                                          if '"type":"compile"' in frame.replace(" ", "") else None))
    open_file(page, OPTION_FILE)
    wait_for_graph(page, states_of(editor_text(page))[0])
    page.check("#compile-on-save")
    page.reload()
    page.wait_for_selector("body[data-ready=true]", timeout=15000)
    assert page.is_checked("#compile-on-save")
    wait_for_graph(page, states_of(editor_text(page))[0])
    output = "() => window.xabslIde.store.getState().output"
    # two files edited: saving one of them does not compile
    open_file(page, "agents.xabsl")
    set_cursor(page, 0)
    page.keyboard.type("// edited\n")
    open_file(page, OPTION_FILE)
    set_cursor(page, 0)
    page.keyboard.type("// edited\n")
    page.keyboard.press("Control+s")
    page.wait_for_function("() => document.querySelector('#notice').textContent.includes('compile on save skipped')")
    assert compiles == [] and page.evaluate(output)["ok"] is None
    # saving the other one compiles
    open_file(page, "agents.xabsl")
    page.keyboard.press("Control+s")
    page.wait_for_function(f"() => ({output})().ok === true", timeout=30000)
    assert len(compiles) == 1
    assert any(p.endswith(".ic") for p in page.evaluate(output)["written"])
    assert (behavior_copy / "build" / "behavior.ic").is_file()
    # Ctrl+B with an unsaved file: its save is part of the compile and starts none of its own
    set_cursor(page, 0)
    page.keyboard.type("// again\n")
    page.keyboard.press("Control+b")
    page.wait_for_selector('.tab[data-path="agents.xabsl"]:not(.dirty)')
    for _ in range(100):
        if len(compiles) == 2:
            break
        page.wait_for_timeout(100)
    page.wait_for_function(f"() => ({output})().ok === true")
    page.wait_for_timeout(500)
    assert len(compiles) == 2
    assert (behavior_copy / "agents.xabsl").read_text().startswith("// again\n// edited\n")
