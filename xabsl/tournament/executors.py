"""Where the games run: worker processes on this machine (the default) or Ray tasks.

Both take the same `GameSpec`s and return the same records (`play_game` is a pure function of
its spec), in schedule order; `on_done(record)` is called as each game finishes, in whatever order
they finish.
"""
from __future__ import annotations

import os
import re
import shutil
import tempfile
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import replace
from multiprocessing import get_context
from pathlib import Path
from typing import Callable

from ..check_command import resolve_root
from ..compiler.workspace import Workspace
from .games import Entrant, GameSpec, play_game

OnDone = Callable[[dict], None]
CONNECT_TIMEOUT_S = 5.0     # for a Ray cluster's address: enough across a network, short enough to fail fast


class ExecutorError(Exception):
    """The games could not be run (Ray missing or unreachable, a worker died)."""


def run_local(specs: list[GameSpec], jobs: int, on_done: OnDone | None = None) -> list[dict]:
    """Games in `jobs` worker processes (in this process when jobs is 1)."""
    records: dict[int, dict] = {}
    if jobs <= 1:
        for spec in specs:
            records[spec.index] = play_game(spec)
            if on_done:
                on_done(records[spec.index])
    else:
        from concurrent.futures.process import BrokenProcessPool
        try:
            with ProcessPoolExecutor(max_workers=jobs, mp_context=get_context("spawn")) as pool:
                futures = {pool.submit(play_game, spec): spec for spec in specs}
                for future in as_completed(futures):
                    record = future.result()
                    records[record["game"]] = record
                    if on_done:
                        on_done(record)
        except BrokenProcessPool:
            raise ExecutorError("a worker process ended abruptly (out of memory?)") from None
    return [records[s.index] for s in specs]


def run_ray(specs: list[GameSpec], address: str | None, jobs: int, on_done: OnDone | None = None) -> list[dict]:
    """Games as Ray tasks: on a local Ray instance with `jobs` CPUs, or on the cluster at `address`
    (`HOST:PORT` of its head, or `ray://HOST:PORT` through Ray Client). Unless the caller has
    connected to Ray already, the behaviors' source files travel with the job as its working
    directory, so the cluster's nodes need xabsl installed but not the behaviors."""
    try:
        import ray
    except ImportError:
        raise ExecutorError("--ray needs Ray: pip install 'xabsl[cluster]'") from None
    where = f" at {address}" if address else ""
    started = not ray.is_initialized()
    with tempfile.TemporaryDirectory(prefix="xabsl-tournament-") as staging:
        if started:
            if address:
                check_reachable(address)
            specs = stage_behaviors(specs, Path(staging))
            options = dict(runtime_env={"working_dir": staging}, log_to_driver=False, configure_logging=False)
            try:
                if address:
                    _connect(ray, address, options)
                else:
                    # A private local instance for one tournament needs no token authentication.
                    os.environ.setdefault("RAY_AUTH_MODE", "disabled")
                    ray.init(num_cpus=jobs, include_dashboard=False, **options)
            except (ConnectionError, RuntimeError, ValueError) as e:
                raise ExecutorError(f"cannot start or reach Ray{where}: {_first_line(e)}") from None
        else:
            # Tasks of a session the caller opened run in its working directory, not this one.
            specs = [replace(s, a=_absolute(s.a), b=_absolute(s.b)) for s in specs]
        try:
            task = ray.remote(num_cpus=1)(play_game)
            pending = [task.remote(spec) for spec in specs]
            records: dict[int, dict] = {}
            while pending:
                done, pending = ray.wait(pending, num_returns=1)
                try:
                    record = ray.get(done[0])
                except ray.exceptions.RayError as e:
                    raise ExecutorError(f"a game failed on Ray{where}: {_task_failure(e)}") from None
                records[record["game"]] = record
                if on_done:
                    on_done(record)
            return [records[s.index] for s in specs]
        finally:
            if started:
                ray.shutdown()


CLIENT_ATTEMPTS = 3   # Ray Client connections (ray://); see _connect


def _connect(ray, address: str, options: dict) -> None:
    """`ray.init` at a cluster's address. Ray Client's proxy starts a server process per connection
    by forking its multithreaded gRPC process, and that child dies now and then (ray-project/ray
    issue 63202, about one connection in 15): the connection fails with "Initialization failure
    from server" and nothing in the logs. A new connection gets a new server, so that failure is
    tried again, up to CLIENT_ATTEMPTS times in all."""
    for attempt in range(1, CLIENT_ATTEMPTS + 1):
        try:
            ray.init(address=address, **options)
            return
        except ConnectionError as e:
            if attempt == CLIENT_ATTEMPTS or not str(e).startswith("Initialization failure from server"):
                raise
            ray.shutdown()


def check_reachable(address: str, timeout_s: float = CONNECT_TIMEOUT_S) -> None:
    """Raises ExecutorError unless a gRPC server (a Ray head or its Ray Client server) answers at
    `address` within `timeout_s`. `ray.init` itself retries an unreachable address for minutes."""
    import grpc

    target = address.removeprefix("ray://")
    host, _, port = target.rpartition(":")
    if not host or not port.isdigit():
        raise ExecutorError(f"--address {address}: expected HOST:PORT (the address `ray start --head` prints) "
                            f"or ray://HOST:PORT (Ray Client)")
    channel = grpc.insecure_channel(target)
    try:
        grpc.channel_ready_future(channel).result(timeout=timeout_s)
    except grpc.FutureTimeoutError:
        raise ExecutorError(f"no Ray cluster answers at {address} (waited {timeout_s:g} s); "
                            f"start one with `ray start --head` or check the address") from None
    finally:
        channel.close()


def stage_behaviors(specs: list[GameSpec], into: Path) -> list[GameSpec]:
    """Copies the source files of each behavior of `specs` (the files its compilation reads, with
    their relative layout) into a directory of `into`, and returns the specs with behavior paths
    relative to `into`: the paths a task finds in a copy of `into` as its working directory."""
    staged: dict[Path, str] = {}

    def moved(entrant: Entrant) -> Entrant:
        root = resolve_root(Path(entrant.behavior)).resolve()
        if root not in staged:
            files = Workspace(root).analyze().files
            base = Path(os.path.commonpath([root.parent, *(f.parent for f in files)]))
            directory = f"behavior_{len(staged) + 1}"
            for f in files:
                target = into / directory / f.relative_to(base)
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(f, target)
            staged[root] = f"{directory}/{root.relative_to(base).as_posix()}"
        return replace(entrant, behavior=staged[root])

    return [replace(s, a=moved(s.a), b=moved(s.b)) for s in specs]


def _absolute(entrant: Entrant) -> Entrant:
    return replace(entrant, behavior=str(Path(entrant.behavior).resolve()))


def _first_line(error: BaseException) -> str:
    text = str(error).strip()
    return text.splitlines()[0] if text else type(error).__name__


def _task_failure(error) -> str:
    """What went wrong in a Ray task, in one line (the task's own exception where there is one)."""
    cause = getattr(error, "cause", None)       # a RayTaskError's: the exception the game raised
    message = f"{type(cause).__name__}: {_first_line(cause)}" if isinstance(cause, BaseException) else \
        f"{type(error).__name__}: {_first_line(error)}"
    # A worker that cannot import xabsl fails unpickling the task: a RaySystemError that names the module.
    if re.search(r"No module named 'xabsl(\.[\w.]+)?'", message):
        return "xabsl is not installed on a node of the cluster (docs/tournaments.md, 'On a Ray cluster')"
    return message
