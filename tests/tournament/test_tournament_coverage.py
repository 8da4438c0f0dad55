"""`xabsl tournament --coverage`: the games' states and transitions per behavior and side, the
result document unchanged by counting."""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from xabsl.cli import main
from xabsl.sim.coverage import Coverage, read_document
from xabsl.tournament import run_tournament
from xabsl.tournament.games import play_game, schedule

from .conftest import SMALL, SOCCER, without_wall_time

SHORT = replace(SMALL, games=2, seconds=12.0)


def test_the_coverage_of_a_tournament_is_the_sum_of_its_games_and_leaves_the_result_alone():
    coverage = Coverage()
    counted = run_tournament(SHORT, coverage=coverage)
    plain = run_tournament(SHORT)
    assert without_wall_time(counted["games"]) == without_wall_time(plain["games"])
    assert all("coverage" not in g for g in counted["games"])
    sides = {(k[0].parent.name, k[1]): c for k, c in coverage.teams.items()}
    assert set(sides) == {("soccer", "blue"), ("soccer", "red"), ("ball_chaser", "blue"), ("ball_chaser", "red")}
    games = [play_game(replace(s, coverage=True))["coverage"]
             for s in schedule(SHORT.a, SHORT.b, SHORT.games, SHORT.seed_base, SHORT.seconds)]
    for (behavior, team), counts in coverage.teams.items():
        alone = [g.teams[(behavior, team)] for g in games if (behavior, team) in g.teams]
        assert counts.runs == len(alone) == 1          # sides swapped: each behavior once per side
        assert np.array_equal(counts.visits, sum(a.visits for a in alone))
        assert counts.frames == sum(a.frames for a in alone) == 375      # 12 s of 32 ms frames


def test_the_command_writes_the_file_and_names_the_states_never_visited(tmp_path, capsys):
    out = tmp_path / "coverage.json"
    code = main(["tournament", SHORT.a.behavior, SHORT.b.behavior, "--vs-agent", "soccer", "--games", "2",
                 "--seconds", "12", "--jobs", "2", "--coverage", str(out)])
    printed = capsys.readouterr().out
    assert code == 0, printed
    entries = read_document(out)["coverage"]
    (blue,) = [e for e in entries if e["team"] == "blue" and (tmp_path / e["behavior"]).resolve().parent == SOCCER]
    assert blue["runs"] == 1 and ["handle_game_state", "game_over"] in blue["never"]
    assert "team blue: " in printed and " more\n" in printed      # 12 s of a game leave many states unvisited
    assert f"coverage: {out}" in printed
    assert main(["tournament", SHORT.a.behavior, SHORT.b.behavior, "--games", "2",
                 "--coverage", str(tmp_path / "no" / "c.json")]) == 2
    assert "no directory" in capsys.readouterr().err
