"""``xabsl run``: the trace driver (trace-format spec) through the Python binding.

    xabsl run --ic F [--syms S] [--agent A] [--ticks N] [--seed S] [--hold H] [--summary | --explain [--source AGENTS]]

Prints the same trace lines as the C++ ``xabsl-run`` (or, with ``--explain``, a report for people:
see :mod:`xabsl.runtime.explain`); same exit statuses
(0 ok, 2 bad arguments or unreadable file, 3 load failure, 4 unknown agent,
5 run-time error).
"""
from __future__ import annotations

import argparse
import sys


def register(subparsers) -> argparse.ArgumentParser:
    """Adds the ``run`` subcommand to an argparse subparsers object."""
    p = subparsers.add_parser("run", help="run compiled intermediate code with pseudo-random inputs and print a trace",
                              description="Runs compiled intermediate code in the engine with the seeded "
                                          "pseudo-random input model of the trace format and prints one line per "
                                          "tick (or, with --summary, one summary line with a checksum; with "
                                          "--explain, a readable report of what changed). Exit "
                                          "status: 0 ok, 2 bad arguments or unreadable file, 3 the intermediate "
                                          "code does not load, 4 unknown agent, 5 run-time error.")
    p.add_argument("--ic", required=True, help="intermediate code file")
    p.add_argument("--syms", help="symbol table (default: the --ic path with extension .syms)")
    p.add_argument("--agent", help="agent to run (default: the first)")
    p.add_argument("--ticks", type=int, default=1000, help="number of ticks (default 1000)")
    p.add_argument("--seed", type=int, default=1, help="input model seed (default 1)")
    p.add_argument("--hold", type=int, default=1, help="ticks each random input is held (default 1)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--summary", action="store_true", help="print only a summary line with a checksum")
    mode.add_argument("--explain", action="store_true",
                      help="print for people: a legend, then only the ticks where something changed (inputs, "
                           "state changes per option, basic behaviors, outputs), then the time in each state")
    p.add_argument("--source", metavar="AGENTS_FILE",
                   help="with --explain: the behavior's sources (they must compile to the --ic file); state "
                        "changes then name the decision-tree leaf that chose them")
    p.set_defaults(handler=run, func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Runs the driver for parsed arguments; returns the exit status."""
    from xabsl.runtime.trace import run_trace

    if args.explain:
        from xabsl.runtime.explain import run_explained

        return int(run_explained(args.ic, args.syms, args.agent, args.ticks, args.seed, args.hold,
                                 sys.stdout, sys.stderr, args.source))
    if args.source is not None:
        print("xabsl run: --source needs --explain", file=sys.stderr)
        return 2
    return int(run_trace(args.ic, args.syms, args.agent, args.ticks, args.seed, args.hold, args.summary,
                         sys.stdout, sys.stderr))


def main(argv: list[str] | None = None) -> int:
    """Stand-alone entry point (``python -m xabsl.runtime.run_command``)."""
    parser = argparse.ArgumentParser(prog="xabsl")
    sub = parser.add_subparsers(dest="command", required=True)
    register(sub)
    try:
        args = parser.parse_args(["run", *(sys.argv[1:] if argv is None else argv)])
    except SystemExit as e:
        return 2 if e.code else 0
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
