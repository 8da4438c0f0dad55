"""The run view's simulation channel (`/ws/run`) over a real server and a real simulation: runs,
frames, the timeline, interventions, and hostile messages (an error reply, never a crash)."""
from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
from starlette.testclient import TestClient

from bench.ide_server import copy_example
from editor.server.app import create_app
from editor.server.project import Project
from editor.server.run_payloads import MAX_RUN_MESSAGE_BYTES

@pytest.fixture
def behavior(tmp_path) -> Path:
    return copy_example(tmp_path / "soccer")


@pytest.fixture
def client(behavior):
    app = create_app(Project.open(behavior), watch=False, allowed_hosts=["testserver"])
    with TestClient(app) as test_client:
        yield test_client


class Run:
    """A run channel: requests with ids, and the pushed messages seen while waiting."""

    def __init__(self, ws):
        self.ws = ws
        self.next_id = 1
        self.pushed: list[dict] = []
        self.table: dict | None = None   # the newest behavior table

    def request(self, type_: str, **fields) -> dict:
        rid = self.next_id
        self.next_id += 1
        self.ws.send_text(json.dumps({"type": type_, "id": rid, **fields}))
        return self.reply(rid)

    def reply(self, rid) -> dict:
        while True:
            message = self.ws.receive_json()
            if message.get("type") == "reply" and message.get("id") == rid:
                return message
            if message.get("type") == "run":
                self.table = message
            self.pushed.append(message)

    def last(self, kind: str) -> dict:
        return [m for m in self.pushed if m["type"] == kind][-1]

    def frame_after(self, request: str, **fields) -> dict:
        self.pushed.clear()
        reply = self.request(request, **fields)
        assert "error" not in reply, reply
        return self.last("frame")


@pytest.fixture
def run(client):
    with client.websocket_connect("/ws/run") as ws:
        channel = Run(ws)
        reply = channel.request("start", agent="soccer", seed=3)
        assert reply["result"]["agents"] == ["soccer", "passing_challenge"]
        yield channel


def test_start_sends_the_behavior_table_and_a_first_frame_tagged_with_its_hash(run):
    table, frame = run.table, run.last("frame")
    assert [t["team"] for t in table["teams"]] == ["blue", "red"]
    assert table["teams"][0]["behavior"] == "agents.xabsl" and table["teams"][0]["agent"] == "soccer"
    assert "play_soccer" in table["teams"][0]["options"]
    assert len(table["robots"]) == 8 and table["field"]["length"] == 5400
    assert frame["hash"] == table["hash"] and frame["frame"] == 0 and len(frame["robots"]) == 8


def test_steps_advance_time_and_every_frame_carries_each_robots_active_path(run):
    frame = run.frame_after("step", frames=40)
    assert frame["frame"] == 40 and frame["t_ms"] == 40 * 32 and frame["last"] == 40
    table = run.table["teams"][0]
    options = [table["options"][o] for o in frame["active"][0][0::2]]
    assert options[0] == "play_soccer"
    state = table["states"][frame["active"][0][0]][frame["active"][0][1]]
    assert state in table["states"][table["options"].index("play_soccer")]


def test_play_paces_frames_to_the_speed_and_pause_stops(run):
    run.request("speed", speed=2)
    run.request("play")
    time.sleep(1.0)
    frame = run.frame_after("pause")
    # 1 s at 2x is about 62 frames of 32 ms; allow a slow machine its slack.
    assert 35 <= frame["frame"] <= 75, frame["frame"]
    assert frame["playing"] is False
    time.sleep(0.3)
    assert run.frame_after("select", robots=[])["frame"] == frame["frame"]


def test_seek_shows_a_past_frame_exactly_as_it_was(run):
    first = run.frame_after("step", frames=70)
    later = run.frame_after("step", frames=30)
    assert later["frame"] == 100
    again = run.frame_after("seek", frame=70)
    assert again["frame"] == 70 and again["robots"] == first["robots"] and again["active"] == first["active"]
    assert again["last"] == 100   # the future is kept until something changes the game
    forward = run.frame_after("step", frames=30)
    assert forward["robots"] == later["robots"]


