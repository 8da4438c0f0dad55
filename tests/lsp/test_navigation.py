"""Completion, hover, signature help, go to definition and find references over stdio."""
from __future__ import annotations

from lsp_client import position_of, text_at


def _doc(params_uri, position):
    return {"textDocument": {"uri": params_uri}, "position": position}


def test_completion_after_goto_offers_the_states(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text().replace("goto arrived;", "goto ar")
    uri = server.open(path, text)
    server.diagnostics(uri, 1)
    position = position_of(text, "goto ar", inside=len("goto ar"))
    result = server.request("textDocument/completion", _doc(uri, position))
    labels = {item["label"] for item in result["items"]}
    assert labels == {"arrived", "search"}   # the states whose names start with or contain "ar"
    item = next(i for i in result["items"] if i["label"] == "arrived")
    assert item["kind"] == 20   # EnumMember: states
    assert item["textEdit"]["range"] == {"start": position_of(text, "goto ar", inside=5), "end": position}
    assert item["textEdit"]["newText"] == "arrived"


def test_completion_of_an_option_call_is_a_snippet_with_named_parameters(server, behavior):
    path = behavior / "Options/play_striker.xabsl"
    text = path.read_text()
    marker = "action {\n"
    index = text.index(marker) + len(marker)
    text = text[:index] + "      go_\n" + text[index:]
    uri = server.open(path, text)
    server.diagnostics(uri, 1)
    position = position_of(text, "go_\n", inside=3)
    result = server.request("textDocument/completion", _doc(uri, position))
    item = next(i for i in result["items"] if i["label"] == "go_to_ball")
    assert item["insertTextFormat"] == 2
    assert item["textEdit"]["newText"] == "go_to_ball(distance = ${1:distance}, fast = ${2:fast});"


def test_hover_shows_the_declaration_and_its_doc_comment(server, behavior):
    path = behavior / "Options/play_striker.xabsl"
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    result = server.request("textDocument/hover", _doc(uri, position_of(text, "go_to_ball", inside=3)))
    value = result["contents"]["value"]
    assert value.startswith("```xabsl\noption go_to_ball(float @distance, bool @fast)\n```")
    assert "Walks to the ball until it is at the requested distance." in value
    assert text_at(text, result["range"]) == "go_to_ball"
    assert server.request("textDocument/hover", _doc(uri, {"line": 0, "character": 0})) is None


def test_signature_help_in_an_option_call(server, behavior):
    path = behavior / "Options/play_striker.xabsl"
    text = path.read_text()
    call = text.index("go_to_ball(")
    uri = server.open(path)
    server.diagnostics(uri, 1)
    inside = text.index("(", call) + 1
    result = server.request("textDocument/signatureHelp", _doc(uri, position_of(text, text[call:inside + 12], len(text[call:inside]))))
    [sig] = result["signatures"]
    assert sig["label"] == "option go_to_ball(float @distance, bool @fast)"
    start, end = sig["parameters"][result["activeParameter"]]["label"]
    assert sig["label"][start:end] == "float @distance"
    after_comma = text.index(",", call) + 2
    result = server.request("textDocument/signatureHelp", _doc(uri, position_of(text, text[call:after_comma], after_comma - call)))
    start, end = result["signatures"][0]["parameters"][result["activeParameter"]]["label"]
    assert result["signatures"][0]["label"][start:end] == "bool @fast"
    outside = server.request("textDocument/signatureHelp", _doc(uri, position_of(text, "initial state")))
    assert outside is None


def test_definition_across_files(server, behavior):
    path = behavior / "Options/play_striker.xabsl"
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    location = server.request("textDocument/definition", _doc(uri, position_of(text, "go_to_ball(", 2)))
    target = behavior / "Options/go_to_ball.xabsl"
    assert location["uri"] == target.as_uri()
    assert text_at(target.read_text(), location["range"]) == "go_to_ball"
    assert location["range"]["start"] == position_of(target.read_text(), "option go_to_ball", len("option "))


def test_references_of_a_state_and_of_a_symbol(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    params = {**_doc(uri, position_of(text, "state approach", len("state "))), "context": {"includeDeclaration": True}}
    found = server.request("textDocument/references", params)
    assert [text_at(text, loc["range"]) for loc in found] == ["approach"] * 3
    assert found[0]["range"]["start"] == position_of(text, "state approach", len("state "))
    params["context"]["includeDeclaration"] = False
    assert len(server.request("textDocument/references", params)) == 2

    symbol = {**_doc(uri, position_of(text, "ball.seen", 1)), "context": {"includeDeclaration": True}}
    found = server.request("textDocument/references", symbol)
    files = {loc["uri"].rsplit("/", 1)[1] for loc in found}
    assert {"soccer_symbols.xabsl", "go_to_ball.xabsl", "play_soccer.xabsl"} <= files


def test_document_highlights_mark_the_declaration_and_its_uses_in_the_file(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    found = server.request("textDocument/documentHighlight", _doc(uri, position_of(text, "goto approach", 6)))
    assert [text_at(text, h["range"]) for h in found] == ["approach"] * 3
    assert [h["kind"] for h in found] == [3, 2, 2]   # Write (the declaration), then Read
    assert server.request("textDocument/documentHighlight", _doc(uri, position_of(text, "decision", 1))) == []


def test_signature_help_in_a_call_written_with_the_option_keyword(server, behavior):
    path = behavior / "Options/play_soccer.xabsl"
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    call = "go_to_ball option(distance = 1000, "
    result = server.request("textDocument/signatureHelp", _doc(uri, position_of(text, call, len(call))))
    [sig] = result["signatures"]
    start, end = sig["parameters"][result["activeParameter"]]["label"]
    assert sig["label"][start:end] == "bool @fast"
