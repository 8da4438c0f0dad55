"""Engine speed: the C++ engine on tiny_soccer, a synthetic 120-option behavior and a behavior shaped like a real one.

Runs the `engine_bench` binary (built by scripts/cpp-build into build/cpp) which times
Engine::execute() alone in thread CPU time, best of 5, with the trace input model as host
(input functions are evaluated inside execute(), as on a robot). Also times the trace driver's
summary mode (`xabsl-run --summary`, wall clock) and the Python binding, and with `--callgrind`
counts instructions per tick with valgrind (stable on a busy machine): the whole driver, and
Engine::execute(), the input model and the summary checksum inside it. With `--profile`, where
the driver's time goes: perf's cpu-clock samples (no hardware counters needed), per part its CPU
time per tick and its share of one run, at hold 1, hold 30 and with inputs drawn only once.
Records, never asserts.

The synthetic behavior comes from bench/synthetic.py compiled with `xabsl compile`; if either
is missing, an equivalent 120-option intermediate code is generated directly. The realistic one
(102 options, 26 agents, the symbol mix of a real team's behavior) from bench/realistic_behavior.py.

    python bench/engine_speed.py [--ticks N] [--options N] [--callgrind] [--profile] [--reference-engine DIR]

With --reference-engine DIR (a folder with the reference engine's sources, Xabsl*.cpp and
Xabsl*.h, e.g. from the NaoTH or GermanTeam code releases), bench/reference_host.cpp is built
against them and run on the realistic behavior with the same input model and the same summary
checksum: the last tick's outputs must equal ours, then both drivers are timed side by side (CPU
time, best of 5) and their checksums over 200,000 ticks compared; with --callgrind, their
execute() is counted per tick. As a conformance check, tiny_soccer, the compiled synthetic
behavior, the bundled examples (every agent) and behaviors generated with 20 other seeds run in
both engines too, and their checksums are compared.
"""
from __future__ import annotations

import argparse
import os
import random
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BENCH = REPO / "build" / "cpp" / "engine_bench"
DRIVER = REPO / "build" / "cpp" / "xabsl-run"
TINY = REPO / "tests" / "fixtures" / "tiny_soccer" / "expected" / "tiny_soccer.ic"
REFERENCE_US_PER_TICK = 3.0  # the reference engine on a 120-option synthetic behavior
# The reference trace driver's summary mode on a real 102-option behavior (hold 1, hold 30), which
# the realistic benchmark behavior imitates: context for our driver's figures, not a measurement here.
REFERENCE_DRIVER_TICKS_PER_S = {1: 316_000, 30: 485_000}
CALLGRIND_TICKS = 20000
# Functions whose inclusive instruction counts are reported, by the label printed.
CALLGRIND_FUNCTIONS = {"execute()": "xabsl::Engine::execute(unsigned int)",
                       "input model": "xabsl::trace::RandomHost::beginTick(long)",
                       "checksum": "xabsl::trace::SummaryChecksum::fold("}
PROFILE_TICKS = 1_000_000
PROFILE_HZ = 10_000  # cpu-clock samples per second of CPU time
# The driver's parts for --profile, by the symbols they own (the first match names a symbol's part).
# run<0> and run<1> are the interpreter loops of decision trees and of state bodies (engine_impl.h).
PROFILE_PARTS = (("decision trees", ("Impl::run<0>",)), ("state bodies", ("Impl::run<1>",)),
                 ("engine, the rest", ("xabsl::Engine::",)), ("summary checksum", ("SummaryChecksum::",)),
                 ("input functions", ("InputState::",)),
                 ("input draws", ("drawDecimals", "drawWords", "RandomHost::beginTick")))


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


