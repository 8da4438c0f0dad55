"""The seed's Rao-Blackwellised particle filter ball model (solution `rbpf`).

Implements the "Ball model" section of the simulation design. A particle is a motion mode (none,
grabbed, kicked, stopped, manipulated), a Kalman filter over the ball (x, y, vx, vy) relative to
the robot, and a weight; a robot keeps at most 30. Each frame, for all robots and particles at
once:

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
5. low-variance resampling when N_eff < N/2, the cap of 30, and merging of particles of one mode
   whose positions (within 50 mm) and velocities (within 100 mm/s) agree.

The output is the best cluster (the particles within 300 mm of the heaviest one), and the mode
with the largest summed weight.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...angles import wrap
from ...representations import BALL_MODES, MOTION
from .ball_solution import MODE, BallModelSolution
from .particle_filter import (move_states, odometry, percept_measurement, robot_uniforms,
                              low_variance_resample, roll)

NONE, GRABBED, KICKED, STOPPED, MANIPULATED = (MODE[m] for m in ("none", "grabbed", "kicked",
                                                                  "stopped", "manipulated"))
CHILDREN = 3
SPAWNS = 5     # lying, rolling, unknown speed, re-inserted lost mass, grabbed (chin sensor)


@dataclass(frozen=True)
class RbpfParameters:
    """The filter's figures (defaults of the design, [assume]); lengths in mm, speeds in mm/s."""

    particles: int = 30
    stay_free: float = 0.97          # row "none" under walking: none, stopped, manipulated
    to_stopped: float = 0.01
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
    merge_distance: float = 50.0
    merge_speed: float = 100.0
    cluster_radius: float = 300.0
    clutter_area: float = 4.0e6      # mm^2: where in view a ball nobody predicted might appear


