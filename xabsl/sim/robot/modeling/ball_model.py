"""The ball model module and its solutions `kalman` and `oracle`.

Every solution estimates the ball relative to the robot (x forward, y left) and hands the
estimate to `BallModelSolution.publish`, which derives what the behavior reads: distance, angle,
speed, where the ball will come to rest, the field position, the grab zone and the mode.

The interface is made for a multi-mode filter such as the Rao-Blackwellised particle filter: the
mode (none, grabbed, kicked, stopped, manipulated) is an output, the action the robot requested
last frame is available as `MotionInfo` of that frame, and `particles(robot)` gives drawable
hypotheses. Filters without modes report "grabbed" when the chin feels the ball and "kicked" in
the frame of the robot's own kick.
"""
from __future__ import annotations

import numpy as np

from ...framework import Module, Solution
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


class BallOracle(BallModelSolution):
    name = "oracle"
    description = "the true ball relative to the true pose; seen and time since seen from the percept"

    def run(self, robots: np.ndarray) -> None:
        world = self.sim.world
        th = world.pose[robots, 2]
        dx, dy = world.ball[0] - world.pose[robots, 0], world.ball[1] - world.pose[robots, 1]
        c, s = np.cos(th), np.sin(th)
        x, y = c * dx + s * dy, -s * dx + c * dy
        vx, vy = c * world.ball[2] + s * world.ball[3], -s * world.ball[2] + c * world.ball[3]
        # The ball's velocity relative to the (moving) robot is what a robot-relative filter sees;
        # the oracle reports the ball's own velocity over the ground, rotated into the robot frame.
        self.publish(robots, x, y, vx, vy, np.zeros(len(robots)))


class KalmanBallModel(BallModelSolution):
    name = "kalman"
    description = ("one constant-velocity Kalman filter per robot with the rolling deceleration, "
                   "in robot coordinates; re-initialised on a percept it cannot explain")

    def __init__(self, sim) -> None:
        super().__init__(sim)
        n = sim.world.robots
        self.mean = np.zeros((n, 4))
        self.cov = np.tile(np.diag([1e6, 1e6, 1e6, 1e6]), (n, 1, 1))

    def reset(self, robots: np.ndarray) -> None:
        self.mean[robots] = 0.0
        self.cov[robots] = np.diag([1e6, 1e6, 1e6, 1e6])

    def state(self):
        return {"mean": self.mean.copy(), "cov": self.cov.copy()}

    def set_state(self, state) -> None:
        self.mean[...] = state["mean"]
        self.cov[...] = state["cov"]

    def bind(self) -> None:
        sim = self.sim
        self.kernel = kernels.KalmanBallModel(sim.board.matrix, self.cols, self.mean, self.cov, sim.motion_kicked,
                                              sim.profile.timing.frame_ms / 1000.0, self.params)

    def run(self, robots: np.ndarray) -> None:
        self.kernel.run(robots, float(self.sim.time_ms))


# The filters in their own files subclass BallModelSolution, so they are imported after it.
from .particle_filter import ParticleBallModel  # noqa: E402
from .rbpf import RbpfBallModel  # noqa: E402


class BallModelModule(Module):
    name = "ball_model"
    kind = "modeling"
    requires = ("BallPercept", "SensorData", "RobotPose")
    provides = ("BallModel",)
    solutions = (KalmanBallModel, BallOracle, RbpfBallModel, ParticleBallModel)
