"""`xabsl compile`: check a behavior and write its intermediate code and companion files.

    xabsl compile AGENTS_FILE -o OUT.ic [--symbol-table F] [--model F] [--keywords F]
                  [--cpp-header F] [--format text|json]

With -o, OUT.ic.sha256 (the SHA-256 of OUT.ic in `sha256sum` format) is written beside it; the
engine's loader refuses code that does not match it.

Diagnostics are printed as by `xabsl check` (text: one rendered block per diagnostic on stderr,
then the summary line; json: the list of diagnostics on stdout). Nothing is written when there are
errors. Every output is generated in memory first and then written atomically (`xabsl.atomic`),
so a failed compile never leaves a half-written or changed output file.

Exit status: 0 success (also with warnings), 1 errors in the behavior, 2 usage errors, an
unreadable input file or an unwritable output; an internal error (a bug in a back end) gets the
CLI's internal-error status.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TextIO

from .. import diagnostics as D
from ..cli import EXIT_ERRORS, EXIT_OK, EXIT_USAGE
from ..gc_pause import paused_gc
from .outputs import OutputFiles, WriteFailed, generate, write


def register(subparsers) -> argparse.ArgumentParser:
    """Add the `compile` subcommand to an argparse subparsers object; it dispatches to `run`."""
    p = subparsers.add_parser(
        "compile", help="compile a behavior to intermediate code",
        description="Check a behavior and write its intermediate code; nothing is written "
                    "when there are errors.")
    p.add_argument("agents_file", metavar="AGENTS_FILE", type=Path,
                   help="the agents file (root of the compilation)")
    p.add_argument("-o", "--output", metavar="OUT.ic", type=Path,
                   help="write the intermediate code to this file")
    p.add_argument("--symbol-table", metavar="FILE", type=Path,
                   help="write the symbol table (.syms) to this file")
    p.add_argument("--model", metavar="FILE", type=Path,
                   help="write the JSON model (schema xabsl-model/1) to this file")
    p.add_argument("--keywords", metavar="FILE", type=Path,
                   help="write the keyword list for editors, merged with the file's old lines")
    p.add_argument("--cpp-header", metavar="FILE", type=Path,
                   help="write a C++17 header binding every symbol and basic behavior for a host "
                        "program (namespace: the file's stem)")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="how diagnostics are printed (default: text)")
    p.set_defaults(handler=run)
    return p


class _Progress:
    """Phase lines on stderr, only when stderr is a terminal (never in pipes, logs, tests)."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.enabled = bool(getattr(stream, "isatty", lambda: False)())
        self.start = time.perf_counter()

    def phase(self, text: str) -> None:
        if self.enabled:
            self.stream.write(f"[{time.perf_counter() - self.start:6.2f}s] {text}\n")
            self.stream.flush()


def _print_diagnostics(args, result, diagnostics: list, base: Path,
                       stdout: TextIO, stderr: TextIO) -> None:
    """As `xabsl check` prints them: json on stdout, or rendered blocks and the summary line."""
    diagnostics = D.sorted_diagnostics(diagnostics)
    if args.format == "json":
        stdout.write(D.render_json(diagnostics) + "\n")
        return
    for d in diagnostics:
        stderr.write(D.render_text(d, result.sources.get, relative_to=base) + "\n\n")
    stderr.write(D.summary_line(diagnostics, len(result.sources)) + "\n")


def run(args, stdout: TextIO | None = None, stderr: TextIO | None = None) -> int:
    """Run `xabsl compile` with parsed arguments; returns the exit status."""
    with paused_gc():
        return _run(args, stdout, stderr)


def _run(args, stdout: TextIO | None, stderr: TextIO | None) -> int:
    stdout = stdout or sys.stdout
    stderr = stderr or sys.stderr
    if not any([args.output, args.symbol_table, args.model, args.keywords, args.cpp_header]):
        stderr.write("xabsl: error: give at least one output (-o, --symbol-table, "
                     "--model, --keywords or --cpp-header)\n")
        return EXIT_USAGE
    from ..check_command import resolve_root, usable_root
    problem = usable_root(args.agents_file)
    if problem:
        stderr.write(f"xabsl: error: {problem}\n")
        return EXIT_USAGE
    agents_file = resolve_root(args.agents_file)
    base = agents_file.resolve().parent

    progress = _Progress(stderr)
    progress.phase(f"load and check {agents_file}")
    from . import compile_project   # the front end; imported late so `--help` stays fast
    result = compile_project(agents_file)
    diagnostics = list(result.diagnostics)
    model = result.model
    progress.phase(f"checked {len(result.sources)} files, {len(model.options)} options, "
                   f"{sum(len(o.states) for o in model.options.values())} states")
    if not result.has_errors and not model.agents and (args.output or args.cpp_header):
        # Intermediate code needs exactly one agents file (language spec 7.4): without an agent
        # the engine could load nothing it can run.
        diagnostics.append(D.error(D.NO_AGENTS, f"{agents_file.name} declares no agent, so there is no agents file "
                                   "to compile", None, 'declare one: `agent name("Title", root_option);`',
                                   file=agents_file))
    if result.has_errors or any(d.severity is D.Severity.ERROR for d in diagnostics):
        _print_diagnostics(args, result, diagnostics, base, stdout, stderr)
        return EXIT_ERRORS

    files = OutputFiles(args.output, args.symbol_table, args.model, args.keywords, args.cpp_header)
    artifacts = generate(model, files, diagnostics, progress.phase)   # a bug here is an internal error
    try:
        written = write(artifacts)
    except WriteFailed as e:
        _print_diagnostics(args, result, diagnostics, base, stdout, stderr)
        stderr.write(f"xabsl: error: {e}\n")
        return EXIT_USAGE
    progress.phase("wrote " + ", ".join(str(p) for p in written))
    _print_diagnostics(args, result, diagnostics, base, stdout, stderr)
    return EXIT_OK


def main(argv: list[str] | None = None) -> int:
    """Stand-alone entry point (`python -m xabsl.compiler.compile_command`), for tests and benches."""
    parser = argparse.ArgumentParser(prog="xabsl")
    sub = parser.add_subparsers(dest="command", required=True)
    register(sub)
    args = parser.parse_args(argv)
    return args.handler(args)


if __name__ == "__main__":
    sys.exit(main())
