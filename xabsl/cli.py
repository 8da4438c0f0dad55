"""The `xabsl` command line: one entry point with subcommands (`check`, `compile`, `doc`, `run`, `sim`, `edit`).

Exit status: 0 success, 1 the input has errors, 2 usage error or unreadable input, 130 interrupted.
Subcommands live with the part of the project they drive; each module offers `register(subparsers)`
and is imported only when present, so the core works without the optional parts.
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys

from . import __version__

EXIT_OK, EXIT_ERRORS, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130

# ORDER: the order of `xabsl --help`. Only the module of the command being run is imported.
SUBCOMMANDS = {
    "check": "xabsl.check_command",
    "compile": "xabsl.compiler.compile_command",
    "doc": "docs_gen.doc_command",
    "fmt": "xabsl.format.fmt_command",
    "diff": "xabsl.diff.diff_command",
    "run": "xabsl.runtime.run_command",
    "sim": "xabsl.sim.sim_command",
    "test": "xabsl.scenarios.test_command",
    "tournament": "xabsl.tournament.tournament_command",
    "edit": "editor.server.edit_command",
    "lsp": "xabsl.lsp.lsp_command",
}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse exits with 2 on usage errors; keep that, with our wording
        self.print_usage(sys.stderr)
        print(f"xabsl: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_USAGE)


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The argument parser; with `command`, only that subcommand's module is imported."""
    parser = _Parser(prog="xabsl", description="XABSL toolchain: check, compile, document, run and edit behaviors.")
    parser.add_argument("--version", action="version", version=f"xabsl {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    wanted = [SUBCOMMANDS[command]] if command in SUBCOMMANDS else list(SUBCOMMANDS.values())
    for module_name in wanted:
        try:
            module = importlib.import_module(module_name)
        except ImportError as e:
            if e.name and (module_name == e.name or module_name.startswith(e.name + ".")):
                continue  # that part of the project is not installed
            raise
        module.register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    parser = build_parser(argv[0] if argv else None)
    args = parser.parse_args(argv)
    if not getattr(args, "handler", None):
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    try:
        return args.handler(args)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        return EXIT_OK


def entry() -> None:
    """The console script: `main`, then exit without tearing down the heap object by object.

    A check leaves hundreds of thousands of objects behind; freeing them one by one at exit takes
    a good part of a check's time, so the process flushes its output and ends at once, as mypy does."""
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    entry()
