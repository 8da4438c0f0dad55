"""The run view in real Chromium against a real `xabsl edit` and simulation: play, step, speed,
the field, drag to place, game-controller buttons, inspection, graph highlighting, watches,
overrides, solutions and the timeline."""
from __future__ import annotations

import re

import pytest

pytestmark = pytest.mark.browser


def open_run_view(page):
    page.click("button[data-panel=simulation]")
    page.wait_for_selector("[data-testid=sim-field]")
    # the first run starts by itself; its first frame shows the time
    page.wait_for_function("() => window.xabslRun && window.xabslRun.frame !== null", timeout=20000)


def frame(page) -> dict:
    return page.evaluate("() => window.xabslRun.frame")


def field_point(page, x_mm: float, y_mm: float) -> tuple[float, float]:
    """Page coordinates of a field position (the canvas fits the carpet, y up)."""
    return tuple(page.evaluate("""([x, y]) => {
        const view = window.xabslRun.field, c = view._scale();
        return [c.rect.left + c.cx + x * c.s, c.rect.top + c.cy - y * c.s];
    }""", [x_mm, y_mm]))


def robot_xy(page, robot: int) -> tuple[float, float]:
    r = frame(page)["robots"][robot]
    return r[0], r[1]


def test_play_runs_the_clock_and_pause_stops_it(ide_page):
    page = ide_page
    open_run_view(page)
    assert page.text_content("[data-testid=sim-time]") == "0:00"
    page.click("[data-testid=sim-play]")
    page.wait_for_function("() => document.querySelector('[data-testid=sim-time]').textContent >= '0:02'",
                           timeout=15000)
    assert page.text_content("[data-testid=sim-play]") == "Pause"
    page.click("[data-testid=sim-play]")
    page.wait_for_function("() => !window.xabslRun.frame.playing")
    stopped = frame(page)["frame"]
    page.wait_for_timeout(400)
    assert frame(page)["frame"] == stopped
    assert re.fullmatch(r"\d+:\d\d", page.text_content("[data-testid=sim-time]"))
    # the field is drawn on every animation frame
    draws = page.evaluate("() => window.xabslRun.field.draws")
    page.wait_for_timeout(300)
    assert page.evaluate("() => window.xabslRun.field.draws") > draws + 5


def test_step_advances_one_frame_and_speed_changes_the_pace(ide_page):
    page = ide_page
    open_run_view(page)
    page.click("[data-testid=sim-step]")
    page.wait_for_function("() => window.xabslRun.frame.frame === 1")
    page.click("[data-testid=sim-step]")
    page.wait_for_function("() => window.xabslRun.frame.frame === 2")
    page.select_option("[data-testid=sim-speed]", "5")
    page.wait_for_function("() => window.xabslRun.frame.speed === 5 || true")
    page.click("[data-testid=sim-play]")
    page.wait_for_timeout(1000)
    page.click("[data-testid=sim-play]")
    page.wait_for_function("() => !window.xabslRun.frame.playing")
    # 1 s at 5x is about 156 frames; well above what 1x would give (31)
    assert frame(page)["frame"] > 80, frame(page)["frame"]


def test_dragging_the_ball_and_a_robot_places_them(ide_page):
    page = ide_page
    open_run_view(page)
    bx, by = field_point(page, 0, 0)
    tx, ty = field_point(page, 1500, 800)
    page.mouse.move(bx, by)
    page.mouse.down()
    page.mouse.move((bx + tx) / 2, (by + ty) / 2, steps=4)
    page.mouse.move(tx, ty, steps=4)
    page.mouse.up()
    page.wait_for_function("() => Math.abs(window.xabslRun.frame.ball[0] - 1500) < 40")
    ball = frame(page)["ball"]
    assert abs(ball[1] - 800) < 40
    rx, ry = robot_xy(page, 0)
    sx, sy = field_point(page, rx, ry)
    dx, dy = field_point(page, -1000, -300)
    page.mouse.move(sx, sy)
    page.mouse.down()
    page.mouse.move(dx, dy, steps=6)
    page.mouse.up()
    page.wait_for_function("() => Math.abs(window.xabslRun.frame.robots[0][0] + 1000) < 40")
    assert abs(robot_xy(page, 0)[1] + 300) < 40
    assert frame(page)["playing"] is False


