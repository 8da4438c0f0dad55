"""Coverage counting: what a `CoverageRecorder` adds to a frame of the full 4 v 4 game.

    .venv/bin/python bench/coverage_speed.py [--seconds S]

The soccer example against the ball chaser in the C++ engine (the game of `xabsl sim`), played
twice from the same seed: without a recorder and with one observing every frame. Prints the
milliseconds per frame of both, the recorder's own microseconds per frame (timed around its
call), and the share of the frame it takes. Asserts nothing.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

from xabsl.sim import SimConfig, Simulation, TeamSetup
from xabsl.sim.coverage import CoverageRecorder

ROOT = Path(__file__).resolve().parents[1]
SOCCER = ROOT / "examples" / "behaviors" / "soccer" / "agents.xabsl"
CHASER = ROOT / "examples" / "behaviors" / "ball_chaser" / "agents.xabsl"


def game() -> Simulation:
    return Simulation(SimConfig(blue=TeamSetup(SOCCER, "soccer"), red=TeamSetup(CHASER), seed=1, game_state="playing"))


def frame_ms(seconds: float, observe) -> float:
    sim = game()
    if observe is not None:
        sim.add_observer(observe)
    start = time.process_time()
    frames = sim.run(seconds=seconds)
    return (time.process_time() - start) * 1000 / frames


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per game (default 60)")
    seconds = parser.parse_args().seconds
    recorder = CoverageRecorder()
    spent = [0.0]

    def timed(sim) -> None:
        start = time.process_time()
        recorder(sim)
        spent[0] += time.process_time() - start

    plain = frame_ms(seconds, None)
    counted = frame_ms(seconds, timed)
    own_us = spent[0] * 1e6 / recorder.until
    print(f"{seconds:g} s of the 4 v 4 game ({recorder.until} frames, 8 robots running XABSL)")
    print(f"  frame without coverage   {plain:7.3f} ms")
    print(f"  frame with coverage      {counted:7.3f} ms")
    print(f"  the recorder per frame   {own_us:7.1f} us ({own_us / 10 / plain:.1f} % of a frame)")


if __name__ == "__main__":
    main()
