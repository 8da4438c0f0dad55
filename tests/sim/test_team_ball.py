"""The team ball: the mates' reported balls fused by age and variance, as `team.ball.*`."""
from __future__ import annotations

import math

from xabsl.sim.robot.behavior_control.symbol_binding import INPUT_BY_NAME

from .conftest import idle


def _team(ball=(0.0, 0.0)):
    """Three standing robots of one team: 1 and 2 look at the ball, 3 has it behind its back."""
    sim = idle(blue=3, game_state="playing", auto_game=False, seed=4)
    sim.place_robot("blue", 1, -1100.0, 0.0, 0.0)        # near the ball
    sim.place_robot("blue", 2, -1900.0, -1500.0, 0.6)    # farther from it
    sim.place_robot("blue", 3, 1000.0, 0.0, 0.0)         # facing away
    sim.place_ball(*ball)
    return sim


def _rep(sim, number, name):
    return sim.representations(sim.robot_index("blue", number))[name]


def test_a_robot_that_does_not_see_the_ball_knows_it_from_its_mates():
    sim = _team(ball=(-100.0, 150.0))
    sim.run(seconds=1.5)
    assert _rep(sim, 3, "BallModel")["seen"] == 0.0
    team = _rep(sim, 3, "TeamBall")
    assert team["valid"] == 1.0 and team["mates"] == 2
    assert math.hypot(team["x"] + 100.0, team["y"] - 150.0) < 80.0
    assert team["age"] < 200.0
    # Distance and angle from robot 3 (at 1000, 0, facing +x): the ball is behind it.
    assert abs(team["distance"] - math.hypot(1100.0, 150.0)) < 100.0
    assert abs(abs(math.degrees(team["angle"])) - 180.0) < 10.0


def test_the_more_certain_report_weighs_more():
    sim = _team(ball=(-100.0, 150.0))
    sim.run(seconds=1.5)
    near, far = _rep(sim, 1, "BallModel"), _rep(sim, 2, "BallModel")
    assert far["variance"] > 4 * near["variance"]
    team = _rep(sim, 3, "TeamBall")
    # The own team frame is the world frame for blue in the first half.
    d_near = math.hypot(team["x"] - near["field_x"], team["y"] - near["field_y"])
    d_far = math.hypot(team["x"] - far["field_x"], team["y"] - far["field_y"])
    assert d_near < d_far


def test_old_reports_grow_uncertain_and_then_no_longer_count():
    sim = _team(ball=(-100.0, 150.0))
    sim.run(seconds=1.0)
    fresh = _rep(sim, 3, "TeamBall")["sd"]
    sim.place_ball(-2600.0, 1700.0)                       # where nobody looks
    sim.run(seconds=1.5)
    old = _rep(sim, 3, "TeamBall")
    assert old["valid"] == 1.0 and old["age"] > 1000.0 and old["sd"] > fresh + 300.0
    sim.run(seconds=2.0)
    gone = _rep(sim, 3, "TeamBall")
    assert gone["valid"] == 0.0 and gone["mates"] == 0


def test_a_robot_without_mates_has_no_team_ball():
    sim = idle(blue=1, game_state="playing", auto_game=False)
    sim.run(seconds=0.5)
    assert sim.representations(0)["TeamBall"]["valid"] == 0.0


def test_the_team_ball_symbols_are_bound_to_the_team_ball():
    for name in ("x", "y", "distance", "angle", "age", "sd", "valid"):
        assert INPUT_BY_NAME[f"team.ball.{name}"].field == f"TeamBall.{name}"
