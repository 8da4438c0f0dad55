"""The Rao-Blackwellised particle filter (`rbpf`, a compiled kernel) and the plain particle filter
(`particle`) ball models: what they estimate, their modes, the reduced model without percepts,
their particles in the API and the log, their place in snapshots and the RBPF's determinism and
parameters. The scripted situations are the ball-model benchmark's (bench/ball_model.py), so the
benchmark's figures rest on tested behavior."""
from __future__ import annotations

import json
import math
from dataclasses import fields

import numpy as np
import pytest

from bench.ball_model import Grab, Pass, Record, run_situation
from xabsl.cli import main
from xabsl.sim import SimConfig, Simulation, TeamSetup
from xabsl.sim import _kernels as kernels
from xabsl.sim.representations import BALL_MODES
from xabsl.sim.robot.modeling.rbpf import RbpfBallModel, RbpfParameters

from .conftest import SOCCER, idle, walkers

MODE = {m: i for i, m in enumerate(BALL_MODES)}


def _watcher(solution: str, seed: int = 5, ball=(1000.0, 200.0, 0.0, 0.0)) -> Simulation:
    sim = idle(blue=1, game_state="playing", auto_game=False, seed=seed, solutions={"ball_model": solution})
    sim.place_robot("blue", 1, 0.0, 0.0, 0.0)
    sim.place_ball(*ball)
    return sim


def _error(sim: Simulation) -> float:
    b, t = sim.board["BallModel"], sim.truth()
    return math.hypot(b.x[0] - t["ball"]["x"], b.y[0] - t["ball"]["y"])


@pytest.mark.parametrize("solution", ["rbpf", "particle"])
def test_a_lying_ball_in_view_is_found_and_held_still(solution):
    sim = _watcher(solution)
    sim.run(seconds=2)
    b = sim.board["BallModel"]
    assert _error(sim) < 60.0
    assert b.speed[0] < 80.0
    assert b.mode[0] == MODE["none"]
    parts = sim.modules["ball_model"].instances[solution].particles(0)
    assert parts and abs(sum(p["weight"] for p in parts) - 1.0) < 0.01
    assert all(p["mode"] in BALL_MODES for p in parts)


@pytest.mark.parametrize("solution", ["rbpf", "particle"])
def test_a_rolling_ball_is_tracked_with_its_speed_and_where_it_will_stop(solution):
    sim = _watcher(solution, ball=(800.0, -600.0, 0.0, 500.0))
    sim.run(seconds=1.0)
    b, t = sim.board["BallModel"], sim.truth()["ball"]
    assert _error(sim) < 100.0
    assert abs(b.speed[0] - math.hypot(t["vx"], t["vy"])) < 120.0
    # Where it comes to rest: v^2 / 2a further along (robot frame = world frame here).
    rest_y = t["y"] + t["vy"] ** 2 / (2 * sim.profile.ball.deceleration)
    assert abs(b.rest_y[0] - rest_y) < 150.0


def test_after_its_own_kick_the_rbpf_knows_where_the_ball_goes_and_the_kalman_filter_lags():
    """The kicker's camera is off the ball during the kick; the RBPF predicts the kicked ball
    from the kick model, a single Kalman filter keeps it lying where it was."""
    errors = {}
    for solution in ("rbpf", "kalman"):
        record = Record()
        for seed in (1, 2, 3):
            run_situation("pass", solution, seed, record)
        errors[solution] = (np.mean(record.after_kick[0.5]), np.mean(record.after_kick[1.0]))
    assert errors["rbpf"][0] < 0.5 * errors["kalman"][0]
    assert errors["rbpf"][1] < 0.7 * errors["kalman"][1]


def test_the_kicked_mode_shows_in_the_frame_of_the_kick():
    sim = Simulation(SimConfig(blue=TeamSetup(players=2, controller="replay"), seed=2, game_state="playing",
                               auto_game=False, solutions={"ball_model": "rbpf"}))
    script = Pass(sim)
    script.setup()
    sim.replay = []
    modes = []
    for _ in range(80):
        sim.replay.extend([None] * (sim.frame - len(sim.replay)))
        sim.replay.append(script.requests())
        sim.step()
        modes.append((int(sim.board["BallModel"].mode[0]), any(e["kind"] == "kick" for e in sim.events)))
    kick_frame = next(i for i, (_, kicked) in enumerate(modes) if kicked)
    # The contact happens in the physics of frame k; the ball model of frame k + 1 knows it.
    assert modes[kick_frame + 1][0] == MODE["kicked"]
    assert modes[kick_frame + 3][0] == MODE["none"]


