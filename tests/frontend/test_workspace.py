"""The analysis service: incremental re-parsing, unsaved buffers, and the editor queries."""
from __future__ import annotations

import shutil

import pytest

from fixture_paths import TINY_SOCCER as FIXTURE
from xabsl.compiler.pipeline import Superseded
from xabsl.compiler.workspace import Workspace
from xabsl.lang import Queries


@pytest.fixture
def project(tmp_path):
    shutil.copytree(FIXTURE, tmp_path / "tiny", ignore=shutil.ignore_patterns("expected"))
    return tmp_path / "tiny"


def test_reparses_only_the_edited_file(project):
    ws = Workspace(project / "agents.xabsl")
    first = ws.analyze()
    assert not first.diagnostics
    assert ws.cache.parse_count == 7
    option = project / "Options" / "kick_ball.xabsl"
    ws.set_buffer(option, option.read_text().replace("state_time > 400", "state_time > 500"))
    ws.analyze()
    assert ws.cache.parse_count == 8  # exactly one more parse: the edited file
    ws.analyze()
    assert ws.cache.parse_count == 8  # nothing changed, nothing parsed


def test_an_analysis_overtaken_by_newer_text_stops_after_the_parse_and_changes_nothing(project):
    ws = Workspace(project / "agents.xabsl")
    first = ws.analyze()
    option = project / "Options" / "go_to_ball.xabsl"
    text = option.read_text()
    ws.set_buffer(option, text.replace("goto arrived;", "goto arived;"))
    asked = []
    with pytest.raises(Superseded):
        ws.analyze(superseded=lambda: asked.append(ws.cache.parse_count) or True)
    assert asked == [8]              # asked once, after the edited file was parsed
    ws.set_buffer(option, text)      # the text typed next is the one analysed before
    assert ws.analyze() is first     # the stopped run left the last snapshot in place
    ws.set_buffer(option, text.replace("goto arrived;", "goto arived;"))
    assert [d.code for d in ws.analyze(superseded=lambda: False).diagnostics] == ["X5552"]


def test_unsaved_buffer_overrides_disk(project):
    ws = Workspace(project / "agents.xabsl")
    option = project / "Options" / "go_to_ball.xabsl"
    text = option.read_text()
    ws.set_buffer(option, text.replace("goto arrived;", "goto arived;"))
    diags = ws.analyze().diagnostics
    line = text[: text.index("goto arrived;")].count("\n") + 1
    assert [(d.code, d.span.file.name, d.span.line) for d in diags] == [("X5552", "go_to_ball.xabsl", line)]
    assert "did you mean `arrived`?" in diags[0].hints
    ws.drop_buffer(option)
    assert ws.analyze().diagnostics == ()


def test_disk_change_is_seen_after_invalidate(project):
    ws = Workspace(project / "agents.xabsl")
    assert not ws.analyze().diagnostics
    option = project / "Options" / "kick_ball.xabsl"
    option.write_text(option.read_text().replace("goto done;", "goto gone;"))
    ws.invalidate(option)
    assert [d.code for d in ws.analyze().diagnostics] == ["X5552"]


def test_buffer_for_a_new_included_file(project):
    ws = Workspace(project / "agents.xabsl")
    agents = (project / "agents.xabsl").read_text()
    ws.set_buffer(project / "agents.xabsl", agents.replace('include "Options/kick_ball.xabsl";',
                                                           'include "Options/kick_ball.xabsl";\ninclude "Options/extra.xabsl";'))
    ws.set_buffer(project / "Options" / "extra.xabsl",
                  "/** An extra option. */\noption extra {\n  initial state a {\n    action { stand_still(); }\n  }\n}\n")
    analysis = ws.analyze()
    assert "extra" in analysis.model.options
    assert [d.code for d in analysis.diagnostics] == ["XB205"]  # nobody calls it yet


def test_partial_model_while_typing(project):
    ws = Workspace(project / "agents.xabsl")
    option = project / "Options" / "go_to_ball.xabsl"
    text = option.read_text()
    broken = text.replace("walk(x = motion.speed, y = ball.y / 2, rot = ball.angle * 0.5);", "walk(x = ;")
    ws.set_buffer(option, broken)
    analysis = Queries(ws.analyze())
    assert any(d.code == "X2537" for d in analysis.diagnostics)
    states = [s.name for s in analysis.model.options["go_to_ball"].states]
    assert states == ["search", "approach", "arrived"]  # the broken state keeps its name


