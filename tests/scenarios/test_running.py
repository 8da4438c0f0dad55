"""Running scenarios in the real simulation: expectations, pass rates, exit status, JUnit XML, the API."""
from __future__ import annotations

import io
import json
import xml.etree.ElementTree as ET

import pytest

from xabsl.cli import main
from xabsl.scenarios import assert_scenario, load_scenario, run_scenario

from .conftest import ROLLING_INTO_GOAL, SHIPPED, write


def _scenario(tmp_path, expect: str, name: str = "s.toml", replace: dict | None = None):
    text = ROLLING_INTO_GOAL + expect
    for old, new in (replace or {}).items():
        text = text.replace(old, new)
    return write(tmp_path, name, text)


def test_a_goal_that_falls_passes_and_the_run_stops_once_decided(tmp_path):
    result = run_scenario(_scenario(tmp_path, 'goal_by = "blue"\nball_held_by = "red"\n', replace={"pass_rate = 1.0": "pass_rate = 0.0"}))
    assert len(result.seeds) == 2
    for seed in result.seeds:
        checks = {c.name: c for c in seed.checks}
        assert checks["goal_by blue"].passed and checks["goal_by blue"].at_s < 1.5
        assert not checks["ball_held_by red"].passed
    result = run_scenario(_scenario(tmp_path, 'goal_by = "blue"\n'))
    assert result.passed and result.rate == 1.0
    assert all(s.sim_seconds < 2.0 for s in result.seeds), "stopped when the goal fell, not after 4 s"


def test_expectations_that_do_not_hold_fail_with_reasons(tmp_path):
    result = run_scenario(_scenario(tmp_path, 'never_entered = ["playing_goalie.guard"]\n'))
    assert not result.passed and result.rate == 0.0
    report = result.report()
    assert "0/2 seeds passed (0%, needs 100%) FAILED" in report
    assert "never_entered playing_goalie.guard: blue 1 entered it at" in report
    assert all(s.sim_seconds < 1.0 for s in result.seeds), "a violation decides the run at once"
    goal = run_scenario(_scenario(tmp_path, 'no_goal_by = "blue"\n'))
    assert "no_goal_by blue: blue scored at" in goal.report() and goal.rate == 0.0


def test_the_ball_at_the_end_and_within_s(tmp_path):
    # After the goal the ball is put back on the centre spot for the kick-off.
    assert run_scenario(_scenario(tmp_path, "ball_in_box = [-100.0, -100.0, 100.0, 100.0]\n")).passed
    late = run_scenario(_scenario(tmp_path, 'within_s = 0.2\ngoal_by = "blue"\n'))
    assert not late.passed and len(late.seeds) == 2
    assert all(s.failures()[0].detail == "not within 0.2 s" for s in late.seeds)


def test_states_entered_and_events(tmp_path):
    result = run_scenario(_scenario(tmp_path, 'state_entered = ["playing_goalie.guard"]\nevents = ["goal", "state"]\n'))
    assert result.passed


def test_worker_processes_give_the_same_outcomes(tmp_path):
    path = _scenario(tmp_path, 'goal_by = "blue"\nnever_entered = ["stand_up.get_up"]\n')
    one = run_scenario(path, jobs=1)
    two = run_scenario(path, jobs=2)
    assert [s.checks for s in one.seeds] == [s.checks for s in two.seeds]
    assert [s.sim_seconds for s in one.seeds] == [s.sim_seconds for s in two.seeds]


def test_the_python_api_inside_pytest(tmp_path):
    assert assert_scenario(_scenario(tmp_path, 'goal_by = "blue"\n'), seeds=1).rate == 1.0
    with pytest.raises(AssertionError, match=r"seed 1: goal_by red: not within 4 s"):
        assert_scenario(_scenario(tmp_path, 'goal_by = "red"\n'), seeds=1)


def test_the_command_exit_status_json_and_junit(tmp_path, capsys):
    good = _scenario(tmp_path, 'goal_by = "blue"\n', name="good.toml")
    bad = _scenario(tmp_path, 'goal_by = "red"\n', name="bad.toml", replace={"ball rolls into the goal": "red scores"})
    junit = tmp_path / "report.xml"
    assert main(["test", str(good), "--junit", str(junit)]) == 0
    assert "1 scenarios: 1 passed, 0 failed" in capsys.readouterr().out
    assert main(["test", str(good), str(bad), "--junit", str(junit), "--format", "json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert [(d["name"], d["passed"], d["rate"]) for d in data] == [("ball rolls into the goal", True, 1.0),
                                                                     ("red scores", False, 0.0)]
    root = ET.parse(junit).getroot()
    suite = root.find("testsuite")
    assert (suite.get("tests"), suite.get("failures")) == ("2", "1")
    cases = {c.get("name"): c for c in suite.findall("testcase")}
    assert cases["ball rolls into the goal"].find("failure") is None
    failure = cases["red scores"].find("failure")
    assert "0/2 seeds passed" in failure.get("message") and "seed 2: goal_by red" in failure.text
    assert "seed 1: failed" in cases["red scores"].find("system-out").text


def test_the_shipped_scenarios_pass_at_their_rates(tmp_path, capsys):
    junit = tmp_path / "junit.xml"
    code = main(["test", str(SHIPPED), "--jobs", "2", "--junit", str(junit)])
    out = capsys.readouterr().out
    assert code == 0, out
    cases = ET.parse(junit).getroot().find("testsuite").findall("testcase")
    assert len(cases) >= 10 and all(c.find("failure") is None for c in cases)
    assert len({load_scenario(f).name for f in SHIPPED.glob("*.toml")}) == len(cases)



class _Terminal(io.StringIO):
    """A stderr that says it is a terminal, so the progress bar draws into it."""

    def isatty(self) -> bool:
        return True


def test_a_progress_bar_on_a_terminal(tmp_path):
    from xabsl.cli import build_parser
    from xabsl.scenarios import test_command

    path = _scenario(tmp_path, 'goal_by = "blue"\n')
    args = build_parser("test").parse_args(["test", str(path)])
    err = _Terminal()
    assert test_command.run(args, stdout=io.StringIO(), stderr=err) == 0
    assert "scenarios" in err.getvalue() and "2/2" in err.getvalue()