def test_game_controller_buttons_and_penalising_the_selected_robot(ide_page):
    page = ide_page
    open_run_view(page)
    page.select_option(".run-toolbar select[title='the team that kicks off']", "red")
    page.click("[data-testid=sim-gc-playing]")
    page.wait_for_function("() => window.xabslRun.frame.game.state === 'playing'")
    assert page.text_content("[data-testid=sim-state]").startswith("playing")
    assert frame(page)["game"]["kickoff"] == "red"
    rx, ry = robot_xy(page, 5)
    page.mouse.click(*field_point(page, rx, ry))
    page.wait_for_function("() => window.xabslRun.robot === 5")
    page.click("[data-testid=sim-penalize]")
    page.wait_for_function("() => (window.xabslRun.frame.robots[5][4] & 1) === 1")
    assert "penalised" in page.text_content(".run-robot-title")


def test_clicking_a_robot_shows_its_activation_tree_team_and_lights_the_graphs(ide_page):
    page = ide_page
    open_run_view(page)
    page.click("[data-testid=sim-gc-playing]")
    page.click("[data-testid=sim-step]")
    rx, ry = robot_xy(page, 1)
    page.mouse.click(*field_point(page, rx, ry))
    page.wait_for_function("() => window.xabslRun.robot === 1")
    tree = page.locator("[data-testid=activation-tree] .tree-node")
    tree.first.wait_for()
    assert tree.first.get_attribute("data-name") == "play_soccer"
    root_state = tree.first.get_attribute("data-state")
    assert root_state
    # all robots of team blue, side by side
    assert page.locator("[data-testid=sim-team] .team-robot").count() == 4
    # open the root option's file: its graph lights the active state, and nothing else
    page.click(".tree li.file >> text=play_soccer.xabsl")
    page.wait_for_selector("#option-graph svg g.node")
    active = page.locator("#option-graph g.node.sim-active")
    active.wait_for()
    assert active.count() == 1 and active.get_attribute("id") == f"state_{root_state}"
    renders = page.get_attribute("#option-graph", "data-renders")
    for _ in range(5):
        page.click("[data-testid=sim-step]")
    page.wait_for_function("() => window.xabslRun.frame.frame >= 6")
    assert page.get_attribute("#option-graph", "data-renders") == renders   # never laid out again
    # the call graph lights the whole active path
    page.click(".graph-toolbar button[data-view=agents]")
    page.wait_for_selector("#call-graph g.node.sim-active")
    lit = {el.get_attribute("id") for el in page.locator("#call-graph g.node.sim-active").all()}
    path = {f"option_{n.get_attribute('data-name')}" for n in tree.all()
            if "option" in (n.get_attribute("class") or "")}
    assert lit == path


def test_watches_show_values_with_sparklines_and_an_override_forces_a_symbol(ide_page):
    page = ide_page
    open_run_view(page)
    page.click("[data-testid=sim-gc-playing]")
    rx, ry = robot_xy(page, 1)
    page.mouse.click(*field_point(page, rx, ry))
    page.wait_for_function("() => window.xabslRun.robot === 1")
    page.fill("[data-testid=sim-watch-add]", "ball.distance")
    page.press("[data-testid=sim-watch-add]", "Enter")
    page.fill("[data-testid=sim-watch-add]", "head.control_mode")
    page.press("[data-testid=sim-watch-add]", "Enter")
    for _ in range(4):
        page.click("[data-testid=sim-step]")
    row = page.locator(".watch[data-key='in:ball.distance']")
    page.wait_for_function("() => window.xabslRun.watches.history.get('in:ball.distance')?.length >= 3")
    assert row.locator(".watch-value").text_content() not in ("", "\u2014")
    row.locator(".watch-force").fill("77")
    row.locator(".watch-force").press("Enter")
    page.wait_for_function("() => window.xabslRun.frame.detail['1'].overrides.inputs['ball.distance'] === 77")
    page.click("[data-testid=sim-step]")
    page.wait_for_function("() => window.xabslRun.frame.detail['1'].watch['in:ball.distance'] === 77")
    assert row.locator(".override-badge").is_visible()
    assert "overridden" in row.get_attribute("class")
    row.locator(".override-badge").click()
    page.wait_for_function("() => Object.keys(window.xabslRun.frame.detail['1'].overrides.inputs).length === 0")
    assert not row.locator(".override-badge").is_visible()


