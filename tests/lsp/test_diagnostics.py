"""Diagnostics as you type: the codes, spans and hints of `xabsl check`, over a real stdio session."""
from __future__ import annotations

from lsp_client import position_of, text_at


def test_open_publishes_nothing_for_a_clean_file(server, behavior):
    uri = server.open(behavior / "Options/go_to_ball.xabsl")
    assert server.diagnostics(uri, 1) == []


def test_an_error_then_its_fix(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    uri = server.open(path)
    assert server.diagnostics(uri, 1) == []

    broken = text.replace("goto arrived;", "goto arived;")
    server.change(uri, 2, broken)
    [diag] = server.diagnostics(uri, 2)
    assert diag["code"] == "X5552"
    assert diag["severity"] == 1
    assert diag["source"] == "xabsl"
    assert diag["range"]["start"] == position_of(broken, "arived")
    assert text_at(broken, diag["range"]) == "arived"
    assert "has no state `arived`" in diag["message"]
    assert "did you mean `arrived`?" in diag["message"]

    server.change(uri, 3, text)
    assert server.diagnostics(uri, 3) == []


def test_syntax_error_range_and_code(server, behavior):
    path = behavior / "Options/kick_ball.xabsl"
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    broken = text.replace("goto shoot;", "goto shoot")
    server.change(uri, 2, broken)
    diags = server.diagnostics(uri, 2)
    assert [d["code"] for d in diags] == ["X2537"]
    assert diags[0]["range"]["start"]["line"] == position_of(broken, "else", nth=0)["line"]


def test_unsaved_buffer_overrides_disk_for_other_files(server, behavior):
    """Renaming a state in the open buffer breaks the `goto` in that buffer and nothing else;
    removing a symbol from the open symbols file breaks its users in files that are not open."""
    symbols = behavior / "Symbols/soccer_symbols.xabsl"
    text = symbols.read_text()
    uri = server.open(symbols)
    server.diagnostics(uri, 1)
    assert "ball.seen" in text
    server.change(uri, 2, text.replace("ball.seen", "ball.visible"))
    go_to_ball = (behavior / "Options/go_to_ball.xabsl").as_uri()
    diags = server.diagnostics(go_to_ball)
    assert {d["code"] for d in diags} == {"X5552"}
    assert all("ball.seen" in d["message"] for d in diags)
    assert (behavior / "Symbols/soccer_symbols.xabsl").read_text() == text   # nothing written


def test_related_information_points_at_the_first_declaration(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    doubled = text.replace("  state approach {", "  state arrived {\n    action {\n    }\n  }\n\n  state approach {")
    server.change(uri, 2, doubled)
    diags = server.diagnostics(uri, 2)
    duplicate = next(d for d in diags if d["code"] == "X5372")
    [related] = duplicate["relatedInformation"]
    assert related["location"]["uri"] == uri
    assert text_at(doubled, related["location"]["range"]) == "arrived"
    assert related["location"]["range"]["start"]["line"] < duplicate["range"]["start"]["line"]
    assert related["message"] == "first declared here" and "declared at" not in duplicate["message"]


def test_closing_a_document_goes_back_to_the_disk(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    uri = server.open(path, text.replace("goto arrived;", "goto arived;"))
    assert [d["code"] for d in server.diagnostics(uri, 1)] == ["X5552"]
    server.notify("textDocument/didClose", {"textDocument": {"uri": uri}})
    assert server.diagnostics(uri) == []


def test_incremental_changes_as_vs_code_sends_them(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    start = position_of(text, "goto arrived", len("goto ar"))
    server.notify("textDocument/didChange", {
        "textDocument": {"uri": uri, "version": 2},
        "contentChanges": [{"range": {"start": start, "end": {**start, "character": start["character"] + 1}},
                            "text": ""}]})
    [diag] = server.diagnostics(uri, 2)
    assert diag["code"] == "X5552" and "`arived`" in diag["message"]


def test_columns_count_utf16_code_units(server, behavior):
    """A character outside the BMP before the error counts two UTF-16 units (the default encoding)."""
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text().replace("goto arrived;", "/* \U0001F916 */ goto arived;")
    uri = server.open(path, text)
    [diag] = server.diagnostics(uri, 1)
    line = text.split("\n")[diag["range"]["start"]["line"]]
    prefix = line[:line.index("arived")]
    assert diag["range"]["start"]["character"] == len(prefix.encode("utf-16-le")) // 2 == len(prefix) + 1
    assert diag["range"]["end"]["character"] - diag["range"]["start"]["character"] == len("arived")


def test_utf8_positions_when_the_client_asks_for_them(behavior):
    from lsp_client import LspClient

    client = LspClient()
    try:
        result = client.request("initialize", {"processId": None, "rootUri": behavior.as_uri(),
                                               "capabilities": {"general": {"positionEncodings": ["utf-8"]}}})
        assert result["capabilities"]["positionEncoding"] == "utf-8"
        client.notify("initialized", {})
        path = behavior / "Options/go_to_ball.xabsl"
        text = path.read_text().replace("goto arrived;", "/* \u00e9\U0001F916 */ goto arived;")
        uri = client.open(path, text)
        [diag] = client.diagnostics(uri, 1)
        line = text.split("\n")[diag["range"]["start"]["line"]]
        assert diag["range"]["start"]["character"] == len(line[:line.index("arived")].encode("utf-8"))
    finally:
        assert client.close() == 0


def test_a_file_changed_on_disk_is_read_again(server, behavior):
    """A file that is not open changes on disk; the client's file watcher says so."""
    path = behavior / "Options/go_to_ball.xabsl"
    uri = server.open(path)
    assert server.diagnostics(uri, 1) == []
    symbols = behavior / "Symbols/soccer_symbols.xabsl"
    symbols.write_text(symbols.read_text().replace("ball.seen", "ball.visible"))
    server.notify("workspace/didChangeWatchedFiles", {"changes": [{"uri": symbols.as_uri(), "type": 2}]})
    diags = server.diagnostics(uri)
    assert {d["code"] for d in diags} == {"X5552"} and all("ball.seen" in d["message"] for d in diags)


def test_an_unreachable_state_is_a_warning_drawn_faded(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    lonely = text.replace("  target state arrived {", "  state lonely {\n    action {\n    }\n  }\n\n  target state arrived {")
    uri = server.open(path, lonely)
    [diag] = server.diagnostics(uri, 1)
    assert diag["code"] == "XB204" and diag["severity"] == 2   # warning
    assert diag["tags"] == [1]                                  # Unnecessary
    assert text_at(lonely, diag["range"]) == "lonely"
