"""What the run view's websocket carries: the behavior table of a run and one message per frame.

A frame is a full snapshot of what the page shows (never a delta): the game, the true ball, each
robot's pose, flags and ball estimate, and each robot's activation path as indices into the
behavior table. The table (option and state names, symbols) is sent once per compiled behavior and
named by `behavior_hash`; every frame carries that hash, so the page can never draw a path with
the names of another behavior. Selected robots add their activation tree, watched symbols,
overrides and (on request) their representations. Numbers are rounded to what a drawing needs
(0.1 mm, 1e-4 rad, as the log), which keeps a 4 v 4 frame near 1.5 kB of JSON.
"""
from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Any

from xabsl.sim.game_controller.game_controller import TEAMS
from xabsl.sim.simulation import MODULES, Simulation

from .run_why import decision_path


def behavior_hash(sim: Simulation) -> str:
    """The digest of every team's compiled behavior (and controller), 16 hex digits."""
    parts = []
    for t, setup in enumerate(sim.team_setups):
        b = sim.behaviors.get(t)
        parts.append(f"{TEAMS[t]}:{setup.controller}:{b.digest if b else ''}")
    return hashlib.sha256("|".join(parts).encode()).hexdigest()[:16]


def _team_tables(sim: Simulation) -> dict[int, Any]:
    control = sim.modules["behavior_control"].instances["xabsl"]
    tables = {}
    for team in control.teams:
        t = int(sim.world.team[int(team.robots[0])])
        tables[t] = team
    return tables


def behavior_table(sim: Simulation, root: Path | None = None) -> dict:
    """Names for the frames' indices, the field, the robots and the modules' solutions."""
    tables = _team_tables(sim)
    teams = []
    for t, setup in enumerate(sim.team_setups):
        b = sim.behaviors.get(t)
        team = tables.get(t)
        behavior = None
        if b is not None:
            behavior = str(b.agents_file)
            if root is not None:
                try:
                    behavior = str(Path(b.agents_file).resolve().relative_to(root.resolve()))
                except ValueError:
                    behavior = Path(b.agents_file).name  # outside the project: its name only
        teams.append({
            "team": TEAMS[t], "controller": setup.controller, "agent": b.agent if b else None,
            "behavior": behavior, "ic_sha256": b.digest if b else None,
            "sources": _sources(b.model, root) if b is not None and root is not None else {},
            "options": list(team.option_names) if team else [],
            "states": [list(s) for s in team.state_names] if team else [],
            "inputs": [s.symbol for s in b.inputs] if b else [],
            "outputs": [s.symbol for s in b.outputs] if b else [],
            "option_parameters": _option_parameters(team) if team else {},
        })
    w = sim.world
    return {
        "type": "run", "hash": behavior_hash(sim), "frame_ms": sim.profile.timing.frame_ms,
        "field": w.field.describe(), "teams": teams,
        "robots": [{"team": TEAMS[int(w.team[r])], "number": int(w.number[r])} for r in range(w.robots)],
        "camera": {"hfov": sim.profile.camera.hfov},
        "modules": {m.name: [s.name for s in m.solutions] for m in MODULES},
    }


_TYPE_NAMES = {"DECIMAL": "decimal", "BOOLEAN": "boolean", "ENUMERATED": "enumerated"}


def _option_parameters(team) -> dict[str, list]:
    """What a root option may be given: {option: [[parameter (short name), type, elements of an
    enumerated one or null]]}."""
    engine = team.engines[0]
    out = {}
    for option in team.option_names:
        out[option] = [[p.name.removeprefix(f"{option}."), _TYPE_NAMES[p.type.name],
                        engine.enumeration_elements(p.enumeration) if p.enumeration else None]
                       for p in engine.option_parameters(option)]
    return out


def _sources(model, root: Path) -> dict[str, dict]:
    """Where each option and its states are written: {option: {path, line, states: {state: line}}}
    with project-relative paths (options outside the project are left out)."""
    out = {}
    for name, option in model.options.items():
        try:
            rel = Path(option.file).resolve().relative_to(root.resolve()).as_posix()
        except ValueError:
            continue
        out[name] = {"path": rel, "line": option.name_span.line,
                     "states": {st.name: st.name_span.line for st in option.states}}
    return out


def _r(v: float, digits: int = 1) -> float:
    v = float(v)
    return round(v, digits) if math.isfinite(v) else 0.0


def tree_nodes(sim: Simulation, robot: int, times: list[float] | None = None) -> list[list]:
    """The robot's activation tree in pre-order: [kind, name, depth, option time, parameters,
    state, state time, transitioned] (basic behaviors stop after parameters). `times`, if given,
    receives the time each node took in µs, in the same order (zeros unless the engine profiles)."""
    out: list[list] = []

    def walk(nodes) -> None:
        for n in nodes:
            params = {k: (_r(v, 3) if isinstance(v, float) else v) for k, v in n.parameters.items()}
            if n.kind == "option":
                out.append(["o", n.name, n.depth, n.time, params, n.state, n.state_time, bool(n.transitioned)])
            else:
                out.append(["b", n.name, n.depth, n.time, params])
            if times is not None:
                times.append(round(n.time_ns / 1000, 2))
            walk(n.children)

    walk(sim.activation_tree(robot))
    return out