class RbpfBallModel(BallModelSolution):
    """See the module docstring. Particles live in fixed slots; weight 0 marks an empty slot."""

    name = "rbpf"
    description = ("the seed's Rao-Blackwellised particle filter: up to 30 particles per robot, each a "
                   "motion mode (none, grabbed, kicked, stopped, manipulated) with a Kalman filter")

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
        self._tables(sim.profile)

    def _tables(self, profile) -> None:
        """Kick and grab figures indexed by motion.type code, so a frame needs no lookups."""
        codes = len(MOTION)
        self.contact_ms = np.full(codes, -1)
        self.zone = np.zeros((codes, 3))        # centre x, half length, half width (0: needs a grab)
        self.kick = np.zeros((codes, 4))        # direction, speed, speed sd, direction sd
        self.is_kick = np.zeros(codes, dtype=bool)
        for spec in profile.kicks:
            m = MOTION[spec.kind]
            self.is_kick[m] = True
            self.contact_ms[m] = spec.contact_ms
            if spec.zone_x is not None:
                lo, hi = spec.zone_x
                self.zone[m] = ((lo + hi) / 2, (hi - lo) / 2, spec.zone_y)
            self.kick[m] = (spec.direction, spec.speed, spec.speed_sd, spec.direction_sd)
        self.contact_ms[MOTION["grab"]] = profile.special_actions["grab"][1]

    # ---------------------------------------------------------------- snapshots
    def reset(self, robots: np.ndarray) -> None:
        self.weight[robots] = 0.0
        self.p_lost[robots] = 0.0
        self.last_z_ms[robots] = -10 ** 9

    def state(self):
        return {k: getattr(self, k).copy() for k in ("mode", "mean", "cov", "weight", "p_lost", "last_z",
                                                      "last_z_ms")}

    def set_state(self, state) -> None:
        for k, v in state.items():
            getattr(self, k)[...] = v

    # ---------------------------------------------------------------- the frame
    def run(self, robots: np.ndarray) -> None:
        sim, prm = self.sim, self.tuning
        dt = sim.profile.timing.frame_ms / 1000.0
        k = len(robots)
        # Live particles are packed at the front of the slots: work on the longest run only.
        live = max(1, int((self.weight[robots] > 0).sum(axis=1).max()))
        ox, oy, orot = odometry(sim, robots)
        mean, cov = self._move(robots, live, ox, oy, orot)
        chin = sim.board["SensorData"].ball_grabbed[robots] > 0
        seen = sim.board["BallPercept"].seen[robots] > 0
        kick_now, grab_now, action, fired_ms = self._contacts(robots)
        cmode, cprob = self._transitions(robots, self.mode[robots, :live], mean, kick_now, grab_now, action)
        w = (self.weight[robots, :live][:, :, None] * cprob).reshape(k, -1)
        cmode = cmode.reshape(k, -1)
        mean = np.repeat(mean, CHILDREN, axis=1)
        cov = np.repeat(cov, CHILDREN, axis=1)
        mean, cov = self._predict(cmode, mean, cov, dt, ox, oy, action, fired_ms)
        # The chin sensor is a measurement of the mode, in every frame (relative likelihoods); the
        # lost ball is a free one.
        disagree = (1.0 - prm.chin_agrees) / prm.chin_agrees
        w = w * np.where((cmode == GRABBED) == chin[:, None], 1.0, disagree)
        kept = w.sum(axis=1)
        lost_mass = self.p_lost[robots] * np.where(chin, disagree, 1.0)
        known = (kept + lost_mass) > 0
        p_lost = np.where(known, lost_mass / np.maximum(lost_mass + (1 - self.p_lost[robots]) * kept, 1e-300),
                          self.p_lost[robots])
        w = w / np.maximum(kept, 1e-300)[:, None]
        lost = self._reduced_model(robots, p_lost, seen, cmode, mean, w)
        spawn_mode = np.zeros((k, SPAWNS), dtype=np.int64)
        spawn_mean = np.zeros((k, SPAWNS, 4))
        spawn_cov = np.zeros((k, SPAWNS, 4, 4))
        spawn_w = np.zeros((k, SPAWNS))
        if seen.any():
            i = np.flatnonzero(seen)
            z, R = percept_measurement(sim, robots[i])
            mean[i], cov[i], loglik = self._update(mean[i], cov[i], z, R)
            rolling = self._spawn_at_percept(robots[i], z, R, spawn_mode, spawn_mean, spawn_cov, i)
            w[i], spawn_w[i] = self._posterior(w[i], loglik, lost[i], rolling)
            lost[i] = 0.0
            self.last_z[robots[i]] = z
            self.last_z_ms[robots[i]] = sim.time_ms
            # New particles at the percept are free balls, which the chin contradicts when it feels one.
            spawn_w[i] *= np.where(chin[i, None], disagree, 1.0)
        # The chin feels a ball no particle holds: a grabbed particle.
        missing = chin & ~((cmode == GRABBED) & (w > 0)).any(axis=1)
        if missing.any():
            j = np.flatnonzero(missing)
            spawn_mode[j, 4] = GRABBED
            spawn_mean[j, 4] = self._grabbed_mean(ox[j], oy[j], dt)
            spawn_cov[j, 4] = self._grabbed_cov()
            spawn_w[j, 4] = np.maximum(w[j].max(axis=1), 1e-6)
        cmode = np.concatenate([cmode, spawn_mode], axis=1)
        mean = np.concatenate([mean, spawn_mean], axis=1)
        cov = np.concatenate([cov, spawn_cov], axis=1)
        w = np.concatenate([w, spawn_w], axis=1)
        total = w.sum(axis=1, keepdims=True)
        w = np.where(total > 0, w / np.maximum(total, 1e-300), 0.0)
        w = self._select(robots, w)
        cmode, mean, cov, w = self._merge(*self._pack(cmode, mean, cov, w))
        cmode, mean, cov, w = self._pack(cmode, mean, cov, w)
        self.weight[robots] = 0.0
        live = w.shape[1]
        self.mode[robots, :live], self.mean[robots, :live], self.cov[robots, :live] = cmode, mean, cov
        self.weight[robots, :live] = w
        self.p_lost[robots] = lost
        self._publish_estimate(robots, cmode, mean, cov, w)

    def _move(self, robots, live, ox, oy, orot):
        """Step 1: odometry applied to means and covariances, plus noise in proportion to it."""
        r = self.sim.profile.robot
        mean = move_states(self.mean[robots, :live], ox, oy, orot)
        c, s = np.cos(-orot), np.sin(-orot)
        rot = np.zeros((len(robots), 1, 4, 4))
        rot[:, 0, 0, 0] = rot[:, 0, 1, 1] = rot[:, 0, 2, 2] = rot[:, 0, 3, 3] = c
        rot[:, 0, 0, 1] = rot[:, 0, 2, 3] = -s
        rot[:, 0, 1, 0] = rot[:, 0, 3, 2] = s
        cov = rot @ self.cov[robots, :live] @ rot.transpose(0, 1, 3, 2)
        walked = np.hypot(ox, oy)[:, None]
        dist = np.hypot(mean[..., 0], mean[..., 1])
        q = (r.odometry_noise_translation * walked) ** 2 + (r.odometry_noise_rotation * orot[:, None] * dist) ** 2
        cov[..., 0, 0] += q
        cov[..., 1, 1] += q
        self.last_z[robots] = move_states(np.concatenate([self.last_z[robots], np.zeros((len(robots), 2))],
                                                         axis=1)[:, None, :], ox, oy, orot)[:, 0, 0:2]
        return mean, cov

    def _contacts(self, robots):
        """Whether the kick or grab the robot executed touched the ball's place in the last frame
        (the contact time, rounded up to a physics step, fell in it)."""
        sim = self.sim
        timing = sim.profile.timing
        info = sim.board["MotionInfo"]
        action = info.type[robots].astype(np.int64)
        contact = self.contact_ms[action]
        step = timing.physics_step_ms
        fired = -(-(info.action_start_ms[robots] + contact) // step) * step
        now = sim.time_ms
        happened = (contact >= 0) & (fired >= now - timing.frame_ms) & (fired < now)
        return happened & self.is_kick[action], happened & (action == MOTION["grab"]), action, fired

    def _transitions(self, robots, mode, mean, kick_now, grab_now, action):
        """Step 2: the child modes (k, N, 3) of every particle and their probabilities."""
        prm, r = self.tuning, self.sim.profile.robot
        k, n = mode.shape
        bx, by = mean[..., 0], mean[..., 1]
        # Kick zone: normalised distance from its centre (1 at the edge); a graze up to 1.5.
        cx, hx, hy = (self.zone[action, j][:, None] for j in range(3))
        d = np.maximum(np.abs(bx - cx) / np.maximum(hx, 1e-9), np.abs(by) / np.maximum(hy, 1e-9))
        zone_kick = kick_now[:, None] & (hy > 0)
        p_kick = np.where(zone_kick, np.where(d <= 1.0, prm.kick_hits, np.where(d <= 1.5, prm.kick_hits / 2, 0.0)), 0.0)
        dist = np.hypot(bx, by)
        in_grab = (dist < r.grab_distance) & (np.abs(np.arctan2(by, bx)) < r.grab_angle)
        p_grab = np.where(grab_now[:, None] & in_grab, prm.grab_takes, 0.0)
        p_stop = np.where(self._near_obstacle(robots, mean), prm.to_stopped_near_obstacle, prm.to_stopped)
        push = (kick_now & (self.zone[action, 2] == 0))[:, None]
        grabbed, kicked = mode == GRABBED, mode == KICKED
        cmode = np.empty((k, n, CHILDREN), dtype=np.int64)
        cprob = np.zeros((k, n, CHILDREN))
        # Free parents (none, stopped, manipulated; kicked goes to none for sure).
        cmode[..., 0] = NONE
        cmode[..., 1] = np.where(p_kick > 0, KICKED, np.where(p_grab > 0, GRABBED, STOPPED))
        cmode[..., 2] = MANIPULATED
        event = np.maximum(p_kick, p_grab)
        cprob[..., 0] = np.where(event > 0, 1 - event, 1 - p_stop - prm.to_manipulated)
        cprob[..., 1] = np.where(event > 0, event, p_stop)
        cprob[..., 2] = np.where(event > 0, 0.0, prm.to_manipulated)
        cprob[kicked] = (1.0, 0.0, 0.0)
        # Grabbed parents: kept, lost, or pushed away by the chest.
        held = np.where(push[..., None], (1 - prm.kick_hits, 0.0, prm.kick_hits),
                        (prm.keep_grabbed, 1 - prm.keep_grabbed, 0.0))            # (k, 1, 3)
        cprob = np.where(grabbed[..., None], held, cprob)
        cmode = np.where(grabbed[..., None], np.array((GRABBED, NONE, KICKED)), cmode)
        return cmode, cprob

    def _near_obstacle(self, robots, mean):
        """Particles whose ball is within reach of the own body or of a robot seen this frame."""
        sim, prm = self.sim, self.tuning
        reach = sim.profile.robot.disc_radius + sim.profile.ball.radius + prm.obstacle_margin
        near = np.hypot(mean[..., 0], mean[..., 1]) < reach
        rp = sim.board["RobotPercept"]
        seen = rp.seen[robots] > 0                                     # (k, robots)
        if seen.any():
            ox = rp.distance[robots] * np.cos(rp.bearing[robots])
            oy = rp.distance[robots] * np.sin(rp.bearing[robots])
            d = np.hypot(mean[..., 0, None] - ox[:, None, :], mean[..., 1, None] - oy[:, None, :])
            near |= ((d < reach) & seen[:, None, :]).any(axis=2)
        return near

    def _grabbed_mean(self, ox, oy, dt):
        r = self.sim.profile.robot
        return np.column_stack([np.full(len(ox), r.grab_hold_distance), np.zeros(len(ox)), ox / dt, oy / dt])

    def _grabbed_cov(self):
        s = self.tuning.grabbed_sd
        return np.diag([s * s, s * s, 4 * s * s, 4 * s * s])

    def _predict(self, cmode, mean, cov, dt, ox, oy, action, fired_ms):
        """Step 3: every child by its mode's motion model."""
        sim, prm = self.sim, self.tuning
        p = sim.profile
        F = np.eye(4)
        F[0, 2] = F[1, 3] = dt
        free = roll(mean, dt, p.ball.deceleration)
        fcov = F @ cov @ F.T
        fcov[..., 0, 0] += prm.position_noise ** 2
        fcov[..., 1, 1] += prm.position_noise ** 2
        fcov[..., 2, 2] += prm.velocity_noise ** 2
        fcov[..., 3, 3] += prm.velocity_noise ** 2
        out_m, out_c = free, fcov
        grabbed = cmode == GRABBED
        if grabbed.any():
            out_m = np.where(grabbed[..., None], self._grabbed_mean(ox, oy, dt)[:, None, :], out_m)
            out_c = np.where(grabbed[..., None, None], self._grabbed_cov(), out_c)
        kicked = cmode == KICKED
        if kicked.any():
            out_m, out_c = self._kicked(kicked, mean, cov, out_m, out_c, action, fired_ms)
        stopped = cmode == STOPPED
        if stopped.any():
            sm = mean.copy()
            sm[..., 2:4] = 0.0
            sc = cov.copy()
            sc[..., 2:4, :] = 0.0
            sc[..., :, 2:4] = 0.0
            sc[..., 2, 2] = sc[..., 3, 3] = prm.velocity_noise ** 2
            sc[..., 0, 0] += prm.stopped_position_sd ** 2
            sc[..., 1, 1] += prm.stopped_position_sd ** 2
            out_m = np.where(stopped[..., None], sm, out_m)
            out_c = np.where(stopped[..., None, None], sc, out_c)
        manipulated = cmode == MANIPULATED
        if manipulated.any():
            mc = cov.copy()
            mc[..., 2:4, :] = 0.0
            mc[..., :, 2:4] = 0.0
            mc[..., 2, 2] = mc[..., 3, 3] = prm.unknown_speed_sd ** 2
            mc[..., 0, 0] += prm.manipulated_position_sd ** 2
            mc[..., 1, 1] += prm.manipulated_position_sd ** 2
            out_c = np.where(manipulated[..., None, None], mc, out_c)
            out_m = np.where(manipulated[..., None], mean, out_m)
        return out_m, out_c

    def _kicked(self, kicked, mean, cov, out_m, out_c, action, fired_ms):
        """The kick model's velocity (mean, and the spread of its speed and direction), from the
        contact on; a chest push starts from just ahead of the chest."""
        p, prm = self.sim.profile, self.tuning
        direction, speed, speed_sd, dir_sd = (self.kick[action, j][:, None] for j in range(4))
        cx, hx, hy = (self.zone[action, j][:, None] for j in range(3))
        d = np.maximum(np.abs(mean[..., 0] - cx) / np.maximum(hx, 1e-9),
                       np.abs(mean[..., 1]) / np.maximum(hy, 1e-9))
        graze = (hy > 0) & (d > 1.0)
        v = speed * np.where(graze, 0.3, 1.0)
        c, s = np.cos(direction), np.sin(direction)
        km = mean.copy()
        push = np.broadcast_to(hy == 0, km.shape[:2])
        km[..., 0] = np.where(push, p.robot.torso_front + p.ball.radius + 5.0, mean[..., 0])
        km[..., 1] = np.where(push, 0.0, mean[..., 1])
        km[..., 2] = v * c
        km[..., 3] = v * s
        since = (self.sim.time_ms - fired_ms)[:, None] / 1000.0
        km[..., 0] += km[..., 2] * since
        km[..., 1] += km[..., 3] * since
        along = (prm.kick_spread * speed_sd) ** 2 + np.zeros_like(v)
        across = (prm.kick_spread * v * dir_sd) ** 2
        kc = cov.copy()
        kc[..., 2:4, :] = 0.0
        kc[..., :, 2:4] = 0.0
        kc[..., 2, 2] = c * c * along + s * s * across
        kc[..., 3, 3] = s * s * along + c * c * across
        kc[..., 2, 3] = kc[..., 3, 2] = c * s * (along - across)
        return (np.where(kicked[..., None], km, out_m), np.where(kicked[..., None, None], kc, out_c))

    def _not_seen_factor(self, robots, mean):
        """Negative information: 1 - p_detect for particles the camera should see (inside the
        image window, near enough, not behind a robot seen this frame), 1 elsewhere."""
        sim = self.sim
        p = sim.profile
        cam, noise = p.camera, p.noise
        sensors = sim.board["SensorData"]
        pan, tilt, nod = sensors.head_pan[robots], sensors.head_tilt[robots], sensors.head_nod[robots]
        dist = np.hypot(mean[..., 0], mean[..., 1])
        bearing = np.arctan2(mean[..., 1], mean[..., 0])
        off = wrap(bearing - pan[:, None])
        pitch = (-tilt - nod)[:, None]
        depression = np.arctan2(cam.height - p.ball.radius, np.maximum(dist, 1.0))
        inside = (np.abs(off) < cam.hfov / 2) & (depression <= pitch + cam.vfov / 2) & \
            (depression >= pitch - cam.vfov / 2) & (dist < cam.ball_max_distance)
        rp = sim.board["RobotPercept"]
        seen = rp.seen[robots] > 0
        if seen.any():
            half = np.arctan2(p.robot.body_width / 2, np.maximum(rp.distance[robots], 1.0))
            gap = np.abs(wrap(bearing[..., None] - rp.bearing[robots][:, None, :]))
            hidden = seen[:, None, :] & (gap < half[:, None, :]) & (rp.distance[robots][:, None, :] < dist[..., None])
            inside &= ~hidden.any(axis=2)
        start = 0.7 * cam.ball_max_distance
        far = np.clip((dist - start) / (cam.ball_max_distance - start), 0.0, 1.0)
        p_detect = noise.p_detect + (noise.p_detect_far - noise.p_detect) * far
        return np.where(inside, 1.0 - p_detect, 1.0)

    def _reduced_model(self, robots, p, seen, cmode, mean, w) -> np.ndarray:
        """Step 5, for robots without a percept (weights changed in place): the children of modes
        that only a percept could confirm (stopped, manipulated) are discarded into the lost
        mass, and particles the camera should have seen lose weight (negative information).
        Returns every robot's new p_lost (from p), the probability that no particle holds the ball."""
        unseen = ~seen
        if not unseen.any():
            return p.copy()
        j = np.flatnonzero(unseen)
        wj = w[j]
        discard = (cmode[j] == STOPPED) | (cmode[j] == MANIPULATED)
        discarded = np.where(discard, wj, 0.0).sum(axis=1)
        # The camera does not see a ball under the chin: no negative information for grabbed ones.
        unseen_factor = np.where(cmode[j] == GRABBED, 1.0, self._not_seen_factor(robots[j], mean[j]))
        wj = np.where(discard, 0.0, wj) * unseen_factor
        particles = (1.0 - p[j]) * wj.sum(axis=1)
        lost_mass = p[j] + (1.0 - p[j]) * discarded
        known = (particles + lost_mass) > 0
        out = p.copy()
        out[j] = np.where(known, lost_mass / np.maximum(particles + lost_mass, 1e-300), p[j])
        w[j] = wj / np.maximum(wj.sum(axis=1, keepdims=True), 1e-300)
        return out

    def _update(self, mean, cov, z, R):
        """Step 4: the Kalman update of every child of robots with a percept; returns the means,
        covariances and the log-likelihood of the percept under each child."""
        S = cov[..., 0:2, 0:2] + R[:, None]
        nu = z[:, None, :] - mean[..., 0:2]
        det = S[..., 0, 0] * S[..., 1, 1] - S[..., 0, 1] * S[..., 1, 0]
        det = np.maximum(det, 1e-9)
        Sinv = np.empty_like(S)
        Sinv[..., 0, 0], Sinv[..., 1, 1] = S[..., 1, 1] / det, S[..., 0, 0] / det
        Sinv[..., 0, 1], Sinv[..., 1, 0] = -S[..., 0, 1] / det, -S[..., 1, 0] / det
        maha = np.einsum("kmi,kmij,kmj->km", nu, Sinv, nu)
        K = cov[..., :, 0:2] @ Sinv
        mean = mean + np.einsum("kmij,kmj->kmi", K, nu)
        cov = cov - K @ cov[..., 0:2, :]
        # A percept can be a false positive, whatever the particle: a floor of clutter density.
        clutter = self.sim.profile.noise.false_positive_rate / self.tuning.clutter_area
        density = np.exp(-0.5 * maha) / (2 * np.pi * np.sqrt(det))
        return mean, cov, np.log(density + clutter)

    def _posterior(self, w, loglik, lost, rolling):
        """Posterior weights of the children (k, M) and the spawns (k, SPAWNS) after a percept.

        Priors: the children share 1 - p_lost; each spawn has 0.1 of the best child's prior (1
        when there is none); the re-inserted particle has p_lost. A spawn's likelihood is that of
        a ball that could be anywhere in view (1 / clutter_area)."""
        prm = self.tuning
        best = w.max(axis=1)
        spawn_prior = np.where(best > 0, prm.spawn_weight * best, 1.0)
        log_area = -np.log(prm.clutter_area)
        live = w > 0
        logw = np.where(live, np.log(np.maximum(w * (1.0 - lost)[:, None], 1e-300)) + loglik, -np.inf)
        spawn = np.empty((len(w), SPAWNS))
        spawn[:, 0:3] = (np.log(spawn_prior) + log_area)[:, None]
        spawn[:, 1] = np.where(rolling, spawn[:, 1], -np.inf)
        spawn[:, 3] = np.where((lost > 0) & (best > 0), np.log(np.maximum(lost, 1e-300)) + log_area, -np.inf)
        spawn[:, 4] = -np.inf
        top = np.maximum(logw.max(axis=1), spawn.max(axis=1))[:, None]
        w, spawn = np.exp(logw - top), np.exp(spawn - top)
        total = (w.sum(axis=1) + spawn.sum(axis=1))[:, None]
        return w / total, spawn / total

    def _spawn_at_percept(self, robots, z, R, spawn_mode, spawn_mean, spawn_cov, i) -> np.ndarray:
        """New particles at the percept (rows i of the spawn arrays): lying, rolling (speed from
        the last percept, if recent), unknown speed; and the slot of the re-inserted lost mass,
        also with unknown speed. Returns where a rolling spawn is possible."""
        sim, prm = self.sim, self.tuning
        m = len(robots)
        base = np.zeros((m, 4, 4))
        base[:, 0:2, 0:2] = R
        unknown = base.copy()
        unknown[:, 2, 2] = unknown[:, 3, 3] = prm.unknown_speed_sd ** 2
        lying = base.copy()
        lying[:, 2, 2] = lying[:, 3, 3] = prm.velocity_noise ** 2
        age = (sim.time_ms - self.last_z_ms[robots]) / 1000.0
        v = (z - self.last_z[robots]) / np.maximum(age, 1e-3)[:, None]
        rolling = base.copy()
        v_var = (2 * R[:, [0, 1], [0, 1]]) / np.maximum(age, 1e-3)[:, None] ** 2 + 100.0 ** 2
        rolling[:, 2, 2], rolling[:, 3, 3] = v_var[:, 0], v_var[:, 1]
        zeros = np.zeros((m, 2))
        spawn_mode[i, 0:4] = (NONE, NONE, MANIPULATED, NONE)
        spawn_mean[i, 0] = np.column_stack([z, zeros])
        spawn_mean[i, 1] = np.column_stack([z, v])
        spawn_mean[i, 2] = np.column_stack([z, zeros])
        spawn_mean[i, 3] = np.column_stack([z, zeros])
        spawn_cov[i, 0], spawn_cov[i, 1], spawn_cov[i, 2], spawn_cov[i, 3] = lying, rolling, unknown, unknown
        # Two percepts imply a speed no ball has (one of them was false): no rolling spawn.
        possible = np.hypot(v[:, 0], v[:, 1]) <= sim.profile.ball.max_speed
        return (age * 1000.0 < prm.rolling_spawn_ms) & possible

    def _select(self, robots, w):
        """Step 5: the weights (k, M) after low-variance resampling where N_eff < N/2 (a child
        drawn j times weighs j/N: the copies would merge anyway) and the cap of N particles."""
        n = self.tuning.particles
        k, m = w.shape
        live = (w > 0).sum(axis=1)
        n_eff = 1.0 / np.maximum((w * w).sum(axis=1), 1e-300)
        resample = (n_eff < live / 2) & (live > 0)
        out = w.copy()
        if resample.any():
            j = np.flatnonzero(resample)
            drawn = low_variance_resample(w[j], robot_uniforms(self.sim, robots[j]), n)
            flat = (drawn + np.arange(len(j))[:, None] * m).ravel()
            out[j] = np.bincount(flat, minlength=len(j) * m).reshape(len(j), m) / n
        if ((out > 0).sum(axis=1) > n).any():
            rank = np.empty_like(live, shape=(k, m))
            np.put_along_axis(rank, np.argsort(-out, axis=1, kind="stable"), np.arange(m)[None, :], axis=1)
            out = np.where(rank < n, out, 0.0)
            out /= out.sum(axis=1, keepdims=True)
        return out

    @staticmethod
    def _pack(mode, mean, cov, w):
        """The particles of each row heaviest first, cut to the longest row of live ones."""
        live = max(1, int((w > 0).sum(axis=1).max()))
        idx = np.argsort(-w, axis=1, kind="stable")[:, :live]
        rows = np.arange(len(w))[:, None]
        return mode[rows, idx], mean[rows, idx], cov[rows, idx], w[rows, idx]

    def _merge(self, mode, mean, cov, w):
        """Particles of one mode that agree in position and velocity become one (moments kept);
        each joins the heaviest agreeing particle, if that one joins no other."""
        prm = self.tuning
        k, n = w.shape
        live = w > 0
        dpos = mean[:, :, None, 0:2] - mean[:, None, :, 0:2]
        dvel = mean[:, :, None, 2:4] - mean[:, None, :, 2:4]
        close = (mode[:, :, None] == mode[:, None, :]) & live[:, :, None] & live[:, None, :] & \
            ((dpos ** 2).sum(axis=3) < prm.merge_distance ** 2) & ((dvel ** 2).sum(axis=3) < prm.merge_speed ** 2)
        leader = np.argmax(close, axis=1)                   # (k, n): the heaviest agreeing particle
        rows = np.arange(k)[:, None]
        own = np.arange(n)[None, :]
        leader = np.where(live & (leader[rows, leader] == leader), leader, own)
        join = (leader[:, :, None] == own[:, None, :]) & live[:, :, None]     # (k, j, l)
        wj = join * w[:, :, None]
        total = wj.sum(axis=1)                                                 # (k, l)
        safe = np.maximum(total, 1e-300)
        new_mean = np.einsum("kjl,kjd->kld", wj, mean) / safe[..., None]
        spread = mean - new_mean[rows, leader]
        second = cov + spread[..., :, None] * spread[..., None, :]
        new_cov = (np.swapaxes(wj, 1, 2) @ second.reshape(k, n, 16)).reshape(k, n, 4, 4) / safe[..., None, None]
        keep = total > 0
        new_cov = np.where(keep[..., None, None], new_cov, 0.0)
        return mode, np.where(keep[..., None], new_mean, 0.0), new_cov, total

    def _publish_estimate(self, robots, mode, mean, cov, w) -> None:
        """Step 6: the best cluster's mean and spread, and the mode of the largest summed weight."""
        prm = self.tuning
        k = len(robots)
        rows = np.arange(k)
        best = np.argmax(w, axis=1)
        centre = mean[rows, best, 0:2]
        near = (((mean[..., 0:2] - centre[:, None, :]) ** 2).sum(axis=2) < prm.cluster_radius ** 2) & (w > 0)
        cw = np.where(near, w, 0.0)
        total = cw.sum(axis=1)
        has = total > 0
        cw = cw / np.maximum(total, 1e-300)[:, None]
        est = np.einsum("kn,knd->kd", cw, mean)
        d = mean[..., 0:2] - est[:, None, 0:2]
        variance = np.einsum("kn,kn->k", cw, cov[..., 0, 0] + cov[..., 1, 1] + (d * d).sum(axis=2))
        modes = np.zeros((k, len(BALL_MODES)))
        np.add.at(modes, (np.repeat(rows, w.shape[1]), mode.ravel()), w.ravel())
        est[~has] = 0.0
        self.publish(robots, est[:, 0], est[:, 1], est[:, 2], est[:, 3], np.where(has, variance, 2e6),
                     np.where(has, np.argmax(modes, axis=1), NONE))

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
