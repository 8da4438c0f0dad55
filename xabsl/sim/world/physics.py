"""Rigid-body physics on pymunk: robots, the ball, goal posts and bars, optional borders.

Robots are dynamic discs (robot-robot contacts) carrying a torso box (ball contacts); the motion
modules set their velocity every step and pymunk resolves the contacts. The ball rolls with a
constant deceleration (pymunk only has proportional damping). The steps themselves run in a
compiled kernel on this pymunk space (`World.advance`); placing bodies from Python goes through
pymunk's batch API, one call to read and one to write all bodies.

pymunk keeps state of its own between steps (cached contacts, the spatial index), which a copy of
the bodies' positions does not capture; `state()` therefore pickles the whole space, and
`canonicalize()` swaps the live space for that copy so that a restore continues exactly as the
original does after the snapshot.
"""
from __future__ import annotations

import pickle

import numpy as np
import pymunk
import pymunk.batch as pb
from pymunk import _chipmunk
from pymunk._chipmunk import ffi

from ..framework.native import kernels

from ..profiles.profile import Profile
from .field import Field

# Collision categories: robot discs collide with each other, posts and borders; the ball with
# torsos, posts, goal bars and borders.
CAT_DISC, CAT_TORSO, CAT_BALL, CAT_STATIC = 1, 2, 4, 8
kernels.bind_chipmunk(_chipmunk.__file__)
_FIELDS = pb.BodyFields.POSITION | pb.BodyFields.ANGLE | pb.BodyFields.VELOCITY | pb.BodyFields.ANGULAR_VELOCITY


