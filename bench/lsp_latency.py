"""Latency of the language server on the example soccer behavior (37 files), over stdio.

Starts `xabsl lsp` as editors do, opens Options/go_to_ball.xabsl, then changes one character at
a time (a state's doc comment, so every change is analysed again) and measures, per change, the
time from sending didChange to the publishDiagnostics for that version; then completion, hover,
definition, references and rename at fixed places. The server waits 50 ms of quiet before it
analyses (DEBOUNCE_S), which is in the change figures. Prints figures; asserts nothing.

    python bench/lsp_latency.py [--changes 30] [--requests 30]
"""
from __future__ import annotations

import argparse
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests" / "lsp"))   # the JSON-RPC client of the server's tests

from lsp_client import LspClient, position_of  # noqa: E402


def _figures(name: str, samples: list[float]) -> None:
    ms = sorted(s * 1000 for s in samples)
    print(f"{name:<24} median {statistics.median(ms):6.1f} ms   p90 {ms[int(len(ms) * 0.9) - 1]:6.1f} ms"
          f"   max {ms[-1]:6.1f} ms   (n={len(ms)})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--changes", type=int, default=30)
    parser.add_argument("--requests", type=int, default=30)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        behavior = Path(tmp) / "soccer"
        shutil.copytree(REPO / "examples" / "behaviors" / "soccer", behavior)
        path = behavior / "Options" / "go_to_ball.xabsl"
        text = path.read_text()
        start = time.perf_counter()
        client = LspClient()
        client.initialize(behavior)
        uri = client.open(path)
        client.diagnostics(uri, 1)
        print(f"{'start to first diagnostics':<24} {1000 * (time.perf_counter() - start):6.1f} ms")

        changes = []
        marker = "the ball moved away"
        for version in range(2, args.changes + 2):
            edited = text.replace(marker, marker + "x" * version)
            sent = time.perf_counter()
            client.change(uri, version, edited)
            client.diagnostics(uri, version)
            changes.append(time.perf_counter() - sent)
        _figures("change -> diagnostics", changes)
        client.change(uri, args.changes + 2, text)
        client.diagnostics(uri, args.changes + 2)

        at = {"textDocument": {"uri": uri}}
        requests = {
            "completion": ("textDocument/completion", {**at, "position": position_of(text, "goto arrived", 5)}),
            "hover": ("textDocument/hover", {**at, "position": position_of(text, "ball.distance", 2)}),
            "definition": ("textDocument/definition", {**at, "position": position_of(text, "ball.distance", 2)}),
            "references": ("textDocument/references", {**at, "position": position_of(text, "ball.distance", 2),
                                                       "context": {"includeDeclaration": True}}),
            "rename": ("textDocument/rename", {**at, "position": position_of(text, "goto arrived", 6),
                                               "newName": "reached"}),
            "semantic tokens": ("textDocument/semanticTokens/full", at),
        }
        for name, (method, params) in requests.items():
            samples = []
            for _ in range(args.requests):
                sent = time.perf_counter()
                client.request(method, params)
                samples.append(time.perf_counter() - sent)
            _figures(name, samples)
        client.close()


if __name__ == "__main__":
    main()
