"""Document and workspace symbols, semantic tokens and folding ranges over stdio."""
from __future__ import annotations

from lsp_client import position_of, text_at


def _open(server, path):
    uri = server.open(path)
    server.diagnostics(uri, 1)
    return uri


def test_document_symbols_nest_states_and_parameters_in_the_option(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    uri = _open(server, path)
    [option] = server.request("textDocument/documentSymbol", {"textDocument": {"uri": uri}})
    assert option["name"] == "go_to_ball" and option["kind"] == 12   # Function
    assert [c["name"] for c in option["children"]] == ["@distance", "@fast", "search", "approach", "arrived"]
    assert text_at(text, option["selectionRange"]) == "go_to_ball"
    arrived = option["children"][-1]
    assert arrived["detail"] == "target state arrived"
    assert text_at(text, arrived["range"]).startswith("target state arrived {")


def test_document_symbols_of_a_symbols_file(server, behavior):
    uri = _open(server, behavior / "Symbols/soccer_symbols.xabsl")
    [namespace] = server.request("textDocument/documentSymbol", {"textDocument": {"uri": uri}})
    assert namespace["kind"] == 3   # Namespace
    names = [c["name"] for c in namespace["children"]]
    assert "ball.seen" in names
    foot = next(c for c in namespace["children"] if c["name"] == "foot")
    assert foot["kind"] == 10 and [e["name"] for e in foot["children"]] == ["left", "right"]


def test_workspace_symbols(server, behavior):
    _open(server, behavior / "agents.xabsl")
    found = server.request("workspace/symbol", {"query": "kick"})
    names = {s["name"] for s in found}
    assert {"kick_ball", "kick.strength", "kick.range"} <= names
    kick_ball = next(s for s in found if s["name"] == "kick_ball")
    assert kick_ball["location"]["uri"] == (behavior / "Options/kick_ball.xabsl").as_uri()


def _decode(data: list[int], legend: dict, text: str) -> list[tuple[str, str, list[str]]]:
    lines = text.split("\n")
    tokens, line, char = [], 0, 0
    for i in range(0, len(data), 5):
        d_line, d_char, length, kind, mods = data[i:i + 5]
        line += d_line
        char = d_char if d_line else char + d_char
        modifiers = [m for bit, m in enumerate(legend["tokenModifiers"]) if mods & (1 << bit)]
        tokens.append((lines[line][char:char + length], legend["tokenTypes"][kind], modifiers))
    return tokens


def test_semantic_tokens_classify_names_by_what_they_name(behavior):
    from lsp_client import LspClient

    client = LspClient()
    try:
        legend = client.initialize(behavior)["capabilities"]["semanticTokensProvider"]["legend"]
        path = behavior / "Options/kick_ball.xabsl"
        text = path.read_text()
        uri = _open(client, path)
        data = client.request("textDocument/semanticTokens/full", {"textDocument": {"uri": uri}})["data"]
        tokens = _decode(data, legend, text)
        assert ("kick_ball", "function", ["declaration"]) in tokens
        assert ("align", "event", ["declaration"]) in tokens
        assert ("shoot", "event", []) in tokens            # goto shoot
        assert ("shoot", "method", []) in tokens           # the basic behavior shoot(...)
        assert ("ball.reachable_with", "property", []) in tokens   # an input symbol
        assert ("motion.type", "variable", []) in tokens   # an output symbol
        assert ("@foot", "parameter", []) in tokens
        assert ("left", "enumMember", ["readonly"]) in tokens
    finally:
        assert client.close() == 0


def test_folding_ranges_for_the_option_its_states_and_branches(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    uri = _open(server, path)
    ranges = server.request("textDocument/foldingRange", {"textDocument": {"uri": uri}})
    starts = {r["startLine"]: r["endLine"] for r in ranges}
    lines = text.split("\n")
    option_line = position_of(text, "option go_to_ball")["line"]
    assert starts[option_line] == len(lines) - 3          # up to the line before the closing brace
    for state in ("initial state search", "state approach", "target state arrived"):
        line = position_of(text, state)["line"]
        assert lines[starts[line] + 1].strip() == "}"