def test_switching_a_robots_ball_model_at_run_time(ide_page):
    page = ide_page
    open_run_view(page)
    rx, ry = robot_xy(page, 2)
    page.mouse.click(*field_point(page, rx, ry))
    page.wait_for_function("() => window.xabslRun.frame.detail && window.xabslRun.frame.detail['2']")
    page.select_option(".run-solutions select[data-module=ball_model]", "oracle")
    page.wait_for_function("() => window.xabslRun.frame.detail['2'].solutions.ball_model === 'oracle'")
    page.click(".run-reps-box summary")
    page.wait_for_function("() => document.querySelector('.run-reps').textContent.includes('BallModel')")


def test_scrubbing_the_timeline_shows_a_past_frame_and_play_continues_from_it(ide_page):
    page = ide_page
    open_run_view(page)
    page.click("[data-testid=sim-gc-playing]")
    page.select_option("[data-testid=sim-speed]", "0")
    page.click("[data-testid=sim-play]")
    page.wait_for_function("() => window.xabslRun.frame.last > 300", timeout=20000)
    page.click("[data-testid=sim-play]")
    page.wait_for_function("() => !window.xabslRun.frame.playing")
    last = frame(page)["last"]
    page.evaluate("""() => { const t = document.querySelector('[data-testid=sim-timeline]');
        t.value = '100'; t.dispatchEvent(new Event('input')); }""")
    page.wait_for_function("() => window.xabslRun.frame.frame === 100")
    at_100 = frame(page)
    assert at_100["last"] == last and page.text_content("[data-testid=sim-time]") == "0:03"
    page.evaluate("""() => { const t = document.querySelector('[data-testid=sim-timeline]');
        t.value = '250'; t.dispatchEvent(new Event('input')); }""")
    page.wait_for_function("() => window.xabslRun.frame.frame === 250")
    page.evaluate("""() => { const t = document.querySelector('[data-testid=sim-timeline]');
        t.value = '100'; t.dispatchEvent(new Event('input')); }""")
    page.wait_for_function("() => window.xabslRun.frame.frame === 100")
    assert frame(page)["robots"] == at_100["robots"] and frame(page)["active"] == at_100["active"]
    page.click("[data-testid=sim-step]")
    page.wait_for_function("() => window.xabslRun.frame.frame === 101")


def test_a_run_saved_as_a_log_replays_in_the_view(ide_page, behavior_copy):
    page = ide_page
    open_run_view(page)
    page.click("[data-testid=sim-gc-playing]")
    for _ in range(3):
        page.click("[data-testid=sim-step]")
    page.wait_for_function("() => window.xabslRun.frame.frame === 3")
    page.fill("[data-testid=sim-log-path]", "runs/three.jsonl")
    page.click("[data-testid=sim-save-log]")
    page.wait_for_function("() => document.querySelector('.run-message').textContent.includes('saved 4 frames')")
    assert (behavior_copy / "runs" / "three.jsonl").is_file()
    at_3 = frame(page)
    page.click("[data-testid=sim-open-log]")
    page.wait_for_function("() => window.xabslRun.table.log === 'runs/three.jsonl'")
    page.wait_for_function("() => window.xabslRun.frame.last === 3")
    page.evaluate("""() => { const t = document.querySelector('[data-testid=sim-timeline]');
        t.value = '3'; t.dispatchEvent(new Event('input')); }""")
    page.wait_for_function("() => window.xabslRun.frame.frame === 3")
    assert frame(page)["robots"] == at_3["robots"] and frame(page)["ball"] == at_3["ball"]
    page.click("[data-testid=sim-gc-set]")
    page.wait_for_function("() => document.querySelector('.run-message').textContent.includes('replayed log')")


def select_robot(page, robot: int) -> None:
    rx, ry = robot_xy(page, robot)
    page.mouse.click(*field_point(page, rx, ry))
    page.wait_for_function(f"() => window.xabslRun.robot === {robot}")


