"""Motion: the walking engine (profile limits, accelerations, path planner, walking around the
ball), special actions (kicks, grab, block, get up) with their durations, and head motion.

`run()` turns this frame's MotionRequest into walk targets, ends and starts special actions and
moves the head (a compiled kernel, sim_cpp/motion.cpp, for all robots in one call). The world's
physics steps (`World.advance`) ramp each robot's speed towards its target within the
acceleration limits and stop when a special action reaches its contact time, where
`fire_contacts()` fires the kick or the grab.
"""
from __future__ import annotations

import math

import numpy as np

from ...framework import Module, Solution
from ...framework.native import columns, kernels, parameters, stream_addresses
from ...representations import MOTION, MOTION_TYPES

SPECIAL = {MOTION[k] for k in ("kick_k", "head_kick_left", "head_kick_right", "chest_push", "soft_tap",
                                "grab", "block", "get_up")}


class AiboMotion(Solution):
    name = "aibo"
    description = "the ERS-7 walk limits and accelerations, special actions with durations, head joints"
    state_arrays = ("target", "speed", "action", "action_start", "action_end", "contact_done", "contact_at",
                    "last_request", "head", "head_speed")

    def __init__(self, sim) -> None:
        super().__init__(sim)
        n = sim.world.robots
        self.target = np.zeros((n, 3))        # wanted walk speed, robot frame (x, y, rot)
        self.speed = np.zeros((n, 3))         # current walk speed, robot frame
        self.action = np.full(n, -1, dtype=np.int64)          # running special action (motion.type code) or -1
        self.action_start = np.zeros(n, dtype=np.int64)
        self.action_end = np.zeros(n, dtype=np.int64)
        self.contact_done = np.ones(n, dtype=bool)
        self.contact_at = np.zeros(n, dtype=np.int64)
        self.last_request = np.zeros(n)
        self.head = np.zeros((n, 3))          # pan, tilt, nod
        self.head_speed = np.zeros(n)
        p = sim.profile
        r = p.robot
        self.cols = columns(sim.board, kernels.MOTION_COLUMNS)
        self.params = parameters(p, kernels.MOTION_PARAMS)
        self.codes = np.array([MOTION[c] for c in kernels.MOTION_CODES], dtype=np.int64)
        self.limits = np.array([*r.pan_range, *r.tilt_range, *r.nod_range], dtype=float)
        self.streams = stream_addresses(sim, "motion")
        self.release_tilt = r.grab_max_tilt + math.radians(15)
        # Per motion type code: (special action, duration ms, contact ms).
        self.actions = np.zeros((len(MOTION_TYPES), 3))
        for code, name in enumerate(MOTION_TYPES):
            spec = p.kick(name)
            timing = (spec.duration_ms, spec.contact_ms) if spec else p.special_actions.get(name)
            if MOTION[name] in SPECIAL and timing:
                self.actions[code] = (1.0, *timing)

    def reset(self, robots: np.ndarray) -> None:
        self.target[robots] = 0.0
        self.action[robots] = -1

    # ---------------------------------------------------------------- per frame
    def bind(self) -> None:
        sim = self.sim
        world = sim.world
        self.kernel = kernels.MotionFrame(
            sim.board.matrix, self.cols, self.target, self.action, self.action_start, self.action_end,
            self.contact_at, self.contact_done, self.last_request, self.head, self.head_speed, world.pose,
            world.removed, world.fallen, world.blocking, self.actions, self.codes, self.limits, self.streams,
            self.params)

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        world = sim.world
        self.kernel.run(robots, sim.time_ms)
        # A held ball is released when the head comes up.
        h = world.holder
        if h >= 0 and self.head[h, 1] > self.release_tilt and np.any(robots == h):
            world.release_ball()
            world.ball[2:4] = 0.0
            world.events.append({"kind": "release", "robot": int(h)})

    # ---------------------------------------------------------------- per physics step
    def fire_contacts(self, now: int) -> None:
        """Special actions whose contact time has come meet the ball (the world's physics steps
        stop for this, see World.advance)."""
        for rb in np.flatnonzero(~self.contact_done & (self.contact_at <= now)):
            self.contact_done[rb] = True
            self._contact(int(rb), now)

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
