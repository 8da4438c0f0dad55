"""`xabsl doc`: write the documentation site of a behavior (editor plan, section 3).

    xabsl doc AGENTS_FILE -o DIR [--check] [--jobs N]

The output directory must be new, empty, or the output of an earlier `xabsl doc` (marked by
the `.xabsl-doc` file), so nothing of the user's is overwritten. A progress bar is drawn on
stderr when it is a terminal. With `--check`, every internal link and anchor of the written
site is verified.

Exit status: 0 success, 1 the behavior has errors (diagnostics on stderr) or `--check` found
broken links, 2 usage errors (bad arguments, unusable output directory, Graphviz missing); an
internal error (a bug of the generator) escapes to the CLI, which reports it with status 70.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TextIO

from xabsl.cli import EXIT_ERRORS, EXIT_OK, EXIT_USAGE


def register(subparsers) -> argparse.ArgumentParser:
    """Add the `doc` subcommand to an argparse subparsers object; it dispatches to `run`."""
    p = subparsers.add_parser(
        "doc", help="write the HTML documentation of a behavior",
        description="Write a static HTML documentation site (agents, options with state-machine "
                    "and decision-tree graphs, symbols, basic behaviors, sources, search).")
    p.add_argument("agents_file", metavar="AGENTS_FILE", type=Path,
                   help="the agents file (root of the compilation)")
    p.add_argument("-o", "--output", metavar="DIR", type=Path, required=True,
                   help="output directory: new, empty, or a previous output of xabsl doc")
    p.add_argument("--check", action="store_true",
                   help="verify every internal link and anchor of the site; exit 1 on broken ones")
    p.add_argument("--jobs", type=int, default=2, metavar="N",
                   help="Graphviz processes run in parallel (default: 2)")
    p.set_defaults(handler=run)
    return p


class ProgressBar:
    """A one-line progress bar on a terminal stream; does nothing when the stream is no tty."""

    WIDTH = 30

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.enabled = bool(getattr(stream, "isatty", lambda: False)())
        self._last = 0.0

    def __call__(self, done: int, total: int, what: str) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if done < total and now - self._last < 0.05:
            return
        self._last = now
        filled = int(self.WIDTH * done / total) if total else self.WIDTH
        bar = "#" * filled + "-" * (self.WIDTH - filled)
        self.stream.write(f"\r[{bar}] {done}/{total} {what[:40]:<40}")
        self.stream.flush()

    def finish(self) -> None:
        """Clear the bar line."""
        if self.enabled:
            self.stream.write("\r" + " " * (self.WIDTH + 55) + "\r")
            self.stream.flush()


def run(args, stdout: TextIO | None = None, stderr: TextIO | None = None) -> int:
    """Run `xabsl doc` with parsed arguments; returns the exit status."""
    stdout = stdout or sys.stdout
    stderr = stderr or sys.stderr
    from xabsl import diagnostics as D
    from xabsl.check_command import resolve_root, usable_root

    problem = usable_root(args.agents_file)
    if problem:
        stderr.write(f"xabsl: error: {problem}\n")
        return EXIT_USAGE
    if getattr(args, "jobs", 2) < 1:
        stderr.write("xabsl: error: --jobs must be at least 1\n")
        return EXIT_USAGE
    from .output import OutputDirectoryError, check_output_dir
    out: Path = args.output
    try:
        check_output_dir(out)
    except OutputDirectoryError as e:
        stderr.write(f"xabsl: error: {e}\n")
        return EXIT_USAGE

    agents_file = resolve_root(args.agents_file)
    base = agents_file.resolve().parent
    from xabsl.compiler import compile_project
    result = compile_project(agents_file)
    diagnostics = D.sorted_diagnostics(result.diagnostics)
    for d in diagnostics:
        stderr.write(D.render_text(d, result.sources.get, relative_to=base) + "\n\n")
    if result.has_errors:
        stderr.write(D.summary_line(diagnostics, len(result.sources)) + "\n")
        stderr.write("xabsl: error: the behavior has errors; no documentation written\n")
        return EXIT_ERRORS

    from xabsl.compiler.graphs import GraphvizMissing
    from . import generate_site
    from .linkcheck import check_links
    progress = ProgressBar(stderr)
    started = time.perf_counter()
    try:
        files = generate_site(result.model, out, result.sources, progress=progress,
                              jobs=getattr(args, "jobs", 2))
    except (GraphvizMissing, OutputDirectoryError) as e:
        stderr.write(f"xabsl: error: {e}\n")
        return EXIT_USAGE
    except OSError as e:
        stderr.write(f"xabsl: error: cannot write {out}: {e.strerror or e}\n")
        return EXIT_USAGE
    finally:   # also before the CLI's message for a bug of the generator
        progress.finish()
    pages = sum(1 for name in files if name.endswith(".html"))
    stderr.write(f"wrote {pages} pages to {out} in {time.perf_counter() - started:.2f} s\n")
    if getattr(args, "check", False):
        broken, checked = check_links(out)
        for link in broken:
            stderr.write(f"broken link: {link}\n")
        stderr.write(f"checked {checked} links: {len(broken)} broken\n")
        if broken:
            return EXIT_ERRORS
    return EXIT_OK


def main(argv: list[str] | None = None) -> int:
    """Stand-alone entry point (`python -m docs_gen.doc_command`)."""
    parser = argparse.ArgumentParser(prog="xabsl")
    sub = parser.add_subparsers(dest="command", required=True)
    register(sub)
    args = parser.parse_args(["doc", *(sys.argv[1:] if argv is None else argv)])
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
