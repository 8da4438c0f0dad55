"""The games of a tournament: the schedule of paired seeds and one game played to a record.

Each seed is played twice with the sides swapped: A as team blue and B as red, then B as blue and
A as red. Whatever luck a seed brings (noise, kick outcomes) falls on both behaviors alike, so the
difference between A and B shows with fewer games. `play_game` is a plain function of a
`GameSpec`, run in the calling process, in a worker process or as a Ray task alike; the record
depends only on the spec (not on where or when it ran), apart from `wall_seconds`.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

PLAYING = "playing"


@dataclass(frozen=True)
class Entrant:
    """One side of the tournament: a behavior (agents file) and its agent."""

    behavior: str           # path of the agents file (or its directory)
    agent: str | None = None


@dataclass(frozen=True)
class GameSpec:
    """Everything one game depends on."""

    index: int              # position in the schedule
    seed: int
    a_is_blue: bool
    a: Entrant
    b: Entrant
    seconds: float | None   # None: a full game (both halves)
    profile: str = "aibo"
    players: int = 4
    coverage: bool = False  # count the states and transitions the game visits (xabsl.sim.coverage)


def schedule(a: Entrant, b: Entrant, games: int, seed_base: int, seconds: float | None,
             profile: str = "aibo", players: int = 4) -> list[GameSpec]:
    """`games` games (an even number): seeds seed_base, seed_base + 1, ..., each played with A as
    blue and then with B as blue."""
    if games < 2 or games % 2:
        raise ValueError("the number of games must be even and at least 2 (each seed is played twice, "
                         "with the sides swapped)")
    return [GameSpec(index=2 * k + swap, seed=seed_base + k, a_is_blue=not swap, a=a, b=b, seconds=seconds,
                     profile=profile, players=players)
            for k in range(games // 2) for swap in (0, 1)]


_BEHAVIORS: dict = {}   # compiled behaviors, one cache per process (compiling takes a moment)


def play_game(spec: GameSpec) -> dict:
    """Plays one game and returns its record (JSON-ready; `docs/tournaments.md` lists the fields;
    with `spec.coverage` also `coverage`, the game's `Coverage`, which `run_tournament` takes out)."""
    from xabsl.sim import SimConfig, Simulation, TeamSetup
    from xabsl.sim.coverage import CoverageRecorder

    start = time.perf_counter()
    blue, red = (spec.a, spec.b) if spec.a_is_blue else (spec.b, spec.a)
    config = SimConfig(blue=TeamSetup(Path(blue.behavior), blue.agent, spec.players),
                       red=TeamSetup(Path(red.behavior), red.agent, spec.players),
                       seed=spec.seed, profile=spec.profile)
    sim = Simulation(config, behaviors=_BEHAVIORS)
    tally = _Tally("A" if spec.a_is_blue else "B")
    sim.add_observer(tally)
    recorder = CoverageRecorder() if spec.coverage else None
    if recorder is not None:
        sim.add_observer(recorder)
    sim.run(seconds=spec.seconds)
    score = sim.truth()["game"]["score"]
    goals = {tally.letter[0]: score[0], tally.letter[1]: score[1]}
    touched = sum(tally.possession_ms.values()) or 1
    diff = goals["B"] - goals["A"]
    record = {
        "game": spec.index, "seed": spec.seed, "blue": tally.letter[0],
        "goals": goals, "goal_difference": diff,
        "result": "B" if diff > 0 else ("A" if diff < 0 else "draw"),
        "possession": {k: round(v / touched, 4) for k, v in tally.possession_ms.items()},
        "penalties": tally.penalties, "goal_events": tally.goals,
        "sim_seconds": sim.time_ms / 1000.0, "state_hash": sim.state_hash,
        "wall_seconds": round(time.perf_counter() - start, 3),
    }
    if recorder is not None:
        record["coverage"] = recorder.coverage
    return record


class _Tally:
    """Observer: goals (with time and scorer), penalties and possession, by entrant letter."""

    def __init__(self, blue_letter: str) -> None:
        self.letter = (blue_letter, "B" if blue_letter == "A" else "A")     # by team index
        self.goals: list[dict] = []
        self.penalties = {"A": 0, "B": 0}
        self.possession_ms = {"A": 0, "B": 0}

    def __call__(self, sim) -> None:
        team_letter = {"blue": self.letter[0], "red": self.letter[1]}
        for e in sim.events:
            if e["kind"] == "goal":
                self.goals.append({"t_ms": e["t_ms"], "half": sim.game.half, "by": team_letter[e["team"]],
                                   "own_goal": bool(e.get("own_goal"))})
            elif e["kind"] == "penalty":
                self.penalties[team_letter[e["team"]]] += 1
        # Possession: the team that touched the ball last, while the ball is in play.
        touch = sim.world.last_touch
        if touch >= 0 and sim.game.state_name() == PLAYING:
            self.possession_ms[self.letter[int(sim.world.team[touch])]] += sim.profile.timing.frame_ms
