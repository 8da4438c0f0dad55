"""Games as tasks on a real local Ray instance (two CPUs) give the local workers' records."""
from __future__ import annotations

from dataclasses import replace

from xabsl.tournament import run_tournament

from .conftest import SMALL, without_wall_time


def test_ray_tasks_give_the_same_results_as_local_workers(small_result):
    on_ray = run_tournament(replace(SMALL, ray=True, jobs=2))
    assert on_ray["executor"]["kind"] == "ray"
    assert without_wall_time(on_ray["games"]) == without_wall_time(small_result["games"])
    assert on_ray["statistics"] == small_result["statistics"]
