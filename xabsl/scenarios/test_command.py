"""`xabsl test [PATH ...]`: run scenario files and report their pass rates.

Every scenario is loaded and checked first (its keys, its behaviors, the states it names), so a
broken file stops the run before any game is played. Exit status: 0 when every scenario reaches
its pass rate, 1 when one does not (or a behavior has errors), 2 for a malformed scenario or
usage errors. With `--coverage FILE` the states and transitions every run visited, merged over
all seeds of all scenarios, go to FILE (xabsl.sim.coverage) and a summary ends the output.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..cli import EXIT_ERRORS, EXIT_OK, EXIT_USAGE


def register(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "test", help="run scenario tests in the simulation",
        description="Run scenario files (TOML, docs/scenarios.md) over their seeds and report pass rates.")
    p.add_argument("paths", metavar="PATH", type=Path, nargs="*",
                   help="scenario files, or directories with scenarios/ folders (default: .)")
    p.add_argument("--seeds", type=int, metavar="N", help="run only the first N seeds of each scenario")
    p.add_argument("--jobs", "-j", type=int, default=1, metavar="J", help="worker processes (default 1)")
    p.add_argument("--junit", type=Path, metavar="FILE", help="write a JUnit XML report to FILE")
    p.add_argument("--format", choices=("text", "json"), default="text", help="output format (default text)")
    p.add_argument("--coverage", type=Path, metavar="FILE",
                   help="write the states and transitions the runs visited to FILE (JSON, docs/scenarios.md)")
    p.set_defaults(handler=run)
    return p


def run(args, stdout=None, stderr=None) -> int:
    stdout = stdout or sys.stdout
    stderr = stderr or sys.stderr
    from xabsl.sim import BehaviorError
    from xabsl.sim.coverage import Coverage

    from .junit import write_junit
    from .runner import collect, prepare, run_scenario
    from .scenario import ScenarioError, load_scenario

    if args.seeds is not None and args.seeds < 1:
        stderr.write("xabsl: error: --seeds must be at least 1\n")
        return EXIT_USAGE
    if args.jobs < 1:
        stderr.write("xabsl: error: --jobs must be at least 1\n")
        return EXIT_USAGE
    if args.coverage and not args.coverage.resolve().parent.is_dir():
        stderr.write(f"xabsl: error: cannot write {args.coverage}: no directory {args.coverage.parent}\n")
        return EXIT_USAGE
    paths = args.paths or [Path(".")]
    files = collect(paths)
    if not files:
        stderr.write(f"xabsl: error: no scenario files in {', '.join(map(str, paths))} "
                     "(*.toml in a scenarios/ directory)\n")
        return EXIT_USAGE
    behaviors: dict = {}
    scenarios = []
    try:
        for f in files:
            scenario = load_scenario(f)
            prepare(scenario, behaviors)
            scenarios.append(scenario)
    except ScenarioError as e:
        stderr.write(f"xabsl: error: {e}\n")
        return EXIT_USAGE
    except BehaviorError as e:
        stderr.write(e.render(relative_to=Path.cwd()) + "\n")
        return EXIT_ERRORS
    total = sum(len(s.seeds[:args.seeds] if args.seeds else s.seeds) for s in scenarios)
    results = []
    with _progress(stderr, total) as advance:
        for scenario in scenarios:
            try:
                result = run_scenario(scenario, seeds=args.seeds, jobs=args.jobs, behaviors=behaviors,
                                      progress=lambda _seed, name=scenario.name: advance(name),
                                      coverage=args.coverage is not None)
            except ScenarioError as e:
                stderr.write(f"xabsl: error: {e}\n")
                return EXIT_USAGE
            results.append(result)
            if args.format == "text":
                report = result.report().replace("\n", "\n  ")
                stdout.write(f"{_shown(scenario.path)}\n  {report}\n")
                stdout.flush()
    failed = [r for r in results if not r.passed]
    if args.format == "json":
        stdout.write(json.dumps([_as_json(r) for r in results], indent=1) + "\n")
    else:
        stdout.write(f"{len(results)} scenarios: {len(results) - len(failed)} passed, {len(failed)} failed "
                     f"({sum(r.wall_seconds for r in results):.1f} s)\n")
    if args.junit:
        try:
            write_junit(args.junit, results, relative_to=Path.cwd())
        except OSError as e:
            stderr.write(f"xabsl: error: cannot write {args.junit}: {e.strerror or e}\n")
            return EXIT_USAGE
    if args.coverage:
        coverage = Coverage()
        for r in results:
            coverage.merge(r.coverage())
        try:
            coverage.write(args.coverage)
        except OSError as e:
            stderr.write(f"xabsl: error: cannot write {args.coverage}: {e.strerror or e}\n")
            return EXIT_USAGE
        if args.format == "text":
            stdout.write(coverage.summary(relative_to=Path.cwd()) + f"coverage: {args.coverage}\n")
    return EXIT_ERRORS if failed else EXIT_OK


def _shown(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _as_json(r) -> dict:
    s = r.scenario
    return {"file": _shown(s.path), "name": s.name, "passed": r.passed, "rate": r.rate, "pass_rate": s.pass_rate,
            "seeds": [{"seed": x.seed, "passed": x.passed, "sim_seconds": x.sim_seconds,
                       "checks": [{"name": c.name, "passed": c.passed, "at_s": c.at_s, "detail": c.detail}
                                  for c in x.checks]} for x in r.seeds]}


class _progress:
    """A rich progress bar over all seeds on a terminal (stderr); nothing otherwise."""

    def __init__(self, stream, total: int) -> None:
        self.stream, self.total = stream, total
        self.bar = None

    def __enter__(self):
        if not getattr(self.stream, "isatty", lambda: False)():
            return lambda name: None
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn
        self.bar = Progress(TextColumn("[bold]scenarios"), BarColumn(), MofNCompleteColumn(),
                            TextColumn("{task.description}"), TimeRemainingColumn(),
                            console=Console(file=self.stream), transient=True)
        self.bar.start()
        task = self.bar.add_task("", total=self.total)
        return lambda name: self.bar.update(task, advance=1, description=name)

    def __exit__(self, *exc) -> None:
        if self.bar is not None:
            self.bar.stop()
