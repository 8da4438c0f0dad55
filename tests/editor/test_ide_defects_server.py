"""Server side of the IDE defects found by trying it as a new user would: graphs of recovered
erroneous files, rename (clashes refused, a preview, option files renamed with their include),
quick fixes, graph editing and project-tree file operations."""
from __future__ import annotations

import json
import re

import pytest
from starlette.testclient import TestClient

from editor.server.app import create_app
from editor.server.project import Project
from test_server import _collect, _open, _request, behavior  # noqa: F401  (the copied fixture)

OPTION = "Options/go_to_ball.xabsl"


@pytest.fixture
def client(behavior):  # noqa: F811
    app = create_app(Project.open(behavior), watch=False, allowed_hosts=["testserver"])
    with TestClient(app) as test_client:
        yield test_client


def broken(text: str) -> str:
    """The text with one syntax error in its last state's action (the parser recovers the rest)."""
    at = text.rindex("motion.speed = ")
    return text[:at] + "motion.speed = ;" + text[text.index("\n", at):]


def test_a_file_with_a_syntax_error_still_has_the_graph_of_what_was_recovered(client, behavior):
    text = (behavior / OPTION).read_text()
    states = re.findall(r"\bstate\s+(\w+)", text)
    with client.websocket_connect("/ws") as ws:
        ws.send_text(json.dumps({"type": "focus", "path": OPTION, "view": "decision", "state": states[0]}))
        _open(ws, OPTION, broken(text))
        messages = _collect(ws, {"analysis", "graph"}, version=1)
        assert any(d["severity"] == "error" for d in messages["analysis"]["diagnostics"])
        graph = messages["graph"]
        assert graph["ok"] is False and graph["recovered"] is True
        assert graph["error"] == "the file has errors"
        assert [s["name"] for s in graph["states"]] == states
        assert all(f"state_{name}" in graph["dot"] for name in states)
        assert graph["decision_state"] == states[0] and graph["decision_dot"]


def _refused(ws, kind: str, **payload) -> dict:
    ws.send_text(json.dumps({"type": kind, "id": 98, **payload}))
    reply = _collect(ws, {"reply"})["reply"]
    assert reply["id"] == 98 and reply["status"] == 409, reply
    return reply


def _apply(behavior, plan: dict) -> None:
    """Applies a plan's edits to the files (as the browser does to its buffers)."""
    by_path: dict[str, list[dict]] = {}
    for edit in plan["edits"]:
        by_path.setdefault(edit["path"], []).append(edit)
    for path, edits in by_path.items():
        text = (behavior / path).read_text()
        for edit in sorted(edits, key=lambda e: -e["from"]):  # ASCII text: UTF-16 = code points
            text = text[:edit["from"]] + edit["text"] + text[edit["to"]:]
        (behavior / path).write_text(text)


def test_rename_refuses_a_clash_and_previews_every_edit(client, behavior):
    text = (behavior / OPTION).read_text()
    first, second = re.findall(r"\bstate\s+(\w+)", text)[:2]
    offset = text.index(f"state {first}") + len("state ")
    with client.websocket_connect("/ws") as ws:
        _open(ws, OPTION, text)
        reply = _refused(ws, "rename", path=OPTION, offset=offset, name=second)
        assert f"state `{second}` already exists" in reply["error"]
        assert "keyword" in _refused(ws, "rename", path=OPTION, offset=offset, name="goto")["error"]
        plan = _request(ws, "rename", path=OPTION, offset=offset, name="looking")
    assert plan["kind"] == "state" and plan["old"] == first and plan["file"] is None
    uses = len(re.findall(rf"\b(?:state|goto)\s+{first}\b", text))
    assert len(plan["edits"]) == uses
    assert all(e["path"] == OPTION and first in e["before"] and "looking" in e["after"] for e in plan["edits"])


def test_an_option_rename_moves_its_file_and_the_include(client, behavior):
    text = (behavior / OPTION).read_text()
    with client.websocket_connect("/ws") as ws:
        _open(ws, OPTION, text)
        _refused(ws, "rename", path=OPTION, offset=text.index("option go_to_ball") + 8, name="kick_ball")
        plan = _request(ws, "rename", path=OPTION, offset=text.index("option go_to_ball") + 8, name="walk_to_ball")
    assert plan["file"] == {"from": OPTION, "to": "Options/walk_to_ball.xabsl"}
    includes = [e for e in plan["edits"] if e["path"] == "agents.xabsl"]
    assert [e["after"] for e in includes] == ['include "Options/walk_to_ball.xabsl";']
    callers = {e["path"] for e in plan["edits"]} - {"agents.xabsl", OPTION}
    assert callers == {"Options/play_soccer.xabsl", "Options/play_striker.xabsl"}


