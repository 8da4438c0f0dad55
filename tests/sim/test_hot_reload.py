"""Hot reload: a team's robots take a newly compiled behavior while the game runs, and each
engine adopts its robot's run-time state where option and state names still match."""
from __future__ import annotations

import shutil

from xabsl.sim import SimConfig, Simulation, TeamSetup, compile_behavior

from .conftest import BALL_CHASER, SOCCER


def _game(seed: int = 4) -> Simulation:
    return Simulation(SimConfig(blue=TeamSetup(SOCCER, "soccer"), red=TeamSetup(BALL_CHASER), seed=seed,
                                game_state="playing"))


def _hashes(sim: Simulation, frames: int) -> list[str]:
    out = []
    for _ in range(frames):
        sim.step()
        out.append(sim.state_hash)
    return out


def _swap(sim: Simulation, agents_file) -> None:
    control = sim.modules["behavior_control"].instances["xabsl"]
    control.swap_behavior(compile_behavior(agents_file, "soccer"), [0, 1, 2, 3])


def test_reloading_the_same_behavior_changes_nothing_in_the_game():
    plain, swapped = _game(), _game()
    plain.run(seconds=4)
    swapped.run(seconds=4)
    paths = [swapped.active_path(r) for r in range(4)]
    _swap(swapped, SOCCER)
    assert _hashes(swapped, 150) == _hashes(plain, 150)
    assert paths != [[] for _ in range(4)]


def test_options_go_on_in_their_states_when_other_states_were_added(tmp_path):
    copy = tmp_path / "soccer"
    shutil.copytree(SOCCER.parent, copy)
    # A new first state in every option file shifts every state index; names still match.
    for f in (copy / "Options").glob("*.xabsl"):
        text = f.read_text()
        at = text.rfind("\n", 0, text.index("initial state")) + 1
        decision = "else stay;" if "common decision" in text else "stay;"
        f.write_text(text[:at] + f"  state unused_new_state {{\n    decision {{ {decision} }}\n    action {{ }}\n  }}\n\n"
                     + text[at:])
    plain, swapped = _game(seed=6), _game(seed=6)
    plain.run(seconds=5)
    swapped.run(seconds=5)
    _swap(swapped, copy / "agents.xabsl")
    swapped.step()
    plain.step()
    assert [swapped.active_path(r) for r in range(4)] == [plain.active_path(r) for r in range(4)]
    assert _hashes(swapped, 100) == _hashes(plain, 100)
