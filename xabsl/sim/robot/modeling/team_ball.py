"""The team ball: one ball estimate fused from the team mates' messages (TeamBall).

Each mate's last message (younger than 2 s) reports its ball in the team's field frame, how long
ago it saw the ball and its estimate's variance. What the ball did since it was seen is unknown,
so a report's variance grows with its age (`drift` mm per second of standard deviation); the
reports are combined with inverse-variance weights, so a fresh, certain report outweighs an old
or vague one. Reports whose ball was seen longer ago than `max_age_ms` are left out.

`nearer_mates` counts the mates (goalie included) whose report puts them nearer to the ball than
this robot is to its own ball estimate: who should go for a ball where no role says so.
"""
from __future__ import annotations

import numpy as np

from ...angles import wrap
from ...framework import Module, Solution
from .team_model import M_BALL_AGE, M_BALL_VAR, M_BALL_X, M_BALL_Y, M_SENT, M_X, M_Y


class FusedTeamBall(Solution):
    name = "fused"
    description = ("the mates' reported balls, weighted by the inverse of their variance grown with "
                   "the report's age")

    message_age_ms = 2000.0      # older messages are ignored, like the team model's
    max_age_ms = 3000.0          # a ball seen longer ago (report age included) is no evidence
    drift = 500.0                # mm/s: how fast the uncertainty of an old report grows

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        inbox = sim.comm.inbox[robots]                              # (k, senders, fields)
        now = float(sim.time_ms)
        message_age = now - inbox[:, :, M_SENT]
        age = message_age + inbox[:, :, M_BALL_AGE]                 # since the mate saw the ball
        use = sim.comm.mates[robots] & (message_age < self.message_age_ms) & (age < self.max_age_ms)
        # Variances are of both axes together (the ball model's), so the drift counts twice.
        variance = np.maximum(inbox[:, :, M_BALL_VAR], 100.0) + 2 * (self.drift * age / 1000.0) ** 2
        w = np.where(use, 1.0 / variance, 0.0)
        total = w.sum(axis=1)
        known = total > 0
        safe = np.maximum(total, 1e-300)
        x = (w * inbox[:, :, M_BALL_X]).sum(axis=1) / safe
        y = (w * inbox[:, :, M_BALL_Y]).sum(axis=1) / safe
        out, pose = sim.board["TeamBall"], sim.board["RobotPose"]
        own = sim.board["BallModel"]
        mate_distance = np.hypot(inbox[:, :, M_BALL_X] - inbox[:, :, M_X], inbox[:, :, M_BALL_Y] - inbox[:, :, M_Y])
        out.nearer_mates[robots] = (use & (mate_distance < own.distance[robots, None])).sum(axis=1)
        out.valid[robots] = known
        out.mates[robots] = use.sum(axis=1)
        out.x[robots] = np.where(known, x, 0.0)
        out.y[robots] = np.where(known, y, 0.0)
        out.age[robots] = np.where(known, (w * age).sum(axis=1) / safe, 1e7)
        # The fused variance of both axes, reported as the standard deviation per axis.
        out.sd[robots] = np.where(known, np.sqrt(1.0 / safe / 2.0), 1e4)
        dx, dy = x - pose.x[robots], y - pose.y[robots]
        out.distance[robots] = np.where(known, np.hypot(dx, dy), 0.0)
        heading = np.arctan2(dy, dx) - pose.angle[robots]
        out.angle[robots] = np.where(known, wrap(heading), 0.0)


class TeamBallModule(Module):
    name = "team_ball"
    kind = "modeling"
    requires = ("RobotPose",)
    provides = ("TeamBall",)
    solutions = (FusedTeamBall,)
