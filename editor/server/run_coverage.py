"""Coverage of a run: how often each state was active and each transition taken, per team.

Fed once per simulated frame with every XABSL robot's activation path (option and state indices);
a transition is an option active in two frames in a row with another state in the second. Frames
simulated again (a seek, a replay) are not counted twice: only frames beyond the newest one
counted so far are.
"""
from __future__ import annotations

from collections import Counter


class Coverage:
    """Counts of one run (see the module docstring); `report` names them."""

    def __init__(self) -> None:
        self.visits: dict[str, Counter] = {}        # team -> (option, state) -> frames
        self.transitions: dict[str, Counter] = {}   # team -> (option, from, to) -> times
        self.until = -1                             # the newest frame counted
        self._previous: dict[int, dict[int, int]] = {}

    def frame(self, frame: int, paths: dict[int, tuple[str, list[tuple[int, int]]]]) -> None:
        """`paths`: robot -> (team, [(option, state), ...]) of frame `frame`."""
        if frame <= self.until:
            return
        if frame != self.until + 1:
            self._previous.clear()    # after a gap (a new future), no transitions across it
        self.until = frame
        for robot, (team, path) in paths.items():
            visits = self.visits.setdefault(team, Counter())
            transitions = self.transitions.setdefault(team, Counter())
            before = self._previous.get(robot, {})
            now = {}
            for option, state in path:
                visits[(option, state)] += 1
                now[option] = state
                was = before.get(option)
                if was is not None and was != state:
                    transitions[(option, was, state)] += 1
            self._previous[robot] = now

    def restart_at(self, frame: int) -> None:
        """The timeline was cut at `frame`: count again from there (the counts stay)."""
        self.until = min(self.until, frame)
        self._previous.clear()

    def report(self, team: str, options: list[str], states: list[list[str]]) -> dict:
        """{options: {name: {states: {state: frames}, transitions: [[from, to, times]]}},
        never: [[option, state], ...] (states of options never visited included)}."""
        visits = self.visits.get(team, Counter())
        transitions = self.transitions.get(team, Counter())
        out: dict[str, dict] = {}
        never = []
        for o, name in enumerate(options):
            counts = {s: visits.get((o, k), 0) for k, s in enumerate(states[o])}
            taken = [[states[o][a], states[o][b], n] for (opt, a, b), n in sorted(transitions.items()) if opt == o]
            out[name] = {"states": counts, "transitions": taken}
            never += [[name, s] for s, n in counts.items() if n == 0]
        return {"team": team, "frames": self.until + 1, "options": out, "never": never}