def test_placing_the_ball_in_the_past_starts_another_future(run):
    run.frame_after("step", frames=100)
    run.frame_after("seek", frame=50)
    placed = run.frame_after("place_ball", x=1000.0, y=-500.0)
    assert placed["ball"][:2] == [1000.0, -500.0] and placed["last"] == 50
    assert run.frame_after("step", frames=5)["last"] == 55
    # the placement is part of the timeline: going back to frame 50 shows it
    run.frame_after("seek", frame=52)
    assert run.frame_after("seek", frame=50)["ball"][:2] == [1000.0, -500.0]


def test_stepping_through_an_intervention_of_the_timeline_replays_it(run):
    run.frame_after("step", frames=64)
    run.frame_after("place_ball", x=-1200.0, y=300.0)     # at frame 64, a snapshot frame
    run.frame_after("step", frames=20)
    run.frame_after("seek", frame=10)
    replayed = run.frame_after("step", frames=54)
    assert replayed["frame"] == 64 and replayed["ball"][:2] == [-1200.0, 300.0]
    assert run.frame_after("step", frames=20)["last"] == 84


def test_selected_robot_frames_carry_its_tree_watches_and_overrides(run):
    run.request("select", robots=[1], inputs=["ball.distance"], outputs=["motion.type"], reps=True)
    frame = run.frame_after("step", frames=3)
    detail = frame["detail"]["1"]
    assert detail["tree"][0][:2] == ["o", "play_soccer"]
    assert set(detail["watch"]) == {"in:ball.distance", "out:motion.type"}
    assert "BallModel" in detail["representations"]
    forced = run.frame_after("override", robot=1, kind="input", symbol="ball.distance", value=123.0)
    assert forced["detail"]["1"]["overrides"]["inputs"] == {"ball.distance": 123.0}
    assert run.frame_after("step")["detail"]["1"]["watch"]["in:ball.distance"] == 123.0
    removed = run.frame_after("override", robot=1, kind="input", symbol="ball.distance", value=None)
    assert removed["detail"]["1"]["overrides"]["inputs"] == {}


def test_game_controller_buttons_change_the_game(run):
    frame = run.frame_after("game_state", state="playing", kickoff="red")
    assert frame["game"]["state"] == "playing" and frame["game"]["kickoff"] == "red"
    penalized = run.frame_after("penalize", robot=5, penalized=True)
    assert penalized["robots"][5][4] & 1
    back = run.frame_after("penalize", robot=5, penalized=False)
    assert not back["robots"][5][4] & 1


def test_a_module_solution_switches_for_one_robot(run):
    run.request("select", robots=[2])
    frame = run.frame_after("solution", robot=2, module="ball_model", solution="oracle")
    assert frame["detail"]["2"]["solutions"]["ball_model"] == "oracle"


def test_a_behavior_with_errors_is_refused_with_its_diagnostics(client, behavior):
    options = behavior / "Options"
    path = next(p for p in sorted(options.glob("*.xabsl")))
    path.write_text(path.read_text() + "\noption broken {")
    with client.websocket_connect("/ws/run") as ws:
        reply = Run(ws).request("start")
        assert reply["status"] == 422
        assert f"Options/{path.name}:" in reply["diagnostics"]


