"""The robot model's compiled parts: walking limits, special actions, head joints, odometry, the
self-locator's error, team messages and the team model, and the kernels' argument checks."""
from __future__ import annotations

import math

import numpy as np
import pytest

from xabsl.sim import _kernels as kernels
from xabsl.sim.representations import MOTION, MotionRequest
from xabsl.sim.robot.modeling.team_model import M_SENT

from .conftest import idle


def _requests(sim, frames: int, **fields) -> None:
    """Replays the same MotionRequest for every robot for `frames` frames from now on."""
    row = np.zeros(len(MotionRequest.FIELDS))
    for name, value in fields.items():
        row[MotionRequest.FIELDS.index(name)] = value
    sim.modules["behavior_control"].switch(list(range(sim.world.robots)), "replay")
    sim.replay = [None] * sim.frame + [np.tile(row, (sim.world.robots, 1))] * frames


def _robot(**kw):
    sim = idle(game_state="playing", auto_game=False, seed=5, **kw)
    sim.world.place_robot(0, -1500.0, 0.0, 0.0)
    sim.place_ball(2000.0, 1500.0)
    return sim


def test_walking_accelerates_within_the_limit_and_stops_at_the_top_speed():
    sim = _robot()
    r = sim.profile.robot
    _requests(sim, 200, type=MOTION["walk"], walk_x=1000.0)      # more than the robot can
    sim.step()
    assert sim.world.velocity[0, 0] == pytest.approx(r.max_acceleration * 0.032, rel=0.01)
    sim.run(seconds=1.5)
    assert sim.world.velocity[0, 0] == pytest.approx(r.max_forward, rel=0.01)
    assert abs(sim.world.velocity[0, 1]) < 1.0


def test_walking_sideways_and_forward_at_once_stays_inside_the_ellipse():
    sim = _robot()
    r = sim.profile.robot
    _requests(sim, 200, type=MOTION["walk"], walk_x=400.0, walk_y=200.0)
    sim.run(seconds=1.5)
    vx, vy = sim.world.velocity[0, 0:2]
    assert (vx / r.max_forward) ** 2 + (vy / r.max_sideways) ** 2 == pytest.approx(1.0, abs=0.02)


def test_a_special_action_locks_walking_for_its_duration():
    sim = _robot()
    _requests(sim, 100, type=MOTION["walk"], walk_x=300.0)
    sim.run(seconds=1.0)
    spec = sim.profile.kick("kick_k")
    _requests(sim, 100, type=MOTION["kick_k"], walk_x=300.0)
    info = sim.board["MotionInfo"]
    sim.step()
    start = sim.time_ms - 32
    assert info.type[0] == MOTION["kick_k"]
    assert sim.motion.target[0].tolist() == [0.0, 0.0, 0.0]
    while info.type[0] == MOTION["kick_k"]:
        assert sim.motion.target[0].tolist() == [0.0, 0.0, 0.0]
        sim.step()
    # the action ran for its duration (rounded to frames), then the repeated request waits 200 ms
    assert abs((sim.time_ms - 32 - start) - spec.duration_ms) <= 32
    assert info.type[0] == MOTION["stand"]


def test_head_joints_move_at_their_speed_and_stop_at_their_range():
    sim = _robot()
    r = sim.profile.robot
    _requests(sim, 100, type=MOTION["stand"], pan=3.0, tilt=-0.5)
    sim.step()
    assert sim.motion.head[0, 0] == pytest.approx(r.head_speed * 0.032)
    assert sim.motion.head_speed[0] == pytest.approx(r.head_speed)
    sim.run(seconds=1.0)
    assert sim.motion.head[0, 0] == pytest.approx(r.pan_range[1])
    assert sim.motion.head[0, 1] == pytest.approx(-0.5)
    assert sim.board["SensorData"].head_pan[0] == pytest.approx(r.pan_range[1])


def test_odometry_reports_the_walked_distance_with_ten_percent_noise():
    sim = _robot()
    _requests(sim, 400, type=MOTION["walk"], walk_x=250.0)
    sim.run(seconds=1.0)
    ratios = []
    for _ in range(300):
        before = sim.world.pose[0].copy()
        sim.step()
        # the odometry of this frame is the motion of the frame before, read at its start
        true = float(np.hypot(*(sim.world.pose[0, :2] - before[:2])))
        ratios.append((sim.board["SensorData"].odometry_x[0], true))
    measured = np.array([o for o, _ in ratios[1:]])
    truth = np.array([t for _, t in ratios[:-1]])
    rel = measured / truth - 1.0
    assert abs(rel.mean()) < 0.03
    assert 0.07 < rel.std() < 0.13        # the profile's 10 %


