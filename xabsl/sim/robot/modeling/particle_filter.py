"""A plain particle filter ball model (solution `particle`), the B-Human-2009-style baseline.

Each particle is one point hypothesis (x, y, vx, vy) of the ball relative to the robot, without
motion modes: odometry moves the particles, the rolling deceleration and random accelerations
predict them, a percept weights them by its likelihood and replaces a share of them by particles
at the percept (sensor resetting), and low-variance resampling keeps 30. The estimate is the
weighted mean. Its pieces (the percept as a measurement with its covariance, odometry applied
to robot-relative states, the rolling prediction, low-variance resampling) are vectorised over
robots and particles.
"""
from __future__ import annotations

import numpy as np

from .ball_solution import BallModelSolution

PARTICLES = 30


def percept_measurement(sim, robots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ball percepts of `robots` as robot-relative points z (k, 2) with the covariance R(z)
    (k, 2, 2) of the percept noise model: distance sd along the line of sight, bearing sd across."""
    percept = sim.board["BallPercept"]
    z = np.column_stack([percept.x[robots], percept.y[robots]])
    d = np.maximum(percept.distance[robots], 1.0)
    b = percept.bearing[robots]
    sd_r, sd_t = percept.distance_sd[robots], d * percept.bearing_sd[robots]
    cb, sb = np.cos(b), np.sin(b)
    R = np.empty((len(robots), 2, 2))
    R[:, 0, 0] = cb * cb * sd_r ** 2 + sb * sb * sd_t ** 2
    R[:, 1, 1] = sb * sb * sd_r ** 2 + cb * cb * sd_t ** 2
    R[:, 0, 1] = R[:, 1, 0] = cb * sb * (sd_r ** 2 - sd_t ** 2)
    return z, R


def odometry(sim, robots: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """What the robots walked since the last frame: ox, oy (mm, robot frame) and orot (rad)."""
    s = sim.board["SensorData"]
    return s.odometry_x[robots], s.odometry_y[robots], s.odometry_rot[robots]


def move_states(states: np.ndarray, ox: np.ndarray, oy: np.ndarray, orot: np.ndarray) -> np.ndarray:
    """States (k, M, 4) of robot-relative balls seen from where each robot is now, after it walked
    (ox, oy) and turned orot: positions shifted and rotated, velocities rotated."""
    c, s = np.cos(-orot)[:, None], np.sin(-orot)[:, None]
    px, py = states[..., 0] - ox[:, None], states[..., 1] - oy[:, None]
    vx, vy = states[..., 2], states[..., 3]
    return np.stack([c * px - s * py, s * px + c * py, c * vx - s * vy, s * vx + c * vy], axis=-1)


def roll(states: np.ndarray, dt: float, deceleration: float) -> np.ndarray:
    """States (..., 4) after `dt` seconds of rolling with constant deceleration; a ball that
    would reverse stops."""
    out = states.copy()
    speed = np.hypot(states[..., 2], states[..., 3])
    t_move = np.minimum(dt, speed / deceleration)
    unit = np.where(speed > 1e-6, 1.0 / np.maximum(speed, 1e-6), 0.0)
    travel = speed * t_move - 0.5 * deceleration * t_move * t_move
    out[..., 0] += states[..., 2] * unit * travel
    out[..., 1] += states[..., 3] * unit * travel
    scale = np.maximum(speed - deceleration * dt, 0.0) * unit
    out[..., 2] *= scale
    out[..., 3] *= scale
    return out


def low_variance_resample(weights: np.ndarray, u0: np.ndarray, count: int) -> np.ndarray:
    """Indices (k, count) drawn by low-variance (systematic) resampling from each row of
    `weights` (k, M), normalised per row, with one uniform offset u0 (k,) in [0, 1) per row."""
    k, m = weights.shape
    cum = np.cumsum(weights, axis=1)
    cum /= cum[:, -1:]
    cum[:, -1] = 1.0
    rows = np.arange(k)[:, None]
    positions = (u0[:, None] + np.arange(count)[None, :]) / count
    # One search over all rows: row r's cumulative weights and positions are offset by r.
    flat = np.searchsorted((cum + rows).ravel(), (positions + rows).ravel(), side="right")
    return np.minimum(flat.reshape(k, count) - rows * m, m - 1)


def robot_uniforms(sim, robots: np.ndarray, shape=()) -> np.ndarray:
    """Uniform draws of `shape` for each robot from its own `ball_model` stream."""
    return np.array([sim.robot_stream(int(r), "ball_model").random(shape) for r in robots])


def robot_normals(sim, robots: np.ndarray, shape) -> np.ndarray:
    """Standard normal draws of `shape` for each robot from its own `ball_model` stream."""
    return np.array([sim.robot_stream(int(r), "ball_model").standard_normal(shape) for r in robots])


class ParticleBallModel(BallModelSolution):
    """30 point particles per robot; see the module docstring."""

    name = "particle"
    description = ("a plain particle filter: 30 point particles (x, y, vx, vy) per robot, sensor "
                   "resetting at percepts, low-variance resampling, no motion modes")
    state_arrays = ("states", "weights")

    position_noise = 5.0        # mm per frame, random walk of every particle
    velocity_noise = 40.0       # mm/s per frame: random accelerations (kicks, bounces)
    reset_share = 0.1           # share of particles placed at a percept (sensor resetting)
    reset_velocity_sd = 300.0   # mm/s, velocity spread of the particles placed at a percept

    def __init__(self, sim) -> None:
        super().__init__(sim)
        n = sim.world.robots
        self.states = np.zeros((n, PARTICLES, 4))
        self.weights = np.zeros((n, PARTICLES))   # all zero: nothing known yet

    def reset(self, robots: np.ndarray) -> None:
        self.states[robots] = 0.0
        self.weights[robots] = 0.0

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        dt = sim.profile.timing.frame_ms / 1000.0
        ox, oy, orot = odometry(sim, robots)
        states = roll(move_states(self.states[robots], ox, oy, orot), dt, sim.profile.ball.deceleration)
        weights = self.weights[robots]
        walked = np.hypot(ox, oy)[:, None, None]
        noise = robot_normals(sim, robots, (PARTICLES, 4))
        states[..., 0:2] += noise[..., 0:2] * (self.position_noise + 0.1 * walked)
        states[..., 2:4] += noise[..., 2:4] * self.velocity_noise
        known = weights.sum(axis=1) > 0
        seen = sim.board["BallPercept"].seen[robots] > 0
        if seen.any():
            i = np.flatnonzero(seen)
            z, R = percept_measurement(sim, robots[i])
            nu = states[i, :, 0:2] - z[:, None, :]
            S = R + np.eye(2) * 25.0                       # the particles' own spread
            det = S[:, 0, 0] * S[:, 1, 1] - S[:, 0, 1] ** 2
            maha = (S[:, None, 1, 1] * nu[..., 0] ** 2 - 2 * S[:, None, 0, 1] * nu[..., 0] * nu[..., 1]
                    + S[:, None, 0, 0] * nu[..., 1] ** 2) / det[:, None]
            likelihood = np.exp(-0.5 * (maha - maha.min(axis=1, keepdims=True)))
            w = np.where(known[i, None], weights[i] * likelihood, 1.0)
            # Sensor resetting: the lightest particles (all, for a robot that knew nothing) move
            # to the percept with a spread of the percept's noise and an unknown velocity.
            draws = robot_normals(sim, robots[i], (PARTICLES, 4))
            chol = np.linalg.cholesky(R)
            fresh = z[:, None, :] + np.einsum("kab,knb->kna", chol, draws[..., 0:2])
            replace = np.zeros((len(i), PARTICLES), dtype=bool)
            lightest = np.argsort(w, axis=1, kind="stable")[:, :max(1, int(self.reset_share * PARTICLES))]
            replace[np.arange(len(i))[:, None], lightest] = True
            replace |= ~known[i, None]
            block = states[i]
            block[..., 0:2] = np.where(replace[..., None], fresh, block[..., 0:2])
            block[..., 2:4] = np.where(replace[..., None], draws[..., 2:4] * self.reset_velocity_sd,
                                       block[..., 2:4])
            w = w / w.sum(axis=1, keepdims=True)
            w = np.where(replace, w.max(axis=1, keepdims=True) * 0.1 + 1e-12, w)
            idx = low_variance_resample(w, robot_uniforms(sim, robots[i]), PARTICLES)
            states[i] = np.take_along_axis(block, idx[..., None], axis=1)
            weights[i] = 1.0 / PARTICLES
        self.states[robots], self.weights[robots] = states, weights
        w = weights / np.maximum(weights.sum(axis=1, keepdims=True), 1e-300)
        est = np.einsum("kn,knd->kd", w, states)
        spread = np.einsum("kn,kn->k", w, ((states[..., 0:2] - est[:, None, 0:2]) ** 2).sum(axis=2))
        has = weights.sum(axis=1) > 0
        est[~has] = 0.0
        self.publish(robots, est[:, 0], est[:, 1], est[:, 2], est[:, 3], np.where(has, spread, 2e6))

    def particles(self, robot: int) -> list[dict] | None:
        """The robot's particles (robot-relative mm, mm/s), all of mode none."""
        w = self.weights[robot]
        if w.sum() <= 0:
            return []
        w = w / w.sum()
        return [{"x": round(float(s[0]), 1), "y": round(float(s[1]), 1), "vx": round(float(s[2]), 1),
                 "vy": round(float(s[3]), 1), "weight": round(float(wi), 4), "mode": "none"}
                for s, wi in zip(self.states[robot], w)]
