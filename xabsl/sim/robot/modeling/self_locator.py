"""Self-localisation (simulation design mode A): the true pose in the team's own frame, plus a
slowly varying error (an AR(1) process per robot from its own stream)."""
from __future__ import annotations

import numpy as np

from ...framework import Module, Solution
from ...framework.native import columns, kernels, parameters, stream_addresses


class NoisyOracle(Solution):
    name = "noisy_oracle"
    description = "true pose plus a correlated error (sd 80 mm, 4 deg by default)"
    noisy = True

    def __init__(self, sim) -> None:
        super().__init__(sim)
        self.error = np.zeros((sim.world.robots, 3))
        self.cols = columns(sim.board, kernels.POSE_COLUMNS)
        self.params = parameters(sim.profile, kernels.POSE_PARAMS)
        self.streams = stream_addresses(sim, "pose") if self.noisy else np.zeros(0, np.uint64)

    def bind(self) -> None:
        self.kernel = kernels.SelfLocator(self.sim.board.matrix, self.cols, self.sim.world.pose, self.error,
                                          self.streams, self.params)

    def run(self, robots: np.ndarray) -> None:
        self.kernel.run(robots)

    def reset(self, robots: np.ndarray) -> None:
        self.error[robots] = 0.0

    def state(self):
        return self.error.copy()

    def set_state(self, state) -> None:
        self.error[...] = state


class PoseOracle(NoisyOracle):
    name = "oracle"
    description = "the true pose"
    noisy = False

    def state(self):
        return None

    def set_state(self, state) -> None:
        pass


class SelfLocator(Module):
    name = "self_locator"
    kind = "modeling"
    requires = ("GameInfo",)
    provides = ("RobotPose",)
    solutions = (NoisyOracle, PoseOracle)
