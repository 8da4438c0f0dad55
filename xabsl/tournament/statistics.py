"""Tournament statistics: means with 95 % bootstrap intervals over seed pairs, and the regression gate.

The unit of resampling is the seed pair (the two games of one seed, sides swapped), because the
two games of a pair share the seed's luck. The bootstrap is a plain percentile bootstrap with a
fixed generator seed, so the same records always give the same intervals.
"""
from __future__ import annotations

import numpy as np

RESAMPLES = 10000
LEVEL = 0.95


def bootstrap_mean(values: np.ndarray, seed: int = 0) -> dict:
    """Mean of `values` (one per pair) with a percentile bootstrap interval."""
    values = np.asarray(values, dtype=float)
    if len(values) == 0:
        return {"mean": None, "low": None, "high": None}
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, len(values), size=(RESAMPLES, len(values)))
    means = values[idx].mean(axis=1)
    tail = (1 - LEVEL) / 2 * 100
    low, high = np.percentile(means, [tail, 100 - tail])
    return {"mean": round(float(values.mean()), 4), "low": round(float(low), 4), "high": round(float(high), 4)}


def by_pair(records: list[dict], value) -> tuple[list[int], np.ndarray]:
    """Seeds and the mean of `value(record)` over each seed's two games."""
    pairs: dict[int, list[float]] = {}
    for r in records:
        pairs.setdefault(r["seed"], []).append(float(value(r)))
    seeds = sorted(pairs)
    return seeds, np.array([np.mean(pairs[s]) for s in seeds])


def summarize(records: list[dict]) -> dict:
    """B's goal difference, win/draw/loss rates, goals and possession, each with its interval."""
    metrics = {
        "goal_difference": lambda r: r["goal_difference"],
        "win_rate": lambda r: r["result"] == "B",
        "draw_rate": lambda r: r["result"] == "draw",
        "loss_rate": lambda r: r["result"] == "A",
        "goals_b": lambda r: r["goals"]["B"],
        "goals_a": lambda r: r["goals"]["A"],
        "possession_b": lambda r: r["possession"]["B"],
    }
    out = {"games": len(records), "pairs": len({r["seed"] for r in records})}
    for name, value in metrics.items():
        out[name] = bootstrap_mean(by_pair(records, value)[1])
    return out


def compare(old: list[dict], new: list[dict]) -> dict:
    """The change of B's mean goal difference from `old` records to `new` ones, with its interval.

    On the same seeds the difference is taken per seed pair (paired); otherwise the two sets are
    resampled independently. `worse` is true when the whole interval lies below zero."""
    old_seeds, old_values = by_pair(old, lambda r: r["goal_difference"])
    new_seeds, new_values = by_pair(new, lambda r: r["goal_difference"])
    if old_seeds == new_seeds:
        change = bootstrap_mean(new_values - old_values)
        paired = True
    else:
        rng = np.random.default_rng(0)
        a = old_values[rng.integers(0, len(old_values), size=(RESAMPLES, len(old_values)))].mean(axis=1)
        b = new_values[rng.integers(0, len(new_values), size=(RESAMPLES, len(new_values)))].mean(axis=1)
        tail = (1 - LEVEL) / 2 * 100
        low, high = np.percentile(b - a, [tail, 100 - tail])
        change = {"mean": round(float(new_values.mean() - old_values.mean()), 4),
                  "low": round(float(low), 4), "high": round(float(high), 4)}
        paired = False
    return {"goal_difference_change": change, "paired": paired, "worse": change["high"] < 0}
