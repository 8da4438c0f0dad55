"""`xabsl sim`: play a game of two XABSL teams in the bundled simulation.

    xabsl sim AGENTS_FILE [--agent A] [--vs AGENTS_FILE] [--vs-agent B]
              [--seconds S | --full-game] [--seed N] [--profile aibo]
              [--solution MODULE=NAME ...] [--log FILE] [--log-every K] [--log-particles] [--json]
    xabsl sim --list-solutions

The first behavior plays as team blue, the `--vs` behavior as red (default: the bundled ball
chaser). On a terminal a progress bar runs; the result names the score, the goals with time and
scorer, the penalties, possession and the speed. Exit status: 0 after a game, 1 when a behavior
has errors (printed as `xabsl check` prints them), 2 for usage errors.
"""
from __future__ import annotations

import argparse
import gzip
import json
import sys
import time
from pathlib import Path

from ..cli import EXIT_ERRORS, EXIT_OK, EXIT_USAGE

BALL_CHASER = Path(__file__).resolve().parents[2] / "examples" / "behaviors" / "ball_chaser" / "agents.xabsl"


def register(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "sim", help="play a game in the bundled soccer simulation",
        description="Play a game of two XABSL teams in the bundled soccer simulation (AIBO profile).")
    p.add_argument("agents_file", metavar="AGENTS_FILE", type=Path, nargs="?",
                   help="the behavior of team blue (an agents file or its directory)")
    p.add_argument("--agent", help="agent of team blue (default: the first)")
    p.add_argument("--vs", metavar="AGENTS_FILE", type=Path, default=None,
                   help="the behavior of team red (default: the bundled ball chaser)")
    p.add_argument("--vs-agent", help="agent of team red (default: the first)")
    length = p.add_mutually_exclusive_group()
    length.add_argument("--seconds", type=float, default=None, help="simulated seconds to play (default 60)")
    length.add_argument("--full-game", action="store_true", help="two full halves")
    p.add_argument("--seed", type=int, default=1, help="master seed (default 1)")
    p.add_argument("--profile", default="aibo", help="simulation profile (default aibo)")
    p.add_argument("--solution", action="append", default=[], metavar="MODULE=NAME",
                   help="module solution for every robot, e.g. ball_model=oracle (repeatable)")
    p.add_argument("--players", type=int, default=4, help="players per team (default 4)")
    p.add_argument("--log", type=Path, help="write the JSON Lines log (docs/sim-log.md) to this file "
                                            "(gzip-compressed when it ends in .gz)")
    p.add_argument("--log-every", type=int, default=1, metavar="K", help="log every K-th frame (default 1)")
    p.add_argument("--log-particles", action="store_true", help="log the ball models' particles, if any")
    p.add_argument("--json", action="store_true", help="print one JSON object with the result")
    p.add_argument("--list-solutions", action="store_true", help="list the modules and their solutions")
    p.set_defaults(handler=run)
    return p


def list_solutions(out) -> int:
    from .simulation import MODULES
    for m in MODULES:
        for i, s in enumerate(m.solutions):
            default = " (default)" if i == 0 else ""
            out.write(f"{m.name}={s.name}{default}: {s.description}\n")
    return EXIT_OK


def _solutions(items: list[str]) -> dict[str, str] | str:
    out = {}
    for item in items:
        module, sep, name = item.partition("=")
        if not sep or not module or not name:
            return f"--solution wants MODULE=NAME, got {item!r}"
        out[module] = name
    return out


def run(args, stdout=None, stderr=None) -> int:
    stdout = stdout or sys.stdout
    stderr = stderr or sys.stderr
    if args.list_solutions:
        return list_solutions(stdout)
    if args.agents_file is None:
        stderr.write("xabsl: error: give the behavior of team blue (AGENTS_FILE), or --list-solutions\n")
        return EXIT_USAGE
    solutions = _solutions(args.solution)
    if isinstance(solutions, str):
        stderr.write(f"xabsl: error: {solutions}\n")
        return EXIT_USAGE
    if args.log_every < 1:
        stderr.write("xabsl: error: --log-every must be at least 1\n")
        return EXIT_USAGE
    if args.seconds is not None and not 0 < args.seconds <= 36000:
        stderr.write("xabsl: error: --seconds must be between 0 and 36000\n")
        return EXIT_USAGE
    from .profiles import PROFILES
    if args.profile not in PROFILES:
        stderr.write(f"xabsl: error: --profile: no profile {args.profile!r} (profiles: {', '.join(sorted(PROFILES))})\n")
        return EXIT_USAGE
    from ..check_command import usable_root
    for path in [args.agents_file] + ([args.vs] if args.vs else []):
        problem = usable_root(path)
        if problem:
            stderr.write(f"xabsl: error: {problem}\n")
            return EXIT_USAGE
    from .robot.behavior_control.compiled_behavior import BehaviorError
    from .simulation import SimConfig, SimError, Simulation, TeamSetup

    vs = args.vs or BALL_CHASER
    config = SimConfig(blue=TeamSetup(args.agents_file, args.agent, args.players),
                       red=TeamSetup(vs, args.vs_agent, args.players),
                       seed=args.seed, profile=args.profile, solutions=solutions)
    try:
        sim = Simulation(config)
    except BehaviorError as e:
        stderr.write(e.render(relative_to=Path.cwd()) + "\n")
        return EXIT_ERRORS
    except SimError as e:
        stderr.write(f"xabsl: error: {e}\n")
        return EXIT_USAGE
    tracker = _Result(sim)
    sim.add_observer(tracker)
    log_stream = None
    if args.log:
        from .log import LogWriter
        try:
            # A name ending in .gz is written compressed (a full game shrinks about 15-fold).
            opener = gzip.open if args.log.suffix == ".gz" else open
            log_stream = opener(args.log, "wt", encoding="utf-8")
        except OSError as e:
            stderr.write(f"xabsl: error: cannot write {args.log}: {e.strerror or e}\n")
            return EXIT_USAGE
        sim.add_observer(LogWriter(log_stream, sim, args.log_every, args.log_particles))
    seconds = None if args.full_game else (args.seconds if args.seconds is not None else 60.0)
    total_ms = (sim.profile.rules.halves * (sim.profile.rules.half_seconds + 60) * 1000
                if seconds is None else int(seconds * 1000))
    start = time.perf_counter()
    try:
        _play(sim, seconds, total_ms, stderr)
    finally:
        if log_stream:
            log_stream.close()
    wall = time.perf_counter() - start
    result = tracker.result(wall)
    if args.json:
        stdout.write(json.dumps(result) + "\n")
    else:
        stdout.write(_text(result, args.log))
    return EXIT_OK


