"""Check speed on a synthetic behavior the size of a real team's (bench/synthetic.py).

Prints the median of
- a cold `xabsl check` process (a new Python process each run; the grammar table cache warm), and
- a warm re-check in a live Workspace after editing one option (what the editor does per keystroke),
  also for an option of the soccer example that many options call (an edit rebuilds only the edited
  option, whatever calls it),
with the phase times of one in-process check. Targets: cold <= 0.3 s, warm <= 30 ms.

    python bench/check_speed.py [--runs N] [--options N]
"""
from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.process_env import user_environment  # noqa: E402
from bench.synthetic import generate  # noqa: E402


def cold(root: Path, runs: int) -> list[float]:
    times = []
    env = user_environment()
    for _ in range(runs):
        start = time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "xabsl", "check", str(root)], capture_output=True, text=True,
                              env=env)
        times.append(time.perf_counter() - start)
        if proc.returncode != 0:
            raise SystemExit(f"check failed:\n{proc.stdout}{proc.stderr}")
    return times


def warm(root: Path, runs: int, option: Path, statement: str) -> list[float]:
    """Re-check times after typing `statement` (with the run's number) into the first action of
    `option`, as when typing there; each run must re-resolve that option only."""
    from xabsl.compiler.workspace import Workspace

    workspace = Workspace(root)
    workspace.analyze()
    text = option.read_text()
    anchor = text.index("action {") + len("action {")
    times = []
    for i in range(runs):
        edited = text[:anchor] + "\n      " + statement.format(i) + text[anchor:]
        start = time.perf_counter()
        workspace.set_buffer(option, edited)
        analysis = workspace.analyze()
        times.append(time.perf_counter() - start)
        assert not analysis.has_errors and analysis.reanalysed_options == {option.stem}, analysis.diagnostics
    return times


def phases(root: Path) -> dict[str, float]:
    from xabsl.compiler.checks import check_model
    from xabsl.compiler.project import ParseCache, load_project
    from xabsl.compiler.semantics import analyze

    t0 = time.perf_counter()
    project = load_project(root, ParseCache())
    t1 = time.perf_counter()
    semantic = analyze(project.files, project.root)
    t2 = time.perf_counter()
    check_model(semantic.model)
    t3 = time.perf_counter()
    return {"load+parse": t1 - t0, "semantics": t2 - t1, "flow checks": t3 - t2}


def main() -> None:
    parser = argparse.ArgumentParser(description="xabsl check speed")
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--options", type=int, default=120)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = generate(Path(tmp), args.options)
        lines = sum(len(p.read_text().splitlines()) for p in Path(tmp).rglob("*.xabsl"))
        files = len(list(Path(tmp).rglob("*.xabsl")))
        cold(root, 1)  # fills the grammar and bytecode caches, like any earlier run would have
        c = cold(root, args.runs)
        w = warm(root, args.runs * 3, root.parent / "Options" / "option_007.xabsl", "out.d0_0 = {};")
        p = phases(root)
    soccer = Path(__file__).resolve().parents[1] / "examples" / "behaviors" / "soccer"
    shared = soccer / "Options" / "go_to_point.xabsl"
    callers = sum("go_to_point" in f.read_text() for f in shared.parent.glob("*.xabsl")) - 1
    s = warm(soccer / "agents.xabsl", args.runs * 3, shared, "motion.walk_speed.x = {};")
    print(f"synthetic behavior: {args.options} options, {files} files, {lines} lines")
    print(f"cold `xabsl check` process: median {statistics.median(c) * 1000:.0f} ms "
          f"(min {min(c) * 1000:.0f}, max {max(c) * 1000:.0f}; target <= 300 ms)")
    print(f"warm re-check after editing one option: median {statistics.median(w) * 1000:.1f} ms "
          f"(min {min(w) * 1000:.1f}, max {max(w) * 1000:.1f}; target <= 30 ms)")
    print(f"soccer example, warm re-check after editing go_to_point (called by {callers} options): median "
          f"{statistics.median(s) * 1000:.1f} ms (min {min(s) * 1000:.1f}, max {max(s) * 1000:.1f})")
    print("in-process phases: " + ", ".join(f"{k} {v * 1000:.0f} ms" for k, v in p.items()))


if __name__ == "__main__":
    main()
