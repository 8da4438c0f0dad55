"""The ball model module and its solutions `kalman` and `oracle`.

Every solution estimates the ball relative to the robot (x forward, y left) and hands the
estimate to `BallModelSolution.publish`, which derives what the behavior reads: distance, angle,
speed, where the ball will come to rest, the field position, the grab zone and the mode.

The base class is in ball_solution.py, the particle filters subclass it in files of their own.
The interface is made for a multi-mode filter such as the Rao-Blackwellised particle filter: the
mode (none, grabbed, kicked, stopped, manipulated) is an output, the action the robot requested
last frame is available as `MotionInfo` of that frame, and `particles(robot)` gives drawable
hypotheses. Filters without modes report "grabbed" when the chin feels the ball and "kicked" in
the frame of the robot's own kick.
"""
from __future__ import annotations

import numpy as np

from ...framework import Module
from ...framework.native import kernels
from .ball_solution import BallModelSolution
from .particle_filter import ParticleBallModel
from .rbpf import RbpfBallModel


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
                   "in robot coordinates; a percept it cannot explain is taken once the next one "
                   "confirms it")
    state_arrays = ("mean", "cov", "last_z", "last_z_ms")

    def __init__(self, sim) -> None:
        super().__init__(sim)
        n = sim.world.robots
        self.mean = np.zeros((n, 4))
        self.cov = np.tile(np.diag([1e6, 1e6, 1e6, 1e6]), (n, 1, 1))
        self.last_z = np.zeros((n, 2))        # the unconfirmed percept, in the robot's current frame
        self.last_z_ms = np.full(n, -1e9)

    def reset(self, robots: np.ndarray) -> None:
        self.mean[robots] = 0.0
        self.cov[robots] = np.diag([1e6, 1e6, 1e6, 1e6])
        self.last_z[robots] = 0.0
        self.last_z_ms[robots] = -1e9

    def bind(self) -> None:
        sim = self.sim
        self.kernel = kernels.KalmanBallModel(sim.board.matrix, self.cols, self.mean, self.cov, self.last_z,
                                              self.last_z_ms, sim.motion_kicked,
                                              sim.profile.timing.frame_ms / 1000.0, self.params)

    def run(self, robots: np.ndarray) -> None:
        self.kernel.run(robots, float(self.sim.time_ms))


class BallModelModule(Module):
    name = "ball_model"
    kind = "modeling"
    requires = ("BallPercept", "SensorData", "RobotPose")
    provides = ("BallModel",)
    solutions = (KalmanBallModel, BallOracle, RbpfBallModel, ParticleBallModel)
