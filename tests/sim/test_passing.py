"""Passing as in the seed's passing challenge: who passes to whom (pass partners), and the
example's receiver and sender (examples/behaviors/soccer, agent passing_challenge) in the engine."""
from __future__ import annotations

import math

import numpy as np

from xabsl.sim import SimConfig, Simulation, TeamSetup
from xabsl.sim.representations import MotionRequest

from .conftest import SOCCER, idle


def test_the_receiver_is_kept_while_another_mate_is_only_a_little_nearer():
    sim = idle(blue=4, game_state="playing", auto_game=False, seed=3, solutions={"self_locator": "oracle"})
    sim.place_robot("blue", 2, 0.0, 0.0, 0.0)
    sim.place_robot("blue", 3, 1000.0, 0.0, math.pi)
    sim.place_robot("blue", 4, 0.0, 1100.0, 0.0)
    sim.place_robot("blue", 1, -2400.0, 1000.0, 0.0)      # the goalie is never a receiver
    sim.run(seconds=0.3)
    me, three, four = (sim.robot_index("blue", n) for n in (2, 3, 4))
    assert sim.pass_target[me] == three
    sim.place_robot("blue", 4, 0.0, 900.0, 0.0)             # 100 mm nearer than number 3
    sim.run(seconds=0.3)
    assert sim.pass_target[me] == three
    sim.place_robot("blue", 4, 0.0, 500.0, 0.0)             # 500 mm nearer
    sim.run(seconds=0.3)
    assert sim.pass_target[me] == four
    partners = sim.representations(me)["PassPartners"]
    assert partners["receiver_known"] == 1.0
    assert abs(math.degrees(partners["receiver_angle"]) - 90.0) < 10.0
    assert abs(partners["receiver_distance"] - 500.0) < 150.0


def test_a_mate_with_the_ball_that_names_this_robot_is_its_sender():
    sim = idle(blue=3, game_state="playing", auto_game=False, seed=3, solutions={"self_locator": "oracle"})
    # Standing robots looking down a little, so that the ball at the feet is seen.
    rows = np.zeros((3, len(MotionRequest.FIELDS)))
    rows[:, MotionRequest.FIELDS.index("tilt")] = math.radians(-30)
    sim.replay = [rows] * 100
    sim.switch_solution("behavior_control", "replay")
    sim.place_robot("blue", 2, 0.0, 0.0, 0.0)               # has the ball at its feet
    sim.place_robot("blue", 3, 1200.0, 600.0, math.pi)
    sim.place_robot("blue", 1, -2400.0, -1000.0, 0.0)
    sim.place_ball(250.0, 0.0)
    sim.run(seconds=0.5)
    sender, receiver = sim.robot_index("blue", 2), sim.robot_index("blue", 3)
    assert sim.pass_target[sender] == receiver
    partners = sim.representations(receiver)["PassPartners"]
    assert partners["sender_known"] == 1.0 and partners["sender_passing"] == 0.0
    # Robot 3 faces -x; the sender lies behind its left shoulder... in front: at (0, 0) from (1200, 600).
    expected = math.degrees(math.atan2(-600.0, -1200.0) - math.pi)
    assert abs((math.degrees(partners["sender_angle"]) - expected + 180) % 360 - 180) < 10.0
    assert sim.representations(sim.robot_index("blue", 1))["PassPartners"]["sender_known"] == 0.0


def _challenge(cache, seed: int, flank: float | None = None) -> Simulation:
    """Robot 2 has the ball ahead; robot 3 waits 1.5 m away (number 1 is far off). The seed's ball
    model on every robot."""
    sim = Simulation(SimConfig(blue=TeamSetup(SOCCER, "passing_challenge", players=3), seed=seed,
                               game_state="playing", auto_game=False, solutions={"ball_model": "rbpf"}),
                     behaviors=cache)
    for number, (x, y, angle) in {1: (-2000.0, -1400.0, 0.0), 2: (-700.0, 0.0, 0.0), 3: (800.0, 0.0, 180.0)}.items():
        sim.place_robot("blue", number, x, y, math.radians(angle))
        sim.set_challenge_home("blue", number, x, y)
    sim.place_ball(-450.0, 0.0)                             # ahead of number 2, within its reach
    if flank is not None:
        for r in range(3):
            sim.set_input(r, "challenge.flank_angle", flank)
    return sim


