"""Modules, solutions and the order they run in."""
from __future__ import annotations

from typing import Any, ClassVar

import numpy as np


class ModuleError(Exception):
    """A module configuration that cannot run: a cycle, a missing provider, an unknown solution."""


class Solution:
    """One implementation of a module. ``run(robots)`` updates the rows of those robots.

    A solution keeps whatever internal state it needs in arrays with a row per robot, returns it
    from ``state()`` and takes it back in ``set_state()`` (snapshots); a solution whose state is
    just such arrays names them in ``state_arrays`` and needs neither. ``reset(robots)`` is called
    for robots that switch to this solution while the game runs."""

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    state_arrays: ClassVar[tuple[str, ...]] = ()   # attributes whose copies are the state

    def __init__(self, sim: Any) -> None:
        self.sim = sim

    def bind(self) -> None:
        """Called once, when every module of the simulation exists: solutions with compiled
        kernels bind the arrays they work on here."""

    def run(self, robots: np.ndarray) -> None:
        raise NotImplementedError

    def reset(self, robots: np.ndarray) -> None:
        pass

    def state(self) -> Any:
        if not self.state_arrays:
            return None
        return {name: getattr(self, name).copy() for name in self.state_arrays}

    def set_state(self, state: Any) -> None:
        # In place: compiled kernels were bound to these very arrays in bind().
        for name in self.state_arrays:
            getattr(self, name)[...] = state[name]


class Module:
    """A module: what it requires and provides, its solutions, and which one each robot uses."""

    name: ClassVar[str] = ""
    kind: ClassVar[str] = ""            # perception, modeling, behavior_control, motion
    requires: ClassVar[tuple[str, ...]] = ()
    provides: ClassVar[tuple[str, ...]] = ()
    solutions: ClassVar[tuple[type[Solution], ...]] = ()

    def __init__(self, sim: Any, robots: int, default: str | None = None) -> None:
        self.instances = {s.name: s(sim) for s in self.solutions}
        first = default or self.solutions[0].name
        if first not in self.instances:
            raise ModuleError(self.unknown(first))
        self.active = [first] * robots
        self._groups: list[tuple[Solution, np.ndarray]] | None = None

    def unknown(self, solution: str) -> str:
        return (f"module {self.name} has no solution {solution!r} "
                f"(solutions: {', '.join(self.instances)})")

    def switch(self, robots: list[int], solution: str) -> None:
        """Makes `solution` active for `robots` from the next frame on (resetting it for them)."""
        if solution not in self.instances:
            raise ModuleError(self.unknown(solution))
        changed = [r for r in robots if self.active[r] != solution]
        for r in changed:
            self.active[r] = solution
        if changed:
            self.instances[solution].reset(np.array(changed, dtype=np.intp))
            self._groups = None

    def run(self) -> None:
        if self._groups is None:
            # Fixed order: solutions in declaration order, robots ascending.
            self._groups = []
            for name, inst in self.instances.items():
                idx = np.array([r for r, a in enumerate(self.active) if a == name], dtype=np.intp)
                if len(idx):
                    self._groups.append((inst, idx))
        for inst, idx in self._groups:
            inst.run(idx)

    def state(self) -> dict:
        return {"active": list(self.active),
                "solutions": {n: s.state() for n, s in self.instances.items()}}

    def set_state(self, state: dict) -> None:
        self.active = list(state["active"])
        self._groups = None
        for n, s in state["solutions"].items():
            self.instances[n].set_state(s)


def order_modules(modules: list[Module], available: tuple[str, ...] = ()) -> list[Module]:
    """The modules in an order where every module runs after the providers of what it requires.

    `available` names representations provided outside the modules (the world's sensors, the game
    controller). Ties keep the given order, so the result is deterministic. A representation that
    nobody provides, two providers of one representation, or a cycle is a ModuleError naming both
    ends."""
    provider: dict[str, Module] = {}
    for m in modules:
        for rep in m.provides:
            if rep in provider:
                raise ModuleError(f"representation {rep} is provided by both {provider[rep].name} and {m.name}")
            provider[rep] = m
    for m in modules:
        for rep in m.requires:
            if rep not in provider and rep not in available:
                raise ModuleError(f"module {m.name} requires {rep}, which no module provides")
    ordered: list[Module] = []
    state: dict[str, int] = {}   # 1 visiting, 2 done

    def visit(m: Module, path: list[Module]) -> None:
        if state.get(m.name) == 2:
            return
        if state.get(m.name) == 1:
            cycle = path[path.index(m):] + [m]
            raise ModuleError("modules form a cycle: " + " -> ".join(x.name for x in cycle))
        state[m.name] = 1
        for rep in m.requires:
            if rep in provider:
                visit(provider[rep], path + [m])
        state[m.name] = 2
        ordered.append(m)

    for m in modules:
        visit(m, [])
    return ordered