def test_an_option_rename_keeps_its_file_when_asked_to(client, behavior):
    text = (behavior / OPTION).read_text()
    at = text.index("option go_to_ball") + 8
    with client.websocket_connect("/ws") as ws:
        _open(ws, OPTION, text)
        target = _request(ws, "rename_target", path=OPTION, offset=at)
        kept = _request(ws, "rename", path=OPTION, offset=at, name="walk_to_ball", rename_file=False)
        state = _request(ws, "rename_target", path=OPTION, offset=text.index("state approach") + 7)
    assert target == {"name": "go_to_ball", "kind": "option", "file": OPTION}   # the box offers to keep the file
    assert kept["file"] is None and not [e for e in kept["edits"] if e["path"] == "agents.xabsl"]
    assert {e["path"] for e in kept["edits"]} == {OPTION, "Options/play_soccer.xabsl", "Options/play_striker.xabsl"}
    assert state["file"] is None                                                # a state has no file


def test_states_and_transitions_are_added_to_the_text(client, behavior):
    text = (behavior / OPTION).read_text()
    first = re.findall(r"\bstate\s+(\w+)", text)[0]
    with client.websocket_connect("/ws") as ws:
        _open(ws, OPTION, text)
        assert "already" in _refused(ws, "add_state", path=OPTION, name=first)["error"]
        steps = [("add_state", {"name": "waiting"}), ("add_transition", {"source": first, "target": "waiting"}),
                 ("add_transition", {"source": "waiting", "target": first})]
        for version, (kind, fields) in enumerate(steps, start=2):
            _apply(behavior, _request(ws, kind, path=OPTION, **fields))
            ws.send_text(json.dumps({"type": "change", "path": OPTION, "text": (behavior / OPTION).read_text(),
                                     "version": version}))
            messages = _collect(ws, {"analysis", "graph"}, version=version)
    assert not [d for d in messages["analysis"]["diagnostics"] if d["severity"] == "error"]
    graph = messages["graph"]
    assert graph["ok"] and "state_waiting" in graph["dot"]
    assert f'"state_{first}" -> "state_waiting"' in graph["dot"]
    assert f'"state_waiting" -> "state_{first}"' in graph["dot"]


def test_file_operations_keep_the_includes_right(client, behavior):
    with client.websocket_connect("/ws") as ws:
        _open(ws, OPTION, (behavior / OPTION).read_text())
        plan = _request(ws, "new_option", name="dribble")
        assert plan["path"] == "Options/dribble.xabsl" and "option dribble" in plan["text"]
        assert [e["after"] for e in plan["edits"]] == ['include "Options/dribble.xabsl";']
        assert "already" in _refused(ws, "new_option", name="go_to_ball")["error"]
        moved = _request(ws, "move_file", path=OPTION, to="Options/approach_ball.xabsl")
        assert [e["after"] for e in moved["edits"]] == ['include "Options/approach_ball.xabsl";']
        assert "exists" in _refused(ws, "move_file", path=OPTION, to="Options/kick_ball.xabsl")["error"]
        deleted = _request(ws, "delete_file", path=OPTION)
        assert [(e["path"], e["text"], e["before"]) for e in deleted["edits"]] == [
            ("agents.xabsl", "", 'include "Options/go_to_ball.xabsl";')]
        assert "agents file" in _refused(ws, "delete_file", path="agents.xabsl")["error"]


def test_delete_api_removes_a_file_but_not_the_agents_file(client, behavior):
    assert client.delete("/api/file", params={"path": OPTION}).status_code == 200
    assert not (behavior / OPTION).exists()
    assert client.delete("/api/file", params={"path": OPTION}).status_code == 404
    assert client.delete("/api/file", params={"path": "agents.xabsl"}).status_code == 400
    assert client.delete("/api/file", params={"path": "../x.xabsl"}).status_code == 403
