"""`xabsl diff` and `xabsl.diff`: Model-level changes between git revisions, rendered as text,
Markdown and an HTML page of merged option graphs. Runs the real `git` on a repository made in a
temporary directory from the tiny_soccer fixture, and the real Graphviz for the HTML."""
from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from fixture_paths import TINY_SOCCER
from xabsl.cli import main
from xabsl.compiler import compile_project
from xabsl.diff import ChangeKind, diff_models
from xabsl.diff.graph_merge import COLOURS, merged_option_graph


def git(repo: Path, *args: str) -> str:
    return subprocess.run(["git", "-c", "user.name=test", "-c", "user.email=test@example.org", *args],
                          cwd=repo, check=True, capture_output=True, text=True).stdout


@pytest.fixture
def repo(tmp_path) -> Path:
    """A repository with the tiny_soccer behavior committed under `behavior/`."""
    root = tmp_path / "repo"
    shutil.copytree(TINY_SOCCER, root / "behavior", ignore=shutil.ignore_patterns("expected"))
    git(root, "init", "-q")
    git(root, "add", ".")
    git(root, "commit", "-q", "-m", "tiny soccer")
    return root


def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))


def changes(capsys) -> list[str]:
    out = capsys.readouterr().out
    return [line.strip() for line in out.splitlines()[1:-1]]


PLAY = "behavior/Options/play_soccer.xabsl"


def make_changes(repo: Path) -> None:
    options = repo / "behavior" / "Options"
    edit(options / "play_soccer.xabsl", "goto wait;", "goto attack;")            # common transition retargeted
    edit(options / "play_soccer.xabsl", "  state support {", "  state support capacity 2 {")
    edit(options / "play_soccer.xabsl", "      play_striker();", "      play_striker();\n      head.mode = scan;")
    edit(options / "play_soccer.xabsl", "team.role != striker)\n        goto support;",
         "team.role != striker && state_time > 500)\n        goto support;")     # condition changed
    symbols = repo / "behavior" / "Symbols" / "soccer_symbols.xabsl"
    edit(symbols, 'float input ball.distance [0..12000] "mm";',
         'float input ball.distance [0..9000] "mm";\n  bool input ball.high;')


def test_no_changes_exit_0(repo, capsys, monkeypatch):
    monkeypatch.chdir(repo / "behavior")
    assert main(["diff"]) == 0
    assert capsys.readouterr().out == "behavior/agents.xabsl: HEAD -> working tree\nno changes\n"


def test_working_tree_changes_at_model_level(repo, capsys):
    make_changes(repo)
    agents = str(repo / "behavior" / "agents.xabsl")
    assert main(["diff", agents]) == 1
    lines = changes(capsys)
    assert lines[0] == "~ option play_soccer"
    assert lines[1:6] == [
        "~ state support: state capacity 2 (was: state)",
        "+ transition any state -> attack: game.phase != playing",
        "~ transition attack -> support: team.role != striker && state_time > 500 (was: team.role != striker)",
        "- transition any state -> wait: game.phase != playing",
        "+ action in attack: head.mode = scan",
    ]
    assert lines[6:] == ["declarations",
                         '~ input symbol ball.distance: float input [0..9000] "mm" (was: float input [0..12000] "mm")',
                         "+ input symbol ball.high: bool input"]
    assert capsys.readouterr().err == ""


def test_two_revisions_and_markdown(repo, capsys):
    make_changes(repo)
    git(repo, "commit", "-q", "-am", "changes")
    assert main(["diff", "HEAD~1", "HEAD", str(repo / "behavior"), "--format", "markdown"]) == 1
    out = capsys.readouterr().out
    assert out.startswith("### behavior/agents.xabsl: HEAD~1 -> HEAD\n")
    assert "#### option `play_soccer`" in out
    assert "| added | transition any state -> attack: `game.phase != playing` |" in out
    assert "| changed | state support: `state capacity 2` (was: `state`) |" in out
    # the working tree equals HEAD now
    assert main(["diff", str(repo / "behavior")]) == 0


