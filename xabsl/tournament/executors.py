"""Where the games run: worker processes on this machine (the default) or Ray tasks.

Both take the same `GameSpec`s and return the same records (`play_game` is a pure function of
its spec), in schedule order; `on_done(record)` is called as each game finishes, in whatever order
they finish.
"""
from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from typing import Callable

from .games import GameSpec, play_game

OnDone = Callable[[dict], None]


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
    (whose nodes must have xabsl installed and the behaviors at the same paths)."""
    try:
        import ray
    except ImportError:
        raise ExecutorError("--ray needs Ray: pip install 'xabsl[cluster]'") from None
    started = not ray.is_initialized()
    if started:
        try:
            if address:
                ray.init(address=address, log_to_driver=False, configure_logging=False)
            else:
                # A private local instance for one tournament needs no token authentication.
                os.environ.setdefault("RAY_AUTH_MODE", "disabled")
                ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False, configure_logging=False)
        except (ConnectionError, RuntimeError, ValueError) as e:
            raise ExecutorError(f"cannot start or reach Ray{' at ' + address if address else ''}: {e}") from None
    try:
        task = ray.remote(num_cpus=1)(play_game)
        pending = [task.remote(spec) for spec in specs]
        records: dict[int, dict] = {}
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            record = ray.get(done[0])
            records[record["game"]] = record
            if on_done:
                on_done(record)
        return [records[s.index] for s in specs]
    finally:
        if started:
            ray.shutdown()
