"""The `xabsl` command line: one entry point with subcommands (`check`, `compile`, `doc`, `run`, `sim`, `edit`).

Exit statuses are in `EXIT_STATUSES` (also shown by `xabsl --help`). A subcommand reports the
errors of its user (a behavior with errors, a missing file, a bad option value) itself and returns
1 or 2; any exception that escapes it is a bug in xabsl: `main` prints a short "please report"
message and exits with 70 (EX_SOFTWARE of sysexits.h), the traceback only with `--traceback` or
XABSL_TRACEBACK=1. Subcommands live with the part of the project they drive; each module offers
`register(subparsers)` and is imported only when present, so the core works without the optional
parts.
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys

from . import __version__

EXIT_OK, EXIT_ERRORS, EXIT_USAGE, EXIT_INTERNAL_ERROR, EXIT_INTERRUPTED = 0, 1, 2, 70, 130

EXIT_STATUSES = """\
exit status:
  0    success
  1    the behavior has errors (also: fmt --check or diff found changes, a scenario or
       tournament gate failed, doc --check found broken links, lsp ended without shutdown)
  2    usage error or unusable input: a bad option, a missing or unreadable file
  3-5  run only: the code does not load (3), unknown agent (4), run-time error (5)
  70   internal error: a bug in xabsl (the traceback with --traceback or XABSL_TRACEBACK=1)
  130  interrupted"""

# The environment variable that asks for tracebacks, for tools that start xabsl themselves.
TRACEBACK_ENV = "XABSL_TRACEBACK"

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
    parser = _Parser(prog="xabsl", description="XABSL toolchain: check, compile, document, run and edit behaviors.",
                     epilog=EXIT_STATUSES, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"xabsl {__version__}")
    parser.add_argument("--traceback", action="store_true",
                        help=f"on an internal error, print the traceback (also: {TRACEBACK_ENV}=1)")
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
    """Run `xabsl` with `argv` (default: the process's arguments); returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        at = _subcommand_at(argv)
        parser = build_parser(argv[at] if at < len(argv) else None)
        args = parser.parse_args(argv)
        if not getattr(args, "handler", None):
            parser.print_help(sys.stderr)
            return EXIT_USAGE
        return args.handler(args)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        return EXIT_OK
    except Exception as error:   # SystemExit (argparse, --help) passes through
        report_internal_error(error, argv)
        return EXIT_INTERNAL_ERROR


def _subcommand_at(argv: list[str]) -> int:
    """The index of the subcommand's name: the first argument that is no option (or len(argv))."""
    return next((i for i, a in enumerate(argv) if not a.startswith("-")), len(argv))


def traceback_wanted(argv: list[str]) -> bool:
    """Whether `--traceback` (before the subcommand) or XABSL_TRACEBACK=1 asks for tracebacks."""
    return "--traceback" in argv[:_subcommand_at(argv)] or os.environ.get(TRACEBACK_ENV, "") not in ("", "0")


def report_internal_error(error: BaseException, argv: list[str], stream=None) -> None:
    """The short message for a bug in xabsl, with the traceback of `error` when it is wanted."""
    import shlex
    stream = stream or sys.stderr
    if traceback_wanted(argv):
        import traceback
        traceback.print_exception(error, file=stream)
    rerun = " ".join(["xabsl"] + (["--traceback"] if "--traceback" not in argv else []) + [shlex.quote(a) for a in argv])
    what = f"{type(error).__name__}: {error}" if str(error) else type(error).__name__
    stream.write(f"xabsl: internal error: {what}\n"
                 f"this is a bug in xabsl; please report it, with the output of `{rerun}`\n")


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