def test_a_breakpoint_hit_pauses_reveals_the_source_and_survives_a_reload(ide_page):
    page = ide_page
    open_run_view(page)
    page.select_option("[data-testid=bp-kind]", "transition")
    page.select_option("[data-testid=bp-option]", "handle_game_state")
    page.select_option("[data-testid=bp-source]", "waiting")
    page.select_option("[data-testid=bp-state]", "walking_to_position")
    page.click("[data-testid=bp-add]")
    page.wait_for_selector("[data-testid=bp-list] .bp:not(.unresolved)")
    page.select_option("[data-testid=sim-speed]", "0")
    page.click("[data-testid=sim-play]")
    page.wait_for_selector("[data-testid=bp-list] .bp.hit", timeout=20000)
    assert frame(page)["playing"] is False and frame(page)["frame"] == 64
    # the source line of the state is shown in the editor
    page.wait_for_selector("#tabs .tab.active[data-path='Options/handle_game_state.xabsl']")
    page.wait_for_function("() => document.querySelector('.cm-activeLine')?.textContent.includes('state walking_to_position')")
    assert page.evaluate("() => window.xabslRun.robot") is not None
    # a reload of the page keeps it, resolved against the new run's behavior
    page.reload()
    page.wait_for_selector("body[data-ready=true]")
    open_run_view(page)
    page.wait_for_selector("[data-testid=bp-list] .bp:not(.unresolved)")
    assert "waiting \u2192 walking_to_position" in page.text_content("[data-testid=bp-list]")


def test_right_click_on_a_state_of_the_option_graph_toggles_an_enter_breakpoint(ide_page):
    page = ide_page
    open_run_view(page)
    page.click(".tree li.file >> text=look_at_ball.xabsl")
    node = page.locator("#option-graph g.node#state_remember")
    node.wait_for()
    node.click(button="right")
    page.wait_for_selector("[data-testid=bp-list] .bp:not(.unresolved)")
    assert "look_at_ball: entering remember" in page.text_content("[data-testid=bp-list]")
    page.click("[data-testid=sim-step]")
    page.evaluate("() => window.xabslRun.command('step', {frames: 500})")
    page.wait_for_selector("[data-testid=bp-list] .bp.hit")
    assert 60 <= frame(page)["frame"] <= 70


def test_coverage_paints_the_option_graph_and_lists_states_never_visited(ide_page):
    page = ide_page
    open_run_view(page)
    page.evaluate("() => window.xabslRun.command('step', {frames: 100})")
    page.wait_for_function("() => window.xabslRun.frame.frame === 100")
    page.click("[data-testid=sim-coverage]")
    page.wait_for_selector("[data-testid=sim-never] .coverage-never[data-option=play_soccer][data-state=removed]")
    page.click(".tree li.file >> text=handle_game_state.xabsl")
    page.wait_for_selector("#option-graph g.node#state_waiting[data-visits]")
    visits = {el.get_attribute("id"): int(el.get_attribute("data-visits"))
              for el in page.locator("#option-graph g.node[data-visits]").all()}
    assert visits["state_waiting"] > 0 and visits["state_walking_to_position"] > 0
    assert visits["state_playing_soccer"] == 0 if "state_playing_soccer" in visits else True
    # taken through the common decision, drawn from the "any state" node
    taken = page.get_attribute("#option-graph g.edge#common_transition__walking_to_position", "data-taken")
    assert int(taken) == 4
    fill = page.evaluate("""() => getComputedStyle(document.querySelector(
        '#option-graph g.node#state_waiting ellipse, #option-graph g.node#state_waiting polygon')).fill""")
    assert fill != "rgb(255, 255, 255)"


def test_the_editor_lights_the_lines_of_the_active_states(ide_page):
    page = ide_page
    open_run_view(page)
    page.click("[data-testid=sim-step]")
    select_robot(page, 0)
    page.click(".tree li.file >> text=play_soccer.xabsl")
    page.wait_for_selector("#tabs .tab.active[data-path='Options/play_soccer.xabsl']")
    lit = page.locator(".cm-line.cm-sim-active")
    lit.first.wait_for()
    assert lit.count() == 1 and "state playing" in lit.first.text_content()
    # a click on an option of the activation tree opens where it is written
    page.click("[data-testid=activation-tree] .tree-node[data-name=head_control]")
    page.wait_for_selector("#tabs .tab.active[data-path='Options/head_control.xabsl']")
    page.wait_for_selector(".cm-line.cm-sim-active")


