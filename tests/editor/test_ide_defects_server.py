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
