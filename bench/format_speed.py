"""Formatter and model-diff speed.

Prints, as medians of several runs:
- `format_source` per file and per 1000 source lines, on the example soccer behavior and on a
  synthetic behavior the size of a real team's (bench/synthetic.py) — what `xabsl fmt`, the IDE's
  Format command and the language server's formatting pay per file;
- `diff_models` on the synthetic behavior against itself with one option edited (`xabsl diff`),
  and `diff_option` plus the merged graph of that option (what the IDE's Changes view adds to
  a graph update).

    python bench/format_speed.py [--runs N] [--options N]
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.synthetic import generate  # noqa: E402
from xabsl.compiler import compile_project  # noqa: E402
from xabsl.diff import diff_models, diff_option  # noqa: E402
from xabsl.diff.graph_merge import merged_option_graph  # noqa: E402
from xabsl.format import format_source  # noqa: E402

REPO = Path(__file__).resolve().parents[1]


def sources(root: Path) -> list[tuple[Path, str]]:
    return [(p, p.read_text()) for p in sorted(root.rglob("*.xabsl"))]


def format_all(files: list[tuple[Path, str]], runs: int) -> float:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        for path, text in files:
            format_source(text, path)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def report(name: str, files: list[tuple[Path, str]], runs: int) -> None:
    seconds = format_all(files, runs)
    lines = sum(text.count("\n") for _p, text in files)
    print(f"{name}: {len(files)} files, {lines} lines: {seconds * 1000:.1f} ms "
          f"({seconds / len(files) * 1000:.2f} ms per file, {seconds / lines * 1e6:.0f} ms per 1000 lines)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--options", type=int, default=60)
    args = parser.parse_args()
    format_source("option x { initial state a { action {} } }")  # grammar tables loaded
    report("soccer example", sources(REPO / "examples" / "behaviors" / "soccer"), args.runs)
    with tempfile.TemporaryDirectory() as tmp:
        root = generate(Path(tmp), args.options)
        report(f"synthetic ({args.options} options)", sources(root.parent), args.runs)
        before = compile_project(root).model
        option = next(iter(before.options.values()))
        path = option.file
        text = path.read_text()
        path.write_text(text.replace("initial state", "target state", 1) if "target state" not in text
                        else text.replace("target state", "state", 1))
        after = compile_project(root).model
        whole, one, merge = [], [], []
        for _ in range(args.runs):
            start = time.perf_counter()
            diff = diff_models(before, after)
            whole.append(time.perf_counter() - start)
            start = time.perf_counter()
            diff = diff_option(before, after, option.name)
            merged_option_graph(before, after, option.name, diff).dot()
            one.append(time.perf_counter() - start)
        print(f"diff_models, synthetic behavior, one option edited: {statistics.median(whole) * 1000:.1f} ms "
              f"({len(diff.changes)} change(s)); the IDE's Changes view of that option (diff_option and the "
              f"merged graph): {statistics.median(one) * 1000:.2f} ms")


if __name__ == "__main__":
    main()