class Physics:
    """The pymunk space and numpy views of its bodies (rows: robots in game order, then the ball)."""

    def __init__(self, profile: Profile, field: Field, robots: int) -> None:
        self.profile = profile
        self.field = field
        self.robots = robots
        self._build(robots)

    # ---------------------------------------------------------------- construction
    def _build(self, robots: int) -> None:
        p, f = self.profile, self.field
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.iterations = 10
        self.robot_bodies: list[pymunk.Body] = []
        self.torsos: list[pymunk.Poly] = []
        r = p.robot
        for i in range(robots):
            body = pymunk.Body(r.mass, float("inf"))
            body.position = (0.0, 0.0)
            disc = pymunk.Circle(body, r.disc_radius)
            disc.filter = pymunk.ShapeFilter(categories=CAT_DISC, mask=CAT_DISC | CAT_STATIC)
            disc.elasticity = 0.0
            disc.friction = 0.0
            hw = r.body_width / 2
            torso = pymunk.Poly(body, [(r.torso_rear, -hw), (r.torso_front, -hw),
                                       (r.torso_front, hw), (r.torso_rear, hw)])
            torso.filter = pymunk.ShapeFilter(group=i + 1, categories=CAT_TORSO, mask=CAT_BALL)
            torso.elasticity = p.ball.restitution_robot
            torso.friction = 0.0
            space.add(body, disc, torso)
            self.robot_bodies.append(body)
            self.torsos.append(torso)
        self.ball_body = pymunk.Body(p.ball.mass, float("inf"))
        self.ball_shape = pymunk.Circle(self.ball_body, p.ball.radius)
        self.ball_shape.filter = pymunk.ShapeFilter(categories=CAT_BALL, mask=CAT_TORSO | CAT_STATIC)
        self.ball_shape.elasticity = 1.0   # pymunk multiplies the two elasticities of a contact
        self.ball_shape.friction = 0.0
        space.add(self.ball_body, self.ball_shape)
        static = space.static_body
        for x, y in f.posts:
            post = pymunk.Circle(static, f.spec.post_radius, (float(x), float(y)))
            post.elasticity = p.ball.restitution_post
            post.filter = pymunk.ShapeFilter(categories=CAT_STATIC)
            space.add(post)
        gx, gw, gd = f.half_length, f.goal_half_width, f.spec.goal_depth
        for s in (1.0, -1.0):   # goal side bars and back bar: the ball stays in the goal
            for a, b in (((s * gx, gw), (s * (gx + gd), gw)), ((s * gx, -gw), (s * (gx + gd), -gw)),
                         ((s * (gx + gd), gw), (s * (gx + gd), -gw))):
                bar = pymunk.Segment(static, a, b, 10.0)
                bar.elasticity = p.ball.restitution_post
                bar.filter = pymunk.ShapeFilter(categories=CAT_STATIC, mask=CAT_BALL)
                space.add(bar)
        if f.spec.borders:
            cx, cy = f.spec.carpet_length / 2, f.spec.carpet_width / 2
            for a, b in (((-cx, -cy), (cx, -cy)), ((cx, -cy), (cx, cy)), ((cx, cy), (-cx, cy)),
                         ((-cx, cy), (-cx, -cy))):
                wall = pymunk.Segment(static, a, b, 20.0)
                wall.elasticity = p.ball.restitution_border
                wall.filter = pymunk.ShapeFilter(categories=CAT_STATIC)
                space.add(wall)
        self.space = space
        self._index_bodies()

    def _index_bodies(self) -> None:
        """Where our rows (robots, then the ball) are in pymunk's native body order, which also
        holds the static body once static shapes exist."""
        buf = pb.Buffer()
        pb.get_space_bodies(self.space, pb.BodyFields.BODY_ID, buf)
        ids = list(memoryview(buf.int_buf()).cast("P"))
        ours = [b.id for b in self.robot_bodies] + [self.ball_body.id]
        self._rows = np.array([ids.index(i) for i in ours], dtype=np.intp)
        layout = pb.get_body_layout(_FIELDS)
        self._stride = layout.float_stride
        self._cols = np.array([layout[pb.BodyFields.POSITION][0], layout[pb.BodyFields.POSITION][0] + 1,
                               layout[pb.BodyFields.ANGLE][0], layout[pb.BodyFields.VELOCITY][0],
                               layout[pb.BodyFields.VELOCITY][0] + 1,
                               layout[pb.BodyFields.ANGULAR_VELOCITY][0]], dtype=np.intp)
        self._buf = pb.Buffer()
        self._out = pb.Buffer()
        self._native = np.zeros((len(ids), self._stride))
        self._ours = np.ix_(self._rows, self._cols)
        # For the compiled physics steps: the space, then our bodies in row order. Filled in
        # place: the kernel holds this array, and a restore brings a new space.
        if not hasattr(self, "pointers"):
            self.pointers = np.zeros(self.robots + 2, dtype=np.uint64)
        self.pointers[:] = [int(ffi.cast("uintptr_t", o)) for o in
                            [self.space._space] + [b._body for b in self.robot_bodies + [self.ball_body]]]
        self.read()

    # ---------------------------------------------------------------- state in arrays
    def read(self) -> np.ndarray:
        """All our bodies as rows [x, y, angle, vx, vy, omega] (robots, then the ball)."""
        self._buf.clear()
        pb.get_space_bodies(self.space, _FIELDS, self._buf)
        self._native = np.frombuffer(self._buf.float_buf(), dtype=np.float64).reshape(-1, self._stride).copy()
        return self._native[self._ours]

    def write(self, rows: np.ndarray) -> None:
        """Sets every body of ours from rows [x, y, angle, vx, vy, omega]."""
        native = self._native
        native[self._ours] = rows
        self._out.set_float_buf(native.tobytes())
        pb.set_space_bodies(self.space, _FIELDS, self._out)

    def set_ball_collides_with(self, holder: int) -> None:
        """While robot `holder` holds the ball (or -1), the ball passes through that robot's torso."""
        self.ball_shape.filter = pymunk.ShapeFilter(group=holder + 1 if holder >= 0 else 0,
                                                    categories=CAT_BALL, mask=CAT_TORSO | CAT_STATIC)

    def set_robot_collides(self, robot: int, on: bool) -> None:
        """A removed (penalised) robot collides with nothing."""
        disc = next(s for s in self.robot_bodies[robot].shapes if isinstance(s, pymunk.Circle))
        disc.filter = pymunk.ShapeFilter(categories=CAT_DISC, mask=(CAT_DISC | CAT_STATIC) if on else 0)
        self.torsos[robot].filter = pymunk.ShapeFilter(group=robot + 1, categories=CAT_TORSO,
                                                       mask=CAT_BALL if on else 0)

    # ---------------------------------------------------------------- snapshots
    def state(self) -> bytes:
        return pickle.dumps((self.space, self.robot_bodies, self.torsos, self.ball_body, self.ball_shape),
                            protocol=pickle.HIGHEST_PROTOCOL)

    def set_state(self, blob: bytes) -> None:
        (self.space, self.robot_bodies, self.torsos, self.ball_body,
         self.ball_shape) = pickle.loads(blob)
        self._index_bodies()

    def canonicalize(self) -> bytes:
        """Replaces the live space by its own copy (see the module docstring); returns the copy."""
        blob = self.state()
        self.set_state(blob)
        return blob
