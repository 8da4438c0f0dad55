"""The module framework: dependency order, configuration errors, solutions switched while running."""
from __future__ import annotations

import numpy as np
import pytest

from xabsl.sim import SimError
from xabsl.sim.framework import Module, ModuleError, Solution, order_modules
from xabsl.sim.simulation import MODULES

from .conftest import walkers


class _Null(Solution):
    name = "null"

    def run(self, robots):
        pass


def _module(name, requires=(), provides=()):
    cls = type(name, (Module,), {"name": name, "requires": requires, "provides": provides, "solutions": (_Null,)})
    return cls(None, 2)


def test_modules_run_after_the_providers_of_what_they_require():
    a = _module("a", requires=("B",), provides=("A",))
    b = _module("b", requires=("C",), provides=("B",))
    c = _module("c", provides=("C",))
    assert [m.name for m in order_modules([a, b, c])] == ["c", "b", "a"]


def test_the_real_robot_runs_perception_before_modeling_before_behavior_before_motion():
    sim = walkers(1, 0)
    kinds = [m.kind for m in sim.order]
    assert kinds == sorted(kinds, key=["perception", "modeling", "behavior_control", "motion"].index)
    assert len(sim.order) == len(MODULES)


def test_a_cycle_names_both_ends():
    a = _module("a", requires=("B",), provides=("A",))
    b = _module("b", requires=("A",), provides=("B",))
    with pytest.raises(ModuleError, match=r"cycle: a -> b -> a"):
        order_modules([a, b])


def test_a_missing_provider_names_the_module_and_the_representation():
    a = _module("a", requires=("Nowhere",), provides=("A",))
    with pytest.raises(ModuleError, match="module a requires Nowhere, which no module provides"):
        order_modules([a])


def test_two_providers_are_refused():
    with pytest.raises(ModuleError, match="provided by both a and b"):
        order_modules([_module("a", provides=("X",)), _module("b", provides=("X",))])


def test_solution_switched_while_running_changes_the_output_for_that_robot_only():
    sim = walkers(2, 0, game_state="playing", seed=3)
    sim.run(seconds=2)
    sim.switch_solution("ball_model", "oracle", robots=[1])
    assert sim.modules["ball_model"].active == ["kalman", "oracle"]
    # The oracle is exact: robot 1's estimate is the true ball relative to the true pose of the
    # frame's start (robots sense the world before this frame's physics steps).
    w = sim.world
    dx, dy = w.ball[0] - w.pose[1, 0], w.ball[1] - w.pose[1, 1]
    sim.step()
    ball = sim.board["BallModel"]
    assert np.hypot(ball.x[1], ball.y[1]) == pytest.approx(np.hypot(dx, dy), abs=1e-6)
    sim.switch_solution("ball_model", "kalman")
    assert sim.modules["ball_model"].active == ["kalman", "kalman"]
    sim.run(seconds=1)


def test_unknown_module_or_solution_is_a_clear_error():
    sim = walkers(1, 0)
    with pytest.raises(SimError, match="unknown module 'ball'"):
        sim.switch_solution("ball", "kalman")
    with pytest.raises(SimError, match="module ball_model has no solution 'rbpff'.*kalman, oracle"):
        sim.switch_solution("ball_model", "rbpff")