def _play(sim, seconds, total_ms: int, stderr) -> None:
    if not getattr(stderr, "isatty", lambda: False)():
        sim.run(seconds=seconds)
        return
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn
    with Progress(TextColumn("[bold]simulating"), BarColumn(), TextColumn("{task.fields[clock]}"),
                  TextColumn("{task.fields[score]}"), TimeRemainingColumn(),
                  console=_console(stderr), transient=True) as progress:
        task = progress.add_task("game", total=total_ms, clock="0:00", score="0:0")

        def tick(frames: int) -> None:
            if frames % 16 == 0:
                g = sim.game
                progress.update(task, completed=min(sim.time_ms, total_ms), clock=_clock(sim.time_ms),
                                score=f"blue {g.score[0]}:{g.score[1]} red")

        sim.run(seconds=seconds, progress=tick)


def _console(stream):
    from rich.console import Console
    return Console(file=stream)


def _clock(ms: int) -> str:
    s = ms // 1000
    return f"{s // 60}:{s % 60:02d}"


class _Result:
    """Collects goals, penalties and possession while the game runs."""

    def __init__(self, sim) -> None:
        self.sim = sim
        self.goals: list[dict] = []
        self.penalties: list[dict] = []
        self.possession_ms = [0, 0]

    def __call__(self, sim) -> None:
        for e in sim.events:
            if e["kind"] == "goal":
                self.goals.append({"t_ms": e["t_ms"], "team": e["team"], "scorer": e["scorer"],
                                   "own_goal": e.get("own_goal", False), "half": sim.game.half})
            elif e["kind"] == "penalty":
                self.penalties.append({"t_ms": e["t_ms"], "team": e["team"], "number": e["number"],
                                       "penalty": e["penalty"]})
        touch = sim.world.last_touch
        if touch >= 0 and sim.game.state == 3:
            self.possession_ms[int(sim.world.team[touch])] += sim.profile.timing.frame_ms

    def result(self, wall: float) -> dict:
        sim = self.sim
        total = sum(self.possession_ms) or 1
        sim_s = sim.time_ms / 1000.0
        return {"score": list(sim.game.score),
                "goals": self.goals,
                "penalties": self.penalties,
                "possession": [round(self.possession_ms[0] / total, 3), round(self.possession_ms[1] / total, 3)],
                "sim_seconds": sim_s, "wall_seconds": round(wall, 3),
                "speed": round(sim_s / wall, 1) if wall > 0 else None,
                "state_hash": sim.state_hash, "seed": sim.config.seed}


def _text(r: dict, log) -> str:
    lines = [f"blue {r['score'][0]} : {r['score'][1]} red"]
    for g in r["goals"]:
        own = " (own goal)" if g["own_goal"] else ""
        by = f" by {g['scorer']['team']} {g['scorer']['number']}" if g["scorer"] else ""
        lines.append(f"  goal  {_clock(g['t_ms'])}  {g['team']}{by}{own}")
    for p in r["penalties"]:
        lines.append(f"  penalty  {_clock(p['t_ms'])}  {p['team']} {p['number']}: {p['penalty'].replace('_', ' ')}")
    lines.append(f"possession: blue {r['possession'][0]:.0%}, red {r['possession'][1]:.0%}")
    lines.append(f"simulated {r['sim_seconds']:.1f} s in {r['wall_seconds']:.2f} s "
                 f"({r['speed']}x real time); state hash {r['state_hash'][:16]}")
    if log:
        lines.append(f"log: {log}")
    return "\n".join(lines) + "\n"