@pytest.mark.parametrize("message, error", [
    ({"type": "place_robot", "robot": 63, "x": 0, "y": 0}, "no robot 63"),
    ({"type": "penalize", "robot": -1}, "'robot' must be a whole number"),
    ({"type": "speed", "speed": 1e9}, "'speed' must be a number from 0 to 10"),
    ({"type": "speed", "speed": 0.01}, "speed must be from 0.1"),
    ({"type": "speed", "speed": "fast"}, "'speed' must be a number"),
    ({"type": "place_ball", "x": 1e30, "y": 0}, "'x' must be a number"),
    ({"type": "place_ball", "x": 4000, "y": 0}, "not on the carpet"),
    ({"type": "seek"}, "'frame' is required"),
    ({"type": "select", "robots": list(range(100))}, "at most 64 items"),
    ({"type": "override", "robot": 0, "kind": "input", "symbol": "no.such", "value": 1}, "no input symbol"),
    ({"type": "solution", "robot": 0, "module": "ball_model", "solution": "magic"}, "magic"),
    ({"type": "game_state", "state": "halftime"}, "game state must be one of"),
    ({"type": "start", "opponent": "nobody"}, "opponent must be one of"),
    ({"type": "explode"}, "unknown message type"),
    ({"type": "step", "frames": True}, "'frames' must be a whole number"),
    ({"type": "root_option", "robot": 0, "option": "no_such_option"}, "no option 'no_such_option'"),
    ({"type": "root_option", "robot": 0, "option": "go_to_point", "parameters": {"speed": 1}},
     "option 'go_to_point' has no parameter 'speed'"),
    ({"type": "root_option", "robot": 0, "option": "go_to_point", "parameters": {"x": "far"}},
     "parameter 'go_to_point.x' is decimal"),
    ({"type": "root_option", "robot": 0, "option": "kick", "parameters": {"kind": 3}},
     "parameter 'kick.kind' is enumerated: one of motion.type."),
    ({"type": "root_option", "robot": 0, "option": "kick", "parameters": {"kind": "motion.type.moonwalk"}},
     "not 'motion.type.moonwalk'"),
    ({"type": "root_option", "robot": 0, "option": "go_to_point", "parameters": {"x": 1e300}},
     "'parameters.x' must be a number"),
    ({"type": "root_option", "robot": 0, "option": "go_to_point", "parameters": [1, 2]},
     "'parameters' must be an object"),
    ({"type": "root_option", "robot": 0, "option": "go_to_point",
      "parameters": {f"p{i}": 1 for i in range(100)}}, "at most 64 parameters"),
    ({"type": "root_option", "robot": 0, "option": "go_to_point", "parameters": {"x": {"deep": [1]}}},
     "'parameters.x' must be a number"),
    ({"type": "root_option", "robot": 0, "option": "x" * 5000}, "1 to 200 characters"),
    ({"type": "root_option", "robot": 99, "option": "go_to_point"}, "'robot' must be a whole number"),
    ({"type": "root_option", "robot": 63, "option": "go_to_point"}, "no robot 63"),
    ({"type": "root_option", "robot": 5, "option": "go_to_point"}, "no option 'go_to_point' (options: ball_chaser"),
])
def test_hostile_messages_get_an_error_reply_and_the_run_goes_on(run, message, error):
    reply = run.request(message.pop("type"), **message)
    assert error in reply["error"], reply
    assert reply["status"] in (400, 413, 422)
    assert run.frame_after("step")["frame"] >= 1


def test_junk_and_huge_messages_are_refused_without_ending_the_channel(run):
    run.ws.send_text("{not json")
    assert run.ws.receive_json() == {"type": "error", "id": None, "error": "the message must be JSON",
                                     "status": 400, "request": None}
    run.ws.send_text(json.dumps({"type": "select", "inputs": ["x" * 100] * 20000}))
    huge = run.ws.receive_json()
    assert huge["status"] == 413
    run.ws.send_bytes(b"\xff\xfe")
    assert run.ws.receive_json()["status"] == 400
    run.ws.send_text(json.dumps([1, 2, 3]))
    assert run.ws.receive_json()["error"] == "a message must be a JSON object"
    assert run.frame_after("step")["frame"] == 1
    assert MAX_RUN_MESSAGE_BYTES < 16 * 1024 * 1024


def test_commands_before_a_run_are_refused(client):
    with client.websocket_connect("/ws/run") as ws:
        reply = Run(ws).request("play")
        assert reply["status"] == 409 and "start one first" in reply["error"]


def test_another_origin_may_not_open_the_run_channel(client):
    from starlette.websockets import WebSocketDisconnect
    with pytest.raises(WebSocketDisconnect):
        with client.websocket_connect("/ws/run", headers={"origin": "http://evil.example"}) as ws:
            ws.receive_json()


