"""Behavior control: each robot runs its team's XABSL agent in the C++ engine.

The `xabsl` solution gathers every robot's input symbols from the blackboard into one array per
team, runs all engines in one call of the binding, and scatters the output arrays back into the
MotionRequest and BehaviorOutput representations. `walk_to_ball` is a trivial numpy controller
(no engine) for physics and perception work and benchmarks.
"""
from __future__ import annotations

import numpy as np

from ...framework import Module, Solution
from ...representations import MOTION
from .compiled_behavior import CompiledBehavior
from .symbol_binding import POSE_INPUTS

_TYPES = {"decimal": "DECIMAL", "boolean": "BOOLEAN", "enumerated": "ENUMERATED"}


class TeamEngines:
    """The engines of one team's robots, set up from one compiled behavior, and the index maps
    between their arrays and the blackboard."""

    def __init__(self, sim, behavior: CompiledBehavior, robots: list[int]) -> None:
        board = sim.board
        self.behavior = behavior
        self.robots = np.array(robots, dtype=np.intp)
        made = [_make_engine(behavior) for _ in robots]
        self.engines = [e for e, _ in made]
        # Every engine registers the same symbols in the same order, so one map serves all:
        # output array index -> blackboard column, with the unit scale.
        registered = made[0][1]
        self.output_index = {b.symbol: k for b, (k, _, _) in zip(behavior.outputs, registered)}
        outs = sorted((k, board.column(field), scale) for k, field, scale in registered)
        self.out_index = np.array([k for k, _, _ in outs], dtype=np.intp)
        self.out_scale = np.array([s for _, _, s in outs])
        in_cols = np.array([board.column(b.field) for b in behavior.inputs], dtype=np.intp)
        self.in_scale = np.array([b.scale for b in behavior.inputs])
        self.gather = np.ix_(self.robots, in_cols)                                   # board -> input rows
        self.out_cols = np.array([c for _, c, _ in outs], dtype=np.intp)
        first = self.engines[0]
        self.n_in = len(behavior.inputs)
        self.inputs = np.zeros((len(robots), max(self.n_in, 1)))
        self.outputs = np.zeros((len(robots), max(len(first.output_array), 1)))
        self.option_names = first.option_names()
        self.state_names = [first.state_names(o) for o in range(len(self.option_names))]
        self.cooperative = behavior.cooperative
        self.input_index = {b.symbol: i for i, b in enumerate(behavior.inputs)}

    def scatter(self, matrix: np.ndarray, rows: np.ndarray) -> None:
        """Output rows `rows` (team-local) into the blackboard."""
        matrix[np.ix_(self.robots[rows], self.out_cols)] = \
            self.outputs[np.ix_(rows, self.out_index)] * self.out_scale


def _make_engine(behavior: CompiledBehavior):
    """An engine bound to arrays as the binding plan says, loaded, with the agent selected; and
    its outputs as (output array index, "Representation.field", scale)."""
    from xabsl.runtime import Engine, Param, SymbolType

    e = Engine()
    for name, elements in behavior.enumerations.items():
        e.enumeration(name, dict(elements))
    index = {b.symbol: e.array_input(b.symbol, getattr(SymbolType, _TYPES[b.type]), b.enumeration)
             for b in behavior.inputs}
    pose_args = [index.get(s, -1) for s in POSE_INPUTS]
    for f in behavior.functions:
        ok = e.native_function(f.symbol, SymbolType.DECIMAL, f.kernel,
                               [Param.decimal(f"{f.symbol}.{p}") for p in f.params],
                               pose_args if f.pose_args else [])
        if not ok:
            raise RuntimeError(f"binding {f.symbol}: " + "; ".join(d.text for d in e.diagnostics()))
    outs: list[tuple[int, str, float]] = []
    for b in behavior.outputs:
        outs.append((e.array_output(b.symbol, getattr(SymbolType, _TYPES[b.type]), b.enumeration), b.field, b.scale))
    for bb in behavior.behaviors:
        flag, params = e.array_basic_behavior(bb.behavior, [Param.decimal(f"{bb.behavior}.{p}")
                                                            for p, _, _ in bb.params])
        outs.append((flag, bb.flag, 1.0))
        outs += [(k, field, scale) for k, (_, field, scale) in zip(params, bb.params)]
    result = e.load(behavior.ic)
    if not result.ok:
        raise RuntimeError("the engine refused the behavior:\n" + result.text())
    if not e.select_agent(behavior.agent):
        raise RuntimeError(f"no agent {behavior.agent}")
    return e, outs


