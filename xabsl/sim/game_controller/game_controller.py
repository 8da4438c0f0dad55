"""The game controller and the referee (simulation design §5).

States INITIAL, READY, SET, PLAYING, FINISHED; two halves with the sides switched; kick-off for
the blue team in the first half and the red team in the second; a goal leads to READY with
kick-off for the team that conceded; a ball leaving the field is dropped in; penalties (illegal
defender, leaving the field, ball holding, optionally pushing) take a robot off the field for
30 s, after which it comes back at the side line at the halfway line.
"""
from __future__ import annotations

import math

import numpy as np

from ..representations import GAME_STATES

INITIAL, READY, SET, PLAYING, FINISHED = range(5)
TEAMS = ("blue", "red")

# Legal kick-off positions (team frame, own goal at -x) by player number, used when a robot is
# still out of position at the end of READY. The kicking team may enter the centre circle.
KICKOFF_POSITIONS = {
    True: {1: (-2550.0, 0.0), 2: (-250.0, 0.0), 3: (-1000.0, 800.0), 4: (-1000.0, -800.0)},
    False: {1: (-2550.0, 0.0), 2: (-1000.0, 0.0), 3: (-1500.0, 800.0), 4: (-1500.0, -800.0)},
}


class GameController:
    """World-level referee; `update()` runs first in every cognition frame."""

    def __init__(self, sim, state: str = "_initial", auto: bool = True, half: int = 1) -> None:
        self.sim = sim
        self.rules = sim.profile.rules
        self.state = GAME_STATES.index(state)
        self.auto = auto
        self.half = half
        self.score = [0, 0]
        self.kickoff_team = 0 if half == 1 else 1
        self.state_start_ms = 0
        self.half_elapsed_ms = 0
        n = sim.world.robots
        self.penalty_end = np.zeros(n, dtype=np.int64)      # 0: not penalised
        self.penalty_kind = [""] * n
        self.still_ms = 0
        self.finished = False

    # ---------------------------------------------------------------- queries
    def side(self, team: int) -> int:
        """+1 when `team` attacks +x (blue in the first half)."""
        blue = 1 if self.half == 1 else -1
        return blue if team == 0 else -blue

    def secs_remaining(self) -> float:
        return max(0.0, self.rules.half_seconds - self.half_elapsed_ms / 1000.0)

    def penalized(self) -> np.ndarray:
        return self.penalty_end > 0

    def state_name(self) -> str:
        return GAME_STATES[self.state].lstrip("_")

    # ---------------------------------------------------------------- commands (API, IDE)
    def set_state(self, state: str, kickoff_team: int | None = None) -> None:
        if kickoff_team is not None:
            self.kickoff_team = kickoff_team
        self._enter(GAME_STATES.index(state if state != "initial" else "_initial"))

    def penalize(self, robot: int, kind: str = "manual") -> None:
        sim = self.sim
        if self.penalty_end[robot] > 0:
            return
        self.penalty_end[robot] = sim.time_ms + self.rules.penalty_seconds * 1000
        self.penalty_kind[robot] = kind
        sim.world.park(robot)
        sim.event("penalty", robot=robot, penalty=kind)

    def unpenalize(self, robot: int) -> None:
        sim = self.sim
        world = sim.world
        self.penalty_end[robot] = 0
        team = int(world.team[robot])
        side = self.side(team)
        # At the side line at the halfway line, in the own half, on the side away from the ball.
        y = -math.copysign(world.field.half_width, world.ball[1] if world.ball[1] != 0 else 1.0)
        world.unpark(robot, -side * 300.0, y, math.copysign(math.pi / 2, -y))
        sim.event("unpenalized", robot=robot)

    # ---------------------------------------------------------------- the frame
    def update(self) -> None:
        sim = self.sim
        now = sim.time_ms
        for r in np.flatnonzero((self.penalty_end > 0) & (self.penalty_end <= now)):
            self.unpenalize(int(r))
        if self.state == PLAYING:
            self.half_elapsed_ms += sim.profile.timing.frame_ms
        if not self.auto:
            return
        in_state = now - self.state_start_ms
        r = self.rules
        if self.state == INITIAL and in_state >= r.initial_seconds * 1000:
            self._enter(READY)
        elif self.state == READY:
            if in_state >= r.ready_seconds * 1000 or (in_state >= 5000 and self._all_still()):
                self._place_late_robots()
                self.sim.world.place_ball(0.0, 0.0)
                self._enter(SET)
        elif self.state == SET and in_state >= r.set_seconds * 1000:
            self._enter(PLAYING)
        elif self.state == PLAYING and self.half_elapsed_ms >= r.half_seconds * 1000:
            if self.half < r.halves:
                self.half += 1
                self.half_elapsed_ms = 0
                self.kickoff_team = 1
                sim.event("half", half=self.half)
                self._reset_for_kickoff()
                self._enter(INITIAL)
            else:
                self.finished = True
                self._enter(FINISHED)

    def after_physics(self) -> None:
        """Goals, ball out and penalties, from the world after this frame's physics."""
        if self.state != PLAYING:
            return
        sim = self.sim
        world = sim.world
        f = world.field
        bx, by = world.ball[0], world.ball[1]
        radius = sim.profile.ball.radius
        if abs(bx) > f.half_length + radius and abs(by) < f.goal_half_width:
            scorer_side = 1 if bx > 0 else -1
            team = 0 if self.side(0) == scorer_side else 1
            self.score[team] += 1
            touch = world.last_touch
            scorer = None
            if touch >= 0:
                scorer = {"team": TEAMS[int(world.team[touch])], "number": int(world.number[touch])}
            sim.event("goal", team=TEAMS[team], scorer=scorer,
                      own_goal=bool(touch >= 0 and int(world.team[touch]) != team), score=list(self.score))
            self.kickoff_team = 1 - team
            self._reset_for_kickoff()
            if self.auto:
                self._enter(READY)
            return
        if not f.spec.borders and not f.inside(np.array(bx), np.array(by), radius):
            self._drop_in(bx, by)
        self._penalties()

    # ---------------------------------------------------------------- rules
    def _penalties(self) -> None:
        sim, r = self.sim, self.rules
        world = sim.world
        now = sim.time_ms
        f = world.field
        on = ~world.removed
        x, y = world.pose[:, 0], world.pose[:, 1]
        if r.leaving_field:
            out = on & ~f.inside(x, y, r.leaving_margin)
            for rb in np.flatnonzero(out):
                self.penalize(int(rb), "leaving_field")
        if r.illegal_defender:
            own_goal = np.array([-self.side(int(t)) for t in world.team])
            inside = on & (world.number != 1) & f.in_penalty_area(x, y, own_goal)
            for rb in np.flatnonzero(inside & ~world.removed):
                self.penalize(int(rb), "illegal_defender")
        if r.ball_holding and world.holder >= 0 and now - world.hold_start_ms > r.ball_holding_seconds * 1000:
            self.penalize(int(world.holder), "ball_holding")
        if r.pushing:
            for rb in np.flatnonzero(on & (world.contact_ms > r.pushing_seconds * 1000)):
                world.contact_ms[rb] = 0
                self.penalize(int(rb), "pushing")

    def _drop_in(self, bx: float, by: float) -> None:
        """Drop-in: 1 m from where the ball left, towards the goal of the team that touched it last,
        on the throw-in line 200 mm inside the side line."""
        sim = self.sim
        world = sim.world
        f = world.field
        touch = world.last_touch
        toward = -self.side(int(world.team[touch])) if touch >= 0 else (-1.0 if bx > 0 else 1.0)
        x = float(np.clip(bx + 1000.0 * toward, -(f.half_length - 900.0), f.half_length - 900.0))
        y = math.copysign(f.half_width - 200.0, by if by != 0 else 1.0)
        world.place_ball(x, y)
        sim.event("ball_out", team=TEAMS[int(world.team[touch])] if touch >= 0 else None,
                  x=round(x, 1), y=round(y, 1))

    def _all_still(self) -> bool:
        world = self.sim.world
        moving = np.hypot(world.velocity[:, 0], world.velocity[:, 1]) > 20.0
        if (moving & ~world.removed).any():
            self.still_ms = 0
            return False
        self.still_ms += self.sim.profile.timing.frame_ms
        return self.still_ms >= 1000

    def _place_late_robots(self) -> None:
        """Robots not in a legal position at the end of READY are placed by hand."""
        world = self.sim.world
        f = world.field
        for rb in range(world.robots):
            if world.removed[rb]:
                continue
            team = int(world.team[rb])
            side = self.side(team)
            x, y = side * world.pose[rb, 0], side * world.pose[rb, 1]   # team frame
            kicking = team == self.kickoff_team
            legal = x < -50.0 and abs(y) < f.half_width and abs(x) < f.half_length
            if not kicking and math.hypot(x, y) < f.spec.centre_circle_radius + 150.0:
                legal = False
            if world.number[rb] != 1 and f.in_penalty_area(np.array(x), np.array(y), np.array(-1.0)):
                legal = False
            if not legal:
                px, py = KICKOFF_POSITIONS[kicking][int(world.number[rb])]
                world.place_robot(rb, side * px, side * py, 0.0 if side > 0 else math.pi)
                self.sim.event("placed", robot=rb)

    def _reset_for_kickoff(self) -> None:
        self.sim.world.place_ball(0.0, 0.0)

    def _enter(self, state: int) -> None:
        self.state = state
        self.state_start_ms = self.sim.time_ms
        self.still_ms = 0
        self.sim.event("state", state=self.state_name(), half=self.half,
                       kickoff=TEAMS[self.kickoff_team])

    # ---------------------------------------------------------------- snapshots
    def snapshot(self) -> dict:
        return {"state": self.state, "auto": self.auto, "half": self.half, "score": list(self.score),
                "kickoff_team": self.kickoff_team, "state_start_ms": self.state_start_ms,
                "half_elapsed_ms": self.half_elapsed_ms, "penalty_end": self.penalty_end.copy(),
                "penalty_kind": list(self.penalty_kind), "still_ms": self.still_ms, "finished": self.finished}

    def restore(self, s: dict) -> None:
        self.state, self.auto, self.half = s["state"], s["auto"], s["half"]
        self.score = list(s["score"])
        self.kickoff_team, self.state_start_ms = s["kickoff_team"], s["state_start_ms"]
        self.half_elapsed_ms = s["half_elapsed_ms"]
        self.penalty_end[:] = s["penalty_end"]
        self.penalty_kind = list(s["penalty_kind"])
        self.still_ms, self.finished = s["still_ms"], s["finished"]
