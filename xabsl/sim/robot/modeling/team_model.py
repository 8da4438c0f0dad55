"""Team communication and what it tells a robot about its mates (TeamInfo).

Each robot sends one message per frame after its behavior ran: its pose and ball estimate in the
team frame, its role, time to the ball, whether it passes and to whom. A message reaches each mate
after the profile's latency (one frame) unless it is lost (each receiver draws from the world's
communication stream). Messages also carry the engine's cooperative-state message.
"""
from __future__ import annotations

import numpy as np

from ...framework import Module, Solution
from ...framework.native import columns, kernels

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
        self._arrived = np.zeros((n, n), dtype=bool)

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
        kernels.deliver(self.inbox, sent, self.mates, removed, self.loss,
                        rng.bit_generator.ctypes.bit_generator.value, self._arrived)
        if any(m is not None for m in coop):
            for i in range(n):
                self.coop_in[i] = [(int(j), coop[j]) for j in np.flatnonzero(self._arrived[i])
                                   if coop[j] is not None]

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
    description = ("team inputs from the mates' last messages: mates seeing the ball, the best time to "
                   "the ball, mates behind, incoming passes")

    def __init__(self, sim) -> None:
        super().__init__(sim)
        self.cols = columns(sim.board, kernels.TEAM_COLUMNS)

    def bind(self) -> None:
        sim = self.sim
        self.kernel = kernels.TeamModel(sim.board.matrix, self.cols, sim.comm.inbox, sim.comm.mates,
                                        sim.world.number)

    def run(self, robots: np.ndarray) -> None:
        self.kernel.run(robots, float(self.sim.time_ms))


class TeamModel(Module):
    name = "team_model"
    kind = "modeling"
    requires = ("RobotPose",)
    provides = ("TeamInfo",)
    solutions = (MessageTeamModel,)
