"""Percepts: what the camera window holds, occlusion by robots, noise and detection statistics."""
from __future__ import annotations

import math

import numpy as np
import pytest

from .conftest import idle


def _ball_percepts(sim, frames: int) -> tuple[np.ndarray, np.ndarray]:
    seen, dist = [], []
    for _ in range(frames):
        sim.step()
        p = sim.board["BallPercept"]
        seen.append(bool(p.seen[0]))
        dist.append(float(p.distance[0]))
    return np.array(seen), np.array(dist)


def _setup(ball_x: float, ball_y: float = 0.0, robots: int = 1):
    sim = idle(blue=robots, game_state="playing", auto_game=False, seed=7)
    sim.world.place_robot(0, 0.0, 0.0, 0.0)
    for r in range(1, robots):
        sim.world.place_robot(r, -2000.0, 1500.0 - 400 * r, 0.0)
    sim.place_ball(ball_x, ball_y)
    return sim


def test_a_ball_ahead_is_seen_and_a_ball_behind_is_not():
    seen, _ = _ball_percepts(_setup(1000.0), 200)
    assert 0.9 < seen.mean() < 0.99        # p_detect 0.95
    seen, _ = _ball_percepts(_setup(-1000.0), 200)
    assert seen.mean() < 0.03              # only false positives


def test_the_ball_outside_the_field_of_view_is_not_seen():
    half = math.radians(56.9 / 2)
    d = 1500.0
    seen, _ = _ball_percepts(_setup(d * math.cos(half + 0.1), d * math.sin(half + 0.1)), 100)
    assert seen.mean() < 0.03
    seen, _ = _ball_percepts(_setup(d * math.cos(half - 0.1), d * math.sin(half - 0.1)), 100)
    assert seen.mean() > 0.85


def test_a_robot_between_camera_and_ball_hides_it():
    sim = _setup(1500.0, robots=2)
    sim.world.place_robot(1, 700.0, 0.0, math.pi / 2)
    seen, _ = _ball_percepts(sim, 100)
    assert seen.mean() < 0.03
    sim.world.place_robot(1, 700.0, 600.0, math.pi / 2)   # beside the ray: no longer in the way
    seen, _ = _ball_percepts(sim, 100)
    assert seen.mean() > 0.85


@pytest.mark.parametrize("distance,expected_sd", [(1000.0, 30.0), (2500.0, 122.5)])
def test_distance_noise_grows_with_the_square_of_the_distance(distance, expected_sd):
    # sd = max(d^2 / h * 1 px, 3 % of d): 30 mm at 1 m (the floor), 122.5 mm at 2.5 m
    seen, dist = _ball_percepts(_setup(distance), 600)
    real = dist[seen & (np.abs(dist - distance) < 6 * expected_sd)]
    assert abs(real.mean() - distance) < 3 * expected_sd / math.sqrt(len(real)) + 2.0
    assert real.std() == pytest.approx(expected_sd, rel=0.15)


def test_a_robot_showing_its_flank_is_recognised_more_often_than_one_seen_head_on():
    rates = {}
    for name, heading in (("flank", math.pi / 2), ("head_on", math.pi)):
        sim = idle(blue=2, game_state="playing", auto_game=False, seed=11)
        sim.world.place_robot(0, 0.0, 0.0, 0.0)
        sim.world.place_robot(1, 1500.0, 0.0, heading)
        sim.place_ball(-2000.0, 1500.0)
        seen = []
        for _ in range(400):
            sim.step()
            seen.append(bool(sim.board["RobotPercept"].seen[0, 1]))
        rates[name] = np.mean(seen)
    assert rates["flank"] > 0.85
    assert rates["head_on"] < 0.35
