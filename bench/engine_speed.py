"""Engine speed: ticks per second of the C++ engine on tiny_soccer and on a synthetic 120-option behavior.

Runs the `engine_bench` binary (built by scripts/cpp-build into build/cpp) which times
Engine::execute() alone in thread CPU time, best of 5, with the trace input model as host
(input functions are evaluated inside execute(), as on a robot). Also times the Python binding.
Records, never asserts. Target: >= 2x the reference engine, i.e. <= 1.5 us per tick for a
100-option behavior (reference: about 3 us).

The synthetic behavior comes from bench/synthetic.py compiled with `xabsl compile`; if either
is missing, an equivalent 120-option intermediate code is generated directly.

    python bench/engine_speed.py [--ticks N] [--options N]
"""
from __future__ import annotations

import argparse
import os
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BENCH = REPO / "build" / "cpp" / "engine_bench"
TINY = REPO / "runtime_cpp" / "tests" / "data" / "tiny_soccer" / "tiny_soccer.ic"
REFERENCE_US_PER_TICK = 3.0


def _ensure_bench() -> Path:
    if not (REPO / "build" / "cpp" / "build.ninja").exists():
        subprocess.run([str(REPO / "scripts" / "cpp-build")], check=True)
    subprocess.run(["cmake", "--build", str(REPO / "build" / "cpp"), "--target", "engine_bench"], check=True,
                   stdout=subprocess.DEVNULL)
    return BENCH


def _compiled_synthetic(work: Path, options: int) -> tuple[Path, Path] | None:
    """The synthetic source behavior compiled by our compiler, or None if either is unavailable."""
    if not (REPO / "bench" / "synthetic.py").exists():
        return None
    env = dict(os.environ, PYTHONPATH=str(REPO), SKBUILD_EDITABLE_VERBOSE="0")
    gen = subprocess.run([sys.executable, str(REPO / "bench" / "synthetic.py"), str(work / "src"), "--options",
                          str(options)], env=env, capture_output=True, text=True)
    if gen.returncode != 0:
        return None
    ic, syms = work / "synthetic.ic", work / "synthetic.syms"
    comp = subprocess.run([sys.executable, "-m", "xabsl", "compile", str(work / "src" / "agents.xabsl"), "-o", str(ic),
                           "--symbol-table", str(syms)], env=env, capture_output=True, text=True)
    return (ic, syms) if comp.returncode == 0 and ic.exists() else None


def _generated_synthetic(work: Path, options: int) -> tuple[Path, Path]:
    """A valid 120-option IC written directly (option i calls 2i+1 and 2i+2), with its .syms."""
    rng = random.Random(1)
    syms = [f"din in.d{k} -1000 1000" for k in range(40)] + [f"bin in.b{k}" for k in range(40)]
    syms += [f"dout out.d{k}" for k in range(10)] + [f"bb skill{k}\npd skill{k}.speed" for k in range(8)]
    lines = ["// Intermediate code for the agents of Synthetic", "", "0", "0", "", str(options)]
    lines += [f"o{i:03d} 2 d o{i:03d}.speed b o{i:03d}.hurry" for i in range(options)] + [""]
    for i in range(options):
        name = f"o{i:03d}"
        lines += ["3", "s0 n", "s1 n", "s2 n", "", "s0"]
        for j in range(3):
            kids = [c for c in (2 * i + 1, 2 * i + 2) if c < options][: 2 - j]  # s0 calls two, s1 one, s2 none
            skill = rng.randrange(8)
            acts = [f"d out.d{rng.randrange(10)}",
                    f"q p {name}.hurry * p {name}.speed v 2 d i in.d{rng.randrange(40)} 0 v 2"]
            for c in kids:
                acts += [f"o o{c:03d}", "2", f"d o{c:03d}.speed", f"+ p {name}.speed v {j}", f"b o{c:03d}.hurry",
                         f"i in.b{rng.randrange(40)} 0"]
            acts += [f"a skill{skill}", "1", f"d skill{skill}.speed", f"i in.d{rng.randrange(40)} 0"]
            lines += ["1" if j == 2 else "0", str(2 + len(kids))] + acts
            lines += ["i", f"& 2 i in.b{rng.randrange(40)} 0 > s v {rng.randrange(100, 3000)}", f"t s{(j + 1) % 3}",
                      "i", f"> i in.d{rng.randrange(40)} 0 v {rng.randrange(-800, 800)}", f"t s{(j + 2) % 3}",
                      f"t s{j}"]
        lines += ["", "", ""]
    lines += ["1", "synthetic o000"]
    ic, sy = work / "generated.ic", work / "generated.syms"
    ic.write_bytes(("\r\n".join(lines) + "\r\n").encode())
    sy.write_text("\n".join(syms) + "\n")
    return ic, sy


def _run_bench(bench: Path, ic: Path, ticks: int, hold: int, agent: str | None = None) -> dict[str, str]:
    cmd = [str(bench), "--ic", str(ic), "--ticks", str(ticks), "--hold", str(hold)]
    if agent:
        cmd += ["--agent", agent]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines()
    rows = [dict(kv.split("=", 1) for kv in line.split()) for line in out]
    return next(r for r in rows if r["record"] == "1"), next(r for r in rows if r["record"] == "0")


def _python_binding_rate(ic: Path, ticks: int) -> float | None:
    try:
        sys.path.insert(0, str(REPO))
        from xabsl.runtime import Engine
    except ImportError:
        return None
    e = Engine()
    e.use_random_host(ic.with_suffix(".syms").read_text(), 1, 1)
    if not e.load(ic.read_bytes().decode("latin-1")).ok:
        return None
    core = e._core
    start = time.process_time()
    for t in range(ticks):
        core.begin_tick(t)
        core.execute(33 * t)
    return ticks / (time.process_time() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=50000)
    parser.add_argument("--options", type=int, default=120)
    parser.add_argument("--generated", action="store_true", help="use the directly generated IC, not the compiler")
    args = parser.parse_args()
    bench = _ensure_bench()
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        synthetic = None if args.generated else _compiled_synthetic(work, args.options)
        source = "bench/synthetic.py + xabsl compile"
        if synthetic is None:
            synthetic, source = _generated_synthetic(work, args.options), "IC generated by bench/engine_speed.py"
        cases = [("tiny_soccer soccer", TINY, "soccer"), ("tiny_soccer striker_test", TINY, "striker_test"),
                 (f"synthetic {args.options} options", synthetic[0], None)]
        print(f"engine_speed: execute() only, thread CPU time, best of 5 x {args.ticks} ticks")
        print(f"  synthetic behavior: {source}")
        for label, ic, agent in cases:
            for hold in (1, 30):
                rec, norec = _run_bench(bench, ic, args.ticks, hold, agent)
                us = float(rec["execute_us_per_tick"])
                print(f"  {label:28s} hold={hold:<3d} active options/tick={float(rec['active_options_per_tick']):5.1f}"
                      f"  {float(rec['ticks_per_s']):>10,.0f} ticks/s ({us:.3f} us/tick; "
                      f"{float(norec['ticks_per_s']):,.0f} ticks/s without the activation tree)"
                      + (f"  vs reference ~{REFERENCE_US_PER_TICK} us: {REFERENCE_US_PER_TICK / us:.1f}x"
                         if agent is None else ""))
        for label, ic in (("tiny_soccer", TINY), (f"synthetic {args.options} options", synthetic[0])):
            rate = _python_binding_rate(ic, min(args.ticks, 20000))
            if rate is not None:
                print(f"  python binding {label:26s} {rate:>10,.0f} ticks/s (begin_tick + execute from Python)")


if __name__ == "__main__":
    main()
