"""Coverage of scenario runs: counts checked against a plain per-frame count, merged runs adding
up, and `xabsl test --coverage` writing a file that reads back."""
from __future__ import annotations

from collections import Counter

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from xabsl.cli import main
from xabsl.scenarios import load_scenario, run_scenario
from xabsl.scenarios.runner import build_simulation, run_seed
from xabsl.sim.coverage import SCHEMA, Coverage, CoverageFileError, CoverageRecorder, check_document, read_document

from .conftest import ROLLING_INTO_GOAL, SHIPPED, SOCCER, write

# Three robots walk about for two seconds: the states they pass through, and some transitions.
WALKING = ROLLING_INTO_GOAL.replace("seconds = 4", "seconds = 2").replace("[ball]\nx = 2300.0", "[ball]\nx = 0.0").replace(
    "[expect]\n", """
[[robot]]
number = 2
x = -1000.0
y = 500.0

[[robot]]
number = 3
x = 1000.0
y = -500.0
angle = 90.0

[expect]
""")


def _entry(coverage: Coverage, tmp_path) -> dict:
    (entry,) = [e for e in coverage.document(tmp_path)["coverage"] if e["team"] == "blue"]
    return entry


def test_counts_are_the_robot_frames_of_each_active_state_and_the_changes_between_frames(tmp_path):
    scenario = load_scenario(write(tmp_path, "walk.toml", WALKING + 'goal_by = "red"\n'))
    sim = build_simulation(scenario, 1)
    recorder = CoverageRecorder()
    sim.add_observer(recorder)
    visits, transitions, before = Counter(), Counter(), {}

    def plain_count(sim) -> None:      # the same counts, by names, one robot and option at a time
        for r in range(sim.world.robots):
            now = {option: state for option, state in sim.active_path(r)}
            for option, state in now.items():
                visits[(option, state)] += 1
                if before.get(r, {}).get(option, state) != state:
                    transitions[(option, before[r][option], state)] += 1
            before[r] = now

    sim.add_observer(plain_count)
    sim.run(seconds=5)          # 156 frames: the recorder counts in blocks of 64
    entry = _entry(recorder.coverage, tmp_path)
    assert entry["frames"] == sim.frame and entry["runs"] == 1 and entry["agents"] == ["soccer"]
    assert (tmp_path / entry["behavior"]).resolve() == SOCCER     # relative to the given directory
    counted = {(o, s): n for o, d in entry["options"].items() for s, n in d["states"].items() if n}
    assert counted == dict(visits)
    taken = {(o, a, b): n for o, d in entry["options"].items() for a, b, n in d["transitions"]}
    assert taken == dict(transitions) and taken, "the robots change states in five seconds"
    assert sum(entry["options"]["play_soccer"]["states"].values()) == 3 * sim.frame
    never = [tuple(p) for p in entry["never"]]
    assert never == [(o, s) for o, d in entry["options"].items() for s, n in d["states"].items() if n == 0]
    assert ("play_soccer", "removed") in never


def test_frames_run_again_after_going_back_are_not_counted_twice(tmp_path):
    scenario = load_scenario(write(tmp_path, "walk.toml", WALKING + 'goal_by = "red"\n'))
    once, again = CoverageRecorder(), CoverageRecorder()
    straight, replayed = build_simulation(scenario, 1), build_simulation(scenario, 1)
    straight.add_observer(once)
    replayed.add_observer(again)

    def steps(sim, n: int) -> None:
        for _ in range(n):
            sim.step()

    steps(straight, 130)
    steps(replayed, 30)
    back = replayed.snapshot()
    steps(replayed, 100)
    replayed.restore(back)          # the timeline's seek: the same frames once more
    steps(replayed, 100)
    assert _entry(again.coverage, tmp_path) == _entry(once.coverage, tmp_path)
    # an intervention cuts the timeline: from there, the new future counts (the counts stay)
    replayed.restore(back)
    again.restart_at(30)
    steps(replayed, 20)
    assert _entry(again.coverage, tmp_path)["frames"] == 130 + 20


def test_merged_runs_are_the_sums_of_the_single_runs_in_any_order(tmp_path):
    scenario = load_scenario(write(tmp_path, "walk.toml", WALKING + 'goal_by = "red"\n'))
    merged = run_scenario(scenario, coverage=True).coverage()
    one, two = (run_seed(scenario, seed, coverage=True).coverage for seed in scenario.seeds)
    assert _entry(one, tmp_path) != _entry(two, tmp_path), "two seeds, two different runs"
    blue = merged.team("blue")
    assert np.array_equal(blue.visits, one.team("blue").visits + two.team("blue").visits)
    assert np.array_equal(blue.transitions, one.team("blue").transitions + two.team("blue").transitions)
    assert (blue.runs, blue.frames) == (2, one.team("blue").frames + two.team("blue").frames)
    backwards = Coverage()
    backwards.merge(two)
    backwards.merge(one)
    assert _entry(backwards, tmp_path) == _entry(merged, tmp_path)
    # the same seed counts the same, in this process or in a worker
    again = run_scenario(scenario, coverage=True, jobs=2).coverage()
    assert _entry(again, tmp_path) == _entry(merged, tmp_path)