def _driver_rate(ic: Path, ticks: int, hold: int) -> tuple[float, float]:
    """ticks/s of `xabsl-run --summary`: its own wall-clock figure of the tick loop, and ticks per
    second of the process's CPU time (load included), which a busy machine disturbs far less."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run([str(DRIVER), "--ic", str(ic), "--ticks", str(ticks), "--hold", str(hold), "--summary"],
                         check=True, capture_output=True, text=True).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return float(re.search(r"ticks_per_s=([0-9.]+)", out).group(1)), ticks / max(cpu, 1e-9)


def _callgrind_per_tick(ic: Path, hold: int, work: Path) -> dict[str, float] | None:
    """Instructions per tick of the summary driver and of the functions in CALLGRIND_FUNCTIONS."""
    if not shutil.which("valgrind") or not shutil.which("callgrind_annotate"):
        return None
    profile = work / f"callgrind.{ic.stem}.{hold}"
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={profile}", str(DRIVER), "--ic", str(ic),
                    "--ticks", str(CALLGRIND_TICKS), "--hold", str(hold), "--summary"],
                   check=True, capture_output=True)
    report = subprocess.run(["callgrind_annotate", "--inclusive=yes", str(profile)], check=True,
                            capture_output=True, text=True).stdout
    counts: dict[str, float] = {}
    for line in report.splitlines():
        match = re.match(r"\s*([0-9,]+)\s+\(", line)
        if not match:
            continue
        n = int(match.group(1).replace(",", ""))
        if "PROGRAM TOTALS" in line:
            counts["driver total"] = n
        for label, function in CALLGRIND_FUNCTIONS.items():
            if function in line and label not in counts:
                counts[label] = n
    return {k: v / CALLGRIND_TICKS for k, v in counts.items()}


def _profile(ic: Path, hold: int, work: Path) -> dict[str, tuple[float, float]] | None:
    """Per part of PROFILE_PARTS (the rest as "other"): its share (%) of the summary driver's
    samples and its CPU time per tick (µs); None without a usable perf (not installed, or
    kernel.perf_event_paranoid forbids sampling)."""
    if not shutil.which("perf"):
        return None
    data = work / f"perf.{hold}.data"
    recorded = subprocess.run(["perf", "record", "-q", "-e", "cpu-clock", "-F", str(PROFILE_HZ), "-o", str(data),
                               str(DRIVER), "--ic", str(ic), "--ticks", str(PROFILE_TICKS), "--hold", str(hold),
                               "--summary"], capture_output=True)
    if recorded.returncode != 0:
        return None
    report = subprocess.run(["perf", "report", "-i", str(data), "--no-children", "--sort", "symbol",
                             "-F", "overhead,sample,symbol", "--stdio"], check=True, capture_output=True, text=True).stdout
    parts = {label: [0.0, 0] for label, _ in PROFILE_PARTS} | {"other": [0.0, 0]}
    for line in report.splitlines():
        match = re.match(r"\s*([0-9.]+)%\s+([0-9]+)\s+\[\.\]\s+(.*)", line)
        if not match:
            continue
        symbol = match.group(3)
        part = next((label for label, keys in PROFILE_PARTS if any(k in symbol for k in keys)), "other")
        parts[part][0] += float(match.group(1))
        parts[part][1] += int(match.group(2))
    return {label: (share, samples / PROFILE_HZ / PROFILE_TICKS * 1e6) for label, (share, samples) in parts.items()}


def _output_values(line: str) -> dict[str, float]:
    """name -> value of a trace line's OUT field; enumerated values as their element index."""
    values = {}
    for item in line.rsplit("|", 1)[1].split():
        name, value = item.split("=", 1)
        if value.startswith("#"):
            values[name] = float(value[1:])
        elif ".v" in value and not value[0].isdigit() and value[0] != "-":
            values[name] = float(value.rsplit(".v", 1)[1])  # the benchmark's elements are E.vN, value N
        else:
            values[name] = float(value)
    return values


def _compiled_examples(work: Path) -> list[tuple[str, Path, Path, str | None]]:
    """The bundled example behaviors compiled by our compiler, one case per agent."""
    env = dict(os.environ, PYTHONPATH=str(REPO), SKBUILD_EDITABLE_VERBOSE="0")
    cases = []
    for example, agents in (("soccer", ("soccer", "passing_challenge")), ("ball_chaser", (None,))):
        ic, syms = work / f"{example}.ic", work / f"{example}.syms"
        compiled = subprocess.run([sys.executable, "-m", "xabsl", "compile",
                                   str(REPO / "examples" / "behaviors" / example / "agents.xabsl"), "-o", str(ic),
                                   "--symbol-table", str(syms)], env=env, capture_output=True, text=True)
        if compiled.returncode == 0:
            cases += [(f"{example} {agent or ''}".strip(), ic, syms, agent) for agent in agents]
    return cases


