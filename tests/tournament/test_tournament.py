"""Tournaments in the real simulation: records, paired seeds, report files, workers, the command."""
from __future__ import annotations

import io
import json
from dataclasses import replace

from xabsl.cli import main
from xabsl.tournament import run_tournament, write_report

from .conftest import BALL_CHASER, SMALL, SOCCER, without_wall_time


def test_a_tournament_records_seeds_profile_revision_and_every_game(small_result):
    r = small_result
    assert r["schema"] == "xabsl-tournament/1" and r["profile"] == "aibo" and r["seeds"] == [5, 6]
    assert r["a"]["agent"] == "ball_chaser" and r["b"]["agent"] == "soccer" and len(r["b"]["ic_sha256"]) == 64
    assert len(r["git_revision"]["commit"]) == 40
    games = r["games"]
    assert [(g["game"], g["seed"], g["blue"]) for g in games] == [(0, 5, "A"), (1, 5, "B"), (2, 6, "A"), (3, 6, "B")]
    for g in games:
        assert g["goal_difference"] == g["goals"]["B"] - g["goals"]["A"]
        assert g["sim_seconds"] == 60.0 and len(g["state_hash"]) == 64
        assert abs(g["possession"]["A"] + g["possession"]["B"] - 1.0) < 1e-3
        assert len(g["goal_events"]) == g["goals"]["A"] + g["goals"]["B"]
    # The two games of a seed are different games (sides swapped), not one game twice.
    assert games[0]["state_hash"] != games[1]["state_hash"]
    s = r["statistics"]
    assert s["pairs"] == 2 and s["goal_difference"]["low"] <= s["goal_difference"]["mean"] <= s["goal_difference"]["high"]


def test_one_process_and_worker_processes_give_the_same_records(small_result):
    alone = run_tournament(replace(SMALL, jobs=1, games=2))
    assert without_wall_time(alone["games"]) == without_wall_time(small_result["games"][:2])


def test_the_report_directory(small_result, tmp_path):
    write_report(tmp_path, small_result)
    assert json.loads((tmp_path / "results.json").read_text())["games"] == small_result["games"]
    for name in ("goal_difference.png", "distribution.png", "possession.png"):
        data = (tmp_path / name).read_bytes()
        assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 5000
    page = (tmp_path / "index.html").read_text()
    assert "B = soccer against A = ball_chaser" in page and 'src="distribution.png"' in page
    assert page.count("<tr>") == 1 + 7 + 1 + 4        # header, measures, header, games


def test_the_command_with_report_and_regression_gate(tmp_path, capsys):
    out = tmp_path / "run"
    args = ["tournament", str(BALL_CHASER), str(SOCCER), "--vs-agent", "soccer", "--games", "2",
            "--seconds", "45", "--seed-base", "3", "--jobs", "2"]
    assert main(args + ["--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "B = soccer" in text and "goal difference B - A" in text and "index.html" in text
    first = json.loads((out / "results.json").read_text())
    # Against itself: no change.
    assert main(args + ["--against", str(out / "results.json")]) == 0
    assert "changed by +0.00" in capsys.readouterr().out
    # Against an earlier result in which B did three goals better per game: worse beyond the interval.
    better = dict(first, games=[dict(g, goal_difference=g["goal_difference"] + 3) for g in first["games"]])
    old = tmp_path / "old.json"
    old.write_text(json.dumps(better))
    assert main(args + ["--against", str(old), "--json"]) == 1
    result = json.loads(capsys.readouterr().out)
    assert result["against"]["worse"] and result["against"]["goal_difference_change"]["mean"] == -3.0


def test_a_full_game(capsys):
    assert main(["tournament", str(BALL_CHASER), str(SOCCER), "--vs-agent", "soccer", "--games", "2",
                 "--full-game", "--players", "2", "--jobs", "2", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["full_game"] and result["seconds"] is None
    assert len(result["games"]) == 2 and all(g["sim_seconds"] > 1200 for g in result["games"])


def test_command_errors(tmp_path, capsys):
    base = ["tournament", str(BALL_CHASER), str(SOCCER), "--vs-agent", "soccer"]
    assert main(base + ["--games", "3"]) == 2
    assert "--games must be even" in capsys.readouterr().err
    assert main(base + ["--games", "2", "--address", "127.0.0.1:6379"]) == 2
    assert "--address needs --ray" in capsys.readouterr().err
    junk = tmp_path / "old.json"
    junk.write_text("{}")
    assert main(base + ["--games", "2", "--seconds", "5", "--against", str(junk)]) == 2
    assert "not a tournament result" in capsys.readouterr().err
    assert main(["tournament", str(BALL_CHASER), str(SOCCER), "--vs-agent", "goalkeeper", "--games", "2"]) == 1
    assert "no agent `goalkeeper`" in capsys.readouterr().err
    assert main(base + ["--games", "2", "--seconds", "5", "--out", str(junk)]) == 2   # a file, not a directory
    assert "cannot write" in capsys.readouterr().err


class _Terminal(io.StringIO):
    """A stderr that says it is a terminal, so the progress bar draws into it."""

    def isatty(self) -> bool:
        return True


def test_a_progress_bar_on_a_terminal():
    from xabsl.cli import build_parser
    from xabsl.tournament import tournament_command

    args = build_parser("tournament").parse_args(["tournament", str(BALL_CHASER), str(SOCCER), "--games", "2",
                                                  "--seconds", "3", "--jobs", "1"])
    err = _Terminal()
    assert tournament_command.run(args, stdout=io.StringIO(), stderr=err) == 0
    assert "games" in err.getvalue() and "2/2" in err.getvalue()
