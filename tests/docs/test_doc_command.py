"""`xabsl doc`: exit codes, the refuse-to-overwrite rule, `--check`, the progress bar."""
from __future__ import annotations

import argparse
import io
import shutil

import pytest

from docs_gen import MARKER, check_links
from docs_gen.doc_command import ProgressBar, register, run
from fixture_paths import TINY_SOCCER as FIXTURE


def parse(*argv: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="xabsl")
    register(parser.add_subparsers(dest="command"))
    return parser.parse_args(["doc", *argv])


def doc(*argv: str) -> tuple[int, str]:
    err = io.StringIO()
    code = run(parse(*argv), stdout=io.StringIO(), stderr=err)
    return code, err.getvalue()


@pytest.fixture
def fixture_copy(tmp_path):
    copy = tmp_path / "tiny_soccer"
    shutil.copytree(FIXTURE, copy, ignore=shutil.ignore_patterns("expected"))
    return copy


def test_writes_a_checked_site(fixture_copy, tmp_path):
    out = tmp_path / "site"
    code, err = doc(str(fixture_copy / "agents.xabsl"), "-o", str(out), "--check")
    assert code == 0, err
    assert "0 broken" in err
    assert (out / "index.html").is_file() and (out / MARKER).is_file()


def test_directory_argument_means_its_agents_file(fixture_copy, tmp_path):
    code, err = doc(str(fixture_copy), "-o", str(tmp_path / "site"))
    assert code == 0, err


def test_refuses_a_non_empty_directory_that_is_not_a_previous_output(fixture_copy, tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.txt").write_text("precious")
    code, err = doc(str(fixture_copy / "agents.xabsl"), "-o", str(out))
    assert code == 2
    assert "not empty" in err
    assert sorted(p.name for p in out.iterdir()) == ["thesis.txt"]
    assert (out / "thesis.txt").read_text() == "precious"


def test_refuses_a_file_as_output(fixture_copy, tmp_path):
    target = tmp_path / "file.html"
    target.write_text("x")
    assert doc(str(fixture_copy / "agents.xabsl"), "-o", str(target))[0] == 2
    assert target.read_text() == "x"


def test_rewrites_a_previous_output_removing_stale_pages_only(fixture_copy, tmp_path):
    out = tmp_path / "site"
    assert doc(str(fixture_copy / "agents.xabsl"), "-o", str(out))[0] == 0
    assert (out / "options" / "kick_ball.html").is_file()
    (out / "notes.txt").write_text("user file inside the output")
    # rename an option: its old page goes, the new one comes, the user's file stays
    option = fixture_copy / "Options" / "kick_ball.xabsl"
    option.write_text(option.read_text().replace("option kick_ball", "option kick_it"))
    striker = fixture_copy / "Options" / "play_striker.xabsl"
    striker.write_text(striker.read_text().replace("kick_ball(", "kick_it("))
    code, err = doc(str(fixture_copy / "agents.xabsl"), "-o", str(out), "--check")
    assert code == 0, err
    assert not (out / "options" / "kick_ball.html").exists()
    assert (out / "options" / "kick_it.html").is_file()
    assert (out / "notes.txt").read_text() == "user file inside the output"


def test_behavior_with_errors_exits_1_with_diagnostics(fixture_copy, tmp_path):
    option = fixture_copy / "Options" / "go_to_ball.xabsl"
    option.write_text(option.read_text().replace("goto arrived;", "goto nowhere;"))
    out = tmp_path / "site"
    code, err = doc(str(fixture_copy / "agents.xabsl"), "-o", str(out))
    assert code == 1
    assert "nowhere" in err and "error[" in err
    assert not out.exists()


def test_usage_errors_exit_2(tmp_path, fixture_copy):
    assert doc(str(tmp_path / "missing.xabsl"), "-o", str(tmp_path / "o"))[0] == 2
    assert doc(str(fixture_copy / "agents.xabsl"), "-o", str(tmp_path / "o"), "--jobs", "0")[0] == 2
    with pytest.raises(SystemExit) as exit_info:
        parse(str(fixture_copy / "agents.xabsl"))          # -o is required
    assert exit_info.value.code == 2


def test_cli_dispatches_to_doc(fixture_copy, tmp_path, capsys):
    from xabsl.cli import main
    assert main(["doc", str(fixture_copy / "agents.xabsl"), "-o", str(tmp_path / "site")]) == 0


def test_check_finds_broken_links(fixture_copy, tmp_path):
    out = tmp_path / "site"
    assert doc(str(fixture_copy / "agents.xabsl"), "-o", str(out))[0] == 0
    (out / "options" / "kick_ball.html").unlink()
    page = out / "index.html"
    page.write_text(page.read_text().replace('href="all-options.html"', 'href="all-options.html#nowhere"', 1))
    broken, _count = check_links(out)
    reasons = {(b.link, b.reason) for b in broken}
    assert ("all-options.html#nowhere", "no such anchor") in reasons
    assert any(link.endswith("kick_ball.html") and reason == "no such file" for link, reason in reasons)


def test_missing_graphviz_exits_2(fixture_copy, tmp_path, monkeypatch):
    monkeypatch.setattr("shutil.which", lambda name, *a, **k: None)
    code, err = doc(str(fixture_copy / "agents.xabsl"), "-o", str(tmp_path / "site"))
    assert code == 2 and "graphviz" in err.lower()


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_bar_only_on_a_terminal():
    quiet = io.StringIO()
    bar = ProgressBar(quiet)
    bar(1, 2, "x")
    bar.finish()
    assert quiet.getvalue() == ""
    tty = _Tty()
    bar = ProgressBar(tty)
    bar(0, 4, "graphs")
    bar(4, 4, "done")
    bar.finish()
    assert "[" + "#" * ProgressBar.WIDTH + "] 4/4 done" in tty.getvalue()
