"""`xabsl check`: rendering, formats, exit codes."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from fixture_paths import TINY_SOCCER as FIXTURE
from xabsl.cli import main

from .project_builder import option_with, write_project

REPO = Path(__file__).resolve().parents[2]


def test_clean_behavior_exits_zero(capsys):
    assert main(["check", str(FIXTURE / "agents.xabsl")]) == 0
    assert capsys.readouterr().out.strip() == "checked 7 files: 0 errors, 0 warnings"


def test_text_rendering_with_caret_and_hint(tmp_path, capsys):
    root = write_project(tmp_path, option_with(action="fo = fnn(a = 1);"))
    assert main(["check", str(root)]) == 1
    out = capsys.readouterr().out
    assert out == (
        "o.xabsl:6:12: error[X5552]: unknown input symbol `fnn`\n"
        "  |\n"
        "6 |       fo = fnn(a = 1);\n"
        "  |            ^^^\n"
        "  = help: did you mean `fn`?\n"
        "\n"
        "checked 5 files: 1 error, 0 warnings\n")


def test_json_format(tmp_path, capsys):
    root = write_project(tmp_path, option_with(action="fo = true;"))
    assert main(["check", str(root), "--format", "json"]) == 1
    [diag] = json.loads(capsys.readouterr().out)
    assert diag["code"] == "X5732" and diag["severity"] == "error" and diag["name"] == "wrong-type"
    assert (diag["span"]["line"], diag["span"]["column"]) == (6, 12)
    assert diag["file"].endswith("o.xabsl")


def test_werror_turns_warnings_into_failure(tmp_path, capsys):
    syms = (tmp_path / "extra.xabsl")
    root = write_project(tmp_path, option_with(action="fo = q;"),
                         files={"syms.xabsl": 'namespace syms("S") {\n  float output fo;\n  q;\n  bool output bo;\n'
                                              '  float input f; bool input b; float input fn (float a; float c;);\n'
                                              '  enum color { red, green }; enum shape { round }; enum color input ci;\n'
                                              '  enum color output co; enum shape input si;\n}\n'})
    assert main(["check", str(root)]) == 0
    assert main(["check", str(root), "--werror"]) == 1
    assert "warning[XB201]" in capsys.readouterr().out
    assert not syms.exists()


def test_usage_errors_exit_two(tmp_path, capsys):
    assert main(["check", str(tmp_path / "missing.xabsl")]) == 2
    (tmp_path / "notes.txt").write_text("x")
    assert main(["check", str(tmp_path / "notes.txt")]) == 2
    assert "must end in .xabsl" in capsys.readouterr().err


def test_console_script_runs_as_module():
    proc = subprocess.run([sys.executable, "-m", "xabsl", "check", str(FIXTURE / "agents.xabsl")],
                          capture_output=True, text=True, cwd=REPO)
    assert proc.returncode == 0, proc.stderr
    proc = subprocess.run([sys.executable, "-m", "xabsl", "check"], capture_output=True, text=True, cwd=REPO)
    assert proc.returncode == 2


def test_code_registry():
    import re

    from xabsl.diagnostics import all_codes

    codes = all_codes()
    assert len({c.code for c in codes}) == len(codes) and len({c.name for c in codes}) == len(codes)
    assert all(re.fullmatch(r"X\d{4}|XB\d{3}", c.code) and re.fullmatch(r"[a-z]+(-[a-z0-9]+)*", c.name)
               for c in codes)
    assert {"X5552", "X5723", "X2537", "XB108"} <= {c.code for c in codes}
