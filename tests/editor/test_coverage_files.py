"""Coverage files in the IDE: the run view's `coverage_file` command over a real server reads a
coverage file of the project (`xabsl test --coverage`) and answers its entry for the project's
behavior; malformed files and paths outside the project are refused with a clear message. In
Chromium, Load coverage paints the file on the option graph and lists the states never visited."""
from __future__ import annotations

import json
import os

import pytest
from starlette.testclient import TestClient

from bench.ide_server import copy_example
from editor.server.app import create_app
from editor.server.project import Project
from xabsl.scenarios import run_scenario
from xabsl.sim.coverage import SCHEMA

from test_run_server import Run
from test_run_view import open_run_view


def write_coverage(root, name: str = "coverage.json") -> dict:
    """The coverage of one seed of a shipped scenario, written into the project as `name`."""
    result = run_scenario(root / "scenarios" / "grab_ball_ahead.toml", seeds=1, coverage=True)
    coverage = result.coverage()
    coverage.write(root / name)
    return coverage.document(root)


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    root = copy_example(tmp_path_factory.mktemp("coverage") / "soccer")
    document = write_coverage(root)
    (root / "runs").mkdir()
    return root, document


@pytest.fixture
def run(project):
    app = create_app(Project.open(project[0]), watch=False, allowed_hosts=["testserver"])
    with TestClient(app) as client, client.websocket_connect("/ws/run") as ws:
        yield Run(ws)


def _error(reply: dict) -> tuple[int, str]:
    assert "result" not in reply, reply
    return reply["status"], reply["error"]


def test_a_coverage_file_of_the_project_answers_the_entry_of_its_behavior(run, project):
    root, document = project
    (blue,) = [e for e in document["coverage"] if e["team"] == "blue"]
    report = run.request("coverage_file", path="coverage.json", team="blue")["result"]
    assert report == {**blue, "file": "coverage.json"}
    assert report["behavior"] == "agents.xabsl" and report["runs"] == 1
    assert report["options"]["grab_ball_with_head"]["states"]["holding"] > 0
    assert ["handle_game_state", "game_over"] in report["never"]
    # no entry of team red for this behavior (red played no one): the blue one
    assert run.request("coverage_file", path="coverage.json", team="red")["result"]["team"] == "blue"
    # a file further down, naming the behavior relative to itself
    write_coverage(root, "runs/nightly.json")
    nested = run.request("coverage_file", path="runs/nightly.json")["result"]
    assert nested["behavior"] == "../agents.xabsl" and nested["options"] == blue["options"]


@pytest.mark.parametrize("content, message", [
    ("{not json", "bad.json:1:2: not a coverage file (not JSON: Expecting property name"),
    ('{"schema": "xabsl-tournament/1", "games": []}', "not a coverage file (`schema` must be 'xabsl-coverage/1')"),
    ("RUNS", "`coverage[0].runs`: expected a whole number of at least 0, got -3"),
    ("STATE", "`coverage[0].options.play_soccer.states.playing`: expected a whole number of at least 0, got \"many\""),
    ("TRANSITION", "`coverage[0].options.play_soccer.transitions[0]`: expected [from state, to state, times]"),
    ("LISTED", "`coverage[0].options.play_soccer.transitions[0]`: expected [from state, to state, times]"),
    ("NEVER", "`coverage[0].never[0]`: expected [option, state] of the entry's options"),
    ("NAMES", "`coverage[0].never[0]`: expected [option, state] of the entry's options"),
    ("\udcff", "not a coverage file (not UTF-8 text"),
])
def test_a_malformed_coverage_file_is_refused_naming_the_key(run, project, content, message):
    root, document = project
    entry = json.loads(json.dumps(document["coverage"][-1]))
    if content == "RUNS":
        entry["runs"] = -3
    elif content == "STATE":
        entry["options"]["play_soccer"]["states"]["playing"] = "many"
    elif content == "TRANSITION":
        entry["options"]["play_soccer"]["transitions"] = [["playing", "no_such_state", 1]]
    elif content == "LISTED":
        entry["options"]["play_soccer"]["transitions"] = [[["playing"], "playing", 1]]
    elif content == "NEVER":
        entry["never"] = [["no_such_option", "x"]]
    elif content == "NAMES":      # names that are not names (a list cannot be looked up)
        entry["options"]["play_soccer"]["transitions"] = []
        entry["never"] = [[["play_soccer"], "playing"]]
    data = (json.dumps({"schema": SCHEMA, "coverage": [entry]}) if content.isupper() else content)
    (root / "bad.json").write_bytes(data.encode("utf-8", "surrogateescape"))
    status, error = _error(run.request("coverage_file", path="bad.json"))
    assert status == 422 and error.startswith("bad.json") and message in error, error