def test_a_saved_run_is_a_simulation_log_that_loads_for_replay(run, behavior):
    run.frame_after("step", frames=70)
    run.frame_after("place_ball", x=500.0, y=500.0)
    end = run.frame_after("step", frames=30)
    reply = run.request("save_log", path="runs/game.jsonl")
    assert "result" in reply, reply
    assert reply["result"] == {"path": "runs/game.jsonl", "frames": 101}
    lines = [json.loads(line) for line in (behavior / "runs" / "game.jsonl").read_text().splitlines()]
    assert lines[0]["type"] == "header" and lines[0]["schema"] == "xabsl-sim-log/1"
    frames = [line for line in lines if line["type"] == "frame"]
    assert [f["t_ms"] for f in frames] == [32 * k for k in range(101)]
    assert frames[70]["ball"]["x"] == 500.0
    assert frames[-1]["robots"][0]["x"] == end["robots"][0][0]
    assert run.frame_after("select", robots=[])["frame"] == 100   # the run is where it was
    # replay: the same frames, read from the file
    run.pushed.clear()
    assert run.request("load_log", path="runs/game.jsonl")["result"] == {"frames": 101}
    assert run.table["log"] == "runs/game.jsonl"
    replay = run.frame_after("seek", frame=100)
    assert replay["robots"] == end["robots"] and replay["last"] == 100
    names = run.table["teams"][0]
    path = [[names["options"][o], names["states"][o][s]] for o, s in zip(replay["active"][0][0::2], replay["active"][0][1::2])]
    assert path == frames[-1]["robots"][0]["active"]
    assert run.frame_after("seek", frame=70)["ball"][:2] == [500.0, 500.0]
    assert run.frame_after("step", frames=3)["frame"] == 73
    refused = run.request("place_ball", x=0.0, y=0.0)
    assert refused["status"] == 409 and "replayed log" in refused["error"]
    run.request("start")
    assert run.frame_after("step")["frame"] == 1


@pytest.mark.parametrize("path, status, error", [
    ("../outside.jsonl", 403, "not allowed"),
    ("runs/none.jsonl", 404, ""),
    ("agents.xabsl", 400, "a .jsonl file"),
])
def test_logs_are_confined_to_the_project(run, path, status, error):
    reply = run.request("load_log", path=path)
    assert reply["status"] == status and error in reply["error"]


def test_a_file_that_is_no_log_is_refused_with_its_line(run, behavior):
    (behavior / "bad.jsonl").write_text('{"type": "header", "schema": "xabsl-sim-log/1", "teams": []}\nnot json\n')
    reply = run.request("load_log", path="bad.jsonl")
    assert reply["status"] == 422 and reply["error"] == "bad.jsonl:2: not a JSON line"


def test_a_transition_breakpoint_pauses_the_game_and_names_the_source(run, behavior):
    statuses = run.request("breakpoints", items=[
        {"id": "b1", "kind": "transition", "option": "handle_game_state", "source": "waiting",
         "state": "walking_to_position"},
        {"id": "b2", "kind": "enter", "option": "no_such_option", "state": "x"},
    ])["result"]["breakpoints"]
    assert statuses[0] == {"id": "b1", "ok": True, "message": ""}
    assert statuses[1]["ok"] is False and "no option no_such_option" in statuses[1]["message"]
    run.pushed.clear()
    run.request("speed", speed=0)
    run.request("play")
    paused = next(m for m in iter(run.ws.receive_json, None) if m["type"] == "paused")
    assert paused["reason"] == "breakpoint" and paused["breakpoint"] == "b1"
    assert paused["team"] == "blue" and paused["option"] == "handle_game_state"
    source = paused["source"]
    text = (behavior / source["path"]).read_text().splitlines()[source["line"] - 1]
    assert source["path"] == "Options/handle_game_state.xabsl" and "walking_to_position" in text
    frame = run.frame_after("select", robots=[])
    assert frame["frame"] == 64 and frame["playing"] is False   # READY begins after 2 s


def test_an_enter_breakpoint_stops_a_multi_frame_step_at_the_frame_it_hits(run):
    run.request("breakpoints", items=[{"id": "r", "kind": "enter", "option": "look_at_ball", "state": "remember"}])
    frame = run.frame_after("step", frames=500)
    assert 60 <= frame["frame"] <= 70   # the robots look for the ball once READY begins (frame 64)
    table = run.table["teams"][0]
    o = table["options"].index("look_at_ball")
    assert any(path[i] == o and table["states"][o][path[i + 1]] == "remember"
               for path in frame["active"][:4] for i in range(0, len(path), 2))
    # cleared, the step runs through
    run.request("breakpoints", items=[])
    assert run.frame_after("step", frames=100)["frame"] == frame["frame"] + 100


def test_coverage_counts_visits_and_transitions_and_lists_what_never_ran(run):
    run.frame_after("step", frames=100)
    run.frame_after("seek", frame=10)
    run.frame_after("step", frames=90)          # replayed frames are not counted again
    report = run.request("coverage", team="blue")["result"]
    options = report["options"]
    assert options["play_soccer"]["states"]["playing"] == 100 * 4
    assert ["waiting", "walking_to_position", 4] in options["handle_game_state"]["transitions"]
    assert ["play_soccer", "removed"] in report["never"]
    assert ["play_soccer", "playing"] not in report["never"]
    assert run.request("coverage", team="red")["result"]["options"]   # the ball chaser is XABSL too


