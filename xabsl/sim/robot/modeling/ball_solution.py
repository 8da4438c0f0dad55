"""What every ball-model solution shares: the mode codes and `BallModelSolution`, whose `publish`
derives what the behavior reads from a robot-relative estimate (a compiled kernel,
sim_cpp/modeling.cpp). The solutions are in ball_model.py, particle_filter.py and rbpf.py.
"""
from __future__ import annotations

import numpy as np

from ...framework import Solution
from ...framework.native import columns, kernels, parameters
from ...representations import BALL_MODES

MODE = {name: i for i, name in enumerate(BALL_MODES)}


class BallModelSolution(Solution):
    """Base of ball-model solutions: the common outputs (a compiled kernel, sim_cpp/modeling.cpp)."""

    def __init__(self, sim) -> None:
        super().__init__(sim)
        self.cols = columns(sim.board, kernels.BALL_MODEL_COLUMNS)
        self.params = parameters(sim.profile, kernels.BALL_MODEL_PARAMS)

    def publish(self, robots: np.ndarray, x, y, vx, vy, variance, mode=None) -> None:
        """BallModel rows of `robots` from robot-relative estimates; `mode` (codes of BALL_MODES)
        or None for a filter without modes."""
        estimate = np.empty((len(robots), 6))
        estimate[:, 0], estimate[:, 1], estimate[:, 2], estimate[:, 3] = x, y, vx, vy
        estimate[:, 4] = variance
        estimate[:, 5] = -1.0 if mode is None else mode
        kernels.ball_publish(self.sim.board.matrix, self.cols, robots, estimate, self.sim.motion_kicked,
                             float(self.sim.time_ms), self.params)

    def particles(self, robot: int) -> list[dict] | None:
        """Drawable hypotheses of one robot (robot-relative), or None for single-estimate filters."""
        return None