def test_a_file_without_the_project_s_behavior_says_what_it_covers(run, project):
    root, document = project
    other = {**document["coverage"][-1], "behavior": "../ball_chaser/agents.xabsl"}
    (root / "other.json").write_text(json.dumps({"schema": SCHEMA, "coverage": [other]}))
    status, error = _error(run.request("coverage_file", path="other.json"))
    assert status == 422
    assert error == ("other.json: no coverage of this project's behavior (agents.xabsl); "
                     "the file covers ../ball_chaser/agents.xabsl")


def test_only_json_files_inside_the_project_can_be_loaded(run, project, tmp_path):
    root, _ = project
    outside = tmp_path / "outside.json"
    outside.write_text((root / "coverage.json").read_text())
    link = root / "linked.json"
    if not link.exists():
        os.symlink(outside, link)
    for path, status, words in [("../outside.json", 403, "'..' is not allowed"),
                                (str(outside), 403, "absolute paths are not allowed"),
                                ("linked.json", 403, "resolves outside the project"),
                                ("agents.xabsl", 403, "only .json files"),
                                ("missing.json", 404, "missing.json does not exist")]:
        got, error = _error(run.request("coverage_file", path=path))
        assert (got, words in error) == (status, True), (path, error)


@pytest.mark.browser
def test_load_coverage_paints_the_file_on_the_option_graph_and_lists_never_visited_states(ide_page, behavior_copy):
    document = write_coverage(behavior_copy)     # read when asked for: the IDE is running already
    (blue,) = [e for e in document["coverage"] if e["team"] == "blue"]
    page = ide_page
    open_run_view(page)
    page.fill("[data-testid=sim-coverage-path]", "nothing.json")
    page.click("[data-testid=sim-load-coverage]")
    page.wait_for_selector(".run-message.error >> text=nothing.json does not exist")
    page.fill("[data-testid=sim-coverage-path]", "coverage.json")
    page.click("[data-testid=sim-load-coverage]")
    page.wait_for_selector("[data-testid=sim-never] .coverage-never[data-option=handle_game_state][data-state=game_over]")
    summary = page.text_content("[data-testid=sim-never] .coverage-summary")
    assert summary == (f"{len(blue['never'])} state(s) never visited in {blue['frames']} frames "
                       "of 1 run in coverage.json (team blue)")
    assert "active" in page.get_attribute("[data-testid=sim-coverage]", "class")
    page.click(".tree li.file >> text=grab_ball_with_head.xabsl")
    page.wait_for_selector("#option-graph g.node#state_holding[data-visits]")
    visits = {el.get_attribute("id"): int(el.get_attribute("data-visits"))
              for el in page.locator("#option-graph g.node[data-visits]").all()}
    expected = blue["options"]["grab_ball_with_head"]["states"]
    assert visits == {f"state_{s}": n for s, n in expected.items()}
    assert visits["state_holding"] > 0
    # the file's counts stay while the live run goes on; switching coverage off clears the graph
    page.evaluate("() => window.xabslRun.command('step', {frames: 50})")
    page.wait_for_timeout(1200)
    assert page.get_attribute("#option-graph g.node#state_holding", "data-visits") == str(expected["holding"])
    page.click("[data-testid=sim-coverage]")
    page.wait_for_function("() => !document.querySelector('#option-graph g.node[data-visits]')")
    assert page.text_content("[data-testid=sim-never]") == ""
