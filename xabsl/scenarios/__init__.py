"""Scenario tests: a situation in the simulation, what must happen in it, and a pass rate over seeds.

    from xabsl.scenarios import assert_scenario, load_scenario, run_scenario
    assert_scenario("examples/behaviors/soccer/scenarios/receiver_shows_flank.toml", seeds=3)

`xabsl test [PATH ...]` runs scenario files from the command line; `docs/scenarios.md` describes
the file format.
"""
from .expectations import Check, ExpectationWatcher
from .junit import junit_xml, write_junit
from .runner import (ScenarioResult, SeedResult, assert_scenario, build_simulation, collect, prepare,
                     run_scenario, run_seed)
from .scenario import Expectations, RobotPlacement, Scenario, ScenarioError, check_states, load_scenario

__all__ = ["Check", "ExpectationWatcher", "Expectations", "RobotPlacement", "Scenario", "ScenarioError",
           "ScenarioResult", "SeedResult", "assert_scenario", "build_simulation", "check_states", "collect",
           "junit_xml", "load_scenario", "prepare", "run_scenario", "run_seed", "write_junit"]
