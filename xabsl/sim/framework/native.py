"""What the compiled kernels (`xabsl.sim._kernels`, source in sim_cpp/) need from Python.

A kernel works on whole teams in one call. It publishes the representation columns and profile
parameters it reads, by name, in the order it expects them; a solution resolves those names once
(`columns`, `parameters`) and passes the index and value arrays on every call, so the C++ and
the Python side cannot disagree about a layout. Random numbers come from the simulation's own
numpy generators (`stream_addresses`).
"""
from __future__ import annotations

from operator import attrgetter
from typing import Any

import numpy as np

from .. import _kernels as kernels  # noqa: F401  (re-exported for the solutions)


def columns(board: Any, names: list[str]) -> np.ndarray:
    """Blackboard matrix columns of the qualified field names, as the kernels take them."""
    return np.array([board.column(n) for n in names], dtype=np.int64)


def parameters(profile: Any, names: list[str]) -> np.ndarray:
    """Profile values by dotted name ("camera.hfov", "robot.max_forward")."""
    return np.array([float(attrgetter(n)(profile)) for n in names])


def stream_addresses(sim: Any, stream: str) -> np.ndarray:
    """The address of every robot's numpy bit generator for `stream` (numpy's bitgen_t), for
    kernels that draw from it. The generators live as long as the simulation (a restore sets
    their states in place), so the addresses stay valid."""
    return np.array([sim.robot_stream(r, stream).bit_generator.ctypes.bit_generator.value
                     for r in range(sim.world.robots)], dtype=np.uint64)
