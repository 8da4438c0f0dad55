"""Pass partners: the mate this robot passes to, and the mate about to pass to it (PassPartners).

The receiver is the nearest field-player mate (not the goalie, player 1) by its communicated
position, as the team model's, but kept while it stays within 300 mm of the nearest (so that two
mates at about the same distance do not take turns) and not the mate that passed to this robot
last while there is another (so that the ball goes round). It becomes the pass target in this
robot's messages (`Simulation.pass_target`, which this module sets after the team model).

A mate whose message names this robot as its receiver and that has the ball (its ball within
300 mm of itself, known to about 300 mm) or announces a pass is a sender; of several, the
one announcing, then the nearest.

Directions and distances come from the robot percept when the camera sees that mate in the
team's colour, from its message otherwise. `flank_angle` is the angle at which a receiver shows its
side to the sender (80 degrees, so that the sender sees its waist jersey, as in the seed's passing
challenge); forcing the input `challenge.flank_angle` to 0 gives a receiver that keeps facing the
sender, for comparisons.
"""
from __future__ import annotations

import numpy as np

from ...angles import wrap
from ...framework import Module, Solution
from .team_model import M_BALL_VAR, M_BALL_X, M_BALL_Y, M_PASSING, M_SENT, M_TARGET, M_X, M_Y

FLANK_ANGLE = np.radians(80.0)


class MessagePassPartners(Solution):
    name = "messages"
    description = ("the receiver: the nearest field player, kept while nearly as near, not the last sender; the "
                   "sender: a mate with the ball that names this robot as its receiver")
    state_arrays = ("receiver", "last_sender")

    keep_margin = 300.0           # mm: the receiver is kept while at most this much farther than the nearest
    has_ball_distance = 300.0     # mm between a mate and its reported ball

    def __init__(self, sim) -> None:
        super().__init__(sim)
        n = sim.world.robots
        self.receiver = np.full(n, -1)
        self.last_sender = np.full(n, -1)

    def reset(self, robots: np.ndarray) -> None:
        self.receiver[robots] = -1
        self.last_sender[robots] = -1

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        k = np.arange(len(robots))
        inbox = sim.comm.inbox[robots]                                   # (k, mates, fields)
        fresh = sim.comm.mates[robots] & (float(sim.time_ms) - inbox[:, :, M_SENT] < 2000.0)
        pose = sim.board["RobotPose"]
        dx, dy = inbox[:, :, M_X] - pose.x[robots, None], inbox[:, :, M_Y] - pose.y[robots, None]
        dist = np.where(fresh, np.hypot(dx, dy), np.inf)
        told_angle = wrap(np.arctan2(dy, dx) - pose.angle[robots, None])
        # The sender first: it also names who passed last.
        passing = fresh & (inbox[:, :, M_PASSING] > 0)
        to_me = fresh & (inbox[:, :, M_TARGET] == robots[:, None])
        ball_off = np.hypot(inbox[:, :, M_BALL_X] - inbox[:, :, M_X], inbox[:, :, M_BALL_Y] - inbox[:, :, M_Y])
        # A known ball (not a guess), which may lie unseen under the mate's chin.
        has_ball = (ball_off < self.has_ball_distance) & (inbox[:, :, M_BALL_VAR] < 2 * self.has_ball_distance ** 2)
        rank = np.where(to_me & (has_ball | passing), dist - np.where(passing, 1e6, 0.0), np.inf)
        sender = np.argmin(rank, axis=1)
        sender_dist = dist
        sender_known = np.isfinite(rank[k, sender])
        announced = sender_known & passing[k, sender]
        self.last_sender[robots] = np.where(announced, sender, self.last_sender[robots])
        # The receiver: the nearest mate but the last sender (unless it is the only one), kept while
        # nearly as near as the nearest.
        field_players = fresh & (sim.world.number[None, :] != 1)
        dist = np.where(field_players, dist, np.inf)
        others = field_players & (np.arange(fresh.shape[1])[None, :] != self.last_sender[robots, None])
        choice = np.where(others.any(axis=1, keepdims=True) & ~others, np.inf, dist)
        nearest = np.argmin(choice, axis=1)
        current = self.receiver[robots]
        has_current = current >= 0
        current_dist = np.where(has_current, choice[k, np.maximum(current, 0)], np.inf)
        keep = np.isfinite(current_dist) & (current_dist <= choice[k, nearest] + self.keep_margin)
        receiver = np.where(keep, current, nearest)
        receiver_known = np.isfinite(choice[k, receiver])
        receiver = np.where(receiver_known, receiver, -1)
        self.receiver[robots] = receiver
        sim.pass_target[robots] = receiver
        out = sim.board["PassPartners"]
        self._publish(out, "receiver", robots, np.maximum(receiver, 0), receiver_known, dist, told_angle)
        self._publish(out, "sender", robots, sender, sender_known, sender_dist, told_angle)
        out.sender_passing[robots] = announced
        out.flank_angle[robots] = FLANK_ANGLE

    def _publish(self, out, who: str, robots, mate, known, dist, told_angle) -> None:
        sim = self.sim
        k = np.arange(len(robots))
        rp = sim.board["RobotPercept"]
        seen = known & (rp.seen[robots, mate] > 0) & (rp.team[robots, mate] == sim.world.team[robots])
        getattr(out, f"{who}_known")[robots] = known
        getattr(out, f"{who}_seen")[robots] = seen
        getattr(out, f"{who}_angle")[robots] = np.where(seen, rp.bearing[robots, mate],
                                                        np.where(known, told_angle[k, mate], 0.0))
        getattr(out, f"{who}_distance")[robots] = np.where(seen, rp.distance[robots, mate],
                                                           np.where(known, dist[k, mate], 0.0))


class PassPartnersModule(Module):
    name = "pass_partners"
    kind = "modeling"
    # After the team model, whose pass target this module replaces in the messages.
    requires = ("RobotPose", "RobotPercept", "TeamInfo")
    provides = ("PassPartners",)
    solutions = (MessagePassPartners,)
