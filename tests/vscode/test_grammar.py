"""The TextMate grammar on sample files, with vscode-tmgrammar-test (the lockfile's version)."""
from __future__ import annotations

import subprocess

from vscode_paths import EXTENSION, npm_tool

GRAMMAR = EXTENSION / "syntaxes" / "xabsl.tmLanguage.json"
SAMPLES = EXTENSION / "test" / "grammar"


def _run(*files):
    return subprocess.run([str(npm_tool("vscode-tmgrammar-test")), "-c", "-g", str(GRAMMAR), *map(str, files)],
                          capture_output=True, text=True, timeout=120)


def test_samples_have_the_expected_scopes():
    samples = sorted(SAMPLES.glob("*.xabsl"))
    assert {p.name for p in samples} >= {"option.xabsl", "agents.xabsl", "symbols.xabsl"}
    result = _run(*samples)
    assert result.returncode == 0, result.stdout + result.stderr


def test_a_wrong_expectation_fails(tmp_path):
    """The runner really compares scopes: a sample whose assertion is wrong fails."""
    sample = tmp_path / "wrong.xabsl"
    text = (SAMPLES / "option.xabsl").read_text()
    assert "^^^^ keyword.control.goto.xabsl" in text
    sample.write_text(text.replace("^^^^ keyword.control.goto.xabsl", "^^^^ variable.other.xabsl", 1))
    result = _run(sample)
    assert result.returncode != 0
    assert "missing required scopes: [ variable.other.xabsl ]" in (result.stdout + result.stderr).lower()


def test_keyword_runs_follow_the_language_spec(tmp_path):
    """Spec 1.4: a keyword only when the whole run of [A-Za-z0-9_.-] equals it."""
    sample = tmp_path / "names.xabsl"
    sample.write_text(
        '// SYNTAX TEST "source.xabsl"\n'
        "goto_ball = initial_pose.x + action.nothing;\n"
        "// <--------- variable.other.xabsl\n"
        "//          ^^^^^^^^^^^^^^ variable.other.xabsl\n"
        "//                           ^^^^^^^^^^^^^^ variable.other.xabsl - keyword.other.block.xabsl\n"
        "x = state_time-1000 + state_time - 1;\n"
        "//  ^^^^^^^^^^ variable.other.xabsl - variable.language.xabsl\n"
        "//                    ^^^^^^^^^^ variable.language.xabsl\n")
    result = _run(sample)
    assert result.returncode == 0, result.stdout + result.stderr
