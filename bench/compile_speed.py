"""Compile speed: `python -m xabsl compile` on the synthetic 10,000-line behavior, as a cold process.

Each run is a fresh interpreter (imports, parse, check, emit, atomic write), as a user or a build
system runs it. Prints every run's wall time, the median, and the in-process split of the phases
(front end vs. each back end) from one extra warm run. Records, never asserts; target <= 0.3 s.

    python bench/compile_speed.py [--runs N] [--options N] [--profile]

`--profile` prints the top functions of a cProfile run of the in-process compile.
"""
from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "bench"))

from process_env import user_environment  # noqa: E402


def _cold_runs(agents: Path, out: Path, runs: int) -> tuple[list[float], list[float]]:
    """(wall seconds, CPU seconds) per run. CPU time (user + system of the child) is the figure
    to compare on a busy machine; wall time is what a user waits."""
    env = user_environment(PYTHONPATH=str(REPO))
    command = [sys.executable, "-m", "xabsl", "compile", str(agents), "-o", str(out / "b.ic"),
               "--symbol-table", str(out / "b.syms")]
    wall, cpu = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        done = subprocess.run(command, env=env, capture_output=True, text=True)
        wall.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
        if done.returncode != 0:
            sys.exit(f"compile failed ({done.returncode}):\n{done.stderr}")
    return wall, cpu


def _phases(agents: Path) -> dict[str, float]:
    from xabsl.compiler import compile_project
    from xabsl.compiler.backends.ic import emit_ic
    from xabsl.compiler.backends.model_json import emit_model_json
    from xabsl.compiler.backends.symtab import emit_symtab

    t0 = time.perf_counter()
    result = compile_project(agents)
    t1 = time.perf_counter()
    emit_ic(result.model)
    t2 = time.perf_counter()
    emit_symtab(result.model)
    t3 = time.perf_counter()
    emit_model_json(result.model)
    t4 = time.perf_counter()
    return {"front end (load, parse, check)": t1 - t0, "emit_ic": t2 - t1,
            "emit_symtab": t3 - t2, "emit_model_json (not in the timed command)": t4 - t3}


def _startup() -> float:
    """Cost of a bare `python -c pass` plus importing the CLI (the floor of any cold run)."""
    env = user_environment(PYTHONPATH=str(REPO))
    times = []
    for _ in range(5):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", "import xabsl.cli"], env=env, check=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--options", type=int, default=120)
    parser.add_argument("--profile", action="store_true")
    args = parser.parse_args()

    from synthetic import generate

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        agents = generate(tmp / "behavior", options=args.options)
        lines = sum(p.read_text().count("\n") for p in agents.parent.rglob("*.xabsl"))
        out = tmp / "out"
        out.mkdir()
        _cold_runs(agents, out, 1)   # warm the file cache and the bytecode cache
        times, cpu = _cold_runs(agents, out, args.runs)
        ic_lines = (out / "b.ic").read_bytes().count(b"\r\n")
        print(f"synthetic behavior: {args.options} options, {lines} source lines -> {ic_lines} IC lines")
        print("cold `python -m xabsl compile -o --symbol-table` runs: "
              + " ".join(f"{t:.3f}" for t in times) + " s")
        print(f"median: {statistics.median(times):.3f} s wall, {statistics.median(cpu):.3f} s CPU"
              f"  (target <= 0.300 s)")
        print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} CPUs")
        print(f"interpreter start + `import xabsl.cli`: {_startup():.3f} s")
        for name, seconds in _phases(agents).items():
            print(f"  in-process {name}: {seconds:.3f} s")
        if args.profile:
            import cProfile
            import pstats

            from xabsl.compiler import compile_project
            from xabsl.compiler.backends.ic import emit_ic

            profile = cProfile.Profile()
            profile.enable()
            emit_ic(compile_project(agents).model)
            profile.disable()
            pstats.Stats(profile).sort_stats("cumulative").print_stats(25)


if __name__ == "__main__":
    main()