def _compare_checksums(host: Path, work: Path, behaviors: list[tuple[str, Path, Path, str | None]],
                       ticks: int = 50000) -> None:
    """Conformance: the summary checksums of both engines on `behaviors` and on behaviors
    generated with 20 other seeds, at hold 1 and 5."""
    from realistic_behavior import write_realistic_behavior
    cases = list(behaviors) + [(f"seed {seed}", *write_realistic_behavior(work / f"seed{seed}", seed=seed), None)
                               for seed in range(1, 21)]
    differing = []
    for label, ic, syms, agent in cases:
        for hold in (1, 5):
            theirs = subprocess.run([str(host), str(ic), str(syms), str(ticks), str(hold), *([agent] if agent else [])],
                                    check=True, capture_output=True, text=True).stdout
            ours = subprocess.run([str(DRIVER), "--ic", str(ic), "--syms", str(syms), "--ticks", str(ticks), "--hold",
                                   str(hold), "--summary", *(["--agent", agent] if agent else [])],
                                  check=True, capture_output=True, text=True).stdout
            if re.search(r"checksum=(\w+)", theirs).group(1) != re.search(r"checksum=(\w+)", ours).group(1):
                differing.append(f"{label} hold {hold}")
    print(f"  {', '.join(label for label, *_ in behaviors)} and 20 behaviors generated with seeds 1-20, {ticks:,} "
          f"ticks at hold 1 and 5: " + ("the same checksums" if not differing else
                                        "CHECKSUMS DIFFER: " + ", ".join(differing)))


