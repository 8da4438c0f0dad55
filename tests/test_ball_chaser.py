"""The ball chaser: the baseline team of the soccer profile, built only on the profile's symbols."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from xabsl.cli import main
from xabsl.compiler import compile_project

ROOT = Path(__file__).resolve().parents[1]
BEHAVIORS = ROOT / "examples" / "behaviors"
AGENTS = BEHAVIORS / "ball_chaser" / "agents.xabsl"
PROFILE = [BEHAVIORS / "soccer" / "Symbols", BEHAVIORS / "soccer" / "BasicBehaviors"]


@pytest.fixture(scope="module")
def result():
    return compile_project(AGENTS)


@pytest.fixture(scope="module")
def compiled(tmp_path_factory) -> tuple[str, str]:
    out = tmp_path_factory.mktemp("ball_chaser")
    ic, syms = out / "ball_chaser.ic", out / "ball_chaser.syms"
    assert main(["compile", str(AGENTS), "-o", str(ic), "--symbol-table", str(syms)]) == 0
    return ic.read_bytes().decode("latin-1"), syms.read_text(encoding="utf-8")


def test_checks_without_errors_or_warnings(result):
    assert [d.message for d in result.diagnostics] == []


def test_check_command_is_clean(capsys):
    assert main(["check", str(AGENTS)]) == 0
    assert capsys.readouterr().out.strip().endswith(": 0 errors, 0 warnings")


def test_agent_and_options(result):
    agent = result.model.agent("ball_chaser")
    assert agent is not None and agent.root is not None and agent.root.name == "ball_chaser"
    options_dir = AGENTS.parent / "Options"
    assert result.model.options
    for option in result.model.options.values():
        # one option per file, file name = option name, documented
        assert option.file.resolve() == (options_dir / f"{option.name}.xabsl").resolve()
        assert option.description
    assert {p.stem for p in options_dir.glob("*.xabsl")} == set(result.model.options)


def test_only_the_profile_symbols_are_used(result):
    own = AGENTS.parent.resolve()
    profile = [p.resolve() for p in PROFILE]
    for path in result.model.files:
        path = Path(path).resolve()
        if own in path.parents or path == AGENTS.resolve():
            continue
        assert any(d in path.parents for d in profile), f"{path} is outside the soccer profile"
    # and nothing of ball_chaser itself declares symbols or basic behaviors
    declared = ([s.namespace for s in result.model.input_symbols] + [s.namespace for s in result.model.output_symbols]
                + [c.namespace for c in result.model.constants.values()]
                + [b.namespace for b in result.model.basic_behaviors.values()])
    assert declared
    for namespace in declared:
        assert any(d in Path(namespace.file).resolve().parents for d in profile), namespace.name


def test_runs_500_ticks_on_random_inputs(compiled):
    from xabsl.runtime import Engine

    ic, syms = compiled
    for seed, hold in [(1, 1), (2, 5), (3, 30)]:
        engine = Engine()
        engine.use_random_host(syms, seed, hold)
        loaded = engine.load(ic)
        assert loaded.ok, loaded.text()
        assert engine.select_agent("ball_chaser")
        for t in range(500):
            engine.begin_tick(t)
            engine.execute(33 * t)
        assert [d.text for d in engine.diagnostics()] == []
        assert engine.runtime_error_count == 0 and not engine.errors_occurred


# ------------------------------------------------------------------ a scripted world


class World:
    """A tiny host for the profile: plain values for the inputs, the math and field functions computed."""

    def __init__(self, engine, syms: str) -> None:
        from xabsl.runtime import Param, SymbolType

        self.engine = engine
        self.values = {"ball.distance": 1000.0, "ball.x": 1000.0, "team.player_number": 2.0}
        self.inputs = {}
        self.elements = {}   # element name -> value (0..n-1 in declaration order)
        self.walks_around = 0
        functions = {
            "math.abs": abs, "math.min": min, "math.max": max,
            "math.clip": lambda v, lo, hi: max(lo, min(hi, v)),
            "math.distance": lambda x1, y1, x2, y2: math.hypot(x2 - x1, y2 - y1),
            "math.normalize": lambda a: (a + 180) % 360 - 180,
            "field.angle_to": lambda x, y: self._normalize(self._direction(x, y) - self.get("robot_pose.angle")),
            "field.direction_to": self._direction,
            "field.distance_to": lambda x, y: math.hypot(x - self.get("robot_pose.x"), y - self.get("robot_pose.y")),
            "field.to_robot_x": lambda x, y: self._to_robot(x, y)[0],
            "field.to_robot_y": lambda x, y: self._to_robot(x, y)[1],
        }
        behaviors = {"walk_around_ball": self._walk_around}
        decls = [line.split() for line in syms.splitlines() if line.strip()]
        for i, (kind, name, *rest) in enumerate(decls):
            params = [Param.decimal(d[1]) for d in decls[i + 1:][:self._param_count(decls, i)]]
            if kind == "enum":
                engine.enumeration(name, rest)
                self.elements.update((e, v) for v, e in enumerate(rest))
            elif kind == "din" and params:
                engine.input_function(name, SymbolType.DECIMAL, functions[name], params)
            elif kind in ("din", "bin", "ein"):
                add = {"din": engine.decimal_input, "bin": engine.boolean_input}.get(kind)
                self.inputs[name] = add(name) if add else engine.enumerated_input(name, rest[0])
            elif kind in ("dout", "bout"):
                (engine.decimal_output if kind == "dout" else engine.boolean_output)(name)
            elif kind == "eout":
                engine.enumerated_output(name, rest[0])
            elif kind == "bb":
                engine.basic_behavior(name, behaviors.get(name), params)

    @staticmethod
    def _param_count(decls, i) -> int:
        n = 0
        while i + 1 + n < len(decls) and decls[i + 1 + n][0] == "pd":
            n += 1
        return n

    @staticmethod
    def _normalize(a: float) -> float:
        return (a + 180) % 360 - 180

    def get(self, name: str) -> float:
        return self.values.get(name, 0.0)

    def _direction(self, x: float, y: float) -> float:
        return math.degrees(math.atan2(y - self.get("robot_pose.y"), x - self.get("robot_pose.x")))

    def _to_robot(self, x: float, y: float) -> tuple[float, float]:
        dx, dy = x - self.get("robot_pose.x"), y - self.get("robot_pose.y")
        a = math.radians(self.get("robot_pose.angle"))
        return dx * math.cos(a) + dy * math.sin(a), -dx * math.sin(a) + dy * math.cos(a)

    def _walk_around(self, direction: float, distance: float) -> None:
        self.walks_around += 1

    def tick(self, now_ms: int, **values) -> None:
        self.values.update(values)
        for name, symbol in self.inputs.items():
            if name in self.values:
                value = self.values[name]
                symbol.value = self.elements[value] if isinstance(value, str) else value
        self.engine.execute(now_ms)

    def run(self, start_ms: int, ms: int, **values) -> int:
        for t in range(start_ms, start_ms + ms, 40):
            self.tick(t, **values)
        return start_ms + ms

    def state(self, option: str) -> str | None:
        def find(nodes):
            for n in nodes:
                if n.name == option:
                    return n.state
                found = find(n.children)
                if found:
                    return found
            return None
        return find(self.engine.activation_tree())


@pytest.fixture()
def world(compiled):
    from xabsl.runtime import Engine

    ic, syms = compiled
    engine = Engine()
    w = World(engine, syms)
    loaded = engine.load(ic)
    assert loaded.ok, loaded.text()
    assert engine.select_agent("ball_chaser")
    yield w
    assert engine.runtime_error_count == 0


PLAYING = {"game.state": "game.state.playing", "ball.seen": True, "ball.time_since_last_seen": 0.0}


def test_game_states(world):
    t = world.run(0, 200, **{"game.state": "game.state._initial"})
    assert world.state("follow_game_state") == "standing" and world.engine.output("motion.type") == "motion.type.stand"
    t = world.run(t, 200, **{"game.state": "game.state.ready", "robot_pose.x": 1000.0})
    assert world.state("go_to_kickoff_position") == "walk_to_position"
    assert world.engine.output("kickoff_position.x") == -1500 and world.engine.output("kickoff_position.y") == 600
    t = world.run(t, 200, **{"robot_pose.x": -1500.0, "robot_pose.y": 600.0})
    assert world.state("go_to_kickoff_position") == "in_position"
    t = world.run(t, 200, **{"game.state": "game.state.set"})
    assert world.engine.output("motion.type") == "motion.type.stand"
    t = world.run(t, 200, **{"game.penalized": True})
    assert world.state("ball_chaser") == "penalized" and world.engine.output("motion.type") == "motion.type.stand"
    t = world.run(t, 200, **{"game.penalized": False, "robot.fallen": True})
    assert world.engine.output("motion.type") == "motion.type.get_up"


def test_field_player_searches_chases_and_kicks(world):
    t = world.run(0, 200, **PLAYING, **{"ball.x": 1000.0, "ball.distance": 1000.0})
    assert world.state("chase_ball") == "approach" and world.engine.output("motion.walk_speed.x") > 0
    # the ball is lost: turn on the spot, the head sweeps
    t = world.run(t, 400, **{"ball.seen": False, "ball.time_since_last_seen": 2500.0, "ball.angle": -30.0})
    assert world.state("chase_ball") == "search"
    assert world.engine.output("motion.walk_speed.x") == 0 and world.engine.output("motion.walk_speed.rot") < 0
    assert world.state("head_follow_ball").startswith("sweep")
    # the ball in the kick zone, the opponent goal ahead: kick for the kick duration
    t = world.run(t, 80, **PLAYING, **{"ball.x": 100.0, "ball.y": 0.0, "ball.angle": 0.0, "ball.distance": 100.0})
    assert world.state("chase_ball") == "kick" and world.engine.output("motion.type") == "motion.type.kick_k"
    assert world.state("head_follow_ball") == "track" and world.engine.output("head.request.tilt") == -20
    # the goal behind the robot: walk around the ball
    t = world.run(t, 800, **{"robot_pose.angle": 180.0})
    assert world.state("chase_ball") == "walk_around_ball" and world.walks_around > 0


def test_goalie_stays_on_the_goal_line(world):
    goalie = {**PLAYING, "team.player_number": 1.0, "robot_pose.x": -2550.0, "ball.x": 2000.0,
              "ball.field.y": 1500.0}
    world.run(0, 200, **goalie)
    assert world.state("play") == "goalie" and world.state("guard_goal") == "guard"
    # the ball far to the left: walk sideways to the left goal post
    assert world.engine.output("motion.walk_speed.y") > 0 and world.engine.output("motion.walk_speed.x") == 0
    world.run(200, 200, **{"robot_pose.y": 400.0})
    assert world.engine.output("motion.walk_speed.y") == 0
    world.run(400, 80, **{"ball.x": 100.0, "ball.y": 10.0})
    assert world.state("guard_goal") == "kick" and world.engine.output("motion.type") == "motion.type.kick_k"
