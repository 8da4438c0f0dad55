"""A tournament from start to result: check the behaviors, schedule, run, summarize, gate.

    from xabsl.tournament import Entrant, TournamentConfig, run_tournament
    result = run_tournament(TournamentConfig(Entrant("examples/behaviors/ball_chaser"),
                                             Entrant("examples/behaviors/soccer", "soccer"),
                                             games=20, seconds=120))
    result["statistics"]["goal_difference"]      # B's mean goal difference and its 95 % interval

The result is the JSON document `xabsl tournament --out` writes (`docs/tournaments.md`).
"""
from __future__ import annotations

import json
import subprocess
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from xabsl import __version__

from .executors import OnDone, run_local, run_ray
from .games import Entrant, schedule
from .statistics import compare, summarize

if TYPE_CHECKING:
    from xabsl.sim.coverage import Coverage

SCHEMA = "xabsl-tournament/1"


class TournamentError(Exception):
    """A tournament that cannot be run or compared (clear message)."""


@dataclass(frozen=True)
class TournamentConfig:
    a: Entrant
    b: Entrant
    games: int
    seconds: float | None = 60.0      # None: full games
    seed_base: int = 1
    jobs: int = 1
    ray: bool = False
    address: str | None = None
    profile: str = "aibo"
    players: int = 4


def describe_entrant(entrant: Entrant, behaviors: dict | None = None) -> dict:
    """The entrant's behavior, agent and intermediate-code hash (raises BehaviorError)."""
    from xabsl.sim import compile_behavior

    compiled = compile_behavior(Path(entrant.behavior), entrant.agent)
    return {"behavior": entrant.behavior, "agent": compiled.agent, "ic_sha256": compiled.digest}


def git_revision(path: Path) -> dict | None:
    """The git commit of the repository holding `path`, and whether its tree has changes."""
    where = path if path.is_dir() else path.parent
    try:
        head = subprocess.run(["git", "-C", str(where), "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=10)
        if head.returncode != 0:
            return None
        status = subprocess.run(["git", "-C", str(where), "status", "--porcelain", "--untracked-files=no"],
                                capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return {"commit": head.stdout.strip(), "dirty": bool(status.stdout.strip())}


def run_tournament(config: TournamentConfig, on_done: OnDone | None = None,
                   against: dict | None = None, coverage: "Coverage | None" = None) -> dict:
    """Runs the games and returns the result document; with `against` (an earlier result), adds
    the regression check of B against it; with `coverage` (a `xabsl.sim.coverage.Coverage`),
    adds every game's counts to it."""
    a, b = describe_entrant(config.a), describe_entrant(config.b)
    try:
        specs = schedule(config.a, config.b, config.games, config.seed_base, config.seconds,
                         config.profile, config.players)
    except ValueError as e:
        raise TournamentError(str(e)) from None
    if against is not None:
        check_comparable(against, config)
    if coverage is not None:
        specs = [replace(s, coverage=True) for s in specs]
    if config.ray:
        records = run_ray(specs, config.address, config.jobs, on_done)
    else:
        records = run_local(specs, config.jobs, on_done)
    for record in records:
        counts = record.pop("coverage", None)
        if counts is not None:
            coverage.merge(counts)
    result = {
        "schema": SCHEMA, "xabsl_version": __version__,
        "git_revision": git_revision(Path(config.b.behavior).resolve()),
        "profile": config.profile, "players": config.players,
        "seconds": config.seconds, "full_game": config.seconds is None,
        "seed_base": config.seed_base, "seeds": sorted({s.seed for s in specs}),
        "a": a, "b": b,
        "executor": {"kind": "ray" if config.ray else "local", "jobs": config.jobs, "address": config.address},
        "statistics": summarize(records),
        "games": records,
    }
    if against is not None:
        result["against"] = compare(against["games"], records)
    return result


def load_result(path: Path) -> dict:
    """An earlier result document (raises TournamentError with the file's name)."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as e:
        raise TournamentError(f"cannot read {path}: {e.strerror or e}") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise TournamentError(f"{path}: not a tournament result (not JSON: {e})") from None
    if not isinstance(data, dict) or data.get("schema") != SCHEMA or not isinstance(data.get("games"), list):
        raise TournamentError(f"{path}: not a tournament result (schema {SCHEMA} expected)")
    for i, g in enumerate(data["games"]):
        if not isinstance(g, dict) or not {"seed", "goal_difference"} <= set(g):
            raise TournamentError(f"{path}: games[{i}] lacks `seed` or `goal_difference`")
    return data


def check_comparable(old: dict, config: TournamentConfig) -> None:
    """Games of another length or profile say nothing about a regression."""
    if old.get("seconds") != config.seconds or old.get("profile") != config.profile or \
            old.get("players", 4) != config.players:
        raise TournamentError(
            f"the earlier result played other games (seconds {old.get('seconds')}, profile {old.get('profile')}, "
            f"players {old.get('players')}); play the same length and profile to compare")