def test_the_command_writes_the_merged_coverage_of_every_scenario_and_prints_a_summary(tmp_path, capsys):
    walk = write(tmp_path, "walk.toml", WALKING + 'goal_by = "red"\n')
    goal = write(tmp_path, "goal.toml", ROLLING_INTO_GOAL + 'goal_by = "blue"\n')
    out = tmp_path / "coverage.json"
    assert main(["test", str(walk), str(goal), "--coverage", str(out)]) == 1   # walk fails: no red goal
    printed = capsys.readouterr().out
    document = read_document(out)
    (entry,) = document["coverage"]
    assert document["schema"] == SCHEMA and entry["team"] == "blue" and entry["runs"] == 4
    assert (tmp_path / entry["behavior"]).resolve() == SOCCER
    alone = run_scenario(walk, coverage=True).coverage()
    alone.merge(run_scenario(goal, coverage=True).coverage())
    assert entry == _entry(alone, tmp_path)
    visited = sum(1 for d in entry["options"].values() for n in d["states"].values() if n)
    total = sum(len(d["states"]) for d in entry["options"].values())
    assert f"team blue: {visited} of {total} states visited" in printed
    never = [f"{o}.{s}" for o, s in entry["never"]]
    assert len(never) > 24, "two short scenarios leave much of the behavior unvisited"
    assert f"  never visited: {', '.join(never[:24])} and {len(never) - 24} more\n" in printed
    assert f"coverage: {out}" in printed


def test_coverage_of_the_shipped_scenarios_names_the_states_they_never_reach(tmp_path, capsys):
    out = tmp_path / "coverage.json"
    main(["test", str(SHIPPED), "--seeds", "1", "--jobs", "2", "--coverage", str(out)])
    printed = capsys.readouterr().out
    entries = {(e["behavior"].rsplit("/", 2)[-2], e["team"]): e for e in read_document(out)["coverage"]}
    assert set(entries) == {("soccer", "blue"), ("ball_chaser", "red")}
    soccer = entries[("soccer", "blue")]
    assert soccer["runs"] == len(list(SHIPPED.glob("*.toml")))
    assert soccer["options"]["grab_ball_with_head"]["states"]["holding"] > 0
    never = {f"{o}.{s}" for o, s in soccer["never"]}
    assert "handle_game_state.game_over" in never      # no scenario plays a game to its end
    line = next(ln for ln in printed.splitlines() if ln.startswith("coverage of") and "team blue" in ln)
    listed = printed.splitlines()[printed.splitlines().index(line) + 1]
    assert set(listed.removeprefix("  never visited: ").split(", ")) == never


def test_an_unwritable_coverage_file_is_a_usage_error_before_anything_runs(tmp_path, capsys):
    walk = write(tmp_path, "walk.toml", WALKING + 'goal_by = "red"\n')
    assert main(["test", str(walk), "--coverage", str(tmp_path / "no" / "c.json")]) == 2
    captured = capsys.readouterr()
    assert "cannot write" in captured.err and "no directory" in captured.err and captured.out == ""


_JSON = st.recursive(st.none() | st.booleans() | st.integers(-3, 3) | st.floats(allow_nan=False) | st.text(max_size=4),
                     lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner, max_size=3),
                     max_leaves=12)
_ENTRY = st.fixed_dictionaries({
    "behavior": _JSON | st.just("agents.xabsl"), "team": _JSON | st.just("blue"), "runs": _JSON | st.just(1),
    "frames": _JSON | st.just(2),
    "options": _JSON | st.dictionaries(st.sampled_from(["a", "b"]), st.fixed_dictionaries(
        {"states": _JSON | st.dictionaries(st.sampled_from(["x", "y"]), _JSON | st.integers(0, 3)),
         "transitions": _JSON | st.lists(st.lists(_JSON | st.sampled_from(["x", "y", 1]), max_size=3), max_size=2)})),
    "never": _JSON | st.lists(st.lists(_JSON | st.sampled_from(["a", "x"]), max_size=2), max_size=2)})


@settings(max_examples=300, deadline=None)
@given(st.one_of(_JSON, st.fixed_dictionaries({"schema": st.just(SCHEMA), "coverage": _JSON | st.lists(_ENTRY, max_size=2)})))
def test_any_json_is_a_coverage_file_or_a_clear_error(data):
    try:
        check_document(data, "c.json")
    except CoverageFileError as e:
        assert str(e).startswith("c.json: ")
