"""The seed's Rao-Blackwellised particle filter ball model (solution `rbpf`).

Implements the "Ball model" section of the simulation design (docs/ball-model.md). A particle is
a motion mode (none, grabbed, kicked, stopped, manipulated), a Kalman filter over the ball (x, y,
vx, vy) relative to the robot, and a weight; a robot keeps at most 30. The frame is a compiled
kernel (sim_cpp/rbpf.cpp) bound once to the arrays here, which hold the whole state (packed
heaviest first, weight 0 marking an empty slot), so snapshots are these arrays:

1. odometry moves every mean and covariance, with noise in proportion to what the robot walked;
2. every particle has up to three children, one per mode it can go to; their probabilities come
   from the action the robot executed last frame (a kick or grab whose contact fell in that frame)
   and from geometry (the ball in the kick or grab zone, near an obstacle) — all children are
   kept and resampling prunes them (enumeration, as RoboJackets did);
3. each child is predicted by its mode's motion model;
4. with a percept: a Kalman update of every child, weights times the innovation likelihood, new
   particles at the percept (lying, rolling, unknown speed) and the re-inserted lost mass;
   without one (the reduced model): only the modes the robot can know without seeing are kept
   (none, and kicked or grabbed from its own action and chin sensor), the discarded mass goes to
   `p_lost`, and particles where the camera looks but sees nothing lose weight;
5. low-variance resampling when N_eff < N/2 (one uniform from the robot's `ball_model` stream),
   the cap of 30, and merging of particles of one mode whose positions (within 50 mm) and
   velocities (within 100 mm/s) agree.

The output is the best cluster (the particles within 300 mm of the heaviest one), and the mode
with the largest summed weight.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ...framework.native import columns, kernels, parameters, stream_addresses
from ...representations import BALL_MODES, MOTION
from .ball_solution import BallModelSolution


@dataclass(frozen=True)
class RbpfParameters:
    """The filter's figures (defaults of the design, [assume]); lengths in mm, speeds in mm/s."""

    particles: int = 30
    to_stopped: float = 0.01         # row "none" under walking: stopped, manipulated, else none
    to_manipulated: float = 0.02
    to_stopped_near_obstacle: float = 0.2
    obstacle_margin: float = 30.0    # a ball this close to a robot's disc may be stopped by it
    grab_takes: float = 0.8          # under "grab" with the ball in the zone
    kick_hits: float = 0.9           # under a kick with the ball in the zone
    keep_grabbed: float = 0.95
    chin_agrees: float = 0.995       # likelihood of the chin sensor's reading given the mode
    position_noise: float = 2.0      # per frame, free ball
    velocity_noise: float = 15.0     # per frame, free ball
    stopped_position_sd: float = 50.0
    manipulated_position_sd: float = 100.0
    unknown_speed_sd: float = 1000.0
    grabbed_sd: float = 15.0
    kick_spread: float = 1.5         # the kick model's speed and direction sd, widened
    spawn_weight: float = 0.1        # a new particle's weight relative to the best
    rolling_spawn_ms: int = 700      # a rolling spawn needs a percept younger than this
    rolling_spawn_speed_sd: float = 100.0   # added to the velocity spread the two percepts imply
    merge_distance: float = 50.0
    merge_speed: float = 100.0
    cluster_radius: float = 300.0
    clutter_area: float = 4.0e6      # mm^2: where in view a ball nobody predicted might appear


class RbpfBallModel(BallModelSolution):
    """See the module docstring. Particles live in fixed slots; weight 0 marks an empty slot."""

    name = "rbpf"
    description = ("the seed's Rao-Blackwellised particle filter: up to 30 particles per robot, each a "
                   "motion mode (none, grabbed, kicked, stopped, manipulated) with a Kalman filter")
    state_arrays = ("mode", "mean", "cov", "weight", "p_lost", "last_z", "last_z_ms")

    def __init__(self, sim, params: RbpfParameters | None = None) -> None:
        super().__init__(sim)
        self.tuning = params or RbpfParameters()
        n, c = sim.world.robots, self.tuning.particles
        self.mode = np.zeros((n, c), dtype=np.int64)
        self.mean = np.zeros((n, c, 4))
        self.cov = np.zeros((n, c, 4, 4))
        self.weight = np.zeros((n, c))
        self.p_lost = np.zeros(n)
        self.last_z = np.zeros((n, 2))          # the last percept, in the robot's current frame
        self.last_z_ms = np.full(n, -10 ** 9)

    def reset(self, robots: np.ndarray) -> None:
        for empty in (self.mode, self.mean, self.cov, self.weight, self.p_lost, self.last_z):
            empty[robots] = 0
        self.last_z_ms[robots] = -10 ** 9

    def bind(self) -> None:
        sim = self.sim
        seen_robots = sim.board["RobotPercept"]
        tuning = asdict(self.tuning)
        self.kernel = kernels.RbpfBallModel(
            sim.board.matrix, self.cols, columns(sim.board, kernels.RBPF_COLUMNS), self.mode, self.mean,
            self.cov, self.weight, self.p_lost, self.last_z, self.last_z_ms, seen_robots.seen,
            seen_robots.distance, seen_robots.bearing, sim.motion_kicked, stream_addresses(sim, "ball_model"),
            self.params, parameters(sim.profile, kernels.RBPF_PARAMS),
            np.array([float(tuning[k]) for k in kernels.RBPF_TUNING]), action_table(sim.profile))

    def run(self, robots: np.ndarray) -> None:
        self.kernel.run(robots, float(self.sim.time_ms))

    def particles(self, robot: int) -> list[dict] | None:
        """The robot's particles (robot-relative mm), heaviest first."""
        out = []
        for i in np.argsort(-self.weight[robot], kind="stable"):
            if self.weight[robot, i] <= 0:
                break
            m = self.mean[robot, i]
            out.append({"x": round(float(m[0]), 1), "y": round(float(m[1]), 1),
                        "vx": round(float(m[2]), 1), "vy": round(float(m[3]), 1),
                        "weight": round(float(self.weight[robot, i]), 4), "mode": BALL_MODES[self.mode[robot, i]]})
        return out


def action_table(profile) -> np.ndarray:
    """What each motion.type does to the ball, a row per code with the kernel's RBPF_ACTION_FIELDS:
    the contact time (-1: none), kick and grab flags, the kick zone (centre x, half length, half
    width; 0 for a kick of the grabbed ball) and the kick model (direction, speed and their sds)."""
    fields = {name: i for i, name in enumerate(kernels.RBPF_ACTION_FIELDS)}
    table = np.zeros((len(MOTION), len(fields)))
    table[:, fields["contact_ms"]] = -1.0
    for spec in profile.kicks:
        row = table[MOTION[spec.kind]]
        row[fields["contact_ms"]] = spec.contact_ms
        row[fields["kick"]] = 1.0
        if spec.zone_x is not None:
            lo, hi = spec.zone_x
            row[fields["zone_x"]] = (lo + hi) / 2
            row[fields["zone_half_length"]] = (hi - lo) / 2
            row[fields["zone_half_width"]] = spec.zone_y
        for name in ("direction", "speed", "speed_sd", "direction_sd"):
            row[fields[name]] = getattr(spec, name)
    grab = table[MOTION["grab"]]
    grab[fields["contact_ms"]] = profile.special_actions["grab"][1]
    grab[fields["grab"]] = 1.0
    return table
