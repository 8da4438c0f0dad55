"""Snapshots: what `Workspace.analyze()` hands out never changes, and the queries over a snapshot
stay right after edits that rebuilt only part of it."""
from __future__ import annotations

import shutil

import pytest

from fixture_paths import TINY_SOCCER as FIXTURE
from xabsl.compiler import model as M
from xabsl.compiler.backends.model_json import emit_model_json
from xabsl.compiler.workspace import Workspace
from xabsl.lang import Queries


@pytest.fixture
def project(tmp_path):
    shutil.copytree(FIXTURE, tmp_path / "tiny", ignore=shutil.ignore_patterns("expected"))
    return tmp_path / "tiny"


def fingerprint(result) -> tuple:
    """Everything a holder of the snapshot can see, as plain values."""
    model = result.model
    states = {name: [(s.name, id(s), [id(a) for a in s.actions], id(s.decision)) for s in o.states]
              for name, o in model.options.items()}
    return (emit_model_json(model), states, [id(o) for o in model.options.values()],
            [(d.code, d.message, d.span) for d in result.diagnostics],
            [(r.span, id(r.target)) for r in result.references],
            {p: s.text for p, s in result.sources.items()}, result.reanalysed_options)


EDITS = [
    ("goto arrived;", "goto approach;"),                        # inside a body: copy on write
    ("goto approach;", "goto nowhere;"),                        # an error inside a body
    ("option go_to_ball", "option go_to_the_ball"),             # a declaration: everything afresh
]


def test_a_snapshot_held_across_edits_never_changes(project):
    ws = Workspace(project / "agents.xabsl")
    first = ws.analyze()
    assert not first.diagnostics
    before = fingerprint(first)
    option = project / "Options" / "go_to_ball.xabsl"
    text = option.read_text()
    snapshots = [first]
    for old, new in EDITS:
        assert old in text
        text = text.replace(old, new, 1)
        ws.set_buffer(option, text)
        snapshots.append(ws.analyze())
        assert snapshots[-1] is not snapshots[-2] and snapshots[-1].model is not snapshots[-2].model
        assert fingerprint(first) == before
    body_edit = snapshots[1]
    assert body_edit.reanalysed_options == {"go_to_ball"}
    # the edited option is a new object with the old header; every other option is shared
    assert body_edit.model.options["go_to_ball"] is not first.model.options["go_to_ball"]
    assert body_edit.model.options["go_to_ball"].header is first.model.options["go_to_ball"].header
    for name in first.model.options:
        if name != "go_to_ball":
            assert body_edit.model.options[name] is first.model.options[name]
    assert snapshots[3].reanalysed_options is None and "go_to_the_ball" in snapshots[3].model.options


def test_the_snapshot_is_read_only(project):
    result = Workspace(project / "agents.xabsl").analyze()
    with pytest.raises(AttributeError):
        result.model = None
    with pytest.raises(TypeError):
        result.sources[project / "agents.xabsl"] = None
    assert isinstance(result.diagnostics, tuple) and isinstance(result.references, tuple)


def test_queries_see_callers_that_were_not_rebuilt(project):
    """After a body edit the callers keep their calls (they hold the header); find-references,
    hover and the call graph still reach the option of the new snapshot."""
    ws = Workspace(project / "agents.xabsl")
    ws.analyze()
    option = project / "Options" / "go_to_ball.xabsl"
    edited = option.read_text().replace("goto arrived;", "goto approach;", 1)
    ws.set_buffer(option, edited)
    snapshot = ws.analyze()
    assert snapshot.reanalysed_options == {"go_to_ball"}
    queries = Queries(snapshot)
    caller = project / "Options" / "play_striker.xabsl"
    call_at = caller.read_text().index("go_to_ball(")
    target = queries.target_at(caller, call_at)
    assert target is snapshot.model.options["go_to_ball"]       # the current option, not the header
    places = {(s.file.name, s.line) for s in queries.references_at(caller, call_at)}
    assert {("go_to_ball.xabsl", 2), ("play_striker.xabsl", 13), ("play_soccer.xabsl", 53)} <= places
    assert queries.hover_at(caller, call_at).startswith("option go_to_ball(float @distance, bool @fast)")
    callers = [o.name for o in snapshot.model.options.values()
               if snapshot.model.options["go_to_ball"] in snapshot.model.callees(o)]
    assert sorted(callers) == ["play_soccer", "play_striker"]
    root = snapshot.model.agents[0].root
    assert isinstance(root, M.OptionHeader) and snapshot.model.option_of(root).name == root.name
