"""Physics on pymunk: rolling deceleration, bounces, the kick and grab models."""
from __future__ import annotations

import math

import numpy as np
import pytest

from xabsl.sim.rng import RandomStreams

from .conftest import idle


def _far_away(sim):
    """Robots parked where the ball cannot reach them."""
    for r in range(sim.world.robots):
        sim.world.place_robot(r, -2000.0 + 300 * r, -1500.0, 0.0)


def test_the_ball_rolls_with_the_profiles_constant_deceleration():
    sim = idle(game_state="playing", auto_game=False)
    _far_away(sim)
    sim.place_ball(-1000.0, 500.0, 1000.0, 0.0)
    sim.run(seconds=1.0)
    t = sim.time_ms / 1000.0          # whole frames: a little over a second
    a = sim.profile.ball.deceleration
    speed = math.hypot(*sim.world.ball[2:4])
    assert speed == pytest.approx(1000.0 - a * t, abs=1.0)
    # distance travelled: v t - a t^2 / 2
    assert sim.world.ball[0] - -1000.0 == pytest.approx(1000.0 * t - a * t * t / 2, abs=5.0)
    sim.run(seconds=4.0)
    assert math.hypot(*sim.world.ball[2:4]) == 0.0   # it stops, and does not roll back


def test_the_ball_bounces_off_a_post_with_the_posts_restitution():
    sim = idle(game_state="playing", auto_game=False)
    _far_away(sim)
    post_y = sim.world.field.goal_half_width
    sim.place_ball(2300.0, post_y, 1500.0, 0.0)
    sim.run(seconds=0.5)
    vx = sim.world.ball[2]
    assert vx < 0, "the ball comes back from the post"
    # speed at impact about 1500 - 250 * 0.27 s; after it, the restitution of 0.6
    assert abs(vx) == pytest.approx(0.6 * 1430.0, rel=0.12)


def test_a_robot_stops_a_ball_with_the_torso_restitution():
    sim = idle(game_state="playing", auto_game=False)
    sim.world.place_robot(0, 0.0, 0.0, math.pi)    # facing the incoming ball
    sim.place_ball(-800.0, 0.0, 1200.0, 0.0)
    sim.run(seconds=1.0)
    assert sim.world.ball[0] < -100.0
    assert sim.world.ball[2] < 0.0
    assert sim.world.last_touch == 0


def test_kick_speeds_follow_the_kick_model():
    sim = idle(game_state="playing", auto_game=False)
    world = sim.world
    spec = sim.profile.kick("kick_k")
    rng = RandomStreams(5).get("test", "kicks")
    speeds, directions, misses = [], [], 0
    for _ in range(400):
        world.place_robot(0, 0.0, 0.0, 0.0)
        world.place_ball(110.0, 0.0)
        if world.kick(0, spec, rng):
            speeds.append(math.hypot(*world.ball[2:4]))
            directions.append(math.atan2(world.ball[3], world.ball[2]))
        else:
            misses += 1
    assert np.mean(speeds) == pytest.approx(spec.speed, rel=0.05)
    assert np.std(speeds) == pytest.approx(spec.speed_sd, rel=0.2)
    assert np.std(directions) == pytest.approx(spec.direction_sd, rel=0.2)
    assert misses < 20          # the zone's centre: nearly always a hit
    world.place_ball(400.0, 0.0)  # far outside the zone: a miss, the ball stays
    assert not world.kick(0, spec, rng)
    assert world.ball[2] == 0.0


def test_a_grabbed_ball_is_pinned_in_front_of_the_robot_while_it_walks():
    sim = idle(game_state="playing", auto_game=False)
    world = sim.world
    world.place_robot(0, 0.0, 0.0, 0.0)
    world.place_ball(110.0, 0.0)
    world.grab(0, sim.time_ms)
    motion = sim.motion
    for frame in range(15):                      # 60 physics steps
        motion.target[0] = (200.0, 0.0, 0.5)     # walk forward while turning left
        world.advance(motion, frame * sim.profile.timing.frame_ms)
    dx, dy = world.robot_frame(0, world.ball[0], world.ball[1])
    assert dx == pytest.approx(sim.profile.robot.grab_hold_distance, abs=5.0)
    assert dy == pytest.approx(0.0, abs=5.0)
    assert world.pose[0, 2] > 0.1 and world.pose[0, 0] > 10.0
