"""The schedule of paired seeds, bootstrap intervals and the regression comparison."""
from __future__ import annotations

import numpy as np
import pytest

from xabsl.tournament import Entrant, bootstrap_mean, compare, schedule, summarize


def _record(seed: int, diff: int, blue: str = "A") -> dict:
    b = max(diff, 0)
    a = b - diff
    return {"seed": seed, "blue": blue, "goal_difference": diff, "goals": {"A": a, "B": b},
            "result": "B" if diff > 0 else ("A" if diff < 0 else "draw"), "possession": {"A": 0.5, "B": 0.5}}


def test_each_seed_is_played_twice_with_the_sides_swapped():
    specs = schedule(Entrant("a"), Entrant("b", "x"), games=6, seed_base=10, seconds=30.0)
    assert [(s.index, s.seed, s.a_is_blue) for s in specs] == [
        (0, 10, True), (1, 10, False), (2, 11, True), (3, 11, False), (4, 12, True), (5, 12, False)]
    with pytest.raises(ValueError, match="even"):
        schedule(Entrant("a"), Entrant("b"), games=5, seed_base=1, seconds=30.0)


def test_bootstrap_interval_contains_the_mean_and_is_reproducible():
    values = np.array([0.0, 1.0, 2.0, 3.0, 1.0, 2.0, 0.5, 1.5])
    first = bootstrap_mean(values)
    assert first == bootstrap_mean(values)
    assert first["mean"] == pytest.approx(values.mean())
    assert first["low"] < first["mean"] < first["high"]
    assert first["high"] - first["low"] < values.max() - values.min()
    assert bootstrap_mean(np.array([2.0, 2.0, 2.0])) == {"mean": 2.0, "low": 2.0, "high": 2.0}


def test_summary_resamples_seed_pairs():
    records = [_record(1, 2), _record(1, 0, "B"), _record(2, -1), _record(2, 1, "B")]
    s = summarize(records)
    assert (s["games"], s["pairs"]) == (4, 2)
    assert s["goal_difference"]["mean"] == 0.5     # pairs average to 1.0 and 0.0
    assert s["win_rate"]["mean"] == 0.5 and s["draw_rate"]["mean"] == 0.25 and s["loss_rate"]["mean"] == 0.25


def test_regression_comparison_paired_and_unpaired():
    old = [_record(s, d) for s, d in [(1, 2), (1, 3), (2, 2), (2, 1), (3, 3), (3, 2)]]
    same = compare(old, old)
    assert same["paired"] and not same["worse"] and same["goal_difference_change"]["mean"] == 0.0
    worse = [dict(r, goal_difference=r["goal_difference"] - 2) for r in old]
    result = compare(old, worse)
    assert result["worse"] and result["goal_difference_change"]["high"] < 0
    better_elsewhere = [dict(r, seed=r["seed"] + 10) for r in old]
    unpaired = compare(old, better_elsewhere)
    assert not unpaired["paired"] and not unpaired["worse"]
