"""Breakpoints of the run view: on entering a state, on a transition from one state to another,
and on a condition over symbols becoming true (`run_conditions`, checked by the front end).

A breakpoint names its option and states; it is resolved against each XABSL team's behavior
table when set and again after every new behavior (a new run, a hot reload), and one that names
something the behavior does not have stays in the set, reported as unresolved, so it comes back
when the behavior has it again. `check` compares every robot's activation path of this frame
with that of the frame before and returns the first breakpoint hit.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from .run_conditions import Condition, ConditionError

KINDS = ("enter", "transition", "condition")


@dataclass(frozen=True)
class Breakpoint:
    """`enter`: `option` enters `state`; `transition`: `option` goes from `source` to `state`;
    `condition`: the expression `condition` becomes true (option and state unused)."""

    id: str
    kind: str
    option: str | None = None
    state: str | None = None
    source: str | None = None
    condition: str | None = None


@dataclass(frozen=True)
class Hit:
    breakpoint: Breakpoint
    robot: int
    team: str


class Breakpoints:
    """The page's breakpoints, resolved to indices per team (see the module docstring)."""

    def __init__(self) -> None:
        self.items: list[Breakpoint] = []
        # team -> [(breakpoint, option index, state index, source state index or -1)]
        self._resolved: dict[str, list[tuple[Breakpoint, int, int, int]]] = {}
        self._previous: dict[int, dict[int, int]] = {}
        self._conditions: list[tuple[Breakpoint, Condition]] = []
        self._condition_teams: set[str] = set()
        self._held: dict[tuple[str, int], bool] = {}   # (breakpoint, robot) -> the condition's last value

    def set(self, items: list[Breakpoint], tables: dict[str, tuple[list[str], list[list[str]]]],
            conditions: Callable[[str], Condition] | None = None, condition_teams: tuple[str, ...] = ()) -> list[dict]:
        """Replace the set; returns each breakpoint's status ({id, ok, message, problems?}) for
        `tables` (team -> (option names, state names per option)); conditions are checked by
        `conditions(text)` and watched on the robots of `condition_teams`."""
        self.items = list(items)
        return self.resolve(tables, conditions, condition_teams)

    def resolve(self, tables: dict[str, tuple[list[str], list[list[str]]]],
                conditions: Callable[[str], Condition] | None = None, condition_teams: tuple[str, ...] = ()) -> list[dict]:
        self._resolved = {team: [] for team in tables}
        self._conditions = []
        self._condition_teams = set(condition_teams)
        self._previous.clear()
        self._held.clear()
        statuses = []
        for bp in self.items:
            if bp.kind == "condition":
                statuses.append(self._resolve_condition(bp, conditions))
                continue
            problems = []
            for team, (options, states) in tables.items():
                if bp.option not in options:
                    problems.append(f"{team}: no option {bp.option}")
                    continue
                o = options.index(bp.option)
                missing = [s for s in (bp.state, bp.source) if s is not None and s not in states[o]]
                if missing:
                    problems.append(f"{team}: option {bp.option} has no state {missing[0]}")
                    continue
                source = states[o].index(bp.source) if bp.source is not None else -1
                self._resolved[team].append((bp, o, states[o].index(bp.state), source))
            ok = any(bp in [r[0] for r in resolved] for resolved in self._resolved.values())
            statuses.append({"id": bp.id, "ok": ok, "message": "" if ok else "; ".join(problems)})
        return statuses

    def _resolve_condition(self, bp: Breakpoint, conditions: Callable[[str], Condition] | None) -> dict:
        if conditions is None or not self._condition_teams:
            return {"id": bp.id, "ok": False, "message": "no team of this run plays the project's behavior",
                    "problems": []}
        try:
            condition = conditions(bp.condition or "")
        except ConditionError as exc:
            return {"id": bp.id, "ok": False, "message": str(exc), "problems": exc.problems}
        self._conditions.append((bp, condition))
        return {"id": bp.id, "ok": True, "message": "", "problems": []}

    def check(self, paths: dict[int, tuple[str, list[tuple[int, int]]]],
              read: Callable[[int], Callable[[str, str], float | None]] | None = None) -> Hit | None:
        """The first breakpoint hit by this frame's paths (robot -> (team, [(option, state)]));
        `read(robot)` gives the robot's symbol reader for conditions."""
        hit = None
        if self._conditions and read is not None:
            for robot, (team, _) in paths.items():
                if team not in self._condition_teams:
                    continue
                reader = read(robot)
                for bp, condition in self._conditions:
                    now = condition.evaluate(reader)
                    before = self._held.get((bp.id, robot))
                    self._held[(bp.id, robot)] = now
                    if now and before is False and hit is None:   # it became true in this frame
                        hit = Hit(bp, robot, team)
        for robot, (team, path) in paths.items():
            before = self._previous.get(robot)
            now = dict(path)
            self._previous[robot] = now
            if before is None or hit is not None:
                continue
            for bp, option, state, source in self._resolved.get(team, ()):
                if now.get(option) != state or before.get(option) == state:
                    continue
                if bp.kind == "enter" or before.get(option) == source:
                    hit = Hit(bp, robot, team)
                    break
        return hit

    def forget_previous(self) -> None:
        """After a jump in time, the next frame has no frame before it to compare with."""
        self._previous.clear()
        self._held.clear()