def test_hot_reload_swaps_the_saved_behavior_into_the_running_robots(run, behavior):
    run.frame_after("step", frames=20)
    old_hash = run.table["hash"]
    source = behavior / "Options" / "look_forward.xabsl"
    source.write_text(source.read_text().replace("head.request.tilt = -10;", "head.request.tilt = -20;"))
    run.pushed.clear()
    result = run.request("reload")["result"]
    assert result["frame"] == 20 and result["hash"] == run.table["hash"] != old_hash
    frame = run.last("frame")
    assert frame["hash"] == run.table["hash"] and frame["first"] == 20 and frame["last"] == 20
    assert run.frame_after("step", frames=5)["frame"] == 25
    assert run.frame_after("seek", frame=3)["frame"] == 20     # the timeline starts at the reload


def test_a_reload_with_errors_keeps_the_old_behavior_running(run, behavior):
    run.frame_after("step", frames=10)
    old_hash = run.table["hash"]
    source = behavior / "Options" / "look_forward.xabsl"
    source.write_text(source.read_text().replace("head.request.nod = 0;", "head.request.nod = ;"))
    reply = run.request("reload")
    assert reply["status"] == 422 and "Options/look_forward.xabsl:" in reply["diagnostics"]
    frame = run.frame_after("step", frames=5)
    assert frame["hash"] == old_hash and frame["frame"] == 15 and frame["first"] == 0


def test_why_gives_the_decision_path_that_fired_with_its_conditions_and_values(run):
    run.request("select", robots=[1], why="handle_game_state")
    run.frame_after("step", frames=63)
    why = run.frame_after("step")["detail"]["1"]["why"]     # frame 64: READY begins
    assert (why["option"], why["state"], why["target"], why["chosen"]) == \
        ("handle_game_state", "waiting", "walking_to_position", "walking_to_position")
    assert [(s["node"], s["condition"], s["value"]) for s in why["steps"]] == [
        ("dt_waiting_c", "game.state == _initial", False), ("dt_waiting_ce", "game.state == ready", True)]
    assert why["steps"][1]["reads"] == {"game.state": "ready"}
    assert why["steps"][1]["description"] == "the robots walk to their kick-off positions"
    assert why["leaf"] == "dt_waiting_cet"
    # the graph and its edges on the path, as the decision-tree graph names them
    assert why["graph"] == "decision_graph_waiting"
    assert why["edges"] == ["dt_waiting_c__dt_waiting_ce", "dt_waiting_ce__dt_waiting_cet"]
    # a frame later the decision is that of the new state
    later = run.frame_after("step")["detail"]["1"]["why"]
    assert later["state"] == "walking_to_position" and all(s["value"] is False for s in later["steps"][:1])
    run.request("select", robots=[1], why="no_such_option")
    assert run.frame_after("step")["detail"]["1"]["why"] is None


def test_a_scenario_file_sets_up_the_run(run, behavior):
    run.pushed.clear()
    result = run.request("open_scenario", path="scenarios/ready_walk_to_kickoff.toml")["result"]
    assert result["scenario"] == "READY: the team walks to its kick-off positions"
    frame = run.last("frame")
    assert frame["frame"] == 0 and frame["game"]["state"] == "ready"
    assert frame["robots"][0][:2] == [-400.0, -1800.0]
    assert run.frame_after("step", frames=5)["frame"] == 5
    (behavior / "scenarios" / "broken.toml").write_text('name = "x"\nseconds = "long"\n')
    reply = run.request("open_scenario", path="scenarios/broken.toml")
    assert reply["status"] == 422 and reply["error"].startswith("scenarios/broken.toml")
    assert run.request("open_scenario", path="agents.xabsl")["status"] == 403


def test_particles_of_a_particle_ball_model_on_demand(run):
    run.request("select", robots=[0], particles=True)
    assert run.frame_after("step")["detail"]["0"]["particles"] is None     # the Kalman filter
    frame = run.frame_after("solution", robot=0, module="ball_model", solution="rbpf")
    frame = run.frame_after("step", frames=10)
    parts = frame["detail"]["0"]["particles"]
    assert parts and all(len(p) == 3 for p in parts)
    assert abs(sum(p[2] for p in parts) - 1.0) < 0.01


