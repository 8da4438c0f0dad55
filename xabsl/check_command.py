"""`xabsl check AGENTS_FILE [--format text|json] [--werror]`: report every problem of a behavior."""
from __future__ import annotations

import sys
from pathlib import Path

from .cli import EXIT_ERRORS, EXIT_OK, EXIT_USAGE
from .compiler.project import SOURCE_SUFFIXES
from .diagnostics import render_json, render_text, summary_line
from .gc_pause import paused_gc


def register(subparsers) -> None:
    p = subparsers.add_parser("check", help="check a behavior and report its problems",
                              description="Parse and check a behavior (its agents file and everything it includes).")
    p.add_argument("agents_file", metavar="AGENTS_FILE", type=Path, help="the behavior's root file (agents.xabsl)")
    p.add_argument("--format", choices=("text", "json"), default="text", help="output format (default: text)")
    p.add_argument("--werror", action="store_true", help="treat warnings as errors (exit 1 on warnings)")
    p.set_defaults(handler=run)


def usable_root(path: Path) -> str | None:
    """Why `path` cannot be a root file, or None when it can."""
    if path.is_dir():
        candidate = path / "agents.xabsl"
        return None if candidate.is_file() else f"{path} is a directory without agents.xabsl"
    if not path.name.endswith(SOURCE_SUFFIXES):
        return f"{path}: the root file must end in .xabsl or .yabsl"
    if not path.is_file():
        return f"{path}: no such file"
    try:
        path.open("rb").close()
    except OSError as e:
        return f"{path}: cannot read ({e.strerror})"
    return None


def resolve_root(path: Path) -> Path:
    return path / "agents.xabsl" if path.is_dir() else path


def run(args) -> int:
    with paused_gc():  # also while printing: the first collection after analysis scans everything
        return _check(args)


def _check(args) -> int:
    from .compiler import compile_project

    problem = usable_root(args.agents_file)
    if problem:
        print(f"xabsl: error: {problem}", file=sys.stderr)
        return EXIT_USAGE
    root = resolve_root(args.agents_file)
    result = compile_project(root)
    diags = result.diagnostics
    if args.format == "json":
        print(render_json(diags))
    else:
        base = root.resolve().parent
        for d in diags:
            print(render_text(d, result.sources.get, relative_to=base), end="\n\n", file=sys.stdout)
        print(summary_line(diags, len(result.sources)))
    if result.has_errors or (args.werror and diags):
        return EXIT_ERRORS
    return EXIT_OK
