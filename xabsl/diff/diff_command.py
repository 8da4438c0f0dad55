"""`xabsl diff [REV_A [REV_B]] [AGENTS_FILE] [--format text|markdown] [--html DIR]`.

Compares a behavior in two git revisions at the level of the Model (default: HEAD against the
working tree). AGENTS_FILE (default: `agents.xabsl` in the current directory) is recognised as
the last argument that names an existing file or directory or ends in `.xabsl`/`.yabsl`.
Exit status: 0 when there are no changes, 1 when there are, 2 for a usage error (no repository,
an unknown revision, a missing agents file, Graphviz missing for `--html`).
"""
from __future__ import annotations

import sys
from pathlib import Path

from ..check_command import resolve_root
from ..cli import EXIT_ERRORS, EXIT_OK, EXIT_USAGE
from ..compiler.project import SOURCE_SUFFIXES
from . import diff_models
from .render import render_markdown, render_text
from .revisions import Behavior, GitError


def register(subparsers) -> None:
    p = subparsers.add_parser("diff", help="compare a behavior in two git revisions",
                              description="Compare options, states, transitions, actions, symbols and parameters "
                                          "of a behavior in two git revisions (default: HEAD against the working tree).")
    p.add_argument("args", metavar="[REV_A [REV_B]] [AGENTS_FILE]", nargs="*",
                   help="revisions (REV_B defaults to the working tree, REV_A to HEAD) and the behavior's root file")
    p.add_argument("--format", choices=("text", "markdown"), default="text", help="output format (default: text)")
    p.add_argument("--html", metavar="DIR", type=Path,
                   help="also write DIR/index.html: the merged option graphs of both sides, coloured")
    p.set_defaults(handler=run)


def _is_path(arg: str) -> bool:
    return arg.endswith(SOURCE_SUFFIXES) or Path(arg).exists()


def split_arguments(args: list[str]) -> tuple[list[str], Path]:
    """(revisions, agents file) from the positional arguments; ValueError when they do not fit."""
    agents = Path("agents.xabsl")
    if args and _is_path(args[-1]):
        agents, args = Path(args[-1]), args[:-1]
    if len(args) > 2:
        raise ValueError(f"too many revisions: {' '.join(args)}")
    return args, resolve_root(agents)


def run(args) -> int:
    try:
        revisions, agents = split_arguments(args.args)
    except ValueError as e:
        print(f"xabsl: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    if not agents.is_file():
        print(f"xabsl: error: {agents}: no such file", file=sys.stderr)
        return EXIT_USAGE
    rev_a = revisions[0] if revisions else "HEAD"
    rev_b = revisions[1] if len(revisions) > 1 else None
    try:
        behavior = Behavior.of(agents)
        before = behavior.analyze_revision(rev_a)
        after = behavior.analyze_revision(rev_b) if rev_b is not None else behavior.analyze_working_tree()
    except GitError as e:
        print(f"xabsl: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    for name, result in ((rev_a, before), (rev_b or "the working tree", after)):
        errors = sum(1 for d in result.diagnostics if d.severity.value == "error")
        if errors:
            print(f"xabsl: warning: {name} has {errors} error{'s' if errors != 1 else ''}; "
                  f"the diff shows what could be analysed", file=sys.stderr)
    diff = diff_models(before.model, after.model)
    title = f"{behavior.agents_file.as_posix()}: {rev_a} -> {rev_b or 'working tree'}"
    render = render_markdown if args.format == "markdown" else render_text
    sys.stdout.write(render(diff, title))
    if args.html is not None:
        from ..compiler.graphs import GraphvizError, GraphvizMissing
        from .html_report import write_html_report
        try:
            page = write_html_report(args.html, diff, before.model, after.model, title)
        except (GraphvizMissing, GraphvizError) as e:
            print(f"xabsl: error: {e}", file=sys.stderr)
            return EXIT_USAGE
        except OSError as e:
            print(f"xabsl: error: cannot write {args.html}: {e.strerror or e}", file=sys.stderr)
            return EXIT_USAGE
        print(f"wrote {page}", file=sys.stderr)
    return EXIT_ERRORS if diff else EXIT_OK