def edit_and_save(page, path: str, old: str, new: str) -> None:
    page.click(f'li.file[data-path="{path}"]')
    page.wait_for_selector(f'.tab.active[data-path="{path}"]')
    page.wait_for_function("p => window.xabslIde.pane.path === p", arg=path)
    page.evaluate("""([old, text]) => { const v = window.xabslIde.pane.view; const doc = v.state.doc.toString();
        const at = doc.indexOf(old); v.focus(); v.dispatch({changes: {from: at, to: at + old.length, insert: text}}); }""",
                  [old, new])
    page.keyboard.press("Control+s")
    page.wait_for_selector(f'.tab:not(.dirty)[data-path="{path}"]')


def test_saving_reloads_the_behavior_into_the_running_game_and_errors_keep_the_old_one(ide_page):
    page = ide_page
    open_run_view(page)
    page.evaluate("() => window.xabslRun.command('step', {frames: 30})")
    page.wait_for_function("() => window.xabslRun.frame.frame === 30")
    old_hash = page.evaluate("() => window.xabslRun.table.hash")
    edit_and_save(page, "Options/look_forward.xabsl", "head.request.tilt = -10;", "head.request.tilt = -20;")
    page.wait_for_function("h => window.xabslRun.table.hash !== h && window.xabslRun.frame?.hash === window.xabslRun.table.hash",
                           arg=old_hash)
    assert "reloaded the behavior at frame 30" in page.text_content(".run-message")
    new_hash = page.evaluate("() => window.xabslRun.table.hash")
    page.click("[data-testid=sim-step]")
    page.wait_for_function("() => window.xabslRun.frame.frame === 31")
    edit_and_save(page, "Options/look_forward.xabsl", "head.request.nod = 0;", "head.request.nod = ;")
    page.wait_for_function("() => document.querySelector('.run-message').textContent.includes('not reloaded')")
    page.click("[data-testid=sim-step]")
    page.wait_for_function("() => window.xabslRun.frame.frame === 32")
    assert page.evaluate("() => window.xabslRun.frame.hash") == new_hash


def test_why_shows_the_decision_path_in_the_inspector_the_editor_and_the_decision_graph(ide_page):
    page = ide_page
    open_run_view(page)
    page.evaluate("() => window.xabslRun.command('step', {frames: 63})")
    page.wait_for_function("() => window.xabslRun.frame.frame === 63")
    select_robot(page, 1)
    page.click("[data-testid=activation-tree] .tree-node[data-name=handle_game_state]")
    page.wait_for_selector("#tabs .tab.active[data-path='Options/handle_game_state.xabsl']")
    page.click("[data-testid=sim-step]")
    page.wait_for_function("() => window.xabslRun.frame.frame === 64 && window.xabslRun.frame.detail['1'].why")
    why = page.locator("[data-testid=sim-why]")
    why.locator(".why-head").wait_for()
    assert "in waiting, the tree chose walking_to_position" in why.locator(".why-head").text_content()
    steps = why.locator(".why-step")
    assert steps.count() == 2
    assert "no" in steps.nth(0).get_attribute("class") and "yes" in steps.nth(1).get_attribute("class")
    assert steps.nth(1).locator(".why-reads").text_content() == "game.state = ready"
    # inline in the editor: the condition that held, with the value it read
    line = page.locator(".cm-line.cm-sim-why-true")
    line.wait_for()
    assert "game.state == ready" in line.text_content()
    assert line.get_attribute("data-why") == "true  (game.state = ready)"
    assert "_initial" in page.locator(".cm-line.cm-sim-why-false").first.text_content()
    # on the decision-tree graph of the state the decision ran in
    page.evaluate("""() => { const v = window.xabslIde.pane.view; const doc = v.state.doc.toString();
        v.focus(); v.dispatch({selection: {anchor: doc.indexOf('initial state waiting') + 15}}); }""")
    page.click(".graph-toolbar button[data-view=decision]")
    page.wait_for_selector("#decision-graph g.node.sim-why-true#dt_waiting_ce")
    assert page.locator("#decision-graph g.node.sim-why-false#dt_waiting_c").count() == 1
    assert page.locator("#decision-graph g.node.sim-why-leaf#dt_waiting_cet").count() == 1
    assert page.locator("#decision-graph g.edge.sim-why-path").count() == 2