def _sender_bearing(sim: Simulation, receiver: int, sender: int) -> float:
    t = sim.truth()["robots"]
    a = math.atan2(t[sender]["y"] - t[receiver]["y"], t[sender]["x"] - t[receiver]["x"]) - t[receiver]["angle"]
    return math.degrees((a + math.pi) % (2 * math.pi) - math.pi)


def _flank_angles(sim: Simulation, seconds: float) -> list[float]:
    """The sender's bearing from the receiver (number 3) in the frames it shows its flank. The
    sender is told it cannot see the receiver, so that it does not pass meanwhile."""
    out = []
    receiver, sender = sim.robot_index("blue", 3), sim.robot_index("blue", 2)
    sim.set_input(sender, "team.pass_receiver.seen", 0.0)
    for _ in range(int(seconds * 1000 / 32)):
        sim.step()
        if ["receive_pass", "show_flank"] in sim.active_path(receiver):
            out.append(_sender_bearing(sim, receiver, sender))
    return out


def test_the_receiver_turns_its_flank_to_the_sender(compiled_cache):
    angles = _flank_angles(_challenge(compiled_cache, seed=2), 4.0)
    assert len(angles) > 40, "the receiver shows its flank while the sender has the ball"
    settled = angles[-10:]
    assert all(65.0 < abs(a) < 95.0 for a in settled), settled


def test_a_receiver_told_to_keep_facing_the_sender_does_so(compiled_cache):
    angles = _flank_angles(_challenge(compiled_cache, seed=2, flank=0.0), 4.0)
    assert len(angles) > 40
    assert all(abs(a) < 15.0 for a in angles[-10:]), angles[-10:]


def test_the_sender_plays_no_pass_while_it_cannot_see_the_receiver(compiled_cache):
    sim = _challenge(compiled_cache, seed=4)
    sender = sim.robot_index("blue", 2)
    sim.set_input(sender, "team.pass_receiver.seen", 0.0)
    kicks = []
    sim.add_observer(lambda s: kicks.extend(e for e in s.events if e["kind"] == "kick"))
    states = set()
    for _ in range(int(12 * 1000 / 32)):
        sim.step()
        states.update(tuple(x) for x in sim.active_path(sender))
    assert ("pass_ball", "find_receiver") in states and ("pass_ball", "look_up") in states
    assert not kicks
    assert not [e for e in sim.events if e["kind"] == "penalty"]


def _one_pass(cache, seed: int) -> tuple[list, list, list]:
    """Announcements, the first kick (time, kicker, receiver facing the ball) and grabs of 20 s."""
    sim = _challenge(cache, seed=seed)
    receiver, sender = sim.robot_index("blue", 3), sim.robot_index("blue", 2)
    announced, at_kick, grabs = [], [], []

    def watch(s):
        if ["pass_ball", "announce"] in s.active_path(sender):
            announced.append(s.time_ms)
        for e in s.events:
            if e["kind"] == "grab":
                grabs.append((s.time_ms, s.robot_index(e["team"], e["number"])))
            elif e["kind"] == "kick" and not at_kick:
                at_kick.append((s.time_ms, s.robot_index(e["team"], e["number"]),
                                ["receive_pass", "face_ball"] in s.active_path(receiver)))
    sim.add_observer(watch)
    sim.run(seconds=20)
    return announced, at_kick, grabs


def test_a_pass_is_announced_then_played_and_the_receiver_turns_to_the_ball_and_takes_it(compiled_cache):
    facing = received = 0
    seeds = range(3, 9)
    for seed in seeds:
        announced, at_kick, grabs = _one_pass(compiled_cache, seed)
        assert at_kick, f"seed {seed}: a pass is played"
        kick_ms, kicker, receiver_faces_ball = at_kick[0]
        assert kicker == 1                                   # number 2, the robot with the ball
        assert announced and kick_ms - announced[0] >= 500   # announced before it is played
        facing += receiver_faces_ball                        # turned back from its flank in time
        # Controlled as the quality benchmark counts it: the receiver has it within 10 s.
        received += any(kick_ms < t <= kick_ms + 10000 and r == 2 for t, r in grabs)
    # (A receiver still walking back to its circle is passed to as well.)
    assert facing >= len(seeds) - 1
    # The share controlled is a benchmark figure (bench/behavior_quality.py, Q4).
    assert received >= len(seeds) - 2, "the receiver takes passes"