class XabslBehavior(Solution):
    name = "xabsl"
    description = "the team's XABSL agent in the C++ engine (one engine per robot)"

    def __init__(self, sim) -> None:
        super().__init__(sim)
        self.teams: list[TeamEngines] = []
        self.row_of: dict[int, tuple[TeamEngines, int]] = {}
        self.input_overrides: dict[int, dict[str, float]] = {}
        self.output_overrides: dict[int, dict[str, float]] = {}
        # robot -> (option, {parameter: value}) that runs as the root instead of the agent's
        self.root_overrides: dict[int, tuple[str, dict]] = {}
        self.profiled: set[int] = set()   # robots whose engines time each option (display only)

    def setup(self, behaviors: list[tuple[CompiledBehavior, list[int]]]) -> None:
        self.teams = [TeamEngines(self.sim, b, robots) for b, robots in behaviors if robots]
        self.row_of = {int(r): (t, i) for t in self.teams for i, r in enumerate(t.robots)}

    def run(self, robots: np.ndarray) -> None:
        from xabsl.runtime import execute_all

        sim = self.sim
        matrix = sim.board.matrix
        active = set(int(r) for r in robots)
        for team in self.teams:
            rows = [i for i, r in enumerate(team.robots) if int(r) in active]
            if not rows:
                continue
            np.multiply(matrix[team.gather], team.in_scale, out=team.inputs[:, :team.n_in])
            for r, values in self.input_overrides.items():
                if r in self.row_of and self.row_of[r][0] is team:
                    i = self.row_of[r][1]
                    for symbol, v in values.items():
                        team.inputs[i, team.input_index[symbol]] = v
            if team.cooperative:
                self._team_messages_in(team, rows)
            if len(rows) == len(team.robots):
                execute_all(team.engines, sim.time_ms, team.inputs, team.outputs)
            else:
                sub_out = np.ascontiguousarray(team.outputs[rows])
                execute_all([team.engines[i] for i in rows], sim.time_ms,
                            np.ascontiguousarray(team.inputs[rows]), sub_out)
                team.outputs[rows] = sub_out
            for r, values in self.output_overrides.items():
                if r in self.row_of and self.row_of[r][0] is team:
                    i = self.row_of[r][1]
                    for symbol, v in values.items():
                        team.outputs[i, team.output_index[symbol]] = v
            team.scatter(matrix, np.array(rows, dtype=np.intp))
            if team.cooperative:
                for i in rows:
                    sim.coop_outgoing[int(team.robots[i])] = team.engines[i].generate_outgoing_message()

    def set_root_option(self, robot: int, option: str | None, parameters: dict | None = None) -> None:
        """Runs `option` with `parameters` as the robot's root instead of its agent's root option
        from the next frame on (None: back to the agent's). Raises KeyError for a robot without
        an engine and xabsl.runtime.RootActionError (nothing changed) for an unknown option or
        parameter or a value of the wrong type."""
        engine = self.engine(robot)
        if option is None:
            engine.reset_root_actions()
            self.root_overrides.pop(robot, None)
            return
        engine.run_option(option, parameters or {})
        self.root_overrides[robot] = (option, dict(parameters or {}))

    def set_profiled(self, robots) -> None:
        """Profiling on for the engines of `robots`, off for every other one."""
        self.profiled = {r for r in robots if r in self.row_of}
        for r in self.row_of:
            self.engine(r).set_profiling(r in self.profiled)

    def swap_behavior(self, behavior: CompiledBehavior, robots: list[int]) -> list[str]:
        """Hot reload: `robots` (the robots of one team) run `behavior` from the next frame on.
        Each new engine adopts its robot's old run-time state where names still match (an
        option whose active state still exists goes on in it with its times; outputs keep their
        values); overrides of symbols that the new behavior still binds stay, and so does a root
        option that still exists with its parameters. Returns a notice for each root option
        dropped."""
        new = TeamEngines(self.sim, behavior, robots)
        for j, r in enumerate(new.robots):
            if int(r) not in self.row_of:
                continue
            old, i = self.row_of[int(r)]
            new.engines[j].adopt_state(old.engines[i])
            kept = new.engines[j].output_array
            for symbol, k in new.output_index.items():
                if symbol in old.output_index:
                    kept[k] = new.outputs[j, k] = old.outputs[i, old.output_index[symbol]]
        self.sim.behaviors[int(self.sim.world.team[robots[0]])] = behavior   # snapshots name it
        old = {id(t) for r in robots if r in self.row_of for t in [self.row_of[r][0]]}
        self.teams = [t for t in self.teams if id(t) not in old] + [new]
        self.row_of = {int(r): (t, i) for t in self.teams for i, r in enumerate(t.robots)}
        for table, index in ((self.input_overrides, new.input_index), (self.output_overrides, new.output_index)):
            for r in robots:
                kept = {s: v for s, v in table.get(r, {}).items() if s in index}
                if kept:
                    table[r] = kept
                else:
                    table.pop(r, None)
        self.set_profiled(self.profiled)
        return self._reapply_root_options(robots)

    def _reapply_root_options(self, robots: list[int]) -> list[str]:
        from xabsl.runtime import RootActionError

        notices = []
        for r in robots:
            if r not in self.root_overrides:
                continue
            option, parameters = self.root_overrides[r]
            try:
                self.engine(r).run_option(option, parameters)
            except RootActionError as exc:
                del self.root_overrides[r]
                notices.append(f"robot {r}: the root option {option} is no longer run ({exc}); "
                               "it plays its agent again")
        return notices

    def _team_messages_in(self, team: TeamEngines, rows: list[int]) -> None:
        comm = self.sim.comm
        for i in rows:
            e = team.engines[i]
            e.prepare_incoming_messages()
            for _sender, message in comm.coop_in[int(team.robots[i])]:
                e.process_incoming_message(message)

    # ---------------------------------------------------------------- inspection
    def engine(self, robot: int):
        return self.row_of[robot][0].engines[self.row_of[robot][1]]

    def active_path(self, robot: int) -> list[list[str]]:
        team, i = self.row_of[robot]
        states = team.engines[i].active_states()
        return [[team.option_names[o], team.state_names[o][s]] for o, s in states.tolist()]

    def state(self):
        # The engine's run-time state, plus the host-owned symbol arrays: an output keeps its
        # value in ticks that do not assign it.
        engines = {r: (t.engines[i].save_state(), t.engines[i].input_array.copy(), t.engines[i].output_array.copy())
                   for r, (t, i) in sorted(self.row_of.items())}
        overrides = ({r: dict(v) for r, v in self.input_overrides.items()},
                     {r: dict(v) for r, v in self.output_overrides.items()})
        # The engines' blobs hold their root actions; this is which robots were told to.
        roots = {r: (o, dict(p)) for r, (o, p) in self.root_overrides.items()}
        return {"engines": engines, "overrides": overrides, "root_options": roots}

    def set_state(self, state) -> None:
        for r, (t, i) in self.row_of.items():
            blob, inputs, outputs = state["engines"][r]
            e = t.engines[i]
            if not e.restore_state(blob):
                raise RuntimeError(f"robot {r}: the engine refused the saved state: "
                                   + "; ".join(d.text for d in e.diagnostics()))
            e.input_array[:] = inputs
            e.output_array[:] = outputs
            t.outputs[i, :len(outputs)] = outputs
        self.input_overrides, self.output_overrides = ({r: dict(v) for r, v in x.items()}
                                                       for x in state["overrides"])
        self.root_overrides = {r: (o, dict(p)) for r, (o, p) in state["root_options"].items()}