def test_a_grabbed_ball_is_in_the_grabbed_mode_while_it_is_held():
    sim = Simulation(SimConfig(blue=TeamSetup(players=2, controller="replay"), seed=1, game_state="playing",
                               auto_game=False, solutions={"ball_model": "rbpf"}))
    script = Grab(sim)
    script.setup()
    sim.replay = []
    held = []
    for _ in range(250):
        sim.replay.extend([None] * (sim.frame - len(sim.replay)))
        sim.replay.append(script.requests())
        sim.step()
        if sim.truth()["ball"]["held_by"] is not None:
            b = sim.board["BallModel"]
            held.append((int(b.mode[0]), b.x[0], b.y[0]))
    assert len(held) > 20, "the script grabs the ball"
    modes = [m for m, _, _ in held[2:]]
    assert modes.count(MODE["grabbed"]) > 0.9 * len(modes)
    # Held 110 mm ahead under the chin.
    assert all(abs(x - 110.0) < 30.0 and abs(y) < 30.0 for _, x, y in held[2:])


def test_without_percepts_only_the_modes_the_robot_knows_of_survive_and_the_lost_mass_grows():
    sim = _watcher("rbpf", ball=(1000.0, 0.0, 0.0, 0.0))
    sim.run(seconds=1.0)
    rbpf = sim.modules["ball_model"].instances["rbpf"]
    assert rbpf.p_lost[0] == 0.0
    sim.place_ball(-1500.0, 0.0)            # behind the robot: out of view
    sim.run(seconds=1.0)
    live = rbpf.weight[0] > 0
    assert set(rbpf.mode[0][live].tolist()) == {MODE["none"]}
    assert rbpf.p_lost[0] > 0.5           # where the ball should be the camera sees nothing


def test_a_ball_moved_while_unseen_is_found_again_where_the_percept_is():
    sim = _watcher("rbpf", ball=(1000.0, 0.0, 0.0, 0.0))
    sim.run(seconds=1.0)
    sim.place_ball(-1500.0, 0.0)
    sim.run(seconds=1.0)
    sim.place_ball(1200.0, -300.0)          # back in view, somewhere else
    sim.run(seconds=0.3)
    assert _error(sim) < 80.0


def test_the_lost_mass_is_reinserted_at_the_next_percept():
    sim = _watcher("rbpf", ball=(1000.0, 0.0, 0.0, 0.0))
    sim.run(seconds=1.0)
    rbpf = sim.modules["ball_model"].instances["rbpf"]
    sim.place_ball(-1500.0, 0.0)
    sim.run(seconds=0.5)
    assert rbpf.p_lost[0] > 0
    sim.place_ball(1000.0, 0.0)
    sim.run(until=lambda s: s.board["BallPercept"].seen[0] > 0)
    assert rbpf.p_lost[0] == 0.0


def test_robots_switch_to_the_rbpf_while_the_game_runs_and_back():
    sim = _watcher("kalman")
    sim.run(seconds=0.5)
    sim.switch_solution("ball_model", "rbpf")
    sim.run(seconds=1.0)
    assert _error(sim) < 60.0
    rbpf = sim.modules["ball_model"].instances["rbpf"]
    assert rbpf.particles(0)
    sim.switch_solution("ball_model", "kalman")
    sim.run(seconds=0.5)
    sim.switch_solution("ball_model", "rbpf")          # starts afresh: nothing of before is kept
    assert rbpf.particles(0) == [] and not rbpf.mean.any() and rbpf.p_lost[0] == 0.0
    sim.run(seconds=0.5)
    assert _error(sim) < 60.0


def test_a_snapshot_holds_the_particles_and_the_game_continues_identically():
    sim = _watcher("rbpf", ball=(900.0, 300.0, 0.0, -400.0))
    sim.run(seconds=0.5)
    blob = sim.snapshot()
    sim.run(seconds=1.0)
    after, particles = sim.state_hash, sim.modules["ball_model"].instances["rbpf"].particles(0)
    sim.restore(blob)
    sim.run(seconds=1.0)
    assert sim.state_hash == after
    assert sim.modules["ball_model"].instances["rbpf"].particles(0) == particles


def _rbpf_game(seed: int) -> Simulation:
    return walkers(seed=seed, game_state="playing", solutions={"ball_model": "rbpf"})


def _frames(sim: Simulation, frames: int) -> list[tuple]:
    """Every frame's state hash and the RBPF's weights."""
    rbpf = sim.modules["ball_model"].instances["rbpf"]
    out = []
    for _ in range(frames):
        sim.step()
        out.append((sim.state_hash, rbpf.weight.tobytes()))
    return out