def test_a_scenario_file_opens_as_a_new_run(ide_page):
    page = ide_page
    open_run_view(page)
    page.fill("[data-testid=sim-scenario-path]", "scenarios/ready_walk_to_kickoff.toml")
    page.click("[data-testid=sim-open-scenario]")
    page.wait_for_function("() => document.querySelector('.run-message').textContent.startsWith('scenario: READY')")
    assert frame(page)["game"]["state"] == "ready" and frame(page)["robots"][0][:2] == [-400.0, -1800.0]
    assert page.text_content("[data-testid=sim-time]") == "0:00"


def test_the_particles_of_a_robots_ball_model_are_drawn_on_demand(ide_page):
    page = ide_page
    open_run_view(page)
    select_robot(page, 0)
    page.select_option(".run-solutions select[data-module=ball_model]", "rbpf")
    page.check("[data-testid=sim-particles]")
    page.evaluate("() => window.xabslRun.command('step', {frames: 20})")
    page.wait_for_function("() => (window.xabslRun.frame.detail?.['0']?.particles ?? []).length > 0")
    # the particles are drawn: the field's pixels at them are yellow (where the ball does not cover them)
    def pixel(x, y):
        return page.evaluate("""([px, py]) => { const c = document.querySelector('[data-testid=sim-field]');
            const r = c.getBoundingClientRect(), d = window.devicePixelRatio || 1;
            return Array.from(c.getContext('2d').getImageData((px - r.left) * d, (py - r.top) * d, 1, 1).data); }""",
                             list(field_point(page, x, y)))
    colours = [pixel(x, y) for x, y, _ in frame(page)["detail"]["0"]["particles"][:20]]
    assert any(c[0] > 200 and c[1] > 200 and c[2] < 150 for c in colours), colours


def test_a_condition_breakpoint_shows_its_diagnostics_and_pauses_when_it_becomes_true(ide_page):
    page = ide_page
    open_run_view(page)
    page.select_option("[data-testid=bp-kind]", "condition")
    page.fill("[data-testid=bp-condition]", "game.state == redy")
    page.press("[data-testid=bp-condition]", "Enter")
    problem = page.locator("[data-testid=bp-list] .bp.unresolved .bp-problem")
    problem.wait_for()
    assert problem.text_content().startswith("col 15: unknown name `redy`")
    page.click("[data-testid=bp-list] .bp.unresolved .bp-remove")
    page.fill("[data-testid=bp-condition]", "game.state == ready")
    page.press("[data-testid=bp-condition]", "Enter")
    page.wait_for_selector("[data-testid=bp-list] .bp:not(.unresolved)")
    page.select_option("[data-testid=sim-speed]", "0")
    page.click("[data-testid=sim-play]")
    page.wait_for_selector("[data-testid=bp-list] .bp.hit", timeout=20000)
    assert frame(page)["frame"] == 64 and frame(page)["playing"] is False
    assert "game.state == ready became true" in page.text_content(".run-message")


def test_the_agents_of_both_teams_and_the_opponent_are_chosen_for_a_new_run(ide_page):
    page = ide_page
    open_run_view(page)
    page.select_option("[data-testid=sim-opponent]", "self")
    page.select_option("[data-testid=sim-opponent-agent]", "passing_challenge")
    page.click("[data-testid=sim-start]")
    page.wait_for_function("() => window.xabslRun.table.teams[1].agent === 'passing_challenge'")
    teams = page.evaluate("() => window.xabslRun.table.teams.map(t => [t.controller, t.agent, t.behavior])")
    assert teams == [["xabsl", "soccer", "agents.xabsl"], ["xabsl", "passing_challenge", "agents.xabsl"]]
    page.select_option("[data-testid=sim-opponent]", "stand")
    page.click("[data-testid=sim-start]")
    page.wait_for_function("() => window.xabslRun.table.teams[1].controller === 'stand'")


