"""Helpers for the simulation tests: small set-ups with numpy controllers or the real engine."""
from __future__ import annotations

from pathlib import Path

import pytest

from xabsl.sim import SimConfig, Simulation, TeamSetup

ROOT = Path(__file__).resolve().parents[2]
SOCCER = ROOT / "examples" / "behaviors" / "soccer" / "agents.xabsl"
BALL_CHASER = ROOT / "examples" / "behaviors" / "ball_chaser" / "agents.xabsl"


def walkers(blue: int = 4, red: int = 4, **kw) -> Simulation:
    """A game of trivial numpy controllers (no engine): physics, perception, modeling, referee."""
    return Simulation(SimConfig(blue=TeamSetup(players=blue, controller="walk_to_ball"),
                                red=TeamSetup(players=red, controller="walk_to_ball") if red else None, **kw))


def idle(blue: int = 1, red: int = 0, **kw) -> Simulation:
    """Robots that stand still (for physics and perception measurements)."""
    sim = Simulation(SimConfig(blue=TeamSetup(players=blue, controller="stand"),
                               red=TeamSetup(players=red, controller="stand") if red else None, **kw))
    return sim


@pytest.fixture(scope="session")
def compiled_cache():
    """Compiled behaviors shared by the tests of one session (compiling takes a fraction of a second)."""
    return {}


def soccer_game(cache, seed: int = 1, **kw) -> Simulation:
    return Simulation(SimConfig(blue=TeamSetup(SOCCER, "soccer"), red=TeamSetup(BALL_CHASER), seed=seed, **kw),
                      behaviors=cache)
