"""Self-localisation (simulation design mode A): the true pose in the team's own frame, plus a
slowly varying error (an AR(1) process per robot from its own stream)."""
from __future__ import annotations

import numpy as np

from ...framework import Module, Solution
from ..perception.camera import wrap


def to_own_frame(x, y, angle, side):
    """World coordinates into the team's own frame (own goal at -x): a half turn for side -1."""
    return side * x, side * y, wrap(angle + np.where(side > 0, 0.0, np.pi))


class NoisyOracle(Solution):
    name = "noisy_oracle"
    description = "true pose plus a correlated error (sd 80 mm, 4 deg by default)"

    def __init__(self, sim) -> None:
        super().__init__(sim)
        self.error = np.zeros((sim.world.robots, 3))

    def run(self, robots: np.ndarray) -> None:
        sim, n = self.sim, self.sim.profile.noise
        rho = n.pose_correlation
        k = np.sqrt(1 - rho * rho)
        z = np.array([sim.robot_stream(int(r), "pose").standard_normal(3) for r in robots])
        sd = np.array([n.pose_sd_xy, n.pose_sd_xy, n.pose_sd_angle])
        self.error[robots] = rho * self.error[robots] + k * sd * z
        _publish(sim, robots, self.error[robots])

    def reset(self, robots: np.ndarray) -> None:
        self.error[robots] = 0.0

    def state(self):
        return self.error.copy()

    def set_state(self, state) -> None:
        self.error[...] = state


class PoseOracle(Solution):
    name = "oracle"
    description = "the true pose"

    def run(self, robots: np.ndarray) -> None:
        _publish(self.sim, robots, np.zeros((len(robots), 3)))


def _publish(sim, robots: np.ndarray, error: np.ndarray) -> None:
    pose = sim.world.pose[robots]
    side = sim.board["GameInfo"].side[robots]
    x, y, a = to_own_frame(pose[:, 0], pose[:, 1], pose[:, 2], side)
    out = sim.board["RobotPose"]
    out.x[robots] = x + error[:, 0]
    out.y[robots] = y + error[:, 1]
    out.angle[robots] = wrap(a + error[:, 2])
    n = sim.profile.noise
    out.validity[robots] = np.exp(-0.5 * (np.hypot(error[:, 0], error[:, 1]) / (3 * n.pose_sd_xy)) ** 2)


class SelfLocator(Module):
    name = "self_locator"
    kind = "modeling"
    requires = ("GameInfo",)
    provides = ("RobotPose",)
    solutions = (NoisyOracle, PoseOracle)
