"""Scenario files: what loads, and clear errors (file, key, line) for what does not, before any game."""
from __future__ import annotations

import pytest

from xabsl.cli import main
from xabsl.scenarios import ScenarioError, load_scenario, prepare

from .conftest import ROLLING_INTO_GOAL, SHIPPED, SOCCER, write


def test_a_scenario_loads_with_defaults_and_paths_relative_to_the_file(tmp_path):
    (tmp_path / "scenarios").mkdir()
    path = write(tmp_path / "scenarios", "s.toml", ROLLING_INTO_GOAL.replace(str(SOCCER), "../agents.xabsl") +
                 'goal_by = "blue"\n')
    (tmp_path / "agents.xabsl").write_text(SOCCER.read_text())
    s = load_scenario(path)
    assert s.behavior == (tmp_path / "agents.xabsl").resolve()
    assert s.seeds == (1, 2) and s.seconds == 4 and s.ball == (2300.0, 0.0, 1500.0, 0.0)
    assert s.game_state == "playing" and s.opponent is None
    assert s.expect.within_s == 4 and s.expect.goal_by == "blue"
    r = s.robots[0]
    assert (r.team, r.number, r.x, r.angle, r.home, r.penalized) == ("blue", 1, -2500.0, 0.0, None, False)


@pytest.mark.parametrize("edit, message", [
    (("[expect]\n", "[expect]\ngoal_bye = \"blue\"\n"),
     r"s.toml:20:1: key `expect.goal_bye`: unknown key \(did you mean `goal_by`\?\)"),
    (("seconds = 4", 'seconds = "4"'), r"s.toml:5:1: key `seconds`: expected a number, got a string"),
    (("seeds = 2", "seeds = 2.5"), r"s.toml:6:1: key `seeds`: expected an integer, got a number"),
    (("[expect]\n", '[expect]\ngoal_by = "green"\n'), r"s.toml:20:1: key `expect.goal_by`: expected \"blue\" or \"red\", got 'green'"),
    (("[expect]\n", "[expect]\nball_in_box = [1, 2, 3]\n"), r"key `expect.ball_in_box`: expected \[x1, y1, x2, y2\]"),
    (("[expect]\n", '[expect]\nevents = ["goals"]\n'), r"unknown event kind 'goals' \(did you mean `goal`\?\)"),
    (("[expect]\n", '[expect]\nstate_entered = ["playing_goalie"]\n'), r"element 0 is 'playing_goalie', expected \"option.state\""),
    (("number = 1", "number = 2"), r"s.toml:15:1: key `robot\[0\].number`: the robots of team blue must be numbered 1 to 1"),
    (("seconds = 4\n", ""), r"s.toml: missing key `seconds`"),
    (("[expect]\n", "[expect]\nwithin_s = 9\ngoal_by = \"blue\"\n"), r"key `expect.within_s`: must be between 0 and seconds \(4\), got 9"),
    (("pass_rate = 1.0", "pass_rate = 1.5"), r"key `pass_rate`: must be between 0 and 1"),
    (("[expect]\n", "[expect]\n"), r"key `expect`: expects nothing"),
    (("[[robot]]", "[[robot]]\nteam = \"red\""), r"robots of team red need an opponent behavior"),
    (("x = 2300.0", "x = 2300.0 +"), r"s.toml:10:\d+: not valid TOML"),
    (("agent = \"soccer\"", "agent = \"soccer\"\nopponent = \"nowhere/agents.xabsl\""), r"key `opponent`: no behavior at 'nowhere/agents.xabsl'"),
])
def test_malformed_scenarios_name_file_key_and_line(tmp_path, edit, message):
    text = ROLLING_INTO_GOAL if "expects nothing" in message or "goal_by" in edit[1] or "within_s" in edit[1] \
        else ROLLING_INTO_GOAL + 'goal_by = "blue"\n'
    path = write(tmp_path, "s.toml", text.replace(*edit, 1))
    with pytest.raises(ScenarioError, match=message):
        load_scenario(path)


@pytest.mark.parametrize("entry, message", [
    ("receive_pass.show_flanc", r"key `expect.state_entered`: option `receive_pass` has no state `show_flanc` "
                                r"\(did you mean `show_flank`\?\)"),
    ("recieve_pass.show_flank", r"the behavior has no option `recieve_pass` \(did you mean `receive_pass`\?\)"),
])
def test_a_state_the_behavior_does_not_have_is_an_error_before_anything_runs(tmp_path, entry, message):
    path = write(tmp_path, "s.toml", ROLLING_INTO_GOAL + f'state_entered = ["{entry}"]\n')
    with pytest.raises(ScenarioError, match=message) as info:
        prepare(load_scenario(path))
    assert str(info.value).startswith(f"{path}:")


def test_the_command_stops_at_a_broken_scenario_before_running_any(tmp_path, capsys):
    good = write(tmp_path, "a_good.toml", ROLLING_INTO_GOAL + 'goal_by = "blue"\n')
    bad = write(tmp_path, "b_bad.toml", ROLLING_INTO_GOAL + 'never_entered = ["stand_up.get_upp"]\n')
    assert main(["test", str(good), str(bad)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""                       # nothing ran, not even the good one
    assert f"{bad}:" in captured.err and "has no state `get_upp` (did you mean `get_up`?)" in captured.err
    assert "Traceback" not in captured.err


def test_a_broken_behavior_is_reported_as_check_reports_it(tmp_path, capsys):
    broken = tmp_path / "agents.xabsl"
    broken.write_text("option x {")
    path = write(tmp_path, "s.toml", (ROLLING_INTO_GOAL + 'goal_by = "blue"\n').replace(str(SOCCER), str(broken)))
    assert main(["test", str(path)]) == 1
    assert "error[" in capsys.readouterr().err


def test_no_scenario_files_is_a_usage_error(tmp_path, capsys):
    assert main(["test", str(tmp_path)]) == 2
    assert "no scenario files" in capsys.readouterr().err


def test_every_shipped_scenario_loads_and_names_existing_states():
    files = sorted(SHIPPED.glob("*.toml"))
    assert len(files) >= 10
    behaviors: dict = {}
    for f in files:
        prepare(load_scenario(f), behaviors)