def test_a_robot_pushing_into_another_slips_and_its_odometry_reports_the_walk():
    sim = idle(blue=2, game_state="playing", auto_game=False, seed=5)
    sim.world.place_robot(0, -1000.0, 0.0, 0.0)
    sim.world.place_robot(1, -1000.0 + 2 * sim.profile.robot.disc_radius + 5.0, 0.0, math.pi)
    sim.place_ball(2000.0, 1500.0)
    _requests(sim, 200, type=MOTION["walk"], walk_x=300.0)
    sim.run(seconds=2.0)                      # both walk into each other: stuck, pushing
    before = sim.world.pose[0].copy()
    sim.step()
    sim.step()
    moved = float(np.hypot(*(sim.world.pose[0, :2] - before[:2]))) / 2
    assert moved < 3.0                        # the body hardly moves
    assert sim.world.contact_ms[0] > 0
    assert sim.board["SensorData"].odometry_x[0] == pytest.approx(300.0 * 0.032, rel=0.4)


def test_a_robot_placed_elsewhere_reports_no_odometry():
    sim = _robot()
    sim.step()
    sim.place_robot("blue", 1, 1000.0, 1000.0, 1.0)
    sim.step()
    s = sim.board["SensorData"]
    assert (s.odometry_x[0], s.odometry_y[0], s.odometry_rot[0]) == (0.0, 0.0, 0.0)


def test_the_self_locators_error_has_the_profiles_spread():
    sim = _robot()
    errors = []
    for _ in range(3000):
        sim.step()
        errors.append(sim.board["RobotPose"].x[0] - sim.world.pose[0, 0])   # side +1: own = world
    errors = np.array(errors)
    assert abs(errors.mean()) < 40.0
    assert 55.0 < errors.std() < 105.0    # 80 mm, strongly correlated samples
    sim.switch_solution("self_locator", "oracle")
    sim.step()
    assert sim.board["RobotPose"].x[0] == sim.world.pose[0, 0]


def test_team_messages_arrive_one_frame_later_and_five_percent_are_lost():
    sim = idle(blue=3, game_state="playing", auto_game=False, seed=9)
    arrived, total = 0, 0
    for _ in range(600):
        sim.step()
        sent = sim.comm.inbox[0, 1, M_SENT]
        total += 1
        arrived += sent == sim.time_ms - 64          # sent last frame (its clock), delivered this frame
    assert 0.9 < arrived / total < 0.99
    assert sim.comm.inbox[0, 0, M_SENT] < 0          # nobody messages itself


def test_the_pass_receiver_is_the_nearest_field_player_mate_and_the_goalie_never_is():
    sim = idle(blue=4, game_state="playing", auto_game=False, seed=2, solutions={"self_locator": "oracle"})
    sim.world.place_robot(0, -2500.0, 0.0, 0.0)         # the goalie, nearest to robot 1
    sim.world.place_robot(1, -2000.0, 0.0, 0.0)
    sim.world.place_robot(2, 0.0, 1000.0, 0.0)
    sim.world.place_robot(3, 1500.0, -1000.0, 0.0)
    sim.run(seconds=0.5)
    partners = sim.board["PassPartners"]
    assert partners.receiver_distance[1] == pytest.approx(math.hypot(2000.0, 1000.0), abs=30.0)
    assert sim.pass_target[1] == 2
    assert sim.pass_target[3] == 2


def test_kernels_refuse_arrays_that_do_not_fit():
    sim = idle(blue=2, game_state="playing", auto_game=False)
    solution = sim.modules["ball_perceptor"].instances["camera"]
    with pytest.raises(ValueError, match="robot index out of range"):
        solution.kernel.run(np.array([5], dtype=np.int64))
    with pytest.raises(ValueError, match="a row per robot"):
        kernels.BallPercepts(sim.board.matrix, solution.cols, sim.world.pose, np.zeros((1, 3)),
                             sim.world.removed, sim.world.ball, solution.streams, solution.params,
                             True).run(np.array([0], dtype=np.int64))
    with pytest.raises(ValueError, match="columns"):
        kernels.BallPercepts(sim.board.matrix, solution.cols[:3], sim.world.pose, sim.motion.head,
                             sim.world.removed, sim.world.ball, solution.streams, solution.params,
                             True).run(np.array([0], dtype=np.int64))
