"""Rename over stdio: the WorkspaceEdit is applied to the files as an editor would, and the
behavior must check clean afterwards; refusals are LSP errors with a message."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

from lsp_client import ResponseError, position_of

REQUEST_FAILED = -32803


def _path(uri: str) -> Path:
    return Path(unquote(urlparse(uri).path))


def _offset(text: str, position: dict) -> int:
    lines = text.split("\n")
    return sum(len(line) + 1 for line in lines[:position["line"]]) + position["character"]


def apply_workspace_edit(edit: dict) -> None:
    """Text edits (each file's edits against its current text), then file operations, in order."""
    for change in edit["documentChanges"]:
        if change.get("kind") == "rename":
            _path(change["oldUri"]).rename(_path(change["newUri"]))
            continue
        path = _path(change["textDocument"]["uri"])
        text = path.read_text()
        for e in sorted(change["edits"], key=lambda e: _offset(text, e["range"]["start"]), reverse=True):
            text = text[:_offset(text, e["range"]["start"])] + e["newText"] + text[_offset(text, e["range"]["end"]):]
        path.write_text(text)


def check(behavior: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "xabsl", "check", str(behavior / "agents.xabsl")],
                          capture_output=True, text=True)


def _rename(server, path: Path, needle: str, inside: int, new_name: str):
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    return server.request("textDocument/rename", {"textDocument": {"uri": uri},
                                                  "position": position_of(text, needle, inside), "newName": new_name})


def test_rename_a_state(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    edit = _rename(server, path, "state approach", len("state "), "closing_in")
    [change] = edit["documentChanges"]
    assert len(change["edits"]) == 3
    apply_workspace_edit(edit)
    text = path.read_text()
    assert "approach" not in text and text.count("closing_in") == 3
    assert check(behavior).returncode == 0


def test_rename_an_option_parameter_keeps_the_at_sign(server, behavior):
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    uri = server.open(path)
    server.diagnostics(uri, 1)
    position = position_of(text, "<= @distance", len("<= @") + 2)
    prepared = server.request("textDocument/prepareRename", {"textDocument": {"uri": uri}, "position": position})
    assert prepared["placeholder"] == "distance"
    assert prepared["range"]["start"] == position_of(text, "<= @distance", len("<= @"))
    edit = server.request("textDocument/rename", {"textDocument": {"uri": uri}, "position": position,
                                                  "newName": "keep_off"})
    apply_workspace_edit(edit)
    assert "float @keep_off [0..2000]" in path.read_text()
    assert "go_to_ball(keep_off = kick.range" in (behavior / "Options/play_striker.xabsl").read_text()
    assert check(behavior).returncode == 0


def test_rename_an_option_renames_its_file_and_the_include(server, behavior):
    edit = _rename(server, behavior / "Options/play_striker.xabsl", "go_to_ball(", 3, "walk_to_ball")
    operations = edit["documentChanges"]
    assert operations[-1] == {"kind": "rename", "oldUri": (behavior / "Options/go_to_ball.xabsl").as_uri(),
                              "newUri": (behavior / "Options/walk_to_ball.xabsl").as_uri(),
                              "options": {"overwrite": False, "ignoreIfExists": False}}
    edited = {_path(c["textDocument"]["uri"]).name for c in operations[:-1]}
    assert edited == {"go_to_ball.xabsl", "play_striker.xabsl", "play_soccer.xabsl", "agents.xabsl"}
    apply_workspace_edit(edit)
    assert 'include "Options/walk_to_ball.xabsl";' in (behavior / "agents.xabsl").read_text()
    assert not (behavior / "Options/go_to_ball.xabsl").exists()
    assert "option walk_to_ball {" in (behavior / "Options/walk_to_ball.xabsl").read_text()
    result = check(behavior)
    assert result.returncode == 0, result.stdout


@pytest.mark.parametrize("needle, inside, new_name, reason", [
    ("state approach", 6, "arrived", "state `arrived` already exists"),
    ("state approach", 6, "2fast", "`2fast` is not an identifier"),
    ("state approach", 6, "a-b", "`a-b` is not an identifier"),
    ("state approach", 6, "close.", "`close.` is not an identifier"),
    ("state approach", 6, "stay", "`stay` is a keyword"),
    ("option go_to_ball", 7, "kick_ball", "option `kick_ball` already exists"),
    ("option go_to_ball", 7, "walk", "basic behavior `walk` already exists"),
    ("bool @fast", 6, "distance", "parameter `distance` already exists"),
])
def test_rename_refused(server, behavior, needle, inside, new_name, reason):
    path = behavior / "Options/go_to_ball.xabsl"
    before = path.read_text()
    with pytest.raises(ResponseError) as refused:
        _rename(server, path, needle, inside, new_name)
    assert refused.value.code == REQUEST_FAILED
    assert reason in refused.value.message
    assert path.read_text() == before
    # the server keeps serving
    assert server.request("textDocument/hover", {"textDocument": {"uri": path.as_uri()},
                                                 "position": position_of(before, needle, inside)}) is not None
    assert "Traceback" not in "".join(server.stderr_lines)


def test_nothing_to_rename_is_an_error(server, behavior):
    with pytest.raises(ResponseError) as refused:
        _rename(server, behavior / "Options/go_to_ball.xabsl", "decision", 2, "x")
    assert "nothing that can be renamed" in refused.value.message


def test_rename_a_namespace_renames_its_file_too(server, behavior):
    edit = _rename(server, behavior / "Symbols/soccer_symbols.xabsl", "namespace soccer_symbols", 12, "match_symbols")
    assert edit["documentChanges"][-1]["newUri"] == (behavior / "Symbols/match_symbols.xabsl").as_uri()
    apply_workspace_edit(edit)
    assert 'include "Symbols/match_symbols.xabsl";' in (behavior / "agents.xabsl").read_text()
    result = check(behavior)
    assert result.returncode == 0, result.stdout


def test_a_client_without_file_operations(behavior):
    """Plain `changes` for a client that takes no document changes; an option rename, which
    needs a file rename, is refused."""
    from lsp_client import LspClient

    client = LspClient()
    try:
        client.request("initialize", {"processId": None, "rootUri": behavior.as_uri(), "capabilities": {}})
        client.notify("initialized", {})
        path = behavior / "Options/go_to_ball.xabsl"
        edit = _rename(client, path, "state approach", len("state "), "closing_in")
        assert list(edit) == ["changes"]
        assert len(edit["changes"][path.as_uri()]) == 3
        with pytest.raises(ResponseError) as refused:
            client.request("textDocument/rename", {"textDocument": {"uri": path.as_uri()},
                                                   "position": position_of(path.read_text(), "option go_to_ball", 8),
                                                   "newName": "walk_to_ball"})
        assert "renames its file, which this editor cannot do" in refused.value.message
    finally:
        assert client.close() == 0
