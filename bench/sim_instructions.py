"""Instructions per simulated frame (callgrind), the figure that stays put on a noisy machine.

    .venv/bin/python bench/sim_instructions.py

Runs each simulation benchmark of bench/sim_speed.py under valgrind's callgrind twice, for two
lengths of simulated time, and divides the difference of the instruction counts by the difference
of the frames, so start-up (imports, compiling the behaviors, warm-up) drops out. Prints figures;
asserts nothing.
"""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
FRAME_MS = 32
RUNS = {"p1": "P1 physics + percepts, trivial controllers", "p1-frame": "P1 whole frame, numpy controllers",
        "p2": "P2 full stack, XABSL in the engine", "p3": "P3 full stack, RBPF ball model"}


def instructions(bench: str, seconds: float) -> int:
    with tempfile.TemporaryDirectory() as tmp:
        done = subprocess.run(
            ["valgrind", "--tool=callgrind", f"--callgrind-out-file={tmp}/out", sys.executable,
             str(HERE / "sim_speed.py"), "--only", bench, "--seconds", str(seconds)],
            capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{bench} failed under valgrind:\n{done.stdout}{done.stderr[-3000:]}")
    found = re.search(r"Collected : (\d+)", done.stderr)
    if not found:
        raise SystemExit(f"callgrind printed no instruction count:\n{done.stderr[-2000:]}")
    return int(found.group(1))


def main() -> None:
    if shutil.which("valgrind") is None:
        raise SystemExit("valgrind is not installed (Debian package valgrind)")
    short, long = 2.0, 6.0
    frames = (long - short) * 1000 / FRAME_MS
    for bench, title in RUNS.items():
        per_frame = (instructions(bench, long) - instructions(bench, short)) / frames
        print(f"{title:45s} {per_frame / 1000:8.1f} k instructions per frame")


if __name__ == "__main__":
    main()