def test_definition_references_hover(project):
    ws = Workspace(project / "agents.xabsl")
    analysis = Queries(ws.analyze())
    option = project / "Options" / "go_to_ball.xabsl"
    text = option.read_text()
    use = text.index("goto arrived") + len("goto ")
    definition = analysis.definition_at(option, use)
    assert definition.line == text[: text.index("target state arrived")].count("\n") + 1
    refs = analysis.references_at(option, use)
    assert len(refs) == 1 + text.count("goto arrived")
    hover = analysis.hover_at(option, text.index("@distance +"))
    assert hover.startswith("float go_to_ball.distance [0..2000] \"mm\"")
    assert "The distance to keep from the ball." in hover
    assert analysis.option_at(option) == "go_to_ball"
    assert analysis.state_at(option, use) == "approach"


def test_completion_contexts(project):
    ws = Workspace(project / "agents.xabsl")
    analysis = Queries(ws.analyze())
    option = project / "Options" / "go_to_ball.xabsl"
    text = option.read_text()
    after_goto = text.index("goto approach") + len("goto ")
    assert [c.label for c in analysis.completions_at(option, after_goto)] == ["search", "approach", "arrived"]
    enum_value = text.index("motion.type = walk") + len("motion.type = ")
    assert [c.label for c in analysis.completions_at(option, enum_value)] == ["stand", "walk", "kick"]
    args = text.index("walk(x = 0") + len("walk(")
    assert [c.label for c in analysis.completions_at(option, args)] == ["x", "y", "rot"]
    at = text.index("@fast ?") + 1
    assert [c.label for c in analysis.completions_at(option, at)] == ["@distance", "@fast"]
    start = text.index("      stand_still();") + 6
    calls = {c.label: c.insert_text for c in analysis.completions_at(option, start)}
    assert calls["kick_ball"] == "kick_ball(foot = ${foot});"
    assert calls["motion.speed"] == "motion.speed = "


def _summary(analysis):
    return [(d.code, d.span.file.name if d.span else None, d.span.start if d.span else None, d.message)
            for d in analysis.diagnostics]


@pytest.mark.parametrize("old,new", [
    ("goto arrived;", "goto arived;"),                       # unknown state
    ("motion.speed = 0;", "motion.speed = true;"),           # type error
    ("stand_still();", "kick_ball(foot = left);"),           # a new call
    ("walk(x = 0,", "walk(x = 0, x = 1,"),                   # duplicate argument
    ("if (ball.seen)", "if (ball.seen && ball.seen)"),      # no diagnostic at all
    ("if (ball.seen)", "if (ball.seen && decision-1 > 0)"),  # a keyword glued to `-`: read in the new text
    ("goto approach;\n      else\n        stay;", "goto approach;\n      else\n        goto approach;"),
])
def test_incremental_result_equals_a_fresh_analysis(project, old, new):
    ws = Workspace(project / "agents.xabsl")
    ws.analyze()
    option = project / "Options" / "go_to_ball.xabsl"
    text = option.read_text()
    assert old in text
    edited = text.replace(old, new, 1)
    ws.set_buffer(option, edited)
    parses = ws.cache.parse_count
    incremental = ws.analyze()
    assert ws.cache.parse_count == parses + 1
    assert incremental.reanalysed_options == {"go_to_ball"}
    fresh = Workspace(project / "agents.xabsl")
    fresh.set_buffer(option, edited)
    assert _summary(incremental) == _summary(fresh.analyze())
    ws.set_buffer(option, text)  # and back
    assert ws.analyze().diagnostics == ()
    # the callers were not rebuilt: their calls hold the edited option's header, which leads to
    # the option of the current Model
    model = ws.analyze().model
    play = model.options["play_soccer"]
    calls = [a for s in play.states for a in s.actions if getattr(a, "option", None) is not None]
    assert play is incremental.model.options["play_soccer"]
    assert calls[-1].option is model.options["go_to_ball"].header
    assert model.option_of(calls[-1]) is model.options["go_to_ball"]


def test_declaration_change_rebuilds(project):
    ws = Workspace(project / "agents.xabsl")
    ws.analyze()
    symbols = project / "Symbols" / "soccer_symbols.xabsl"
    ws.set_buffer(symbols, symbols.read_text().replace("bool input ball.seen;", "bool input ball.visible;"))
    analysis = ws.analyze()
    assert {d.code for d in analysis.diagnostics} == {"X5552"}
    assert analysis.reanalysed_options is None
