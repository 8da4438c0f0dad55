"""Seeded random streams: one generator per (master seed, owner, stream name).

Each stream is a numpy PCG64 generator whose seed is derived from a SHA-256 of the string
"seed/owner/stream", so streams are independent of each other, of the number of robots and of
Python's hash randomisation. A robot's perception noise depends only on its own stream.
"""
from __future__ import annotations

import hashlib

import numpy as np


def stream_seed(seed: int, owner: str, stream: str) -> int:
    digest = hashlib.sha256(f"{seed}/{owner}/{stream}".encode()).digest()
    return int.from_bytes(digest[:16], "little")


class RandomStreams:
    """The simulation's named generators; their states are part of every snapshot."""

    def __init__(self, seed: int) -> None:
        self.seed = seed
        self._streams: dict[tuple[str, str], np.random.Generator] = {}

    def get(self, owner: str, stream: str) -> np.random.Generator:
        g = self._streams.get((owner, stream))
        if g is None:
            g = self._streams[owner, stream] = np.random.Generator(
                np.random.PCG64(stream_seed(self.seed, owner, stream)))
        return g

    def state(self) -> dict[str, dict]:
        return {f"{o}/{s}": g.bit_generator.state for (o, s), g in sorted(self._streams.items())}

    def set_state(self, state: dict[str, dict]) -> None:
        """Streams not in `state` start afresh, as they would in a new process. Generators are
        set in place, never replaced: the compiled kernels hold their addresses."""
        for (owner, stream), g in self._streams.items():
            key = f"{owner}/{stream}"
            g.bit_generator.state = state[key] if key in state else \
                np.random.PCG64(stream_seed(self.seed, owner, stream)).state
        for key, s in state.items():
            owner, stream = key.split("/", 1)
            self.get(owner, stream).bit_generator.state = s
