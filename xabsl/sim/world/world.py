"""Ground truth: where robots and the ball are, who holds the ball, and what touched it.

The world advances in physics steps: the motion modules hand it each robot's walk velocity (world
frame), it integrates robots and ball on pymunk, keeps a grabbed ball pinned in front of its
holder, slows the rolling ball, and reports touches, goals and the ball leaving the field.
"""
from __future__ import annotations

import math

import numpy as np

from ..framework.native import kernels, parameters
from ..profiles.profile import KickSpec, Profile
from .field import Field
from .physics import Physics


_DONE, _CONTACT, _BLOCKED = 0, 1, 2     # why kernels.advance returned


class World:
    """Truth arrays (rows in game order) over the physics."""

    def __init__(self, profile: Profile, team: np.ndarray, number: np.ndarray) -> None:
        self.profile = profile
        self.field = Field(profile)
        self.robots = len(team)
        self.team = team              # 0 blue, 1 red
        self.number = number          # 1..players
        self.physics = Physics(profile, self.field, self.robots)
        n = self.robots
        self.pose = np.zeros((n, 3))
        self.velocity = np.zeros((n, 3))      # world frame, actual
        self.ball = np.zeros(4)               # x, y, vx, vy
        self.holder = -1
        self.hold_start_ms = 0
        self.last_touch = -1
        self.removed = np.zeros(n, dtype=bool)
        self.fallen = np.zeros(n, dtype=bool)
        self.contact_ms = np.zeros(n)         # time pushing into another robot
        self.blocking = np.zeros(n, dtype=bool)
        self.events: list[dict] = []          # of the current frame, drained by the simulation
        self._advance_params = parameters(profile, kernels.PHYSICS_PARAMS)
        self._steps = None            # (motion, its bound physics-steps kernel)

    # ---------------------------------------------------------------- placing
    def place_robot(self, robot: int, x: float, y: float, angle: float) -> None:
        self.pose[robot] = (x, y, angle)
        self.velocity[robot] = 0.0
        self._push()

    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        self.release_ball()
        self.ball[:] = (x, y, vx, vy)
        self._push()

    def park(self, robot: int) -> None:
        """Takes a robot off the field (penalised): outside the carpet, colliding with nothing."""
        self.removed[robot] = True
        if self.holder == robot:
            self.release_ball()
        self.physics.set_robot_collides(robot, False)
        c = self.profile.field
        self.pose[robot] = (-c.carpet_length / 2 + 300.0 * (robot + 1), c.carpet_width / 2 + 1000.0, 0.0)
        self.velocity[robot] = 0.0
        self._push()

    def unpark(self, robot: int, x: float, y: float, angle: float) -> None:
        self.removed[robot] = False
        self.physics.set_robot_collides(robot, True)
        self.place_robot(robot, x, y, angle)

    def _push(self) -> None:
        rows = np.vstack([np.column_stack([self.pose, self.velocity]),
                          [[self.ball[0], self.ball[1], 0.0, self.ball[2], self.ball[3], 0.0]]])
        self.physics.write(rows)

    # ---------------------------------------------------------------- the ball and robots
    def robot_frame(self, robot: int, x: float, y: float) -> tuple[float, float]:
        """A world point in the robot's frame."""
        px, py, th = self.pose[robot]
        dx, dy = x - px, y - py
        c, s = math.cos(th), math.sin(th)
        return c * dx + s * dy, -s * dx + c * dy

    def ball_in_robot_frames(self) -> tuple[np.ndarray, np.ndarray]:
        dx, dy = self.ball[0] - self.pose[:, 0], self.ball[1] - self.pose[:, 1]
        c, s = np.cos(self.pose[:, 2]), np.sin(self.pose[:, 2])
        return c * dx + s * dy, -s * dx + c * dy

    def grab(self, robot: int, now_ms: int) -> None:
        self.holder = robot
        self.hold_start_ms = now_ms
        self.last_touch = robot
        self.physics.set_ball_collides_with(robot)
        self.events.append({"kind": "grab", "robot": robot})

    def release_ball(self) -> None:
        if self.holder >= 0:
            self.physics.set_ball_collides_with(-1)
            self.holder = -1

    def kick(self, robot: int, spec: KickSpec, rng: np.random.Generator) -> bool:
        """The kick model: whether the ball is hit, and with what velocity. Returns True on a hit."""
        bx, by = self.robot_frame(robot, self.ball[0], self.ball[1])
        held = self.holder == robot
        if spec.zone_x is None:
            hit, quality = held, 1.0
        else:
            lo, hi = spec.zone_x
            cx, hx = (lo + hi) / 2, (hi - lo) / 2
            # Normalised distance from the zone centre: 1 at the zone's edge.
            d = max(abs(bx - cx) / hx, abs(by) / spec.zone_y) if not held else 0.0
            if d <= 1.0:
                hit, quality = rng.random() < 1.0 - 0.3 * d * d, 1.0
            elif d <= 1.5:
                hit, quality = rng.random() < 0.5, 0.3     # a graze
            else:
                hit, quality = False, 0.0
        u = rng.standard_normal(2)
        if not hit:
            return False
        speed = max(0.0, spec.speed + spec.speed_sd * u[0]) * quality
        direction = self.pose[robot, 2] + spec.direction + spec.direction_sd * u[1] / max(quality, 0.3)
        self.release_ball()
        if held:   # put the ball just ahead of the chest, so it leaves the holder's torso
            hx_, hy_ = math.cos(self.pose[robot, 2]), math.sin(self.pose[robot, 2])
            reach = self.profile.robot.torso_front + self.profile.ball.radius + 5.0
            self.ball[0] = self.pose[robot, 0] + hx_ * reach
            self.ball[1] = self.pose[robot, 1] + hy_ * reach
        self.ball[2] = speed * math.cos(direction)
        self.ball[3] = speed * math.sin(direction)
        self.last_touch = robot
        self._push()
        self.events.append({"kind": "kick", "robot": robot, "type": spec.kind, "speed": round(speed, 1)})
        return True

    # ---------------------------------------------------------------- the physics steps of a frame
    def advance(self, motion, t0_ms: int) -> None:
        """The physics steps of the frame starting at `t0_ms`, in one compiled kernel
        (sim_cpp/physics.cpp): walk speeds ramp within the acceleration limits, a held ball stays
        pinned in front of its holder, a free ball slows, pymunk's space steps, touches are
        found and a blocking robot stops the ball. The kernel stops when a special action reaches
        its contact time (the motion fires it here, in Python: kicks and grabs change the world)
        and when a block happens (recorded here), and goes on from there."""
        if self._steps is None or self._steps[0] is not motion:
            self._steps = (motion, kernels.PhysicsSteps(
                self.physics.pointers, motion.target, motion.speed, motion.contact_done, motion.contact_at,
                self.pose, self.velocity, self.ball, self.removed, self.blocking, self._advance_params))
        steps = self._steps[1]
        first, ramped = 0, False
        while True:
            step, why, robot, self.last_touch = steps.run(self.holder, self.last_touch, t0_ms, first, ramped)
            if why == _DONE:
                return
            if why == _CONTACT:
                motion.fire_contacts(t0_ms + step * self.profile.timing.physics_step_ms)
                first, ramped = step, True
            else:
                self.events.append({"kind": "block", "robot": int(robot)})
                first, ramped = step + 1, False

    # ---------------------------------------------------------------- snapshots
    def state(self) -> dict:
        return {"pose": self.pose.copy(), "velocity": self.velocity.copy(), "ball": self.ball.copy(),
                "holder": self.holder, "hold_start_ms": self.hold_start_ms, "last_touch": self.last_touch,
                "removed": self.removed.copy(), "fallen": self.fallen.copy(),
                "contact_ms": self.contact_ms.copy(), "blocking": self.blocking.copy(),
                "physics": self.physics.state()}

    def set_state(self, s: dict) -> None:
        self.pose[:] = s["pose"]
        self.velocity[:] = s["velocity"]
        self.ball[:] = s["ball"]
        self.holder, self.hold_start_ms, self.last_touch = s["holder"], s["hold_start_ms"], s["last_touch"]
        self.removed[:] = s["removed"]
        self.fallen[:] = s["fallen"]
        self.contact_ms[:] = s["contact_ms"]
        self.blocking[:] = s["blocking"]
        self.physics.set_state(s["physics"])
