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
from ...representations import BALL_MODES

MODE = {name: i for i, name in enumerate(BALL_MODES)}


class BallModelSolution(Solution):
    """Base of ball-model solutions: the common outputs."""

    def publish(self, robots: np.ndarray, x, y, vx, vy, variance, mode=None) -> None:
        sim = self.sim
        out = sim.board["BallModel"]
        percept = sim.board["BallPercept"]
        sensors = sim.board["SensorData"]
        pose = sim.board["RobotPose"]
        now = sim.time_ms
        seen = percept.seen[robots] > 0
        out.last_seen_ms[robots] = np.where(seen, now, out.last_seen_ms[robots])
        out.seen[robots] = seen
        out.time_since_last_seen[robots] = np.minimum(now - out.last_seen_ms[robots], 1e7)
        out.x[robots], out.y[robots], out.vx[robots], out.vy[robots] = x, y, vx, vy
        dist = np.hypot(x, y)
        speed = np.hypot(vx, vy)
        out.distance[robots] = dist
        out.angle[robots] = np.arctan2(y, x)
        out.speed[robots] = speed
        a = sim.profile.ball.deceleration
        travel = speed * speed / (2 * a)
        unit = np.where(speed > 1e-6, 1.0 / np.maximum(speed, 1e-6), 0.0)
        out.rest_x[robots] = x + vx * unit * travel
        out.rest_y[robots] = y + vy * unit * travel
        c, s = np.cos(pose.angle[robots]), np.sin(pose.angle[robots])
        out.field_x[robots] = pose.x[robots] + c * x - s * y
        out.field_y[robots] = pose.y[robots] + s * x + c * y
        out.variance[robots] = variance
        r = sim.profile.robot
        out.in_grab_zone[robots] = (dist < r.grab_distance) & (np.abs(out.angle[robots]) < r.grab_angle)
        if mode is None:
            kicked = sim.motion_kicked[robots]
            mode = np.where(sensors.ball_grabbed[robots] > 0, MODE["grabbed"],
                            np.where(kicked, MODE["kicked"], MODE["none"]))
        out.mode[robots] = mode
        out.valid[robots] = out.time_since_last_seen[robots] < 5000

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

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        dt = sim.profile.timing.frame_ms / 1000.0
        m, P = self.mean[robots], self.cov[robots]
        sensors = sim.board["SensorData"]
        # 1. Odometry: the robot moved by (ox, oy) and turned by orot since the last frame.
        ox, oy, orot = sensors.odometry_x[robots], sensors.odometry_y[robots], sensors.odometry_rot[robots]
        c, s = np.cos(-orot), np.sin(-orot)
        px, py = m[:, 0] - ox, m[:, 1] - oy
        rot = np.zeros((len(robots), 4, 4))
        rot[:, 0, 0] = rot[:, 1, 1] = rot[:, 2, 2] = rot[:, 3, 3] = c
        rot[:, 0, 1] = rot[:, 2, 3] = -s
        rot[:, 1, 0] = rot[:, 3, 2] = s
        m = np.einsum("rij,rj->ri", rot, np.column_stack([px, py, m[:, 2], m[:, 3]]))
        P = rot @ P @ rot.transpose(0, 2, 1)
        walked = np.hypot(ox, oy)
        P[:, 0, 0] += (0.1 * walked) ** 2 + 1.0
        P[:, 1, 1] += (0.1 * walked) ** 2 + 1.0
        # 2. Prediction: constant velocity slowed by the rolling deceleration.
        speed = np.hypot(m[:, 2], m[:, 3])
        a = sim.profile.ball.deceleration
        new_speed = np.maximum(speed - a * dt, 0.0)
        t_move = np.where(speed > 0, np.minimum(dt, speed / a), 0.0)
        ratio = np.where(speed > 1e-6, 1.0 / np.maximum(speed, 1e-6), 0.0)
        travel = speed * t_move - 0.5 * a * t_move * t_move
        m[:, 0] += m[:, 2] * ratio * travel
        m[:, 1] += m[:, 3] * ratio * travel
        m[:, 2] *= new_speed * ratio
        m[:, 3] *= new_speed * ratio
        F = np.eye(4)
        F[0, 2] = F[1, 3] = dt
        P = F @ P @ F.T
        P[:, 0, 0] += 4.0
        P[:, 1, 1] += 4.0
        P[:, 2, 2] += 40.0 ** 2
        P[:, 3, 3] += 40.0 ** 2
        # 3. Update with the percept, if any.
        percept = sim.board["BallPercept"]
        seen = percept.seen[robots] > 0
        if seen.any():
            i = np.flatnonzero(seen)
            z = np.column_stack([percept.x[robots[i]], percept.y[robots[i]]])
            d = np.maximum(percept.distance[robots[i]], 1.0)
            b = percept.bearing[robots[i]]
            sd_r, sd_t = percept.distance_sd[robots[i]], d * percept.bearing_sd[robots[i]]
            cb, sb = np.cos(b), np.sin(b)
            R = np.empty((len(i), 2, 2))
            R[:, 0, 0] = cb * cb * sd_r ** 2 + sb * sb * sd_t ** 2
            R[:, 1, 1] = sb * sb * sd_r ** 2 + cb * cb * sd_t ** 2
            R[:, 0, 1] = R[:, 1, 0] = cb * sb * (sd_r ** 2 - sd_t ** 2)
            Pi = P[i]
            S = Pi[:, :2, :2] + R
            nu = z - m[i, :2]
            det = S[:, 0, 0] * S[:, 1, 1] - S[:, 0, 1] * S[:, 1, 0]
            Sinv = np.empty_like(S)
            Sinv[:, 0, 0], Sinv[:, 1, 1] = S[:, 1, 1] / det, S[:, 0, 0] / det
            Sinv[:, 0, 1], Sinv[:, 1, 0] = -S[:, 0, 1] / det, -S[:, 1, 0] / det
            maha = np.einsum("ri,rij,rj->r", nu, Sinv, nu)
            K = Pi[:, :, :2] @ Sinv
            upd_m = m[i] + np.einsum("rij,rj->ri", K, nu)
            upd_P = Pi - K @ Pi[:, :2, :]
            # A percept far outside the prediction (the ball was kicked or moved): start again.
            restart = maha > 60.0
            upd_m[restart] = np.column_stack([z[restart], np.zeros((restart.sum(), 2))])
            init = np.zeros((restart.sum(), 4, 4))
            init[:, :2, :2] = R[restart]
            init[:, 2, 2] = init[:, 3, 3] = 500.0 ** 2
            upd_P[restart] = init
            m[i], P[i] = upd_m, upd_P
        self.mean[robots], self.cov[robots] = m, P
        self.publish(robots, m[:, 0], m[:, 1], m[:, 2], m[:, 3], P[:, 0, 0] + P[:, 1, 1])


class BallModelModule(Module):
    name = "ball_model"
    kind = "modeling"
    requires = ("BallPercept", "SensorData", "RobotPose")
    provides = ("BallModel",)
    solutions = (KalmanBallModel, BallOracle)
