"""`xabsl tournament --ray --address`: the games on an existing Ray cluster, a real head node
started for these tests only, through the command as a user runs it."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
import time
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

import pytest

from xabsl.compiler.workspace import Workspace
from xabsl.tournament import run_tournament
from xabsl.tournament.executors import CLIENT_ATTEMPTS, ExecutorError, _connect, check_reachable, stage_behaviors
from xabsl.tournament.games import schedule

from .conftest import BALL_CHASER, SMALL, SOCCER, without_wall_time
from .ray_head import RayHead, free_ports

XABSL = [sys.executable, "-m", "xabsl"]


@contextmanager
def running(head: RayHead, **env: str):
    try:
        head.start(**env)
        yield head
    finally:
        left = head.stop()
        assert not left, f"processes of a test's Ray head still running: {left}"


@pytest.fixture(scope="module")
def ray_head(tmp_path_factory):
    # A short directory: Ray's socket paths under it must stay within 107 bytes.
    with running(RayHead(tmp_path_factory.mktemp("ray"))) as head:
        yield head


@pytest.fixture(scope="module")
def head_without_xabsl(tmp_path_factory):
    """A head whose worker processes cannot import xabsl, as on a node where it is not installed."""
    blocker = tmp_path_factory.mktemp("no_xabsl")
    (blocker / "sitecustomize.py").write_text(NO_XABSL)
    with running(RayHead(tmp_path_factory.mktemp("ray")), PYTHONPATH=str(blocker)) as head:
        yield head


# Imported at start-up by every Python process that has its directory on PYTHONPATH.
NO_XABSL = """import sys


class NoXabsl:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] == "xabsl":
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)


