"""Behaviors in the simulation: the profile's symbol binding, errors at start, a smoke game, the CLI."""
from __future__ import annotations

import gzip
import json
import shutil

import pytest

from xabsl.cli import main
from xabsl.sim import BehaviorError, SimConfig, Simulation, TeamSetup, compile_behavior

from .conftest import BALL_CHASER, ROOT, SOCCER, soccer_game


def _behavior_with(tmp_path, extra_symbol: str, use: str):
    """A copy of the ball chaser whose root option also uses `use`, declared in an extra file."""
    dest = tmp_path / "bc"
    shutil.copytree(BALL_CHASER.parent, dest)
    shutil.copytree(ROOT / "examples" / "behaviors" / "soccer", tmp_path / "soccer")
    (dest / "Extra.xabsl").write_text(extra_symbol)
    agents = (dest / "agents.xabsl").read_text()
    (dest / "agents.xabsl").write_text(agents.replace("// Options", 'include "Extra.xabsl";\n// Options', 1)
                                       if "// Options" in agents else 'include "Extra.xabsl";\n' + agents)
    root = dest / "Options" / "ball_chaser.xabsl"
    text = root.read_text()
    root.write_text(text.replace("action {", "action {\n      " + use, 1))
    return dest / "agents.xabsl"


def test_every_symbol_of_the_example_behaviors_is_bound():
    for path in (SOCCER, BALL_CHASER):
        plan = compile_behavior(path)
        assert plan.inputs and plan.outputs and plan.functions
        assert {b.behavior for b in plan.behaviors} <= {"go_to_point_avoiding", "walk_around_ball"}


def test_a_symbol_the_profile_does_not_provide_fails_at_start_with_its_position(tmp_path):
    agents = _behavior_with(tmp_path, '/** x */\nnamespace extra("Extra") {\n  float output laser.power [0..1];\n}\n',
                            "laser.power = 1;")
    with pytest.raises(BehaviorError) as info:
        Simulation(SimConfig(blue=TeamSetup(agents), red=None))
    text = info.value.render()
    assert "error[XB301]: output symbol `laser.power` is not provided by the simulation profile" in text
    assert "Extra.xabsl:3:" in text


def test_a_wrongly_typed_profile_symbol_is_refused(tmp_path):
    # `ball.seen` is boolean in the profile; declared as a float it cannot be bound.
    agents = _behavior_with(tmp_path, '/** x */\nnamespace extra("Extra") {\n  float input ball.seen2 [0..1];\n}\n',
                            "motion.walk_speed.x = ball.seen2;")
    with pytest.raises(BehaviorError, match="error"):
        Simulation(SimConfig(blue=TeamSetup(agents), red=None))


def test_an_unknown_agent_is_an_error():
    with pytest.raises(BehaviorError) as info:
        compile_behavior(SOCCER, "goalkeeper")
    assert "no agent `goalkeeper`" in info.value.render()


def test_smoke_the_soccer_team_plays_the_ball_chaser_for_a_minute_and_touches_the_ball(compiled_cache):
    sim = soccer_game(compiled_cache, seed=2)
    touches = {0: 0, 1: 0}
    errors = []

    def watch(s):
        if s.world.last_touch >= 0 and s.game.state_name() == "playing":
            touches[int(s.world.team[s.world.last_touch])] += 1
        for t in s.modules["behavior_control"].instances["xabsl"].teams:
            for e in t.engines:
                errors.extend(d for d in e.diagnostics() if d.severity == "error")

    sim.add_observer(watch)
    sim.run(seconds=60)
    assert sim.game.state_name() in ("playing", "ready", "set")    # after a goal: READY, SET
    assert not errors
    assert touches[0] > 0, "the soccer team touched the ball"
    paths = [sim.active_path(r) for r in range(4)]
    assert all(p and p[0][0] == "play_soccer" for p in paths)


def test_input_and_output_overrides(compiled_cache):
    sim = soccer_game(compiled_cache, seed=3, game_state="playing")
    sim.set_input(0, "game.penalized", 1.0)
    sim.run(seconds=0.2)
    assert sim.active_path(0)[0] == ["play_soccer", "removed"]
    sim.set_input(0, "game.penalized", None)
    sim.set_output(1, "motion.walk_speed.x", 0.0)
    with pytest.raises(Exception, match="no input symbol 'ball.colour'"):
        sim.set_input(0, "ball.colour", 1.0)
    sim.run(seconds=0.2)
    assert sim.active_path(0)[0] == ["play_soccer", "playing"]


def test_cli_json_result(capsys):
    assert main(["sim", str(SOCCER), "--agent", "soccer", "--seconds", "5", "--seed", "3", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert set(result) >= {"score", "goals", "penalties", "sim_seconds", "wall_seconds", "state_hash"}
    assert result["sim_seconds"] >= 5.0


def test_cli_text_result_and_log(tmp_path, capsys):
    log = tmp_path / "game.jsonl"
    assert main(["sim", str(SOCCER), "--seconds", "3", "--log", str(log), "--log-every", "2",
                 "--solution", "ball_model=oracle"]) == 0
    out = capsys.readouterr().out
    assert "blue 0 : 0 red" in out and "x real time" in out
    lines = [json.loads(line) for line in log.read_text().splitlines()]
    assert lines[0]["type"] == "header" and lines[0]["solutions"]["ball_model"] == "oracle"
    frames = [x for x in lines if x["type"] == "frame"]
    assert len(frames) == pytest.approx(3000 / 32 / 2, abs=2)
    robot = frames[-1]["robots"][0]
    assert set(robot) >= {"team", "number", "x", "y", "angle", "penalized", "ball_estimate", "active", "motion"}


def test_cli_writes_a_compressed_log_when_the_name_ends_in_gz(tmp_path, capsys):
    log = tmp_path / "game.jsonl.gz"
    assert main(["sim", str(SOCCER), "--seconds", "1", "--log", str(log)]) == 0
    with gzip.open(log, "rt", encoding="utf-8") as f:
        lines = [json.loads(line) for line in f]
    assert lines[0]["type"] == "header"
    assert sum(x["type"] == "frame" for x in lines) == pytest.approx(1000 / 32, abs=1)


def test_cli_errors(tmp_path, capsys):
    assert main(["sim", str(SOCCER), "--solution", "ball_model"]) == 2
    assert main(["sim", str(SOCCER), "--solution", "ball_model=nonsense", "--seconds", "1"]) == 2
    assert "has no solution 'nonsense'" in capsys.readouterr().err
    assert main(["sim", str(tmp_path / "none.xabsl")]) == 2
    broken = tmp_path / "agents.xabsl"
    broken.write_text("option x {")
    assert main(["sim", str(broken)]) == 1
    assert "error[" in capsys.readouterr().err


def test_cli_lists_the_solutions(capsys):
    assert main(["sim", "--list-solutions"]) == 0
    out = capsys.readouterr().out
    assert "ball_model=kalman (default):" in out and "ball_model=oracle:" in out
    assert "behavior_control=xabsl (default):" in out


def test_the_profile_document_lists_every_bound_symbol():
    from xabsl.sim.robot.behavior_control import symbol_binding as B

    text = (ROOT / "docs" / "sim-profile.md").read_text()
    names = [b.symbol for b in B.INPUTS + B.OUTPUTS] + [f.symbol for f in B.FUNCTIONS] + \
        [b.behavior for b in B.BEHAVIORS]
    assert [n for n in names if f"`{n}`" not in text] == []
