"""`xabsl fmt [PATH ...] [--check] [--diff]`: rewrite XABSL sources in the canonical layout.

A PATH is a source file or a directory (searched for `.xabsl` and `.yabsl` files, hidden
directories left out); the default is the current directory. Files are replaced atomically and
keep their encoding. A file that does not parse is left untouched and its syntax errors are
printed. With `--check` nothing is written and the files that would change are named; `--diff`
prints what would change as a unified diff instead. Exit status: 0 when nothing was (or would be)
wrong, 1 when a file does not parse or, with `--check`/`--diff`, would change, 2 for a path that
cannot be read or written, 70 when the formatter's own check finds a bug of it (that file is left
as it is, the others are formatted).
"""
from __future__ import annotations

import difflib
import sys
from pathlib import Path

from ..atomic import write_atomic
from ..cli import EXIT_ERRORS, EXIT_INTERNAL_ERROR, EXIT_OK, EXIT_USAGE
from ..compiler.project import SOURCE_SUFFIXES
from ..diagnostics import render_text
from ..source import SourceFile, decode
from . import LayoutMismatch, format_source


def register(subparsers) -> None:
    p = subparsers.add_parser("fmt", help="format sources in the canonical layout",
                              description="Rewrite XABSL sources in the canonical layout (whitespace only; "
                                          "comments are kept and the compiled code does not change).")
    p.add_argument("paths", metavar="PATH", nargs="*", type=Path,
                   help="source files or directories (default: the current directory)")
    p.add_argument("--check", action="store_true",
                   help="write nothing; exit 1 if a file would change (for CI)")
    p.add_argument("--diff", action="store_true", help="write nothing; print the changes as a unified diff")
    p.set_defaults(handler=run)


def source_files(paths: list[Path]) -> tuple[list[Path], list[str]]:
    """The source files named by `paths` (directories searched), and a problem per unusable path."""
    files: list[Path] = []
    problems: list[str] = []
    for path in paths:
        if path.is_dir():
            files.extend(sorted(p for p in path.rglob("*") if p.is_file() and p.name.endswith(SOURCE_SUFFIXES)
                                and not any(part.startswith(".") for part in p.relative_to(path).parts)))
        elif path.is_file():
            files.append(path)
        else:
            problems.append(f"{path}: no such file or directory")
    return files, problems


def run(args) -> int:
    files, problems = source_files(args.paths or [Path(".")])
    for problem in problems:
        print(f"xabsl: error: {problem}", file=sys.stderr)
    if problems:
        return EXIT_USAGE
    status = EXIT_OK
    counts = {"changed": 0, "unchanged": 0, "failed": 0, "unusable": 0, "internal": 0}
    for path in files:
        outcome = _format_file(path, args)
        counts[outcome] += 1
        if outcome == "internal":
            status = EXIT_INTERNAL_ERROR
        elif outcome == "unusable":
            status = max(status, EXIT_USAGE)
        elif outcome == "failed" or (outcome == "changed" and (args.check or args.diff)):
            status = max(status, EXIT_ERRORS)
    verb = "would be reformatted" if args.check or args.diff else "reformatted"
    summary = f"{_files(counts['changed'])} {verb}, {counts['unchanged']} unchanged"
    not_formatted = counts["failed"] + counts["unusable"] + counts["internal"]
    if not_formatted:
        summary += f", {_files(not_formatted)} not formatted"
    print(summary, file=sys.stderr)
    return status


def _files(n: int) -> str:
    return f"{n} file" + ("" if n == 1 else "s")


def _format_file(path: Path, args) -> str:
    try:
        text, encoding = decode(path.read_bytes())
    except OSError as e:
        print(f"xabsl: error: {path}: cannot read ({e.strerror})", file=sys.stderr)
        return "unusable"
    try:
        result = format_source(text, path)
    except LayoutMismatch as e:   # the formatter's check of its own output: a bug, not the file's fault
        print(f"xabsl: internal error: {path}: {type(e).__name__}: {e} (the file is left as it is)\n"
              "this is a bug in xabsl; please report it, with that file", file=sys.stderr)
        return "internal"
    if result.text is None:
        source = SourceFile(path, text, encoding)
        for diag in result.diagnostics:
            print(render_text(diag, lambda _file: source), end="\n\n", file=sys.stderr)
        print(f"{path}: not formatted: the file does not parse", file=sys.stderr)
        return "failed"
    if not result.changed:
        return "unchanged"
    if args.diff:
        sys.stdout.writelines(difflib.unified_diff(
            text.splitlines(keepends=True), result.text.splitlines(keepends=True),
            f"{path}", f"{path} (formatted)"))
    elif args.check:
        print(f"would reformat {path}", file=sys.stderr)
    else:
        try:
            write_atomic(path, result.text.encode(encoding))
        except OSError as e:
            print(f"xabsl: error: {path}: cannot write ({e.strerror}); the file is unchanged", file=sys.stderr)
            return "unusable"
        print(f"reformatted {path}", file=sys.stderr)
    return "changed"
