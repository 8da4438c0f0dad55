"""The simulation log: JSON Lines (schema in docs/sim-log.md).

The first line is the header; then one `frame` line per logged cognition frame and one `event`
line per event, in time order. Numbers are rounded to 0.1 mm, 0.1 mm/s and 1e-4 rad, which keeps a
full game's log small without losing anything a viewer shows.
"""
from __future__ import annotations

import json
from typing import IO, Any

from .. import __version__
from .game_controller.game_controller import TEAMS

SCHEMA = "xabsl-sim-log/1"


def header(sim, extra: dict | None = None) -> dict:
    """The header line: profile, seed, behaviors, agents, solutions, version, field geometry."""
    teams = []
    for t, setup in enumerate(sim.team_setups):
        b = sim.behaviors.get(t)
        teams.append({"team": TEAMS[t], "players": setup.players, "controller": setup.controller,
                      "behavior": str(b.agents_file) if b else None, "agent": b.agent if b else None,
                      "ic_sha256": b.digest if b else None})
    modules = sim.modules
    solutions = {name: sorted(set(m.active)) if len(set(m.active)) > 1 else m.active[0]
                 for name, m in modules.items()}
    out = {"type": "header", "schema": SCHEMA, "version": __version__, "profile": sim.profile.name,
           "seed": sim.config.seed, "frame_ms": sim.profile.timing.frame_ms, "teams": teams,
           "solutions": solutions, "field": sim.world.field.describe()}
    out.update(extra or {})
    return out


def _r(v: float, digits: int = 1) -> float:
    return round(float(v), digits)


def frame(sim, particles: bool = False) -> dict:
    """The frame line of the simulation's current state."""
    w, g = sim.world, sim.game
    robots = []
    for r in range(w.robots):
        est = sim.ball_estimate(r)
        robots.append({
            "team": TEAMS[int(w.team[r])], "number": int(w.number[r]),
            "x": _r(w.pose[r, 0]), "y": _r(w.pose[r, 1]), "angle": _r(w.pose[r, 2], 4),
            "penalized": bool(g.penalty_end[r] > 0), "fallen": bool(w.fallen[r]),
            "head_pan": _r(sim.motion.head[r, 0], 3),
            "ball_estimate": None if est is None else {k: _r(est[k]) for k in ("x", "y", "vx", "vy", "sd")},
            "ball_seen": bool(sim.board["BallPercept"].seen[r]),
            "active": sim.active_path(r),
            "motion": sim.motion_name(r),
        })
        if particles:
            sol = sim.modules["ball_model"]
            parts = sol.instances[sol.active[r]].particles(r)
            if parts is not None:
                robots[-1]["particles"] = parts
    return {"type": "frame", "t_ms": sim.time_ms,
            "game": {"state": g.state_name(), "half": g.half, "score": list(g.score),
                     "secs_remaining": _r(g.secs_remaining())},
            "ball": {"x": _r(w.ball[0]), "y": _r(w.ball[1]), "vx": _r(w.ball[2]), "vy": _r(w.ball[3])},
            "robots": robots}


class LogWriter:
    """Writes the header at once, then frames every `every` frames and every event."""

    def __init__(self, stream: IO[str], sim, every: int = 1, particles: bool = False,
                 extra: dict | None = None) -> None:
        self.stream = stream
        self.every = max(1, every)
        self.particles = particles
        self._write(header(sim, extra))

    def _write(self, obj: Any) -> None:
        self.stream.write(json.dumps(obj, separators=(",", ":"), allow_nan=False) + "\n")

    def __call__(self, sim) -> None:
        for e in sim.events:
            self._write(e)
        if sim.frame % self.every == 0:
            self._write(frame(sim, self.particles))