def symbol_values(sim: Simulation, robot: int, inputs: list[str], outputs: list[str]) -> dict[str, float]:
    """Watched symbols as the engine saw them this frame (inputs after overrides, outputs after
    overrides), keyed `in:NAME` / `out:NAME`; symbols the behavior does not bind are left out."""
    control = sim.modules["behavior_control"].instances["xabsl"]
    if robot not in control.row_of:
        return {}
    team, i = control.row_of[robot]
    values = {}
    for name in inputs:
        k = team.input_index.get(name)
        if k is not None:
            values[f"in:{name}"] = _r(team.inputs[i, k], 3)
    for name in outputs:
        k = team.output_index.get(name)
        if k is not None:
            values[f"out:{name}"] = _r(team.outputs[i, k], 3)
    return values


def representations(sim: Simulation, robot: int) -> dict[str, dict]:
    """The robot's representations, numbers rounded, arrays cut to their first 8 values."""
    def clean(v):
        if isinstance(v, float):
            return _r(v, 3)
        if isinstance(v, (list, tuple)):
            return [clean(x) for x in list(v)[:8]]
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if hasattr(v, "tolist"):
            return clean(v.tolist())
        return v
    return {name: clean(rep) for name, rep in sim.representations(robot).items()}


def frame_message(sim: Simulation, table_hash: str, detail: dict[int, dict]) -> dict:
    """One frame: `detail` maps a selected robot to what to add for it ({"watch": (inputs,
    outputs), "reps": bool, "why": option name or None, "particles": bool})."""
    w, g = sim.world, sim.game
    control = sim.modules["behavior_control"]
    robots, active = [], []
    seen = sim.board["BallPercept"].seen
    head = sim.motion.head
    for r in range(w.robots):
        est = sim.ball_estimate(r)
        flags = int(g.penalty_end[r] > 0) | int(bool(w.fallen[r])) << 1 | int(bool(seen[r])) << 2
        robots.append([_r(w.pose[r, 0]), _r(w.pose[r, 1]), _r(w.pose[r, 2], 4), _r(head[r, 0], 3), flags,
                       None if est is None else [_r(est["x"]), _r(est["y"]), _r(est["sd"])]])
        if control.active[r] == "xabsl":
            active.append(control.instances["xabsl"].engine(r).active_states().ravel().tolist())
        else:
            active.append([])
    message = {
        "type": "frame", "hash": table_hash, "frame": sim.frame, "t_ms": sim.time_ms,
        "game": {"state": g.state_name(), "half": g.half, "score": list(g.score),
                 "kickoff": TEAMS[g.kickoff_team], "secs_remaining": _r(g.secs_remaining())},
        "ball": [_r(w.ball[0]), _r(w.ball[1]), _r(w.ball[2]), _r(w.ball[3])],
        "robots": robots, "active": active,
    }
    if detail:
        message["detail"] = {str(r): _detail(sim, r, d) for r, d in detail.items() if 0 <= r < w.robots}
    return message


def _why(sim: Simulation, robot: int, option: str) -> dict | None:
    """The decision path of `option` in the robot's last frame (run_why), if it ran."""
    def find(nodes):
        for n in nodes:
            if n.kind == "option" and n.name == option:
                return n
            hit = find(n.children)
            if hit is not None:
                return hit
        return None

    node = find(sim.activation_tree(robot))
    behavior = sim.behaviors.get(int(sim.world.team[robot]))
    if node is None or behavior is None:
        return None
    team, _ = sim.modules["behavior_control"].instances["xabsl"].row_of[robot]
    values = symbol_values(sim, robot, list(team.input_index), list(team.output_index))
    return decision_path(behavior.model, option, node, values, behavior.enumerations)


def _detail(sim: Simulation, robot: int, want: dict) -> dict:
    control = sim.modules["behavior_control"]
    xabsl = control.instances["xabsl"]
    out: dict[str, Any] = {"solutions": {name: m.active[robot] for name, m in sim.modules.items()}}
    if control.active[robot] == "xabsl":
        times = [] if robot in xabsl.profiled else None
        out["tree"] = tree_nodes(sim, robot, times)
        if times is not None:
            out["tree_us"] = times
        if want.get("why"):
            out["why"] = _why(sim, robot, want["why"])
        inputs, outputs = want.get("watch", ((), ()))
        out["watch"] = symbol_values(sim, robot, list(inputs), list(outputs))
        root = xabsl.root_overrides.get(robot)
        out["overrides"] = {"inputs": dict(xabsl.input_overrides.get(robot, {})),
                            "outputs": dict(xabsl.output_overrides.get(robot, {})),
                            "root": None if root is None else {"option": root[0], "parameters": dict(root[1])}}
    if want.get("reps"):
        out["representations"] = representations(sim, robot)
    if want.get("particles"):
        out["particles"] = particles(sim, robot)
    return out


def particles(sim: Simulation, robot: int) -> list[list[float]] | None:
    """The robot's ball-model particles in world coordinates ([x, y, weight], placed at the true
    pose like `ball_estimate`), or None when its ball model keeps a single estimate."""
    module = sim.modules["ball_model"]
    found = module.instances[module.active[robot]].particles(robot)
    if found is None:
        return None
    x0, y0, a = (float(v) for v in sim.world.pose[robot])
    c, s = math.cos(a), math.sin(a)
    return [[_r(x0 + c * p["x"] - s * p["y"]), _r(y0 + s * p["x"] + c * p["y"]), round(p["weight"], 4)]
            for p in found]
