"""The IDE's Format command, the common-decision node and its Expand switch, and the "changes
since HEAD" option graph, in a real browser against `xabsl edit` on a copy of the example
behavior (made a git repository for the changes view)."""
from __future__ import annotations

import subprocess

import pytest

from test_e2e import editor_text, open_file, set_cursor, wait_for_graph

pytestmark = pytest.mark.browser

COMMON = "Options/handle_game_state.xabsl"


def git(repo, *args: str) -> None:
    subprocess.run(["git", "-c", "user.name=test", "-c", "user.email=test@example.org", *args],
                   cwd=repo, check=True, capture_output=True)


def test_format_button_rewrites_the_buffer_as_one_undoable_edit(ide_page):
    page = ide_page
    open_file(page, "Options/go_to_ball.xabsl")
    original = editor_text(page)
    set_cursor(page, 0)
    page.keyboard.insert_text("/** ugly */ option")
    messy = editor_text(page)
    # `/** ugly */ option option go_to_ball` does not parse: nothing changes, the error is shown
    page.click("#format")
    page.wait_for_function("() => document.getElementById('notice').textContent.startsWith('not formatted')")
    assert editor_text(page) == messy
    page.keyboard.press("Control+z")
    page.wait_for_function("t => window.xabslIde.pane.view.state.doc.toString() === t", arg=original)
    # spacing the formatter puts back
    text = original.replace("  initial state", "initial    state", 1)
    page.evaluate("t => { const v = window.xabslIde.pane.view; v.dispatch({changes: {from: 0, to: v.state.doc.length, insert: t}}); }", text)
    page.keyboard.press("Shift+Alt+F")
    page.wait_for_function("t => window.xabslIde.pane.view.state.doc.toString() === t", arg=original)
    page.keyboard.press("Control+z")
    page.wait_for_function("t => window.xabslIde.pane.view.state.doc.toString() === t", arg=text)


def test_common_decision_is_one_node_and_expands(ide_page):
    page = ide_page
    open_file(page, COMMON)
    wait_for_graph(page, "waiting")
    graph = page.locator("#option-graph")
    page.wait_for_selector('#option-graph g.node[id="common_decision"]')
    assert graph.locator("g.edge.common").count() == 4
    page.click("#expand-common")
    page.wait_for_selector('#option-graph g.node[id="common_decision"]', state="detached")
    assert graph.locator("g.edge.common").count() > 4 * 4      # from every state but the target
    page.click("#expand-common")
    page.wait_for_selector('#option-graph g.node[id="common_decision"]')
    # the copy is not in a git repository: the Changes view says so and the graph stays
    page.click("#changes")
    page.wait_for_function("() => document.getElementById('changes').textContent === 'Changes (?)'")
    assert "is not in a git repository" in page.get_attribute("#changes", "title")
    assert page.locator('#option-graph g.node[id="common_decision"]').count() == 1


def test_changes_since_head_colour_the_option_graph(chromium, behavior_copy, start_ide):
    git(behavior_copy, "init", "-q")
    git(behavior_copy, "add", ".")
    git(behavior_copy, "commit", "-q", "-m", "soccer")
    server = start_ide(behavior_copy)
    context = chromium.new_context(viewport={"width": 1400, "height": 900})
    page = context.new_page()
    try:
        page.goto(server.url)
        page.wait_for_selector("body[data-ready=true]", timeout=15000)
        open_file(page, COMMON)
        wait_for_graph(page, "waiting")
        page.click("#changes")
        page.wait_for_function("() => document.getElementById('changes').textContent === 'Changes (0)'")
        text = editor_text(page)
        edited = text.replace("goto game_over;", "goto waiting;", 1)  # in the common decision
        edited = edited.replace("  state game_over {", "  target state game_over {", 1)
        page.evaluate("t => { const v = window.xabslIde.pane.view; v.dispatch({changes: {from: 0, to: v.state.doc.length, insert: t}}); }", edited)
        page.wait_for_selector('#option-graph g.edge[id="common_transition__game_over"].diff_removed')
        assert page.locator('#option-graph g.node[id="state_game_over"].diff_changed').count() == 1
        assert page.locator('#option-graph g.node[id="common_decision"].diff_changed').count() == 1
        title = page.get_attribute("#changes", "title")
        assert "removed: transition any state -> game_over" in title
        assert "changed: state game_over: target state (was: state)" in title
        page.click("#changes")
        page.wait_for_selector('#option-graph g.edge.diff_removed', state="detached")
    finally:
        context.close()
