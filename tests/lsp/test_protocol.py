"""The session itself: capabilities, malformed requests (an error response, the server keeps
running), the option-graph request, the command line, shutdown and exit."""
from __future__ import annotations

import subprocess
import sys

import pytest

from lsp_client import LspClient, ResponseError, position_of

INVALID_PARAMS, METHOD_NOT_FOUND, PARSE_ERROR = -32602, -32601, -32700


def _still_serving(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    hover = server.request("textDocument/hover", {"textDocument": {"uri": path.as_uri()},
                                                  "position": position_of(text, "goto arrived", 6)})
    assert "target state arrived" in hover["contents"]["value"]
    assert "Traceback" not in "".join(server.stderr_lines)   # answered, not logged as a crash


def test_initialize_announces_the_features(behavior):
    client = LspClient()
    try:
        result = client.initialize(behavior)
        caps = result["capabilities"]
        assert result["serverInfo"]["name"] == "xabsl"
        for feature in ("completionProvider", "hoverProvider", "signatureHelpProvider", "definitionProvider",
                        "documentHighlightProvider",
                        "referencesProvider", "renameProvider", "documentSymbolProvider", "workspaceSymbolProvider",
                        "semanticTokensProvider", "foldingRangeProvider", "codeActionProvider",
                        "documentFormattingProvider"):
            assert caps.get(feature), feature
        assert caps["renameProvider"] == {"prepareProvider": True}
        assert caps["textDocumentSync"]["change"] == 2   # incremental
    finally:
        assert client.close() == 0


def test_parameters_of_the_wrong_shape_get_an_error_response(server, behavior):
    server.open(behavior / "Options/go_to_ball.xabsl")
    with pytest.raises(ResponseError) as error:
        server.request("textDocument/hover", {"textDocument": {"uri": "file:///x.xabsl"}, "position": {"line": "one"}})
    assert error.value.code == INVALID_PARAMS
    assert "textDocument/hover" in error.value.message and "position" in error.value.message
    _still_serving(server, behavior)


def test_a_body_that_is_not_json_gets_a_parse_error(server, behavior):
    server.send_raw(b'{"jsonrpc": "2.0", "id": 99, "method": ')
    answer = server.response(None)
    assert answer["error"]["code"] == PARSE_ERROR
    _still_serving(server, behavior)


def test_unknown_methods_and_odd_documents(server, behavior):
    with pytest.raises(ResponseError) as error:
        server.request("xabsl/noSuchThing", {})
    assert error.value.code == METHOD_NOT_FOUND
    with pytest.raises(ResponseError) as error:
        server.request("textDocument/definition", {"textDocument": {"uri": "untitled:Untitled-1"},
                                                   "position": {"line": 0, "character": 0}})
    assert error.value.code == INVALID_PARAMS and "not a file URI" in error.value.message
    # a file that does not exist, and a position far beyond the end of a file: no answer, no crash
    missing = (behavior / "Options/nothing.xabsl").as_uri()
    assert server.request("textDocument/hover", {"textDocument": {"uri": missing},
                                                 "position": {"line": 3, "character": 4}}) is None
    assert server.request("textDocument/definition", {
        "textDocument": {"uri": (behavior / "agents.xabsl").as_uri()},
        "position": {"line": 10_000, "character": 10_000}}) is None
    with pytest.raises(ResponseError) as error:
        server.request("xabsl/optionGraph", ["not", "an", "object"])
    assert error.value.code == INVALID_PARAMS
    _still_serving(server, behavior)


def test_option_graph_of_the_option_under_the_cursor(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    graph = server.request("xabsl/optionGraph", {"uri": uri, "position": position_of(text, "goto arrived")})
    assert graph["ok"] is True and graph["option"] == "go_to_ball"
    assert graph["dot"].lstrip().startswith("digraph")
    assert [s["name"] for s in graph["states"]] == ["search", "approach", "arrived"]
    for state in graph["states"]:
        assert state["id"] in graph["dot"]
    assert graph["current_state"] == "approach"
    # the agents file: the option named at the cursor
    agents = behavior / "agents.xabsl"
    agents_text = agents.read_text()
    graph = server.request("xabsl/optionGraph", {"uri": agents.as_uri(),
                                                 "position": position_of(agents_text, "play_striker);", 2)})
    assert graph["option"] == "play_striker" and graph["ok"]
    # while the file has errors the graph is not ok (the view keeps the last good one); the
    # option the parser recovered still comes, marked, for a view that has no good graph yet
    server.change(uri, 2, text.replace("goto arrived;", "goto nowhere;"))
    server.diagnostics(uri, 2)
    graph = server.request("xabsl/optionGraph", {"uri": uri, "position": {"line": 0, "character": 0}})
    assert graph["ok"] is False and graph["recovered"] is True
    assert graph["error"] == "go_to_ball.xabsl has 1 error(s)" and "state_approach" in graph["dot"]
    # a file that declares no option
    symbols = behavior / "Symbols/soccer_symbols.xabsl"
    graph = server.request("xabsl/optionGraph", {"uri": symbols.as_uri()})
    assert graph == {"ok": False, "option": None, "error": "no option is defined here"}


def test_option_graph_draws_the_common_decision_once_unless_expanded(server, behavior):
    path = behavior / "Options/play_soccer.xabsl"
    uri = server.open(path)
    server.diagnostics(uri, 1)
    once = server.request("xabsl/optionGraph", {"uri": uri})["dot"]
    expanded = server.request("xabsl/optionGraph", {"uri": uri, "expandCommon": True})["dot"]
    assert '"common_decision" -> "state_finished"' in once
    assert "common_decision" not in expanded and '"state_attack" -> "state_finished"' in expanded


def test_exit_without_shutdown_is_status_1(behavior):
    client = LspClient()
    client.initialize(behavior)
    client.notify("exit")
    assert client.process.wait(timeout=30) == 1
    client.close()


def test_a_missing_agents_file_is_a_usage_error(tmp_path):
    result = subprocess.run([sys.executable, "-m", "xabsl", "lsp", "--agents", str(tmp_path / "none.xabsl")],
                            capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=60)
    assert result.returncode == 2
    assert "no such file" in result.stderr and "Traceback" not in result.stderr


def test_agents_file_from_the_initialization_options(behavior, tmp_path):
    """A document outside the behavior's directory tree joins the compilation named by the client."""
    client = LspClient()
    try:
        client.initialize(tmp_path, agentsFile=str(behavior / "agents.xabsl"))
        path = behavior / "Options/go_to_ball.xabsl"
        uri = client.open(path, path.read_text().replace("goto arrived;", "goto arived;"))
        assert [d["code"] for d in client.diagnostics(uri, 1)] == ["X5552"]
    finally:
        assert client.close() == 0
