"""The run view's timeline: every frame of a run can be shown again, at small memory cost.

A compressed snapshot is kept every `every` frames, and also right after each intervention (a
placed ball, a game-controller command, an override...), which replaces the snapshot of that
frame. Any frame is then reached by restoring the nearest snapshot at or before it and simulating
forward: the simulation is deterministic and no intervention lies between that snapshot and the
frame. Taking a snapshot replaces the physics space by its copy (`Simulation.snapshot`), so a
frame that is a multiple of `every` is snapshotted every time it is simulated, the first time
and restored from that snapshot on every later pass, which keeps every pass over a frame
identical. An intervention at a past frame makes the frames after it another future, so they are
dropped (`truncate`).
"""
from __future__ import annotations

import bisect
import zlib
from typing import Callable

from xabsl.sim.simulation import Simulation

DEFAULT_EVERY = 64   # frames between snapshots (about 2 s of game; a seek simulates at most 63)


class Timeline:
    """Snapshots of one run, from frame `first` (the start, or the last hot reload) to `last`."""

    def __init__(self, sim: Simulation, every: int = DEFAULT_EVERY) -> None:
        self.every = max(1, every)
        self._frames: list[int] = []             # sorted snapshot frames
        self._blobs: dict[int, bytes] = {}
        self.first = sim.frame
        self.last = sim.frame
        self.mark(sim)

    @property
    def snapshot_bytes(self) -> int:
        return sum(len(b) for b in self._blobs.values())

    def mark(self, sim: Simulation) -> None:
        """Keep the current state as the snapshot of its frame (after an intervention, too)."""
        f = sim.frame
        if f not in self._blobs:
            bisect.insort(self._frames, f)
        self._blobs[f] = zlib.compress(sim.snapshot(), 1)
        self.last = max(self.last, f)

    def recorded(self, sim: Simulation) -> None:
        """Called after each frame simulated: within the timeline, a frame with a snapshot is
        restored from it (what happened there, perhaps an intervention); beyond it, the timeline
        grows and every `every`-th frame is snapshotted."""
        if sim.frame <= self.last and sim.frame in self._blobs:
            self.restore(sim, sim.frame)
            return
        self.last = max(self.last, sim.frame)
        if sim.frame % self.every == 0:
            self.mark(sim)

    def truncate(self, frame: int) -> None:
        """Drop everything after `frame` (a new future starts there)."""
        cut = bisect.bisect_right(self._frames, frame)
        for f in self._frames[cut:]:
            del self._blobs[f]
        del self._frames[cut:]
        self.last = min(self.last, max(frame, self.first))

    def restore(self, sim: Simulation, frame: int) -> None:
        sim.restore(zlib.decompress(self._blobs[frame]))

    def seek(self, sim: Simulation, target: int) -> None:
        """Bring `sim` to frame `target` (clamped to the timeline): simulating forward from where
        it is when that is on the way, else from the nearest snapshot before it."""
        target = min(max(target, self.first), self.last)
        base = self._frames[bisect.bisect_right(self._frames, target) - 1]
        if not base <= sim.frame <= target:
            self.restore(sim, base)
        self._forward(sim, target)

    def replay(self, sim: Simulation, each: Callable[[Simulation], None]) -> None:
        """Every frame of the timeline again, first to last, with `each(sim)` at each one."""
        self.restore(sim, self.first)
        each(sim)
        self._forward(sim, self.last, each)

    def _forward(self, sim: Simulation, target: int, each: Callable[[Simulation], None] | None = None) -> None:
        while sim.frame < target:
            sim.step()
            self.recorded(sim)
            if each is not None:
                each(sim)
