"""Watching a running simulation for a scenario's expectations.

`ExpectationWatcher` is a simulation observer. It notes when each positive expectation was first
met (a goal, a state entered by a robot of team blue, a grab, an event) and the first violation of
a negative one (a state that must never be entered, a goal that must not fall, an event that must
not happen). `decided` tells the runner it may stop early: a violation happened, a positive
expectation is overdue, or everything is met and nothing is left that needs the rest of the run.
"""
from __future__ import annotations

from dataclasses import dataclass

from .scenario import Expectations


@dataclass(frozen=True)
class Check:
    """One expectation's outcome in one run: `at_s` is when it was met or violated (None: never)."""

    name: str          # e.g. "state_entered receive_pass.show_flank"
    passed: bool
    at_s: float | None
    detail: str


class ExpectationWatcher:
    """Observer (`sim.add_observer(watcher)`) that evaluates `Expectations` frame by frame."""

    def __init__(self, expect: Expectations) -> None:
        self.expect = expect
        self.met: dict[str, float] = {}         # positive expectation -> first time (s)
        self.violated: dict[str, tuple[float, str]] = {}   # negative expectation -> (time, what)
        self.positive = self._positive_names()
        self.negative = ([f"never_entered {s}" for s in expect.never_entered] +
                         [f"no_events {k}" for k in expect.no_events] +
                         ([f"no_goal_by {expect.no_goal_by}"] if expect.no_goal_by else []))
        self._never = {tuple(s.split(".")): s for s in expect.never_entered}
        self._wanted = {tuple(s.split(".")): s for s in expect.state_entered}
        self.t_s = 0.0
        self._blue: list[tuple[int, int]] | None = None    # (robot index, number) of team blue

    def _positive_names(self) -> list[str]:
        e = self.expect
        names = [f"state_entered {s}" for s in e.state_entered] + [f"events {k}" for k in e.events]
        if e.goal_by:
            names.append(f"goal_by {e.goal_by}")
        if e.ball_held_by:
            names.append(f"ball_held_by {e.ball_held_by}")
        return names

    def __call__(self, sim) -> None:
        t = sim.time_ms / 1000.0
        self.t_s = t
        for e in sim.events:
            kind = e["kind"]
            if kind == "goal":
                self._meet(f"goal_by {e['team']}", t)
                if e["team"] == self.expect.no_goal_by:
                    self._violate(f"no_goal_by {e['team']}", t, f"{e['team']} scored at {t:.1f} s")
            elif kind == "grab":
                self._meet(f"ball_held_by {e['team']}", t)
            self._meet(f"events {kind}", t)
            if kind in self.expect.no_events:
                who = f" ({e['team']} {e['number']})" if "number" in e else ""
                self._violate(f"no_events {kind}", t, f"event {kind}{who} at {t:.1f} s")
        if self._wanted or self._never:
            if self._blue is None:
                self._blue = [(r, robot["number"]) for r, robot in enumerate(sim.truth()["robots"])
                              if robot["team"] == "blue"]
            for r, number in self._blue:
                for option, state in sim.active_path(r):
                    key = (option, state)
                    if key in self._wanted:
                        self._meet(f"state_entered {self._wanted[key]}", t)
                    if key in self._never:
                        self._violate(f"never_entered {self._never[key]}", t, f"blue {number} entered it at {t:.1f} s")

    def _meet(self, name: str, t: float) -> None:
        if name in self.positive and name not in self.met and t <= self.expect.within_s + 1e-9:
            self.met[name] = t

    def _violate(self, name: str, t: float, what: str) -> None:
        if name not in self.violated:
            self.violated[name] = (t, what)

    @property
    def decided(self) -> bool:
        """Whether the rest of the run cannot change the outcome."""
        if self.violated:
            return True
        pending = [n for n in self.positive if n not in self.met]
        if pending and self.t_s > self.expect.within_s:
            return True
        return not pending and not self.negative and self.expect.ball_in_box is None

    def finish(self, sim) -> list[Check]:
        """The outcome of every expectation at the end of the run."""
        checks = []
        for name in self.positive:
            at = self.met.get(name)
            detail = f"at {at:.1f} s" if at is not None else f"not within {self.expect.within_s:g} s"
            checks.append(Check(name, at is not None, at, detail))
        for name in self.negative:
            hit = self.violated.get(name)
            checks.append(Check(name, hit is None, hit[0] if hit else None, hit[1] if hit else "held"))
        box = self.expect.ball_in_box
        if box is not None:
            ball = sim.truth()["ball"]
            x, y = ball["x"], ball["y"]
            inside = box[0] <= x <= box[2] and box[1] <= y <= box[3]
            checks.append(Check("ball_in_box", inside, self.t_s,
                                f"ball at ({x:.0f}, {y:.0f}) at {self.t_s:.1f} s"))
        return checks

