"""The default ball model, `kalman` (sim_cpp/modeling.cpp), driven frame by frame with percepts the
test writes itself: what it takes, what it leaves out until a second percept confirms it, and that
a single false percept no longer becomes an estimate rolling off the field."""
from __future__ import annotations

import math

import numpy as np
import pytest

from .conftest import idle

FRAME_MS = 33.0


class Filter:
    """One standing robot's Kalman ball model, fed percepts in its own frame (x forward, y left)."""

    def __init__(self) -> None:
        self.sim = idle(blue=1, game_state="playing", auto_game=False, seed=1, solutions={"ball_model": "kalman"})
        self.kalman = self.sim.modules["ball_model"].instances["kalman"]
        self.board = self.sim.board
        self.t = 0.0

    def frame(self, percept: tuple[float, float] | None = None) -> dict:
        p, s = self.board["BallPercept"], self.board["SensorData"]
        s.odometry_x[0] = s.odometry_y[0] = s.odometry_rot[0] = 0.0
        p.seen[0] = percept is not None
        if percept is not None:
            d = math.hypot(*percept)
            p.x[0], p.y[0], p.distance[0], p.bearing[0] = percept[0], percept[1], d, math.atan2(percept[1], percept[0])
            p.distance_sd[0], p.bearing_sd[0] = 0.05 * d + 10.0, 0.02
        self.t += FRAME_MS
        self.kalman.kernel.run(np.array([0], dtype=np.int64), self.t)
        b = self.board["BallModel"]
        return {"x": b.x[0], "y": b.y[0], "speed": b.speed[0], "seen": bool(b.seen[0]), "valid": bool(b.valid[0]),
                "since": b.time_since_last_seen[0]}

    def frames(self, n: int, percept: tuple[float, float] | None = None) -> dict:
        for _ in range(n):
            out = self.frame(percept)
        return out


def near(out: dict, x: float, y: float, mm: float) -> bool:
    return math.hypot(out["x"] - x, out["y"] - y) < mm


def test_a_lying_ball_seen_in_every_frame_is_held_still_where_it_lies():
    f = Filter()
    out = f.frames(30, (1000.0, 0.0))
    assert out["seen"] and out["valid"] and near(out, 1000.0, 0.0, 30.0) and out["speed"] < 50.0


def test_a_first_percept_is_where_to_look_and_the_second_makes_it_seen():
    f = Filter()
    first = f.frame((800.0, 300.0))
    assert near(first, 800.0, 300.0, 1.0) and not first["seen"] and not first["valid"]
    second = f.frame((805.0, 298.0))
    assert second["seen"] and second["valid"] and near(second, 805.0, 298.0, 20.0)


def test_one_false_percept_after_a_time_unseen_neither_moves_nor_refreshes_the_estimate():
    """The fault this guards against: after 1.5 s unseen, one false percept 1.6 m away was explained
    by the filter's grown uncertainty and became a ball rolling at over 1 m/s, valid for seconds."""
    f = Filter()
    f.frames(30, (1000.0, 0.0))
    before = f.frames(45)
    fooled = f.frame((500.0, 1500.0))
    assert not fooled["seen"] and fooled["since"] > before["since"]
    after = f.frames(30)
    assert near(after, 1000.0, 0.0, 150.0) and after["speed"] < 100.0


def test_a_tracked_ball_ignores_an_outlier_but_follows_a_ball_that_was_moved():
    f = Filter()
    f.frames(30, (1000.0, 0.0))
    outlier = f.frame((300.0, -900.0))
    assert not outlier["seen"] and near(outlier, 1000.0, 0.0, 30.0)
    back = f.frame((1000.0, 0.0))
    assert back["seen"] and near(back, 1000.0, 0.0, 30.0)
    moved = f.frame((400.0, 800.0))                   # picked up and put down elsewhere
    assert not moved["seen"] and near(moved, 1000.0, 0.0, 30.0)
    confirmed = f.frame((402.0, 801.0))
    assert confirmed["seen"] and near(confirmed, 402.0, 801.0, 30.0)
    assert f.frames(10, (402.0, 801.0))["speed"] < 60.0


def test_a_rolling_ball_is_tracked_with_its_speed():
    f = Filter()
    decel = float(f.sim.profile.ball.deceleration)
    y, v = -600.0, 700.0
    for _ in range(30):
        out = f.frame((900.0, y))
        dt = FRAME_MS / 1000.0
        y, v = y + v * dt - 0.5 * decel * dt * dt, max(v - decel * dt, 0.0)
    assert out["seen"] and abs(out["speed"] - v) < 120.0


def test_the_kernel_refuses_a_confirmation_state_that_does_not_fit():
    from xabsl.sim import _kernels as kernels
    f = Filter()
    k, sim = f.kalman, f.sim
    wrong = kernels.KalmanBallModel(sim.board.matrix, k.cols, k.mean, k.cov, np.zeros((2, 2)), k.last_z_ms,
                                    sim.motion_kicked, 0.033, k.params)
    with pytest.raises(ValueError, match="last_z"):
        wrong.run(np.array([0], dtype=np.int64), 33.0)
