"""The game controller and referee: goals, halves, drop-ins, penalties and the way back."""
from __future__ import annotations

import math

import numpy as np
import pytest

from .conftest import idle


def _playing(**kw):
    sim = idle(blue=2, red=2, game_state="playing", seed=2, **kw)
    for r in range(sim.world.robots):
        sim.world.place_robot(r, -600.0 + 400 * r, -1200.0, 0.0)
    return sim


def test_a_goal_counts_and_leads_to_ready_with_kickoff_for_the_team_that_conceded():
    sim = _playing()
    sim.place_ball(2400.0, 100.0, 1500.0, 0.0)       # blue attacks +x in the first half
    sim.run(until=lambda s: s.game.score != [0, 0], seconds=2)
    assert sim.game.score == [1, 0]
    assert sim.game.state_name() == "ready"
    assert sim.game.kickoff_team == 1
    assert (sim.world.ball == 0.0).all()                # back on the centre spot
    goals = [e for e in sim.events if e["kind"] == "goal"]
    assert goals and goals[0]["team"] == "blue"


def test_ready_set_playing_follow_each_other_and_late_robots_are_placed():
    sim = idle(blue=2, red=2, seed=2)
    assert sim.game.state_name() == "initial"
    sim.run(until=lambda s: s.game.state_name() == "set", seconds=60)
    assert sim.game.state_name() == "set"
    # The robots stood still at the side line, so they were placed on legal kick-off positions.
    for r in range(sim.world.robots):
        assert abs(sim.world.pose[r, 1]) < sim.world.field.half_width
    sim.run(until=lambda s: s.game.state_name() == "playing", seconds=10)
    assert sim.game.state_name() == "playing"


def test_half_time_switches_sides_and_the_kickoff():
    sim = _playing()
    sim.game.half_elapsed_ms = sim.profile.rules.half_seconds * 1000 - 100
    assert sim.game.side(0) == 1
    sim.run(seconds=0.5)
    assert sim.game.half == 2
    assert sim.game.side(0) == -1 and sim.game.side(1) == 1
    assert sim.game.kickoff_team == 1
    assert sim.game.state_name() in ("initial", "ready")


def test_the_game_finishes_after_the_second_half():
    sim = _playing(half=2)
    sim.game.half_elapsed_ms = sim.profile.rules.half_seconds * 1000 - 50
    sim.run()   # until the game is over
    assert sim.game.finished and sim.game.state_name() == "finished"


def test_ball_out_is_dropped_in_a_metre_towards_the_goal_of_the_team_that_touched_it():
    sim = _playing()
    sim.world.last_touch = 0                          # a blue robot played it out
    sim.place_ball(500.0, 1700.0, 0.0, 600.0)
    sim.world.last_touch = 0
    sim.run(until=lambda s: any(e["kind"] == "ball_out" for e in s.events), seconds=2)
    assert sim.world.ball[0] == pytest.approx(500.0 - 1000.0, abs=30.0)
    assert sim.world.ball[1] == pytest.approx(sim.world.field.half_width - 200.0)


def test_an_illegal_defender_is_removed_for_30_seconds_and_comes_back_at_the_halfway_line():
    sim = _playing()
    sim.world.place_robot(1, -2500.0, 0.0, 0.0)       # blue 2 in its own penalty area
    sim.step()
    assert sim.game.penalty_kind[1] == "illegal_defender"
    assert sim.board["GameInfo"].penalized[1] == 0    # the robot learns it in the next frame
    sim.step()
    assert sim.board["GameInfo"].penalized[1] == 1
    assert sim.world.removed[1]
    assert not sim.world.field.inside(sim.world.pose[1, 0], sim.world.pose[1, 1])
    sim.run(seconds=29.0)
    assert sim.world.removed[1]
    sim.run(seconds=1.5)
    assert not sim.world.removed[1]
    assert abs(sim.world.pose[1, 1]) == pytest.approx(sim.world.field.half_width)
    assert abs(sim.world.pose[1, 0]) <= 300.0
    kinds = [e["kind"] for e in sim.events]
    assert "unpenalized" in kinds or not sim.world.removed[1]


def test_holding_the_ball_too_long_is_penalised():
    sim = _playing()
    sim.world.place_robot(0, 0.0, 0.0, 0.0)
    sim.world.place_ball(110.0, 0.0)
    sim.world.grab(0, sim.time_ms)
    # The robot stands with its head down on the ball (a replayed motion request).
    fields = sim.board["MotionRequest"].FIELDS
    row = np.zeros((sim.world.robots, len(fields)))
    row[:, fields.index("tilt")] = math.radians(-70)
    sim.replay = [row] * 400
    sim.switch_solution("behavior_control", "replay", robots=[0])
    sim.motion.head[0, 1] = math.radians(-70)
    sim.run(until=lambda s: s.game.penalty_end[0] > 0, seconds=5)
    assert sim.game.penalty_kind[0] == "ball_holding"
    assert sim.world.holder == -1
