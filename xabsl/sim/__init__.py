"""The bundled soccer simulation: XABSL agents playing a Four-Legged-League game.

    from xabsl.sim import Simulation, SimConfig, TeamSetup
    sim = Simulation(SimConfig(blue=TeamSetup("examples/behaviors/soccer/agents.xabsl", "soccer"),
                               red=TeamSetup("examples/behaviors/ball_chaser/agents.xabsl")))
    sim.run(seconds=60)
    print(sim.truth()["game"]["score"], sim.state_hash)

The layout follows the seed team's robot software: `world/` (truth and physics), `robot/` with the
modules by kind (perception, modeling, behavior control, motion) and their solutions,
`game_controller/`, `profiles/`, and `framework/` (modules, solutions, representations).
"""
from .robot.behavior_control.compiled_behavior import BehaviorError, CompiledBehavior, compile_behavior
from .simulation import SimConfig, SimError, Simulation, TeamSetup

__all__ = ["Simulation", "SimConfig", "TeamSetup", "SimError", "BehaviorError", "CompiledBehavior",
           "compile_behavior"]
