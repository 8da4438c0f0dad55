"""Simulation speed: simulated seconds per wall second on one core, and where a frame's time goes.

    .venv/bin/python bench/sim_speed.py [--seconds S]

P1: physics and percepts only, 4 v 4, trivial controllers: per frame every robot's sensing, its
    three perceptors and the world's physics steps, each robot walking a fixed circle (a constant
    walk target); no referee, modeling or behavior.
P1 full frame: the whole frame (referee, every module, messages, hash) with the trivial numpy
    controller `walk_to_ball` instead of an engine, for comparison.
P2: the full stack, 4 v 4: the soccer example against the ball chaser in the C++ engine, Kalman
    ball models.
P3: the same with the Rao-Blackwellised particle filter ball model (30 particles) on every robot.
Then the milliseconds per frame by module for P2, and the size of a logged game (JSON Lines),
measured on a logged stretch and scaled to a full game (2 x 10 min plus the READY and SET phases).
Prints figures; asserts nothing.
"""
from __future__ import annotations

import argparse
import gzip
import io
import time
from collections import defaultdict
from pathlib import Path

from xabsl.sim import SimConfig, Simulation, TeamSetup
from xabsl.sim.log import LogWriter

ROOT = Path(__file__).resolve().parents[1]
SOCCER = ROOT / "examples" / "behaviors" / "soccer" / "agents.xabsl"
CHASER = ROOT / "examples" / "behaviors" / "ball_chaser" / "agents.xabsl"


def p1_world_and_percepts(seconds: float) -> float:
    """P1 proper: sensing, the perceptors and the physics steps of every frame (see above)."""
    sim = p1()
    sim.run(seconds=2)
    sim.motion.target[:] = (200.0, 0.0, 0.6)     # the trivial controller: walk a circle
    perceptors = [m for m in sim.order if m.kind == "perception"]
    frames = int(seconds * 1000 / sim.profile.timing.frame_ms)
    start = time.process_time()
    for _ in range(frames):
        sim.sense()
        for module in perceptors:
            module.run()
        sim.world.advance(sim.motion, sim.time_ms)
        sim.time_ms += sim.profile.timing.frame_ms
    return seconds / (time.process_time() - start)


def p1() -> Simulation:
    return Simulation(SimConfig(blue=TeamSetup(controller="walk_to_ball"), red=TeamSetup(controller="walk_to_ball"),
                                seed=1, game_state="playing"))


def p2(ball_model: str = "kalman") -> Simulation:
    return Simulation(SimConfig(blue=TeamSetup(SOCCER, "soccer"), red=TeamSetup(CHASER), seed=1,
                                game_state="playing", solutions={"ball_model": ball_model}))


def p3() -> Simulation:
    return p2("rbpf")


def speed(sim: Simulation, seconds: float) -> float:
    sim.run(seconds=2)     # warm up
    start = time.process_time()
    sim.run(seconds=seconds)
    return seconds / (time.process_time() - start)


def breakdown(sim: Simulation, seconds: float) -> dict[str, float]:
    """ms per frame for each module, the physics steps and the rest of the frame."""
    spent: dict[str, float] = defaultdict(float)
    for module in sim.order:
        run = module.run

        def timed(run=run, name=module.name):
            t = time.perf_counter()
            run()
            spent[name] += time.perf_counter() - t
        module.run = timed
    world_advance = sim.world.advance

    def physics(motion, t0):
        t = time.perf_counter()
        world_advance(motion, t0)
        spent["physics (4 steps)"] += time.perf_counter() - t
    sim.world.advance = physics
    frames = 0
    start = time.perf_counter()
    while frames * 32 < seconds * 1000:
        sim.step()
        frames += 1
    total = time.perf_counter() - start
    out = {k: v / frames * 1000 for k, v in spent.items()}
    out["rest (referee, sensing, messages, hash)"] = (total - sum(spent.values())) / frames * 1000
    out["total"] = total / frames * 1000
    return out


def log_size(seconds: float) -> tuple[float, float]:
    """Bytes of a full game's log (plain and gzip-compressed), scaled from a logged stretch."""
    sim = p2()
    stream = io.StringIO()
    sim.add_observer(LogWriter(stream, sim))
    sim.run(seconds=seconds)
    raw = stream.getvalue().encode()
    scale = (2 * 600 + 2 * 40) / seconds
    return len(raw) * scale, len(gzip.compress(raw, 6)) * scale


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--only", choices=("p1", "p1-frame", "p2", "p3"),
                    help="run just this benchmark (bench/sim_instructions.py counts its instructions)")
    args = ap.parse_args()
    if args.only:
        runs = {"p1": lambda: p1_world_and_percepts(args.seconds), "p1-frame": lambda: speed(p1(), args.seconds),
                "p2": lambda: speed(p2(), args.seconds), "p3": lambda: speed(p3(), args.seconds)}
        print(f"{args.only}: {runs[args.only]():.1f} x real time")
        return
    print(f"P1 physics + percepts, 4 v 4, trivial controllers: {p1_world_and_percepts(args.seconds):7.1f} x "
          f"real time (target >= 2000)")
    print(f"P1 full frame, 4 v 4, numpy controllers:           {speed(p1(), args.seconds):7.1f} x real time")
    print(f"P2 full stack, 4 v 4, XABSL in the engine, Kalman:  {speed(p2(), args.seconds):7.1f} x real time "
          f"(target >= 100)")
    print(f"P3 full stack, 4 v 4, XABSL in the engine, RBPF:    {speed(p3(), args.seconds):7.1f} x real time "
          f"(target >= 50)")
    for title, sim in (("P2", p2()), ("P3", p3())):
        print(f"{title} milliseconds per frame (32 ms of simulated time):")
        for name, ms in breakdown(sim, args.seconds / 2).items():
            print(f"  {name:42s} {ms:7.3f}")
    size, compressed = log_size(min(args.seconds, 30.0))
    print(f"log of a full game, every frame: about {size / 1e6:.0f} MB ({size / 1e6 / 20:.1f} MB with --log-every 20); "
          f"{compressed / 1e6:.1f} MB as .jsonl.gz")


if __name__ == "__main__":
    main()
