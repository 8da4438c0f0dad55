"""Running a scenario over its seeds: set-up, the watched run, pass rates.

    from xabsl.scenarios import run_scenario
    result = run_scenario("examples/behaviors/soccer/scenarios/goalie_blocks_rolling_ball.toml")
    assert result.passed, result.report()

Each seed is an independent game (the scenario's set-up, the seed's random streams). A run ends
after `seconds` of simulated time or as soon as its outcome is decided (see ExpectationWatcher).
With `jobs > 1` the seeds run in worker processes; results do not depend on `jobs`.
"""
from __future__ import annotations

import math
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path
from typing import Callable

from xabsl.sim import SimConfig, SimError, Simulation, TeamSetup
from xabsl.sim.coverage import Coverage, CoverageRecorder

from .expectations import Check, ExpectationWatcher
from .scenario import Scenario, ScenarioError, check_states, load_scenario

_GAME_STATE = {"initial": "_initial"}     # the simulation spells INITIAL as the behavior does


@dataclass(frozen=True)
class SeedResult:
    """One seed's run: every expectation's outcome (and its coverage, when asked for)."""

    seed: int
    checks: tuple[Check, ...]
    sim_seconds: float
    wall_seconds: float
    coverage: Coverage | None = None

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def failures(self) -> list[Check]:
        return [c for c in self.checks if not c.passed]


@dataclass(frozen=True)
class ScenarioResult:
    """A scenario's runs; `passed` when the share of passing seeds reaches its `pass_rate`."""

    scenario: Scenario
    seeds: tuple[SeedResult, ...]

    @property
    def rate(self) -> float:
        return sum(s.passed for s in self.seeds) / len(self.seeds)

    @property
    def passed(self) -> bool:
        return self.rate + 1e-9 >= self.scenario.pass_rate

    @property
    def wall_seconds(self) -> float:
        return sum(s.wall_seconds for s in self.seeds)

    def coverage(self) -> Coverage:
        """The merged coverage of the seeds' runs (empty unless run with `coverage=True`)."""
        total = Coverage()
        for s in self.seeds:
            if s.coverage is not None:
                total.merge(s.coverage)
        return total

    def report(self) -> str:
        """A few lines: the pass rate against the required one, then each failing seed's reasons."""
        s = self.scenario
        ok = sum(x.passed for x in self.seeds)
        verdict = "ok" if self.passed else "FAILED"
        lines = [f"{s.name}: {ok}/{len(self.seeds)} seeds passed ({self.rate:.0%}, needs {s.pass_rate:.0%}) {verdict}"]
        for seed in self.seeds:
            for c in seed.failures():
                lines.append(f"  seed {seed.seed}: {c.name}: {c.detail}")
        return "\n".join(lines)


def build_simulation(scenario: Scenario, seed: int, behaviors: dict | None = None) -> Simulation:
    """The scenario's situation in a new simulation for `seed` (raises ScenarioError, BehaviorError)."""
    blue = TeamSetup(scenario.behavior, scenario.agent, players=scenario.players("blue"))
    red = (TeamSetup(scenario.opponent, scenario.opponent_agent, players=scenario.players("red"))
           if scenario.opponent else None)
    config = SimConfig(blue=blue, red=red, seed=seed, solutions=dict(scenario.solutions),
                       game_state=_GAME_STATE.get(scenario.game_state, scenario.game_state),
                       auto_game=scenario.auto_game)
    try:
        sim = Simulation(config, behaviors=behaviors)
    except SimError as e:
        raise ScenarioError(f"{scenario.path}: {e}") from None
    for i, r in enumerate(scenario.robots):
        try:
            sim.place_robot(r.team, r.number, r.x, r.y, math.radians(r.angle))
            # The circle centre is in the team's frame; red plays towards -x in the first half.
            side = 1.0 if r.team == "blue" else -1.0
            hx, hy = r.home if r.home is not None else (side * r.x, side * r.y)
            sim.set_challenge_home(r.team, r.number, hx, hy)
            if r.penalized:
                sim.game.penalize(sim.robot_index(r.team, r.number))
        except SimError as e:
            raise ScenarioError(f"{scenario.path}: key `robot[{i}]`: {e}") from None
    try:
        sim.place_ball(*scenario.ball)
    except SimError as e:
        raise ScenarioError(f"{scenario.path}: key `ball`: {e}") from None
    return sim


