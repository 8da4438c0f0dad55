"""A small tournament shared by the tournament tests (played once per session, in worker processes)."""
from __future__ import annotations

from pathlib import Path

import pytest

from xabsl.tournament import Entrant, TournamentConfig, run_tournament

ROOT = Path(__file__).resolve().parents[2]
SOCCER = ROOT / "examples" / "behaviors" / "soccer"
BALL_CHASER = ROOT / "examples" / "behaviors" / "ball_chaser"

# 60 s games: INITIAL, READY and SET take up to about 37 s, so every game has some PLAYING.
SMALL = TournamentConfig(Entrant(str(BALL_CHASER)), Entrant(str(SOCCER), "soccer"), games=4, seconds=60.0,
                         seed_base=5, jobs=2)


def without_wall_time(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_seconds"} for r in records]


@pytest.fixture(scope="session")
def small_result() -> dict:
    return run_tournament(SMALL)