def test_a_condition_breakpoint_is_checked_by_the_front_end_and_hits_when_it_becomes_true(run):
    statuses = run.request("breakpoints", items=[
        {"id": "bad", "kind": "condition", "condition": "ball.distanse < 300"},
        {"id": "type", "kind": "condition", "condition": "game.state == 3"},
        {"id": "ready", "kind": "condition", "condition": "game.state == ready && ball.distance > 0"},
    ])["result"]["breakpoints"]
    bad, wrong, good = statuses
    assert bad["ok"] is False and bad["problems"][0]["col"] == 1 and bad["problems"][0]["end_col"] == 14
    assert "unknown name `ball.distanse`" in bad["problems"][0]["message"]
    assert "did you mean `ball.distance`" in bad["problems"][0]["message"]
    assert wrong["ok"] is False and wrong["problems"][0]["col"] == 12
    assert good == {"id": "ready", "ok": True, "message": "", "problems": []}
    run.pushed.clear()
    frame = run.frame_after("step", frames=500)
    assert frame["frame"] == 64     # READY begins in frame 64, and the robots read it in that frame
    paused = run.last("paused")
    assert paused["breakpoint"] == "ready" and paused["condition"].startswith("game.state == ready")
    assert paused["team"] == "blue"


def test_a_condition_over_a_symbol_the_behavior_does_not_use_is_refused(run):
    status = run.request("breakpoints", items=[
        {"id": "c", "kind": "condition", "condition": "state_time > 3"}])["result"]["breakpoints"][0]
    assert status["ok"] is False and "belongs to an option" in status["problems"][0]["message"]


def test_a_refused_intervention_in_the_past_keeps_the_future(run):
    run.frame_after("step", frames=80)
    run.frame_after("seek", frame=20)
    reply = run.request("place_ball", x=9000.0, y=0.0)
    assert "not on the carpet" in reply["error"]
    assert run.frame_after("select", robots=[])["last"] == 80


def _root(frame, robot=1):
    detail = frame["detail"][str(robot)]
    return detail["tree"][0][1], detail["tree"][0][4], detail["overrides"]["root"]


def test_a_chosen_option_runs_as_the_root_and_is_part_of_the_run_state(run):
    run.request("select", robots=[1])
    run.frame_after("step", frames=10)
    set_ = run.frame_after("root_option", robot=1, option="go_to_point",
                           parameters={"x": 1000, "y": -500.5, "max_speed": 150})
    assert set_["detail"]["1"]["overrides"]["root"] == {
        "option": "go_to_point", "parameters": {"x": 1000.0, "y": -500.5, "max_speed": 150.0}}
    name, params, _ = _root(run.frame_after("step", frames=5))
    assert name == "go_to_point" and params == {"go_to_point.x": 1000.0, "go_to_point.y": -500.5,
                                                 "go_to_point.angle": 0.0, "go_to_point.max_speed": 150.0}
    assert run.frame_after("step")["active"][1][0] == run.table["teams"][0]["options"].index("go_to_point")
    # the other robots still play their agent; a refused one changes nothing
    assert _root(run.frame_after("select", robots=[2]), 2)[0] == "play_soccer"
    run.request("select", robots=[1])
    assert "no option" in run.request("root_option", robot=1, option="nope")["error"]
    assert _root(run.frame_after("step"))[0] == "go_to_point"
    # the timeline: before the override it is not there, after it it is again
    before = run.frame_after("seek", frame=5)
    assert _root(before)[0] == "play_soccer" and _root(before)[2] is None
    again = run.frame_after("seek", frame=17)
    assert _root(again)[0] == "go_to_point" and _root(again)[2]["option"] == "go_to_point"
    # removed: back to the agent's root option
    removed = run.frame_after("root_option", robot=1, option=None)
    assert removed["detail"]["1"]["overrides"]["root"] is None
    assert _root(run.frame_after("step"))[0] == "play_soccer"


