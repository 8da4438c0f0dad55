"""`xabsl lsp [--agents FILE]`: the language server on stdin/stdout, for editors to start."""
from __future__ import annotations

import logging
import os
import sys
from pathlib import Path


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "lsp", help="run the language server (LSP over stdio) for editors",
        description="Serve the Language Server Protocol on stdin/stdout. Documents belong to the "
                    "nearest agents.xabsl above them unless --agents names the agents file.")
    p.add_argument("--agents", type=Path, default=None, metavar="FILE",
                   help="the agents file every document belongs to (default: the nearest agents.xabsl)")
    p.add_argument("--log-level", choices=("error", "warning", "info", "debug"), default="warning",
                   help="what the server logs on stderr (default: warning)")
    p.set_defaults(handler=run)


def run(args) -> int:
    from ..cli import EXIT_ERRORS, EXIT_OK, EXIT_USAGE
    from .protocol import AnsweredErrors
    from .server import create_server

    if args.agents is not None and not args.agents.is_file():
        print(f"xabsl lsp: error: {args.agents}: no such file", file=sys.stderr)
        return EXIT_USAGE
    logging.basicConfig(stream=sys.stderr, level=args.log_level.upper(), format="xabsl lsp: %(levelname)s: %(message)s")
    for handler in logging.getLogger().handlers:
        handler.addFilter(AnsweredErrors())
    server = create_server(args.agents)
    server.start_io()
    if sys.stdout.closed:   # the protocol closes stdout at `exit`; the CLI flushes it at the end
        sys.stdout = open(os.devnull, "w")
    # LSP: exit status 0 after `shutdown` then `exit`, 1 when the client went away without `shutdown`
    return EXIT_OK if server.shut_down else EXIT_ERRORS
