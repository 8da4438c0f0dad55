"""Quick fixes over stdio: every "did you mean" hint, and creating a missing state."""
from __future__ import annotations

from lsp_client import position_of
from test_rename import check


def _actions(server, uri, text, needle, inside=1):
    position = position_of(text, needle, inside)
    return server.request("textDocument/codeAction", {
        "textDocument": {"uri": uri}, "range": {"start": position, "end": position},
        "context": {"diagnostics": []}})


def _apply(text: str, edit: dict) -> str:
    [(_, [change])] = edit["changes"].items()
    lines = text.split("\n")
    def offset(p):
        return sum(len(line) + 1 for line in lines[:p["line"]]) + p["character"]
    return text[:offset(change["range"]["start"])] + change["newText"] + text[offset(change["range"]["end"]):]


def test_did_you_mean_becomes_a_fix(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text().replace("if (ball.seen)", "if (ball.sen)")
    uri = server.open(path, text)
    [diag] = server.diagnostics(uri, 1)
    assert diag["code"] == "X5552"
    actions = _actions(server, uri, text, "ball.sen")
    fix = next(a for a in actions if a["title"] == "Change to `ball.seen`")
    assert fix["kind"] == "quickfix" and fix["isPreferred"] is True
    assert fix["diagnostics"][0]["code"] == "X5552"
    path.write_text(_apply(text, fix["edit"]))
    assert check(behavior).returncode == 0


def test_create_the_missing_state(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text().replace("goto search;", "goto give_up;")
    uri = server.open(path, text)
    assert [d["code"] for d in server.diagnostics(uri, 1)] == ["X5552"]
    actions = _actions(server, uri, text, "give_up")
    create = next(a for a in actions if a["title"] == "Create state `give_up` in option `go_to_ball`")
    fixed = _apply(text, create["edit"])
    assert fixed.endswith("  }\n\n  state give_up {\n    action {\n    }\n  }\n}\n")
    server.change(uri, 2, fixed)
    assert server.diagnostics(uri, 2) == []
    path.write_text(fixed)
    assert check(behavior).returncode == 0


def test_no_actions_where_nothing_is_wrong(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    assert _actions(server, uri, text, "goto arrived") == []
