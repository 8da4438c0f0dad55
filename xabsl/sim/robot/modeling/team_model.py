"""Team communication and what it tells a robot about its mates (TeamInfo).

Each robot sends one message per frame after its behavior ran: its pose and ball estimate in the
team frame, its role, time to the ball, whether it passes and to whom. A message reaches each mate
after the profile's latency (one frame) unless it is lost (each receiver draws from the world's
communication stream). Messages also carry the engine's cooperative-state message.
"""
from __future__ import annotations

import numpy as np

from ...framework import Module, Solution
from ..perception.camera import wrap

# Message layout (columns of a message row).
M_SENT, M_X, M_Y, M_ANGLE, M_BALL_X, M_BALL_Y, M_BALL_AGE, M_BALL_VAR, M_ROLE, M_TTB, M_PASSING, \
    M_TARGET = range(12)
MESSAGE_FIELDS = 12
NEVER = -1e9


class TeamCommunication:
    """Sending, delivery with latency and loss, and the inbox of every robot (world level)."""

    def __init__(self, team: np.ndarray, latency_frames: int, loss: float) -> None:
        n = len(team)
        self.mates = (team[:, None] == team[None, :]) & ~np.eye(n, dtype=bool)
        self.latency = max(1, latency_frames)
        self.loss = loss
        self.outbox: list[np.ndarray] = []      # one array (robots, fields) per frame in flight
        self.inbox = np.full((n, n, MESSAGE_FIELDS), 0.0)   # [receiver, sender]
        self.inbox[:, :, M_SENT] = NEVER
        self.coop_out: list[list] = []          # engine messages in flight, per frame
        self.coop_in: list[list] = [[] for _ in range(n)]   # delivered this frame: (sender, message)

    def send(self, messages: np.ndarray, coop: list) -> None:
        self.outbox.append(messages.copy())
        self.coop_out.append(list(coop))

    def deliver(self, rng: np.random.Generator, removed: np.ndarray) -> None:
        """Delivers what was sent `latency` frames ago (call once per frame, before the robots run)."""
        n = len(self.mates)
        self.coop_in = [[] for _ in range(n)]
        if len(self.outbox) < self.latency:
            return
        sent = self.outbox.pop(0)
        coop = self.coop_out.pop(0)
        arrive = self.mates & (rng.random((n, n)) >= self.loss)
        arrive &= ~removed[None, :]               # a removed robot's radio is off
        for i in range(n):
            senders = np.flatnonzero(arrive[i])
            self.inbox[i, senders] = sent[senders]
            if coop:
                self.coop_in[i] = [(int(j), coop[j]) for j in senders if coop[j] is not None]

    def state(self) -> dict:
        return {"outbox": [m.copy() for m in self.outbox], "coop_out": list(self.coop_out),
                "inbox": self.inbox.copy(), "coop_in": list(self.coop_in)}

    def set_state(self, s: dict) -> None:
        self.outbox = [m.copy() for m in s["outbox"]]
        self.coop_out = list(s["coop_out"])
        self.inbox[...] = s["inbox"]
        self.coop_in = list(s["coop_in"])


class MessageTeamModel(Solution):
    name = "messages"
    description = ("team inputs from the mates' last messages: ball, time to ball, positions, pass "
                   "receiver (seen in the image when possible), incoming passes")

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        comm = sim.comm
        inbox = comm.inbox[robots]                              # (k, n, fields)
        now = sim.time_ms
        age = now - inbox[:, :, M_SENT]
        mates = comm.mates[robots]
        fresh = mates & (age < 2000)
        numbers = sim.world.number
        field_player = numbers[None, :] != 1
        out = sim.board["TeamInfo"]
        pose = sim.board["RobotPose"]
        seeing = fresh & (inbox[:, :, M_BALL_AGE] < 1000)
        out.mates_seeing_ball[robots] = seeing.sum(axis=1)
        # Team ball: the mates' estimates weighted by the inverse of their variance.
        w = np.where(seeing, 1.0 / np.maximum(inbox[:, :, M_BALL_VAR], 100.0), 0.0)
        wsum = w.sum(axis=1)
        own = sim.board["BallModel"]
        has = wsum > 0
        out.ball_x[robots] = np.where(has, (w * inbox[:, :, M_BALL_X]).sum(axis=1) / np.maximum(wsum, 1e-12),
                                      own.field_x[robots])
        out.ball_y[robots] = np.where(has, (w * inbox[:, :, M_BALL_Y]).sum(axis=1) / np.maximum(wsum, 1e-12),
                                      own.field_y[robots])
        ttb = np.where(fresh & field_player, inbox[:, :, M_TTB], np.inf).min(axis=1)
        out.best_mate_time_to_ball[robots] = np.where(np.isfinite(ttb), ttb, 100000.0)
        behind = fresh & field_player & (inbox[:, :, M_X] < pose.x[robots, None])
        out.mates_behind_me[robots] = behind.sum(axis=1)
        # Pass receiver: the nearest field-player mate by its communicated position.
        dx = inbox[:, :, M_X] - pose.x[robots, None]
        dy = inbox[:, :, M_Y] - pose.y[robots, None]
        dist = np.where(fresh & field_player, np.hypot(dx, dy), np.inf)
        k = np.arange(len(robots))
        target = np.argmin(dist, axis=1)
        nearest = dist[k, target]
        known = np.isfinite(nearest)
        angle = wrap(np.arctan2(dy[k, target], dx[k, target]) - pose.angle[robots])
        # Seen in the image: the percept of that robot (with a team colour matching ours).
        rp = sim.board["RobotPercept"]
        seen = known & (rp.seen[robots, target] > 0) & (rp.team[robots, target] == sim.world.team[robots])
        out.pass_receiver_seen[robots] = seen
        out.pass_receiver_angle[robots] = np.where(seen, rp.bearing[robots, target], np.where(known, angle, 0.0))
        out.pass_receiver_distance[robots] = np.where(
            seen, rp.distance[robots, target], np.where(known, nearest, 0.0))
        sim.pass_target[robots] = np.where(known, target, -1)
        incoming = fresh & (inbox[:, :, M_PASSING] > 0) & (inbox[:, :, M_TARGET] == robots[:, None])
        out.pass_incoming[robots] = incoming.any(axis=1)


class TeamModel(Module):
    name = "team_model"
    kind = "modeling"
    requires = ("RobotPose", "BallModel", "RobotPercept")
    provides = ("TeamInfo",)
    solutions = (MessageTeamModel,)