def test_the_same_seed_gives_the_same_game_with_the_rbpf_on_every_robot():
    a, b = _rbpf_game(3), _rbpf_game(3)
    assert _frames(a, 150) == _frames(b, 150)
    # The resampling draws from each robot's own ball_model stream.
    start = _rbpf_game(3)
    drawn = [a.robot_stream(r, "ball_model").bit_generator.state != start.robot_stream(r, "ball_model").bit_generator.state
             for r in range(a.world.robots)]
    assert sum(drawn) >= a.world.robots // 2
    assert _frames(_rbpf_game(4), 150) != _frames(_rbpf_game(3), 150)


def test_a_snapshot_restored_into_a_fresh_simulation_continues_the_rbpf_identically():
    sim = _rbpf_game(6)
    sim.run(seconds=4)
    blob = sim.snapshot()
    expected = _frames(sim, 100)
    fresh = _rbpf_game(6)
    fresh.restore(blob)
    assert _frames(fresh, 100) == expected


def test_every_robots_particles_stay_packed_normalised_and_within_the_cap():
    sim = _rbpf_game(2)
    rbpf = sim.modules["ball_model"].instances["rbpf"]
    cap = rbpf.tuning.particles
    alive = []
    for _ in range(250):
        sim.step()
        w = rbpf.weight
        live = (w > 0).sum(axis=1)
        alive += live.tolist()
        for r in range(sim.world.robots):
            n = live[r]
            assert np.all(np.diff(w[r, :n]) <= 0) and np.all(w[r, n:] == 0)          # heaviest first
            assert n == 0 or abs(w[r, :n].sum() - 1.0) < 1e-9
            assert not rbpf.mean[r, n:].any() and not rbpf.cov[r, n:].any() and not rbpf.mode[r, n:].any()
            assert set(rbpf.mode[r, :n].tolist()) <= set(range(len(BALL_MODES)))
        assert np.all((rbpf.p_lost >= 0) & (rbpf.p_lost <= 1))
    assert 4 < max(alive) <= cap          # several hypotheses at times, never more than the cap


def test_the_filters_parameters_reach_the_kernel_by_name():
    assert sorted(kernels.RBPF_TUNING) == sorted(f.name for f in fields(RbpfParameters))
    sim = walkers(seed=2, game_state="playing")
    small = sim.modules["ball_model"].instances["rbpf"] = RbpfBallModel(sim, RbpfParameters(particles=4))
    small.bind()
    sim.switch_solution("ball_model", "rbpf")
    alive = 0
    for _ in range(250):
        sim.step()
        alive = max(alive, int((small.weight > 0).sum(axis=1).max()))
    assert alive == 4          # with the default 30 this game has up to 9


def test_the_kernel_refuses_arrays_that_do_not_fit():
    sim = _watcher("rbpf")
    rbpf = sim.modules["ball_model"].instances["rbpf"]
    with pytest.raises(ValueError, match="robot index out of range"):
        rbpf.kernel.run(np.array([1], dtype=np.int64), 0.0)
    rbpf.weight[0, 0], rbpf.mode[0, 0] = 1.0, len(BALL_MODES)       # a state no frame writes
    with pytest.raises(ValueError, match="mode is out of range"):
        rbpf.kernel.run(np.array([0], dtype=np.int64), 0.0)
    wrong = RbpfBallModel(sim, RbpfParameters(particles=20))
    wrong.weight = np.zeros((1, 30))
    with pytest.raises(ValueError, match="a row per robot"):
        wrong.bind()
    wrong.mode, wrong.mean, wrong.cov = np.zeros((1, 30), np.int64), np.zeros((1, 30, 4)), np.zeros((1, 30, 4, 4))
    with pytest.raises(ValueError, match="a slot per particle"):
        wrong.bind()


def test_cli_logs_the_particles_of_a_game_with_the_rbpf(tmp_path, capsys):
    log = tmp_path / "game.jsonl"
    code = main(["sim", str(SOCCER), "--agent", "soccer", "--seconds", "2", "--players", "2",
                 "--solution", "ball_model=rbpf", "--log", str(log), "--log-particles", "--json"])
    assert code == 0
    lines = [json.loads(line) for line in log.read_text().splitlines()]
    assert lines[0]["solutions"]["ball_model"] == "rbpf"
    frames = [line for line in lines if line["type"] == "frame"]
    drawn = [p for f in frames for r in f["robots"] for p in r.get("particles", [])]
    assert drawn, "particles are logged"
    assert {"x", "y", "weight", "mode"} <= set(drawn[0])
    assert {p["mode"] for p in drawn} <= set(BALL_MODES)
    capsys.readouterr()


def test_cli_lists_the_filters_as_ball_model_solutions(capsys):
    assert main(["sim", "--list-solutions"]) == 0
    out = capsys.readouterr().out
    assert "ball_model=rbpf:" in out and "ball_model=particle:" in out