def test_a_root_option_for_the_whole_team(run):
    options = run.table["teams"][0]["options"]
    run.frame_after("root_option", robot=2, option="look_forward", team=True)
    active = run.frame_after("step")["active"]
    assert active[:4] == [[options.index("look_forward"), 0]] * 4
    assert run.table["teams"][1]["options"][active[4][0]] == "ball_chaser"   # team red plays on
    run.frame_after("root_option", robot=0, option=None, team=True)
    assert {options[a[0]] for a in run.frame_after("step")["active"][:4]} == {"play_soccer"}


def test_the_table_says_which_parameters_each_option_takes(run):
    parameters = run.table["teams"][0]["option_parameters"]
    assert parameters["go_to_point"] == [["x", "decimal", None], ["y", "decimal", None],
                                         ["angle", "decimal", None], ["max_speed", "decimal", None]]
    kind, duration = parameters["kick"]
    assert kind[:2] == ["kind", "enumerated"] and "motion.type.kick_k" in kind[2]
    assert duration == ["duration", "decimal", None]
    assert parameters["play_soccer"] == []
    run.request("select", robots=[0])
    run.frame_after("root_option", robot=0, option="kick", parameters={"kind": "motion.type.kick_k"})
    name, params, _ = _root(run.frame_after("step"), 0)
    assert name == "kick" and params["kick.kind"] == "motion.type.kick_k"


PROBE = """/** Stands and looks to the side. */
option probe {
  /** Where to look. */
  float @pan [-90..90] "deg";

  initial state look {
    action {
      head.request.pan = @pan;
      head.request.tilt = 0;
      head.request.nod = 0;
    }
  }
}
"""


def test_a_root_option_survives_a_hot_reload_while_it_exists_and_is_dropped_with_a_notice_after(
        client, behavior):
    agents = behavior / "agents.xabsl"
    original = agents.read_text()
    (behavior / "Options" / "probe.xabsl").write_text(PROBE)
    agents.write_text(original.replace('include "Options/carry_ball.xabsl";',
                                       'include "Options/carry_ball.xabsl";\ninclude "Options/probe.xabsl";'))
    with client.websocket_connect("/ws/run") as ws:
        run = Run(ws)
        assert "error" not in run.request("start", agent="soccer", seed=3)
        run.request("select", robots=[2])
        run.frame_after("root_option", robot=2, option="probe", parameters={"pan": 30})
        assert _root(run.frame_after("step", frames=3), 2)[:2] == ("probe", {"probe.pan": 30.0})
        source = behavior / "Options" / "look_forward.xabsl"
        source.write_text(source.read_text().replace("head.request.tilt = -10;", "head.request.tilt = -20;"))
        kept = run.request("reload")["result"]
        assert kept["notices"] == []
        assert _root(run.frame_after("step"), 2)[:2] == ("probe", {"probe.pan": 30.0})
        agents.write_text(original)
        dropped = run.request("reload")["result"]
        assert len(dropped["notices"]) == 1 and "probe" in dropped["notices"][0]
        name, _, root = _root(run.frame_after("step"), 2)
        assert name == "play_soccer" and root is None


def test_profiling_is_on_only_for_robots_inspected_with_it(run):
    run.request("select", robots=[1])
    plain = run.frame_after("step", frames=2)["detail"]["1"]
    assert "tree_us" not in plain
    run.request("select", robots=[1], profile=True)
    detail = run.frame_after("step", frames=2)["detail"]["1"]
    times = detail["tree_us"]
    assert len(times) == len(detail["tree"]) and times[0] > 0
    # inclusive: each node's time covers its children's (pre-order, by depth)
    for i, node in enumerate(detail["tree"]):
        children = []
        for j in range(i + 1, len(detail["tree"])):
            depth = detail["tree"][j][2]
            if depth <= node[2]:
                break
            if depth == node[2] + 1:
                children.append(times[j])
        assert times[i] + 0.02 >= sum(children)    # each is rounded to 0.01 µs
    run.request("select", robots=[])
    run.request("select", robots=[1])
    assert "tree_us" not in run.frame_after("step")["detail"]["1"]


def test_a_huge_root_option_message_is_refused_and_the_run_goes_on(run):
    run.ws.send_text(json.dumps({"type": "root_option", "id": 99, "robot": 1, "option": "go_to_point",
                                 "parameters": {"x": 1, "pad": "y" * (2 * MAX_RUN_MESSAGE_BYTES)}}))
    assert run.ws.receive_json()["status"] == 413
    run.request("select", robots=[1])
    assert _root(run.frame_after("step"))[:1] == ("play_soccer",)
