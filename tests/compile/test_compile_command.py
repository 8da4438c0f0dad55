"""`xabsl compile`: outputs, exit status, diagnostics, and atomic writes (no output on errors)."""
from __future__ import annotations

import json
import os
import stat
import subprocess
import sys

import pytest

from golden_cases import REPO, case_paths, copy_case
from xabsl import cli
from xabsl.atomic import write_atomic


def _compile(*argv) -> int:
    return cli.main(["compile", *map(str, argv)])


def _broken(tmp_path):
    """A copy of the worked example with an unknown goto target (an error)."""
    agents = copy_case("worked_example", tmp_path / "broken")
    option = agents.parent / "Options" / "ex_root.xabsl"
    option.write_text(option.read_text().replace("goto finished;", "goto nowhere;"))
    return agents


def test_writes_every_output(tmp_path, capsys):
    agents, ic, syms = case_paths("tiny_soccer")
    out = tmp_path / "out"
    out.mkdir()
    status = _compile(agents, "-o", out / "b.ic", "--symbol-table", out / "b.syms",
                      "--model", out / "b.json", "--keywords", out / "b.kw")
    captured = capsys.readouterr()
    assert status == 0, captured.err
    assert (out / "b.ic").read_bytes() == ic.read_bytes()
    assert (out / "b.syms").read_bytes() == syms.read_bytes() or \
        sorted((out / "b.syms").read_text().splitlines()) == sorted(syms.read_text().splitlines())
    assert json.loads((out / "b.json").read_text())["schema"] == "xabsl-model/1"
    assert "kick_ball(foot = )" in (out / "b.kw").read_text().splitlines()
    assert captured.out == ""
    assert captured.err.strip().splitlines()[-1] == "checked 7 files: 0 errors, 0 warnings"
    assert sorted(p.name for p in out.iterdir()) == ["b.ic", "b.ic.sha256", "b.json", "b.kw", "b.syms"]


def test_errors_write_nothing_and_keep_old_outputs(tmp_path, capsys):
    agents = _broken(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    old = out / "old.ic"
    old.write_bytes(b"previous contents\r\n")
    status = _compile(agents, "-o", old, "--symbol-table", out / "new.syms", "--model", out / "m.json")
    err = capsys.readouterr().err
    assert status == 1
    assert old.read_bytes() == b"previous contents\r\n"
    assert sorted(p.name for p in out.iterdir()) == ["old.ic"]   # no temporary files left
    assert "error[X5552]" in err and "nowhere" in err
    assert "1 error," in err.strip().splitlines()[-1]


def test_a_compilation_without_an_agent_writes_no_intermediate_code(tmp_path, capsys):
    agents = copy_case("tiny_soccer", tmp_path / "no_agent")
    text = agents.read_text()
    agents.write_text("\n".join(line for line in text.splitlines() if not line.startswith(("agent ", "/** "))))
    status = _compile(agents, "-o", tmp_path / "b.ic")
    err = capsys.readouterr().err
    assert status == 1
    assert "error[XB109]" in err and "declares no agent" in err
    assert not (tmp_path / "b.ic").exists()
    assert _compile(agents, "--symbol-table", tmp_path / "b.syms") == 0    # a check-only output may go on


def test_warnings_are_printed_and_do_not_fail(tmp_path, capsys):
    agents, _, _ = case_paths("constructs")
    assert _compile(agents, "-o", tmp_path / "c.ic") == 0
    err = capsys.readouterr().err
    assert "warning[XB208]" in err
    assert err.count("warning[XB213]") == 3   # the deliberately over-precise literals
    assert err.strip().splitlines()[-1].endswith("0 errors, 4 warnings")


def test_json_format(tmp_path, capsys):
    agents = _broken(tmp_path)
    assert _compile(agents, "-o", tmp_path / "x.ic", "--format", "json") == 1
    captured = capsys.readouterr()
    diagnostics = json.loads(captured.out)
    assert [d["code"] for d in diagnostics if d["severity"] == "error"] == ["X5552"]
    assert not (tmp_path / "x.ic").exists()


def test_usage_errors(tmp_path, capsys):
    agents, _, _ = case_paths("worked_example")
    assert _compile(tmp_path / "missing.xabsl", "-o", tmp_path / "x.ic") == 2
    assert _compile(agents) == 2                                       # no output requested
    assert "at least one output" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_:
        _compile(agents, "-o", tmp_path / "x.ic", "--format", "xml")   # argparse
    assert exit_.value.code == 2
    assert not (tmp_path / "x.ic").exists()


def test_unwritable_output_is_a_tool_error(tmp_path, capsys):
    agents, _, _ = case_paths("worked_example")
    assert _compile(agents, "-o", tmp_path / "no" / "such" / "dir.ic") == 2
    assert "cannot write" in capsys.readouterr().err


def test_keyword_list_is_merged(tmp_path, capsys):
    agents, _, _ = case_paths("worked_example")
    kw = tmp_path / "words.txt"
    kw.write_text("my_own_word\n\nex_root()\n")
    assert _compile(agents, "--keywords", kw) == 0
    lines = kw.read_text().splitlines()
    assert "my_own_word" in lines and "" not in lines
    assert lines.count("ex_root()") == 1
    assert lines == sorted(lines, key=lambda w: (w.lower(), w))
    for word in ("ex_approach(speed = )", "example.distance_to(x = , y = )", "@speed", "idle",
                 "example.mode", "approach", "example.near", "example_stand()", "synchronized"):
        assert word in lines


def test_directory_argument_means_its_agents_file(tmp_path, capsys):
    agents, expected, _ = case_paths("worked_example")
    assert _compile(agents.parent, "-o", tmp_path / "w.ic") == 0
    assert (tmp_path / "w.ic").read_bytes() == expected.read_bytes()


def test_cold_process(tmp_path):
    agents, expected, _ = case_paths("worked_example")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    run = subprocess.run([sys.executable, "-m", "xabsl", "compile", str(agents), "-o", str(tmp_path / "w.ic")],
                         capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "w.ic").read_bytes() == expected.read_bytes()
    assert run.stdout == ""
    assert "[" not in run.stderr   # no progress lines: stderr is not a terminal


# ---- the atomic writer --------------------------------------------------------------------------

def test_write_atomic_replaces_and_keeps_mode(tmp_path):
    target = tmp_path / "f.txt"
    target.write_text("old")
    os.chmod(target, 0o640)
    write_atomic(target, "new\r\n")
    assert target.read_bytes() == b"new\r\n"
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o640
    write_atomic(target, b"\x00bytes")
    assert target.read_bytes() == b"\x00bytes"
    assert [p.name for p in tmp_path.iterdir()] == ["f.txt"]


def test_write_atomic_failure_leaves_the_target(tmp_path, monkeypatch):
    target = tmp_path / "f.txt"
    target.write_text("old")

    def broken_replace(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(OSError):
        write_atomic(target, "new")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["f.txt"]


def test_write_atomic_new_file(tmp_path):
    target = tmp_path / "new.txt"
    write_atomic(target, "x")
    assert target.read_text() == "x"


def test_progress_only_on_a_terminal():
    import io

    from xabsl.compiler.compile_command import _Progress

    class Tty(io.StringIO):
        def isatty(self):
            return True

    quiet, loud = io.StringIO(), Tty()
    _Progress(quiet).phase("load")
    _Progress(loud).phase("load")
    assert quiet.getvalue() == ""
    assert loud.getvalue().rstrip().endswith("load")