def test_added_and_removed_options_states_and_parameters(repo):
    before = compile_project(repo / "behavior" / "agents.xabsl").model
    options = repo / "behavior" / "Options"
    edit(options / "go_to_ball.xabsl", "option go_to_ball {", "option go_to_ball {\n  float @speed;")
    (options / "kick_ball.xabsl").unlink()
    edit(repo / "behavior" / "agents.xabsl", 'include "Options/kick_ball.xabsl";\n', "")
    after = compile_project(repo / "behavior" / "agents.xabsl").model
    diff = diff_models(before, after)
    assert diff.options()["kick_ball"] is ChangeKind.REMOVED
    assert diff.options()["go_to_ball"] is ChangeKind.CHANGED
    whats = {(c.kind, c.what) for c in diff.of_option("go_to_ball")}
    assert (ChangeKind.ADDED, "parameter speed") in whats


def test_formatting_is_no_change(repo, capsys):
    assert main(["fmt", str(repo / "behavior")]) == 0
    assert git(repo, "status", "--porcelain")     # something was reformatted
    capsys.readouterr()
    assert main(["diff", str(repo / "behavior")]) == 0


def test_html_merges_both_graphs_with_colours(repo, tmp_path, capsys):
    make_changes(repo)
    out_dir = tmp_path / "html"
    assert main(["diff", str(repo / "behavior"), "--html", str(out_dir)]) == 1
    page = (out_dir / "index.html").read_text()
    assert page.count("<svg") == 2                    # play_soccer, collapsed and expanded
    assert 'id="expand"' in page
    assert re.search(r'<g id="common_transition__wait" class="edge transition common diff_removed">', page)
    assert re.search(r'<g id="common_transition__attack" class="edge transition common diff_added">', page)
    assert re.search(r'<g id="state_support" class="node diff_changed">', page)
    assert re.search(r'<g id="state_attack" class="node diff_changed">', page)   # its actions changed
    assert re.search(r'<g id="common_decision" class="node diff_changed">', page)
    assert COLOURS[ChangeKind.REMOVED] in page


def test_merged_graph_keeps_removed_states(repo):
    before = compile_project(repo / "behavior" / "agents.xabsl").model
    options = repo / "behavior" / "Options"
    edit(options / "play_soccer.xabsl", "goto finished;", "goto wait;")
    text = (options / "play_soccer.xabsl").read_text()
    start = text.index("  target state finished")
    (options / "play_soccer.xabsl").write_text(text[:start] + "}\n")
    after = compile_project(repo / "behavior" / "agents.xabsl").model
    assert not compile_project(repo / "behavior" / "agents.xabsl").has_errors
    graph = merged_option_graph(before, after, "play_soccer", diff_models(before, after))
    finished = next(e for e in graph.elements if e.id == "state_finished")
    assert finished.attrs["color"] == COLOURS[ChangeKind.REMOVED] and finished.in_cluster


def test_errors_are_clear(repo, tmp_path, capsys):
    agents = str(repo / "behavior" / "agents.xabsl")
    assert main(["diff", "no-such-rev", agents]) == 2
    assert "unknown revision 'no-such-rev'" in capsys.readouterr().err
    outside = tmp_path / "outside"
    shutil.copytree(repo / "behavior", outside)
    assert main(["diff", str(outside / "agents.xabsl")]) == 2
    assert "is not in a git repository" in capsys.readouterr().err
    new = repo / "behavior" / "new_agents.xabsl"
    new.write_text((repo / "behavior" / "agents.xabsl").read_text())
    assert main(["diff", str(new)]) == 2
    assert "behavior/new_agents.xabsl does not exist in revision HEAD" in capsys.readouterr().err
    assert main(["diff", "a", "b", "c", agents]) == 2
    assert "too many revisions" in capsys.readouterr().err
