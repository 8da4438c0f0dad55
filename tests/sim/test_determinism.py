"""Determinism (simulation design D1-D5) with the real engine: same seed, same game; snapshots
restored in a fresh process continue identically; recorded outputs replay the trajectory; seeds
matter; logging changes nothing."""
from __future__ import annotations

import io
import subprocess
import sys

import numpy as np

from xabsl.sim.log import LogWriter

from .conftest import ROOT, soccer_game, walkers


def _hashes(sim, frames: int) -> list[str]:
    out = []
    for _ in range(frames):
        sim.step()
        out.append(sim.state_hash)
    return out


def test_d1_the_same_seed_gives_the_same_hash_sequence(compiled_cache):
    a = _hashes(soccer_game(compiled_cache, seed=4), 300)
    b = _hashes(soccer_game(compiled_cache, seed=4), 300)
    assert a == b


def test_d4_different_seeds_diverge(compiled_cache):
    a = soccer_game(compiled_cache, seed=4)
    b = soccer_game(compiled_cache, seed=5)
    a.run(seconds=5)
    b.run(seconds=5)
    assert a.state_hash != b.state_hash
    assert not np.array_equal(a.world.pose, b.world.pose)


def test_d5_logging_does_not_change_the_game(compiled_cache):
    plain = soccer_game(compiled_cache, seed=6)
    logged = soccer_game(compiled_cache, seed=6)
    stream = io.StringIO()
    logged.add_observer(LogWriter(stream, logged, particles=True))
    assert _hashes(plain, 200) == _hashes(logged, 200)
    assert stream.getvalue().count("\n") > 200


_CONTINUE = r"""
import sys
from pathlib import Path
from xabsl.sim import SimConfig, Simulation, TeamSetup
root = Path(sys.argv[1])
sim = Simulation(SimConfig(blue=TeamSetup(root / "examples/behaviors/soccer/agents.xabsl", "soccer"),
                           red=TeamSetup(root / "examples/behaviors/ball_chaser/agents.xabsl"), seed=8))
sim.restore(Path(sys.argv[2]).read_bytes())
for _ in range(int(sys.argv[3])):
    sim.step()
    print(sim.state_hash)
"""


def test_d2_a_snapshot_restored_in_a_fresh_process_continues_identically(compiled_cache, tmp_path):
    sim = soccer_game(compiled_cache, seed=8)
    sim.run(seconds=45)            # into PLAYING: engines with active states, a moving ball
    blob = sim.snapshot()
    (tmp_path / "snap.bin").write_bytes(blob)
    expected = _hashes(sim, 250)
    proc = subprocess.run([sys.executable, "-c", _CONTINUE, str(ROOT), str(tmp_path / "snap.bin"), "250"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == expected


def test_restore_in_the_same_process_rewinds(compiled_cache):
    sim = soccer_game(compiled_cache, seed=9)
    sim.run(seconds=40)
    blob = sim.snapshot()
    first = _hashes(sim, 100)
    sim.restore(blob)
    assert _hashes(sim, 100) == first


def test_d3_replaying_recorded_motion_requests_reproduces_the_trajectory(compiled_cache):
    sim = soccer_game(compiled_cache, seed=10, game_state="playing")
    requests, poses = [], []
    for _ in range(300):
        sim.step()
        requests.append(sim.board["MotionRequest"].__class__ and
                        np.column_stack([getattr(sim.board["MotionRequest"], f) for f in sim.board["MotionRequest"].FIELDS]))
        poses.append(sim.world.pose.copy())
    replay = soccer_game(compiled_cache, seed=10, game_state="playing")
    # Requests are made in frame k and acted on in frame k: feed frame k's row in frame k.
    replay.replay = requests
    replay.switch_solution("behavior_control", "replay")
    for k in range(300):
        replay.step()
        assert np.array_equal(replay.world.pose, poses[k]), f"frame {k}"


def test_a_snapshot_of_another_setup_is_refused(compiled_cache):
    import pytest
    from xabsl.sim import SimError

    blob = walkers(2, 2).snapshot()
    with pytest.raises(SimError, match="another set-up"):
        soccer_game(compiled_cache).restore(blob)
    with pytest.raises(SimError, match="not a simulation snapshot"):
        soccer_game(compiled_cache).restore(b"garbage")