def _compare_with_reference(source: Path, ic: Path, work: Path, callgrind: bool,
                            others: list[tuple[str, Path, Path, str | None]]) -> None:
    """Builds bench/reference_host.cpp against the reference engine in `source` and compares."""
    host = work / "reference_host"
    sources = sorted(str(p) for p in source.glob("Xabsl*.cpp"))
    if not sources:
        print(f"  no Xabsl*.cpp in {source}")
        return
    subprocess.run(["g++", "-std=c++17", "-O3", "-w", f"-I{source}", str(REPO / "bench" / "reference_host.cpp"),
                    *sources, "-o", str(host)], check=True)
    syms = ic.with_suffix(".syms")
    ticks = 5000
    theirs = subprocess.run([str(host), str(ic), str(syms), str(ticks), "1"], check=True, capture_output=True,
                            text=True).stdout.splitlines()[0]
    ours = subprocess.run([str(DRIVER), "--ic", str(ic), "--ticks", str(ticks)], check=True, capture_output=True,
                          text=True).stdout.splitlines()[-1]
    if _output_values(theirs) != _output_values(ours):
        print(f"  the reference engine's outputs after {ticks} ticks differ from ours: not compared")
        return
    print(f"reference engine from {source} (same outputs after {ticks} ticks); both drivers fold the summary "
          "checksum every tick:")
    _compare_checksums(host, work, others)
    for hold in (1, 30):
        best, checksums = {}, {}
        for _ in range(5):
            for name, cmd in (("reference", [str(host), str(ic), str(syms), "200000", str(hold)]),
                              ("ours", [str(DRIVER), "--ic", str(ic), "--ticks", "200000", "--hold", str(hold), "--summary"])):
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
                best[name] = min(best.get(name, float("inf")), cpu)
                checksums[name] = re.search(r"checksum=([0-9a-f]+)", out).group(1)
        same = "same checksum" if checksums["reference"] == checksums["ours"] else \
            f"CHECKSUMS DIFFER: reference {checksums['reference']}, ours {checksums['ours']}"
        line = (f"  hold={hold:<3d} 200,000 ticks, {same}; ticks per CPU second: reference {200000 / best['reference']:,.0f}, "
                f"ours (xabsl-run --summary) {200000 / best['ours']:,.0f}, {best['reference'] / best['ours']:.2f}x")
        if callgrind and shutil.which("valgrind"):
            profile = work / f"callgrind.reference.{hold}"
            subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={profile}", str(host), str(ic),
                            str(syms), str(CALLGRIND_TICKS), str(hold)], check=True, capture_output=True)
            report = subprocess.run(["callgrind_annotate", "--inclusive=yes", str(profile)], check=True,
                                    capture_output=True, text=True).stdout
            theirs_execute = next((int(m.group(1).replace(",", "")) for m in
                                   (re.match(r"\s*([0-9,]+)\s+\(.*xabsl::Engine::execute\(\)", row)
                                    for row in report.splitlines()) if m), 0) / CALLGRIND_TICKS
            ours_execute = (_callgrind_per_tick(ic, hold, work) or {}).get("execute()", 0)
            if theirs_execute and ours_execute:
                line += (f"; execute() instructions per tick: reference {theirs_execute:,.0f}, ours "
                         f"{ours_execute:,.0f}, {theirs_execute / ours_execute:.2f}x fewer")
        print(line)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=50000)
    parser.add_argument("--options", type=int, default=120)
    parser.add_argument("--generated", action="store_true", help="use the directly generated IC, not the compiler")
    parser.add_argument("--callgrind", action="store_true", help="also count instructions per tick with valgrind")
    parser.add_argument("--profile", action="store_true", help="also show where the driver's time goes (perf)")
    parser.add_argument("--reference-engine", type=Path, metavar="DIR",
                        help="sources of the reference engine to build and compare with (see above)")
    args = parser.parse_args()
    bench = _ensure_bench()
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        synthetic = None if args.generated else _compiled_synthetic(work, args.options)
        source = "bench/synthetic.py + xabsl compile"
        if synthetic is None:
            synthetic, source = _generated_synthetic(work, args.options), "IC generated by bench/engine_speed.py"
        sys.path.insert(0, str(REPO / "bench"))
        from realistic_behavior import write_realistic_behavior
        realistic, _ = write_realistic_behavior(work / "realistic")
        cases = [("tiny_soccer soccer", TINY, "soccer"), ("tiny_soccer striker_test", TINY, "striker_test"),
                 (f"synthetic {args.options} options", synthetic[0], None),
                 ("realistic 102 options", realistic, None)]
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
                         if label.startswith("synthetic") else ""))
        print("trace driver, summary mode (xabsl-run --summary, 200,000 ticks):")
        for hold in (1, 30):
            wall, cpu = _driver_rate(realistic, 200000, hold)
            ref = REFERENCE_DRIVER_TICKS_PER_S[hold]
            print(f"  realistic 102 options hold={hold:<3d} {wall:>10,.0f} ticks/s wall clock, "
                  f"{cpu:,.0f} ticks per CPU second (load included); the reference driver on the real "
                  f"behavior: {ref:,}, {cpu / ref:.2f}x of it")
        if args.callgrind:
            print(f"instructions per tick (callgrind, {CALLGRIND_TICKS} ticks of xabsl-run --summary):")
            for hold in (1, 30):
                counts = _callgrind_per_tick(realistic, hold, work)
                if counts is None:
                    print("  valgrind is not installed")
                    break
                print(f"  realistic 102 options hold={hold:<3d} " + ", ".join(
                    f"{label} {counts.get(label, 0):,.0f}" for label in ("driver total", *CALLGRIND_FUNCTIONS)))
        if args.profile:
            print(f"where the driver's time goes (perf cpu-clock samples, {PROFILE_TICKS:,} ticks of xabsl-run --summary;"
                  " CPU time per tick and share):")
            # Inputs drawn once (a hold longer than the run) show what changing inputs cost.
            for hold, label in ((1, "hold=1  "), (30, "hold=30 "), (PROFILE_TICKS, "inputs drawn once")):
                parts = _profile(realistic, hold, work)
                if parts is None:
                    print("  perf is not installed or may not sample (kernel.perf_event_paranoid)")
                    break
                print(f"  realistic 102 options {label} " + ", ".join(
                    f"{part} {us:.2f} us ({share:.0f}%)" for part, (share, us) in parts.items()))
        if args.reference_engine:
            syms = TINY.with_suffix(".syms")
            others = [("tiny_soccer soccer", TINY, syms, "soccer"), ("tiny_soccer striker_test", TINY, syms, "striker_test"),
                      (f"synthetic {args.options} options", *synthetic, None), *_compiled_examples(work)]
            _compare_with_reference(args.reference_engine, realistic, work, args.callgrind, others)
        for label, ic in (("tiny_soccer", TINY), (f"synthetic {args.options} options", synthetic[0])):
            rate = _python_binding_rate(ic, min(args.ticks, 20000))
            if rate is not None:
                print(f"  python binding {label:26s} {rate:>10,.0f} ticks/s (begin_tick + execute from Python)")


if __name__ == "__main__":
    main()
