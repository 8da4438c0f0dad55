"""Motion: the walking engine (profile limits, accelerations, path planner, walking around the
ball), special actions (kicks, grab, block, get up) with their durations, and head motion.

`run()` turns this frame's MotionRequest into walk targets and starts special actions; the
simulation calls `step()` every physics step, which ramps each robot's speed towards its target
within the acceleration limits and fires kicks and grabs at their contact time.
"""
from __future__ import annotations

import math

import numpy as np

from ...framework import Module, Solution
from ...representations import MOTION, MOTION_TYPES
from ..perception.camera import wrap

SPECIAL = {MOTION[k] for k in ("kick_k", "head_kick_left", "head_kick_right", "chest_push", "soft_tap",
                                "grab", "block", "get_up")}


class AiboMotion(Solution):
    name = "aibo"
    description = "the ERS-7 walk limits and accelerations, special actions with durations, head joints"

    def __init__(self, sim) -> None:
        super().__init__(sim)
        n = sim.world.robots
        self.target = np.zeros((n, 3))        # wanted walk speed, robot frame (x, y, rot)
        self.speed = np.zeros((n, 3))         # current walk speed, robot frame
        self.action = np.full(n, -1)          # running special action (motion.type code) or -1
        self.action_start = np.zeros(n, dtype=np.int64)
        self.action_end = np.zeros(n, dtype=np.int64)
        self.contact_done = np.ones(n, dtype=bool)
        self.contact_at = np.zeros(n, dtype=np.int64)
        self.last_request = np.zeros(n)
        self.head = np.zeros((n, 3))          # pan, tilt, nod
        self.head_speed = np.zeros(n)

    def state(self):
        return {k: getattr(self, k).copy() for k in ("target", "speed", "action", "action_start", "action_end",
                                                      "contact_done", "contact_at", "last_request", "head",
                                                      "head_speed")}

    def set_state(self, s) -> None:
        for k, v in s.items():
            getattr(self, k)[...] = v

    def reset(self, robots: np.ndarray) -> None:
        self.target[robots] = 0.0
        self.action[robots] = -1

    # ---------------------------------------------------------------- per frame
    def run(self, robots: np.ndarray) -> None:
        sim, p = self.sim, self.sim.profile
        req = sim.board["MotionRequest"]
        info = sim.board["MotionInfo"]
        world = sim.world
        now = sim.time_ms
        r = p.robot
        kind = req.type[robots].astype(int)
        # Special actions: start on a new request (or a repeated one after the last ended).
        for i, rb in enumerate(robots):
            k = kind[i]
            if self.action[rb] >= 0 and now >= self.action_end[rb]:
                self._finish(int(rb))
            if k in SPECIAL and self.action[rb] < 0 and not world.removed[rb]:
                repeated = self.last_request[rb] == k
                if not repeated or now >= self.action_end[rb] + 200:
                    if k != MOTION["get_up"] or world.fallen[rb] or not repeated:
                        self._start(int(rb), int(k), now)
            self.last_request[rb] = k
        # Walking: the request, the path planner or walking around the ball, within the limits.
        wx, wy, wr = req.walk_x[robots].copy(), req.walk_y[robots].copy(), req.walk_rot[robots].copy()
        plan = req.planner[robots] > 0
        if plan.any():
            px, py, pr = self._planner(robots[plan])
            wx[plan], wy[plan], wr[plan] = px, py, pr
        around = req.around[robots] > 0
        if around.any():
            ax, ay, ar = self._around(robots[around])
            wx[around], wy[around], wr[around] = ax, ay, ar
        walking = (kind == MOTION["walk"]) | plan | around
        locked = (self.action[robots] >= 0) | world.fallen[robots] | world.removed[robots] | ~walking
        wx = np.where(wx >= 0, np.minimum(wx, r.max_forward), np.maximum(wx, -r.max_backward))
        wy = np.clip(wy, -r.max_sideways, r.max_sideways)
        # Translation inside an ellipse; turning slower the faster the robot walks.
        frac = np.hypot(np.where(wx >= 0, wx / r.max_forward, wx / r.max_backward), wy / r.max_sideways)
        over = np.maximum(frac, 1.0)
        wx, wy = wx / over, wy / over
        turn_max = r.max_turn - (r.max_turn - r.max_turn_moving) * np.minimum(frac, 1.0)
        wr = np.clip(wr, -turn_max, turn_max)
        self.target[robots] = np.where(locked[:, None], 0.0, np.column_stack([wx, wy, wr]))
        # Head: joints follow the requests at the joint speed.
        lo = np.array([r.pan_range[0], r.tilt_range[0], r.nod_range[0]])
        hi = np.array([r.pan_range[1], r.tilt_range[1], r.nod_range[1]])
        want = np.clip(np.column_stack([req.pan[robots], req.tilt[robots], req.nod[robots]]), lo, hi)
        step = r.head_speed * p.timing.frame_ms / 1000.0
        delta = np.clip(want - self.head[robots], -step, step)
        self.head[robots] += delta
        self.head_speed[robots] = np.abs(delta).max(axis=1) / (p.timing.frame_ms / 1000.0)
        # A held ball is released when the head comes up.
        if world.holder >= 0 and world.holder in set(robots.tolist()) and \
                self.head[world.holder, 1] > r.grab_max_tilt + math.radians(15):
            world.release_ball()
            world.ball[2:4] = 0.0
            world.events.append({"kind": "release", "robot": int(world.holder)})
        info.type[robots] = np.where(self.action[robots] >= 0, self.action[robots],
                                     np.where(locked, MOTION["stand"], MOTION["walk"]))
        info.action_start_ms[robots] = self.action_start[robots]
        info.action_end_ms[robots] = self.action_end[robots]

    def _start(self, robot: int, kind: int, now: int) -> None:
        p = self.sim.profile
        name = MOTION_TYPES[kind]
        spec = p.kick(name)
        duration, contact = (spec.duration_ms, spec.contact_ms) if spec else p.special_actions[name]
        self.action[robot] = kind
        self.action_start[robot] = now
        self.action_end[robot] = now + duration
        self.contact_done[robot] = False
        self.contact_at[robot] = now + contact
        if name == "block":
            self.sim.world.blocking[robot] = True

    def _finish(self, robot: int) -> None:
        world = self.sim.world
        name = MOTION_TYPES[int(self.action[robot])]
        if name == "block":
            world.blocking[robot] = False
        if name == "get_up" and world.fallen[robot]:
            if self.sim.robot_stream(robot, "motion").random() < 0.9:
                world.fallen[robot] = False
        self.action[robot] = -1

    def _planner(self, robots: np.ndarray):
        """Walk to a field position (team frame) around robots and posts seen or known."""
        sim = self.sim
        req, pose = sim.board["MotionRequest"], sim.board["RobotPose"]
        dx = req.target_x[robots] - pose.x[robots]
        dy = req.target_y[robots] - pose.y[robots]
        dist = np.hypot(dx, dy)
        heading = pose.angle[robots]
        # Obstacles: other robots (true positions, as a perfect obstacle model), repelling.
        world = sim.world
        side = sim.board["GameInfo"].side[robots]
        ox = side[:, None] * world.pose[None, :, 0] - pose.x[robots, None]
        oy = side[:, None] * world.pose[None, :, 1] - pose.y[robots, None]
        od = np.hypot(ox, oy)
        near = (od > 1.0) & (od < 500.0) & ~world.removed[None, :]
        push = np.where(near, (500.0 - od) / 500.0 / np.maximum(od, 1.0), 0.0)
        ux = dx / np.maximum(dist, 1.0) - (push * ox).sum(axis=1) * 1.5
        uy = dy / np.maximum(dist, 1.0) - (push * oy).sum(axis=1) * 1.5
        direction = np.arctan2(uy, ux)
        speed = np.minimum(req.target_speed[robots], np.maximum(dist * 1.5, 0.0))
        rel = wrap(direction - heading)
        # Far: face the way; near: turn to the wanted heading.
        face = np.where(dist > 500.0, direction, req.target_angle[robots])
        rot = np.clip(2.0 * wrap(face - heading), -3.0, 3.0)
        slow = np.clip(1.0 - np.abs(rel) / math.pi, 0.2, 1.0)
        return speed * np.cos(rel) * slow, speed * np.sin(rel) * slow, rot

    def _around(self, robots: np.ndarray):
        """Walk sideways around the ball, keeping it in front, until facing the direction."""
        sim = self.sim
        req, ball, pose = sim.board["MotionRequest"], sim.board["BallModel"], sim.board["RobotPose"]
        diff = wrap(req.around_direction[robots] - pose.angle[robots])
        vy = -np.sign(diff) * np.minimum(np.abs(diff) * 300.0, 150.0)
        vx = np.clip((ball.distance[robots] - req.around_distance[robots]) * 1.5, -100.0, 150.0)
        rot = np.clip(2.0 * ball.angle[robots] + 0.8 * diff, -2.0, 2.0)
        return vx, vy, rot

    # ---------------------------------------------------------------- per physics step
    def step(self, now: int, dt: float) -> np.ndarray:
        """Ramps speeds, fires contacts; returns every robot's world velocity (vx, vy, omega)."""
        p = self.sim.profile.robot
        world = self.sim.world
        dv = p.max_acceleration * dt
        dw = p.max_angular_acceleration * dt
        delta = self.target - self.speed
        delta[:, 0:2] = np.clip(delta[:, 0:2], -dv, dv)
        delta[:, 2] = np.clip(delta[:, 2], -dw, dw)
        self.speed += delta
        if not self.contact_done.all():
            for rb in np.flatnonzero(~self.contact_done):
                if now >= self.contact_at[rb]:
                    self.contact_done[rb] = True
                    self._contact(int(rb), now)
        th = world.pose[:, 2]
        c, s = np.cos(th), np.sin(th)
        return np.column_stack([c * self.speed[:, 0] - s * self.speed[:, 1],
                                s * self.speed[:, 0] + c * self.speed[:, 1], self.speed[:, 2]])

    def _contact(self, robot: int, now: int) -> None:
        sim, p = self.sim, self.sim.profile
        world = sim.world
        name = MOTION_TYPES[int(self.action[robot])] if self.action[robot] >= 0 else ""
        rng = sim.robot_stream(robot, "motion")
        spec = p.kick(name)
        if spec is not None:
            if world.kick(robot, spec, rng):
                sim.motion_kicked[robot] = True
        elif name == "grab" and world.holder < 0:
            bx, by = world.robot_frame(robot, world.ball[0], world.ball[1])
            d, a = math.hypot(bx, by), math.atan2(by, bx)
            if d < p.robot.grab_distance and abs(a) < p.robot.grab_angle and \
                    self.head[robot, 1] <= p.robot.grab_max_tilt and rng.random() < p.robot.grab_success:
                world.grab(robot, now)


class Motion(Module):
    name = "motion"
    kind = "motion"
    requires = ("MotionRequest", "RobotPose", "BallModel")
    provides = ("MotionInfo",)
    solutions = (AiboMotion,)