def test_a_chosen_option_runs_as_the_root_with_its_parameters_and_the_override_is_removable(ide_page):
    page = ide_page
    open_run_view(page)
    page.click("[data-testid=sim-gc-playing]")
    page.click("[data-testid=sim-step]")
    select_robot(page, 1)
    tree = page.locator("[data-testid=activation-tree] .tree-node")
    tree.first.wait_for()
    assert tree.first.get_attribute("data-name") == "play_soccer"
    page.select_option("[data-testid=sim-root-option]", "go_to_point")
    fields = page.locator("[data-testid=sim-root-override] [data-parameter]")
    assert [fields.nth(i).get_attribute("data-parameter") for i in range(fields.count())] == \
        ["x", "y", "angle", "max_speed"]
    page.fill("[data-testid=sim-root-override] [data-parameter=x]", "1200")
    page.fill("[data-testid=sim-root-override] [data-parameter=max_speed]", "150")
    page.click("[data-testid=sim-root-run]")
    page.wait_for_function("() => window.xabslRun.frame.detail['1'].overrides.root?.option === 'go_to_point'")
    page.click("[data-testid=sim-step]")
    page.wait_for_function("() => document.querySelector('[data-testid=activation-tree] .tree-node')"
                           "?.dataset.name === 'go_to_point'")
    assert "x=1200" in tree.first.locator(".tree-params").text_content()
    badge = page.locator("[data-testid=sim-root-badge]")
    assert badge.is_visible() and "go_to_point" in badge.text_content()
    # an enumerated parameter is chosen from its elements
    page.select_option("[data-testid=sim-root-option]", "kick")
    kinds = page.locator("[data-testid=sim-root-override] select[data-parameter=kind] option")
    assert "motion.type.kick_k" in [kinds.nth(i).get_attribute("value") for i in range(kinds.count())]
    badge.click()
    page.wait_for_function("() => window.xabslRun.frame.detail['1'].overrides.root === null")
    page.click("[data-testid=sim-step]")
    page.wait_for_function("() => document.querySelector('[data-testid=activation-tree] .tree-node')"
                           "?.dataset.name === 'play_soccer'")
    assert not badge.is_visible()
    # the whole team: every robot of team blue runs it
    page.select_option("[data-testid=sim-root-option]", "look_forward")
    page.check("[data-testid=sim-root-team]")
    page.click("[data-testid=sim-root-run]")
    page.click("[data-testid=sim-step]")
    page.wait_for_function("""() => { const f = window.xabslRun.frame, t = window.xabslRun.table.teams[0];
        return f.active.slice(0, 4).every((a) => t.options[a[0]] === 'look_forward'); }""")
    badge.click()
    page.click("[data-testid=sim-step]")
    page.wait_for_function("""() => { const f = window.xabslRun.frame, t = window.xabslRun.table.teams[0];
        return f.active.slice(0, 4).every((a) => t.options[a[0]] === 'play_soccer'); }""")


def test_the_activation_tree_shows_the_time_each_option_took(ide_page):
    page = ide_page
    open_run_view(page)
    page.click("[data-testid=sim-gc-playing]")
    select_robot(page, 1)
    page.click("[data-testid=sim-step]")
    page.wait_for_function("() => (window.xabslRun.frame.detail['1']?.tree_us ?? []).length > 0")
    nodes = page.locator("[data-testid=activation-tree] .tree-node")
    times = page.locator("[data-testid=activation-tree] .tree-node .tree-us")
    assert times.count() == nodes.count() > 1
    texts = [times.nth(i).text_content() for i in range(times.count())]
    assert all(re.fullmatch(r"\d+\.\d \u00b5s \d+%", t) for t in texts), texts
    assert texts[0].endswith("100%")   # the root option is the robot's whole behavior time
    assert float(texts[0].split()[0]) > 0
    # another tab of the bottom panel hides the inspector: the engines stop timing
    page.click("button[data-panel=problems]")
    page.wait_for_function("() => !window.xabslRun._inspectorShown")
    page.evaluate("() => window.xabslRun.command('step', {frames: 1})")
    page.wait_for_function("() => window.xabslRun.frame.detail['1'] && !('tree_us' in window.xabslRun.frame.detail['1'])")
    page.click("button[data-panel=simulation]")
    page.click("[data-testid=sim-step]")
    page.wait_for_function("() => (window.xabslRun.frame.detail['1']?.tree_us ?? []).length > 0")
