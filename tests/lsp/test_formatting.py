"""Formatting over stdio: the canonical layout of `xabsl fmt`; a file that does not parse is refused."""
from __future__ import annotations

import re

import pytest

from lsp_client import ResponseError

REQUEST_FAILED = -32803


def _format(server, uri):
    return server.request("textDocument/formatting", {"textDocument": {"uri": uri},
                                                      "options": {"tabSize": 2, "insertSpaces": True}})


def _apply(text: str, edits: list[dict]) -> str:
    lines = text.split("\n")
    def offset(p):
        return sum(len(line) + 1 for line in lines[:p["line"]]) + p["character"]
    for e in sorted(edits, key=lambda e: offset(e["range"]["start"]), reverse=True):
        text = text[:offset(e["range"]["start"])] + e["newText"] + text[offset(e["range"]["end"]):]
    return text


def test_a_messed_up_buffer_gets_the_canonical_layout(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    canonical = path.read_text()
    messy = re.sub(r"\n +", "\n", canonical).replace(" = ", "=").replace("(", "(  ").replace(";", " ;")
    assert messy != canonical
    uri = server.open(path, messy)
    server.diagnostics(uri, 1)
    edits = _format(server, uri)
    assert _apply(messy, edits) == canonical
    assert path.read_text() == canonical          # the server never writes the file

    server.change(uri, 2, canonical)
    server.diagnostics(uri, 2)
    assert _format(server, uri) == []             # already canonical: nothing to change


def test_a_file_that_does_not_parse_is_not_formatted(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    broken = path.read_text().replace("goto arrived;", "goto arrived")
    uri = server.open(path, broken)
    server.diagnostics(uri, 1)
    with pytest.raises(ResponseError) as refused:
        _format(server, uri)
    assert refused.value.code == REQUEST_FAILED
    assert re.search(r"does not parse: go_to_ball\.xabsl:\d+:\d+: ", refused.value.message)