class WalkToBall(Solution):
    name = "walk_to_ball"
    description = "a trivial numpy controller: face the true ball and walk to it, kick when close"

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        world = sim.world
        req = sim.board["MotionRequest"]
        bx, by = world.ball_in_robot_frames()
        bx, by = bx[robots], by[robots]
        angle = np.arctan2(by, bx)
        req.type[robots] = np.where((bx > 60) & (bx < 160) & (np.abs(by) < 40), MOTION["kick_k"], MOTION["walk"])
        req.walk_x[robots] = np.clip(bx - 100.0, -200.0, 400.0)
        req.walk_y[robots] = np.clip(by, -200.0, 200.0)
        req.walk_rot[robots] = np.clip(2.0 * angle, -3.0, 3.0)
        req.pan[robots] = np.clip(angle, -1.5, 1.5)
        req.tilt[robots] = -0.35
        req.nod[robots] = 0.0
        req.planner[robots] = 0.0
        req.around[robots] = 0.0


class Stand(Solution):
    name = "stand"
    description = "stands still and looks ahead (robots that only take part in the physics)"

    def run(self, robots: np.ndarray) -> None:
        req = self.sim.board["MotionRequest"]
        for f in ("walk_x", "walk_y", "walk_rot", "pan", "tilt", "nod", "planner", "around"):
            getattr(req, f)[robots] = 0.0
        req.type[robots] = MOTION["stand"]


class Replay(Solution):
    """Feeds recorded motion requests back, frame by frame (simulation design D3)."""

    name = "replay"
    description = "replays recorded MotionRequest rows (set sim.replay to a list of arrays, one per frame)"

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        rows = sim.replay[sim.frame] if sim.frame < len(sim.replay) else None
        if rows is None:
            return
        req = sim.board["MotionRequest"]
        for i, f in enumerate(req.FIELDS):
            getattr(req, f)[robots] = rows[robots, i]


class BehaviorControl(Module):
    name = "behavior_control"
    kind = "behavior_control"
    requires = ("GameInfo", "SensorData", "RobotPose", "BallModel", "TeamInfo")
    provides = ("MotionRequest", "BehaviorOutput")
    solutions = (XabslBehavior, WalkToBall, Stand, Replay)