sys.meta_path.insert(0, NoXabsl())
"""


def tournament(cwd, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*XABSL, "tournament", *args], cwd=cwd, capture_output=True, text=True, timeout=300)


def test_a_tournament_on_an_existing_cluster_gives_the_local_workers_results(ray_head, tmp_path):
    # The behaviors in a directory of their own, named relative to it: the cluster's workers run
    # elsewhere (in the head's directory), so they find the games' behaviors only in the copy the
    # job brings along.
    shutil.copytree(SOCCER, tmp_path / "soccer")
    shutil.copytree(BALL_CHASER, tmp_path / "ball_chaser")
    command = ["ball_chaser", "soccer", "--vs-agent", "soccer", "--games", "4", "--seconds", "60",
               "--seed-base", "5", "--json"]
    local = tournament(tmp_path, *command, "--jobs", "2")
    on_cluster = tournament(tmp_path, *command, "--ray", "--address", ray_head.address)
    assert local.returncode == 0 and on_cluster.returncode == 0, on_cluster.stderr
    local, on_cluster = json.loads(local.stdout), json.loads(on_cluster.stdout)
    assert on_cluster["executor"]["kind"] == "ray" and on_cluster["executor"]["address"] == ray_head.address
    assert len(on_cluster["games"]) == 4 and on_cluster["a"] == local["a"] and on_cluster["b"] == local["b"]
    assert without_wall_time(on_cluster["games"]) == without_wall_time(local["games"])
    assert on_cluster["statistics"] == local["statistics"]


def test_a_ray_client_address_runs_the_games_too(ray_head, tmp_path):
    short = replace(SMALL, games=2, seconds=10.0, jobs=1)
    run = tournament(tmp_path, str(BALL_CHASER), str(SOCCER), "--vs-agent", "soccer", "--games", "2",
                     "--seconds", "10", "--seed-base", str(short.seed_base), "--ray",
                     "--address", f"ray://127.0.0.1:{ray_head.client_port}", "--json")
    assert run.returncode == 0, run.stderr
    assert without_wall_time(json.loads(run.stdout)["games"]) == without_wall_time(run_tournament(short)["games"])


class FlakyClient:
    """`ray` whose first `failures` connections fail as a Ray Client server dying at its start does
    (ray-project/ray issue 63202), which a real cluster does now and then but not on demand."""

    def __init__(self, failures: int, message: str = "Initialization failure from server:\n") -> None:
        self.failures, self.message, self.calls = failures, message, []

    def init(self, address, **options):
        self.calls.append("init")
        if self.calls.count("init") <= self.failures:
            raise ConnectionAbortedError(self.message)

    def shutdown(self):
        self.calls.append("shutdown")


def test_a_ray_client_server_that_dies_at_its_start_is_connected_to_again():
    ray = FlakyClient(failures=CLIENT_ATTEMPTS - 1)
    _connect(ray, "ray://127.0.0.1:1", {})
    assert ray.calls == ["init", "shutdown"] * (CLIENT_ATTEMPTS - 1) + ["init"]
    with pytest.raises(ConnectionAbortedError, match="Initialization failure"):
        _connect(FlakyClient(failures=CLIENT_ATTEMPTS), "ray://127.0.0.1:1", {})
    other = FlakyClient(failures=1, message="Ray Client connection timed out")   # not that race: no retry
    with pytest.raises(ConnectionAbortedError, match="timed out"):
        _connect(other, "ray://127.0.0.1:1", {})
    assert other.calls == ["init"]


def test_an_address_where_no_cluster_listens_is_a_clear_error_within_seconds(tmp_path):
    address = f"127.0.0.1:{free_ports(1)[0]}"
    start = time.monotonic()
    run = tournament(tmp_path, str(BALL_CHASER), str(SOCCER), "--vs-agent", "soccer", "--games", "2",
                     "--seconds", "10", "--ray", "--address", address)
    assert time.monotonic() - start < 60        # `ray.init` alone keeps retrying for many minutes
    assert run.returncode == 2
    assert run.stderr.splitlines() == [
        f"xabsl: error: no Ray cluster answers at {address} (waited 5 s); "
        "start one with `ray start --head` or check the address"]
    assert run.stdout == ""


def test_a_malformed_address_is_a_usage_error(tmp_path):
    run = tournament(tmp_path, str(BALL_CHASER), str(SOCCER), "--games", "2", "--ray", "--address", "head-node")
    assert run.returncode == 2
    assert run.stderr.splitlines() == [
        "xabsl: error: --address head-node: expected HOST:PORT (the address `ray start --head` prints) "
        "or ray://HOST:PORT (Ray Client)"]


def test_a_node_without_xabsl_is_named_in_a_one_line_error(head_without_xabsl, tmp_path):
    run = tournament(tmp_path, str(BALL_CHASER), str(SOCCER), "--vs-agent", "soccer", "--games", "2",
                     "--seconds", "10", "--ray", "--address", head_without_xabsl.address)
    assert run.returncode == 2
    assert run.stderr.splitlines() == [
        f"xabsl: error: a game failed on Ray at {head_without_xabsl.address}: xabsl is not installed on a node "
        "of the cluster (docs/tournaments.md, 'On a Ray cluster')"]


def test_stopping_a_head_ends_its_processes_and_no_other_ray(ray_head, head_without_xabsl):
    # After the test above: this one stops the second head for good.
    mine, other = set(head_without_xabsl.processes()), set(ray_head.processes())
    assert mine and other and not mine & other
    assert head_without_xabsl.stop() == []
    with pytest.raises(ExecutorError, match="no Ray cluster answers"):
        check_reachable(head_without_xabsl.address, timeout_s=2)
    # The module's head still answers, with its services (its idle workers may come and go).
    check_reachable(ray_head.address)
    assert {"gcs_server", "raylet"} <= {program(pid) for pid in ray_head.processes()}


def program(pid: int) -> str:
    return Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")[0].decode().rsplit("/", 1)[-1]


def test_the_behaviors_travel_as_their_compilations_files_in_their_layout(tmp_path):
    specs = stage_behaviors(schedule(SMALL.a, SMALL.b, 2, 1, 10.0), tmp_path)
    # The ball chaser includes symbols of the soccer behavior (../soccer/...): its copy keeps both.
    chaser, soccer = specs[0].a.behavior, specs[0].b.behavior
    assert chaser == "behavior_1/ball_chaser/agents.xabsl" and soccer == "behavior_2/agents.xabsl"
    for staged, original in ((chaser, BALL_CHASER), (soccer, SOCCER)):
        originals = Workspace(original / "agents.xabsl").analyze().files
        copies = Workspace(tmp_path / staged).analyze().files
        assert [c.read_bytes() for c in copies] == [o.read_bytes() for o in originals]
    staged_files = {p for p in tmp_path.rglob("*") if p.is_file()}
    assert len(staged_files) == len(Workspace(BALL_CHASER / "agents.xabsl").analyze().files) + \
        len(Workspace(SOCCER / "agents.xabsl").analyze().files)