def prepare(scenario: Scenario, behaviors: dict | None = None) -> None:
    """Everything that can go wrong before a game runs: the behaviors compile and bind, the
    set-up is possible, and every state the expectations name exists (raises on a problem)."""
    sim = build_simulation(scenario, scenario.seeds[0], behaviors)
    check_states(scenario, sim.behaviors[0].model)


def run_seed(scenario: Scenario, seed: int, behaviors: dict | None = None, coverage: bool = False) -> SeedResult:
    """One watched run of the scenario; with `coverage`, the states and transitions it visited
    (xabsl.sim.coverage) come with the result."""
    start = time.perf_counter()
    sim = build_simulation(scenario, seed, behaviors)
    watcher = ExpectationWatcher(scenario.expect)
    sim.add_observer(watcher)
    recorder = CoverageRecorder() if coverage else None
    if recorder is not None:
        sim.add_observer(recorder)
    sim.run(seconds=scenario.seconds, until=lambda s: watcher.decided)
    checks = tuple(watcher.finish(sim))
    return SeedResult(seed, checks, sim.time_ms / 1000.0, time.perf_counter() - start,
                      recorder.coverage if recorder is not None else None)


_WORKER_BEHAVIORS: dict = {}   # compiled behaviors, one cache per worker process


def _run_seed_in_worker(scenario: Scenario, seed: int, coverage: bool) -> SeedResult:
    return run_seed(scenario, seed, _WORKER_BEHAVIORS, coverage)


def run_scenario(source: Scenario | Path | str, seeds: int | None = None, jobs: int = 1,
                 behaviors: dict | None = None,
                 progress: Callable[[SeedResult], None] | None = None,
                 coverage: bool = False) -> ScenarioResult:
    """Loads (if given a path), checks and runs a scenario over its seeds (or the first `seeds`).

    Raises ScenarioError or BehaviorError before anything runs when the scenario or a behavior is
    broken. `progress` is called after each seed. With `coverage`, each seed's result carries its
    coverage (`ScenarioResult.coverage()` merges them)."""
    scenario = source if isinstance(source, Scenario) else load_scenario(source)
    behaviors = {} if behaviors is None else behaviors
    prepare(scenario, behaviors)
    chosen = scenario.seeds[:seeds] if seeds else scenario.seeds
    results: list[SeedResult] = []
    if jobs <= 1 or len(chosen) == 1:
        for seed in chosen:
            results.append(run_seed(scenario, seed, behaviors, coverage))
            if progress:
                progress(results[-1])
    else:
        try:
            with ProcessPoolExecutor(max_workers=min(jobs, len(chosen)), mp_context=get_context("spawn")) as pool:
                for result in pool.map(_run_seed_in_worker, [scenario] * len(chosen), chosen,
                                       [coverage] * len(chosen)):
                    results.append(result)
                    if progress:
                        progress(result)
        except BrokenProcessPool:
            raise ScenarioError(f"{scenario.path}: a worker process ended abruptly (out of memory?)") from None
    return ScenarioResult(scenario, tuple(results))


def assert_scenario(source: Scenario | Path | str, seeds: int | None = None, jobs: int = 1,
                    behaviors: dict | None = None) -> ScenarioResult:
    """`run_scenario`, raising AssertionError with the report when the pass rate is not reached
    (for use inside pytest)."""
    result = run_scenario(source, seeds=seeds, jobs=jobs, behaviors=behaviors)
    if not result.passed:
        raise AssertionError(result.report())
    return result


def collect(paths: list[Path]) -> list[Path]:
    """Scenario files: a file stands for itself; a directory for every `*.toml` below it that lies
    in a directory named `scenarios` (the directory itself included). Sorted, without repeats."""
    found: list[Path] = []
    for p in paths:
        if p.is_dir():
            candidates = list(p.rglob("*.toml"))
            found += sorted(f for f in candidates
                            if "scenarios" in f.relative_to(p).parts[:-1] or p.resolve().name == "scenarios")
        else:
            found.append(p)
    unique: dict[Path, Path] = {}
    for f in found:
        unique.setdefault(f.resolve(), f)
    return list(unique.values())
