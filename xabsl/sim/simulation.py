"""The simulation: one loop, the tick order of the simulation design (§1).

Each cognition frame (every `cognition_steps` physics steps):
 1. the game controller and referee;
 2. sensing: joint angles, odometry with noise, fall and grab flags (SensorData);
 3. the robots' modules in dependency order: perception, modeling, behavior control, motion;
 4. team messages are sent (delivered next frame);
 5. physics steps, with the motion ramping speeds and firing kicks and grabs (World.advance);
 6. goals, ball out, penalties; the frame's log line and the rolling state hash.

Everything random comes from named streams of one master seed; time is integer milliseconds.
"""
from __future__ import annotations

import hashlib
import math
import pickle
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .framework import Blackboard, ModuleError, order_modules
from .framework.native import columns, kernels, parameters, stream_addresses
from .game_controller.game_controller import TEAMS, GameController
from .profiles import get_profile
from .representations import ALL as REPRESENTATIONS
from .representations import MOTION_TYPES
from .rng import RandomStreams
from .robot.behavior_control.behavior_control import BehaviorControl, XabslBehavior
from .robot.behavior_control.compiled_behavior import CompiledBehavior, compile_behavior
from .robot.modeling.ball_model import BallModelModule
from .robot.modeling.pass_partners import PassPartnersModule
from .robot.modeling.self_locator import SelfLocator
from .robot.modeling.team_ball import TeamBallModule
from .robot.modeling.team_model import (M_ANGLE, M_BALL_AGE, M_BALL_VAR, M_BALL_X, M_BALL_Y, M_PASSING,
                                        M_ROLE, M_SENT, M_TARGET, M_TTB, M_X, M_Y, MESSAGE_FIELDS,
                                        TeamCommunication, TeamModel)
from .robot.motion.motion import Motion
from .robot.perception.perceptors import BallPerceptor, LandmarkPerceptor, RobotPerceptor
from .world import World

MODULES = (BallPerceptor, LandmarkPerceptor, RobotPerceptor, SelfLocator, BallModelModule, TeamModel,
           TeamBallModule, PassPartnersModule, BehaviorControl, Motion)
EXTERNAL = ("GameInfo", "SensorData")
SNAPSHOT_FORMAT = "xabsl-sim-snapshot/1"


class SimError(Exception):
    """A simulation that cannot be set up or a request it cannot carry out (clear message)."""


@dataclass
class TeamSetup:
    """One team: its behavior (agents file and agent), or a numpy controller, and its players."""

    behavior: Path | None = None
    agent: str | None = None
    players: int = 4
    controller: str = "xabsl"      # a behavior_control solution


@dataclass
class SimConfig:
    blue: TeamSetup
    red: TeamSetup | None = None
    seed: int = 1
    profile: str = "aibo"
    solutions: dict[str, str] = field(default_factory=dict)     # module -> solution, every robot
    game_state: str = "_initial"
    auto_game: bool = True
    half: int = 1


class Simulation:
    """A game: world, robots, game controller. See the module docstring for the tick order.

    The public API: `step()`, `run()`, `place_robot()`, `place_ball()`, `truth()`,
    `representations()`, `activation_tree()`, `active_path()`, `set_input()`/`set_output()`
    overrides, `switch_solution()`, `snapshot()`/`restore()`, `state_hash`, `add_observer()`."""

    def __init__(self, config: SimConfig, behaviors: dict[str, CompiledBehavior] | None = None) -> None:
        try:
            self.profile = get_profile(config.profile)
        except KeyError as e:
            raise SimError(e.args[0]) from None
        self.config = config
        teams = [config.blue] + ([config.red] if config.red else [])
        team, number = [], []
        for t, setup in enumerate(teams):
            if not 0 <= setup.players <= self.profile.robot.players:
                raise SimError(f"team {TEAMS[t]}: {setup.players} players (the profile allows 0 to "
                               f"{self.profile.robot.players})")
            team += [t] * setup.players
            number += list(range(1, setup.players + 1))
        self.team_setups = teams
        self.world = World(self.profile, np.array(team, dtype=np.int64), np.array(number, dtype=np.int64))
        n = self.world.robots
        self.streams = RandomStreams(config.seed)
        self._owners = [f"{TEAMS[t]}{k}" for t, k in zip(team, number)]
        self.time_ms = 0
        self.frame = 0
        self.board = Blackboard(list(REPRESENTATIONS), n,
                                {"landmarks": len(self.world.field.landmarks), "robots": n})
        self.comm = TeamCommunication(self.world.team, self.profile.rules.message_latency_frames,
                                      self.profile.noise.message_loss)
        self.coop_outgoing: list = [None] * n
        self.pass_target = np.full(n, -1)
        # Nobody has seen the ball yet (not "seen at time 0").
        self.board["BallModel"].last_seen_ms[:] = -1e7
        self.motion_kicked = np.zeros(n, dtype=bool)
        self.prev_pose = self.world.pose.copy()
        self.odometry_error = np.zeros((n, 3))
        self.game = GameController(self, config.game_state, config.auto_game, config.half)
        self.events: list[dict] = []
        self.replay: list[np.ndarray] = []   # for the behavior_control solution `replay`
        self._observers: list[Callable[["Simulation"], None]] = []
        self._hash = hashlib.sha256(f"{config.seed}".encode()).digest()
        try:
            self.modules = {m.name: m(self, n) for m in MODULES}
            self.order = order_modules(list(self.modules.values()), EXTERNAL)
        except ModuleError as e:
            raise SimError(e.args[0]) from None
        # Behaviors: compiled once per distinct (agents file, agent).
        self.behaviors: dict[int, CompiledBehavior] = {}
        control: XabslBehavior = self.modules["behavior_control"].instances["xabsl"]
        plans = []
        for t, setup in enumerate(teams):
            robots = [r for r in range(n) if team[r] == t]
            if setup.controller != "xabsl":
                self.modules["behavior_control"].switch(robots, setup.controller)
                continue
            if setup.behavior is None:
                raise SimError(f"team {TEAMS[t]} has no behavior")
            key = f"{Path(setup.behavior).resolve()}#{setup.agent or ''}"
            cb = (behaviors or {}).get(key) or compile_behavior(Path(setup.behavior), setup.agent)
            if behaviors is not None:
                behaviors[key] = cb
            self.behaviors[t] = cb
            plans.append((cb, robots))
        control.setup(plans)
        for module, solution in config.solutions.items():
            self.switch_solution(module, solution)
        self._initial_placement()
        self.motion = self.modules["motion"].instances["aibo"]
        for module in self.modules.values():
            for solution in module.instances.values():
                solution.bind()
        m, w = self.motion, self.world
        self._sensing = kernels.Sensing(self.board.matrix, columns(self.board, kernels.SENSE_COLUMNS), w.pose,
                                        self.prev_pose, m.head, m.head_speed, w.fallen, m.speed, w.contact_ms,
                                        w.ball, stream_addresses(self, "odometry"),
                                        parameters(self.profile, kernels.SENSE_PARAMS))

    # ---------------------------------------------------------------- set-up
    def _initial_placement(self) -> None:
        """Robots start at the side line of their own half, facing into the field."""
        world, f = self.world, self.world.field
        for r in range(world.robots):
            side = self.game.side(int(world.team[r]))
            x = -side * (400.0 + 500.0 * (int(world.number[r]) - 1))
            world.place_robot(r, x, -f.half_width, math.pi / 2)
        world.place_ball(0.0, 0.0)
        self.prev_pose[:] = world.pose
        self._update_game_info()

    def robot_stream(self, robot: int, stream: str) -> np.random.Generator:
        """The robot's generator for `stream` (owner name: team and number, e.g. "blue3")."""
        return self.streams.get(self._owners[robot], stream)

    def robot_index(self, team: str, number: int) -> int:
        if team not in TEAMS:
            raise SimError(f"unknown team {team!r} (blue or red)")
        t = TEAMS.index(team)
        for r in range(self.world.robots):
            if self.world.team[r] == t and self.world.number[r] == number:
                return r
        raise SimError(f"no robot {team} {number}")

    # ---------------------------------------------------------------- the frame
    def step(self) -> None:
        """One cognition frame (see the module docstring)."""
        world, p = self.world, self.profile
        world.events.clear()
        self.events = []
        self.game.update()
        self.comm.deliver(self.streams.get("world", "comm"), world.removed)
        self._update_game_info()
        self.sense()
        for module in self.order:
            module.run()
        self._send_messages()
        self.motion_kicked[:] = False     # kicks of this frame's physics steps, seen next frame
        world.advance(self.motion, self.time_ms)
        self.time_ms += p.timing.frame_ms
        self.frame += 1
        self._contacts_and_falls()
        for e in world.events:
            self.event(e.pop("kind"), **e)
        self.game.after_physics()
        self._hash = hashlib.sha256(self._hash + self._canonical().tobytes()).digest()
        for observer in self._observers:
            observer(self)

    def run(self, seconds: float | None = None, until: Callable[["Simulation"], bool] | None = None,
            progress: Callable[[int], None] | None = None) -> int:
        """Runs frames for `seconds` of simulated time, until `until(sim)` holds, or until the game
        is over; returns the number of frames run."""
        end = None if seconds is None else self.time_ms + int(round(seconds * 1000))
        frames = 0
        while True:
            if end is not None and self.time_ms >= end:
                break
            if until is not None and until(self):
                break
            if end is None and until is None and self.game.finished:
                break
            self.step()
            frames += 1
            if progress is not None:
                progress(frames)
        return frames

    def event(self, kind: str, **data: Any) -> None:
        robot = data.pop("robot", None)
        e = {"type": "event", "t_ms": self.time_ms, "kind": kind}
        if robot is not None:
            e["team"] = TEAMS[int(self.world.team[robot])]
            e["number"] = int(self.world.number[robot])
        e.update(data)
        self.events.append(e)

    def _update_game_info(self) -> None:
        g, world = self.board["GameInfo"], self.world
        g.state[:] = self.game.state
        g.kickoff[:] = world.team == self.game.kickoff_team
        g.secs_remaining[:] = self.game.secs_remaining()
        g.penalized[:] = self.game.penalized()
        g.player_number[:] = world.number
        g.side[:] = [self.game.side(int(t)) for t in world.team]

    def sense(self) -> None:
        """SensorData: odometry with noise, joints, fall and grab flags (sim_cpp/motion.cpp)."""
        self._sensing.run(self.world.holder)

    def _send_messages(self) -> None:
        n = self.world.robots
        msg = np.zeros((n, MESSAGE_FIELDS))
        pose, ball, out = self.board["RobotPose"], self.board["BallModel"], self.board["BehaviorOutput"]
        msg[:, M_SENT] = self.time_ms
        msg[:, M_X], msg[:, M_Y], msg[:, M_ANGLE] = pose.x, pose.y, pose.angle
        msg[:, M_BALL_X], msg[:, M_BALL_Y] = ball.field_x, ball.field_y
        msg[:, M_BALL_AGE], msg[:, M_BALL_VAR] = ball.time_since_last_seen, ball.variance
        msg[:, M_ROLE], msg[:, M_TTB] = out.message_role, out.message_time_to_ball
        msg[:, M_PASSING], msg[:, M_TARGET] = out.message_passing, self.pass_target
        self.comm.send(msg, self.coop_outgoing)

    def _contacts_and_falls(self) -> None:
        """Robots walking into each other for a while may fall (from the motion stream)."""
        world, p = self.world, self.profile
        pos = world.pose[:, 0:2]
        d = np.hypot(pos[:, None, 0] - pos[None, :, 0], pos[:, None, 1] - pos[None, :, 1])
        touching = (d < 2 * p.robot.disc_radius + 10.0) & ~np.eye(world.robots, dtype=bool)
        touching &= ~world.removed[:, None] & ~world.removed[None, :]
        pushing = touching.any(axis=1) & (np.abs(self.motion.target[:, 0]) > 50.0)
        frame = p.timing.frame_ms
        world.contact_ms[:] = np.where(pushing, world.contact_ms + frame, 0.0)
        for r in np.flatnonzero(pushing & (world.contact_ms > 500) & ~world.fallen):
            if self.robot_stream(int(r), "motion").random() < p.robot.fall_probability_per_s * frame / 1000:
                world.fallen[r] = True
                if world.holder == r:
                    world.release_ball()
                self.event("fall", robot=int(r))

    # ---------------------------------------------------------------- state and hashing
    def _canonical(self) -> np.ndarray:
        g = self.game
        w = self.world
        return np.concatenate([w.pose.ravel(), w.velocity.ravel(), w.ball,
                               [float(w.holder), float(g.state), float(g.half), float(g.score[0]),
                                float(g.score[1]), float(self.time_ms)],
                               self.board["MotionRequest"].type, self.board["BallModel"].x])

    @property
    def state_hash(self) -> str:
        """Rolling SHA-256 over the canonical state of every frame so far (hex)."""
        return self._hash.hex()

    def snapshot(self) -> bytes:
        """The complete state (world, physics, game, robots' modules, engines, random streams)."""
        physics = self.world.physics.canonicalize()
        state = {
            "format": SNAPSHOT_FORMAT, "seed": self.config.seed, "profile": self.profile.name,
            "behaviors": {t: b.digest for t, b in self.behaviors.items()},
            "time_ms": self.time_ms, "frame": self.frame, "hash": self._hash,
            "world": {**self.world.state(), "physics": physics},
            "board": self.board.state(), "game": self.game.snapshot(), "comm": self.comm.state(),
            "modules": {n: m.state() for n, m in self.modules.items()},
            "streams": self.streams.state(), "prev_pose": self.prev_pose.copy(),
            "coop_outgoing": list(self.coop_outgoing), "pass_target": self.pass_target.copy(),
            "motion_kicked": self.motion_kicked.copy(),
        }
        return pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL)

    def restore(self, blob: bytes) -> None:
        """Restores a snapshot of this set-up (same behaviors, seed, profile and robots)."""
        try:
            state = pickle.loads(blob)
        except Exception as e:
            raise SimError(f"not a simulation snapshot: {e}") from None
        if not isinstance(state, dict) or state.get("format") != SNAPSHOT_FORMAT:
            raise SimError("not a simulation snapshot (format tag missing)")
        mine = {t: b.digest for t, b in self.behaviors.items()}
        if state["behaviors"] != mine or state["profile"] != self.profile.name or \
                len(state["world"]["pose"]) != self.world.robots:
            raise SimError("the snapshot is of another set-up (behaviors, profile or robots differ)")
        self.time_ms, self.frame, self._hash = state["time_ms"], state["frame"], state["hash"]
        self.world.set_state(state["world"])
        self.board.set_state(state["board"])
        self.game.restore(state["game"])
        self.comm.set_state(state["comm"])
        for n, s in state["modules"].items():
            self.modules[n].set_state(s)
        self.streams.set_state(state["streams"])
        self.prev_pose[:] = state["prev_pose"]
        self.coop_outgoing = list(state["coop_outgoing"])
        self.pass_target[:] = state["pass_target"]
        self.motion_kicked[:] = state["motion_kicked"]

    # ---------------------------------------------------------------- API
    def add_observer(self, fn: Callable[["Simulation"], None]) -> None:
        """`fn(sim)` after every frame."""
        self._observers.append(fn)

    def place_robot(self, team: str, number: int, x: float, y: float, angle: float) -> None:
        """World coordinates (mm, radians)."""
        self._check_xy(x, y)
        self.world.place_robot(self.robot_index(team, number), float(x), float(y), float(angle))
        self.prev_pose[:] = self.world.pose

    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        self._check_xy(x, y)
        if not all(math.isfinite(v) for v in (vx, vy)) or math.hypot(vx, vy) > self.profile.ball.max_speed:
            raise SimError(f"ball speed must be finite and at most {self.profile.ball.max_speed:g} mm/s")
        self.world.place_ball(float(x), float(y), float(vx), float(vy))

    def set_challenge_home(self, team: str, number: int, x: float, y: float) -> None:
        """The centre of a robot's passing-challenge circle (`challenge.home.*`; team frame, mm)."""
        self._check_xy(x, y)
        info = self.board["TeamInfo"]
        r = self.robot_index(team, number)
        info.home_x[r], info.home_y[r] = float(x), float(y)

    def _check_xy(self, x: float, y: float) -> None:
        f = self.profile.field
        if not (math.isfinite(x) and math.isfinite(y)) or abs(x) > f.carpet_length / 2 or abs(y) > f.carpet_width / 2:
            raise SimError(f"position ({x}, {y}) is not on the carpet "
                           f"({f.carpet_length:g} x {f.carpet_width:g} mm around the centre)")

    def switch_solution(self, module: str, solution: str, robots: list[int] | None = None) -> None:
        """Makes `solution` the active solution of `module` for `robots` (default: all)."""
        if module not in self.modules:
            raise SimError(f"unknown module {module!r} (modules: {', '.join(self.modules)})")
        m = self.modules[module]
        targets = list(range(self.world.robots)) if robots is None else robots
        if module == "behavior_control" and solution == "xabsl":
            control = m.instances["xabsl"]
            missing = [r for r in targets if r not in control.row_of]
            if missing:
                raise SimError("robots without a behavior cannot switch to xabsl")
        try:
            m.switch(targets, solution)
        except ModuleError as e:
            raise SimError(e.args[0]) from None

    def set_input(self, robot: int, symbol: str, value: float | None) -> None:
        """Forces an input symbol of a robot's behavior (None removes the override)."""
        self._override(robot, symbol, value, True)

    def set_output(self, robot: int, symbol: str, value: float | None) -> None:
        """Forces an output symbol (applied after each execution; None removes it)."""
        self._override(robot, symbol, value, False)

    def _override(self, robot: int, symbol: str, value, is_input: bool) -> None:
        control: XabslBehavior = self.modules["behavior_control"].instances["xabsl"]
        if robot not in control.row_of:
            raise SimError(f"robot {robot} runs no XABSL behavior")
        team = control.row_of[robot][0]
        index = team.input_index if is_input else team.output_index
        if symbol not in index:
            kind = "input" if is_input else "output"
            raise SimError(f"the behavior has no {kind} symbol {symbol!r} bound to the profile")
        table = control.input_overrides if is_input else control.output_overrides
        if value is None:
            table.get(robot, {}).pop(symbol, None)
        else:
            if not math.isfinite(float(value)):
                raise SimError("an override must be a finite number")
            table.setdefault(robot, {})[symbol] = float(value)

    def truth(self) -> dict:
        """World truth: time, game, ball, robots (world frame)."""
        w, g = self.world, self.game
        return {
            "t_ms": self.time_ms,
            "game": {"state": g.state_name(), "half": g.half, "score": list(g.score),
                     "kickoff": TEAMS[g.kickoff_team], "secs_remaining": round(g.secs_remaining(), 3)},
            "ball": {"x": float(w.ball[0]), "y": float(w.ball[1]), "vx": float(w.ball[2]), "vy": float(w.ball[3]),
                     "held_by": self._robot_ref(w.holder)},
            "robots": [{"team": TEAMS[int(w.team[r])], "number": int(w.number[r]), "x": float(w.pose[r, 0]),
                        "y": float(w.pose[r, 1]), "angle": float(w.pose[r, 2]),
                        "penalized": bool(g.penalty_end[r] > 0), "fallen": bool(w.fallen[r])}
                       for r in range(w.robots)],
        }

    def _robot_ref(self, r: int):
        if r < 0:
            return None
        return {"team": TEAMS[int(self.world.team[r])], "number": int(self.world.number[r])}

    def representations(self, robot: int) -> dict[str, dict]:
        return {name: self.board[name].as_dict(robot) for name in self.board.names()}

    def active_path(self, robot: int) -> list[list[str]]:
        """[[option, state], ...] of the robot's last engine execution (pre-order)."""
        control = self.modules["behavior_control"]
        if control.active[robot] != "xabsl":
            return []
        return control.instances["xabsl"].active_path(robot)

    def activation_tree(self, robot: int):
        control = self.modules["behavior_control"]
        if control.active[robot] != "xabsl":
            return []
        return control.instances["xabsl"].engine(robot).activation_tree()

    def ball_estimate(self, robot: int) -> dict | None:
        """The robot's ball model in world coordinates (None while it has no valid estimate)."""
        b = self.board["BallModel"]
        if not b.valid[robot]:
            return None
        side = self.board["GameInfo"].side[robot]
        pose = self.world.pose[robot]
        c, s = math.cos(pose[2]), math.sin(pose[2])
        x, y = b.x[robot], b.y[robot]
        return {"x": float(pose[0] + c * x - s * y), "y": float(pose[1] + s * x + c * y),
                "vx": float(c * b.vx[robot] - s * b.vy[robot]), "vy": float(s * b.vx[robot] + c * b.vy[robot]),
                "sd": float(math.sqrt(max(b.variance[robot], 0.0) / 2)), "mode": int(b.mode[robot]),
                "side": int(side)}

    def motion_name(self, robot: int) -> str:
        return MOTION_TYPES[int(self.board["MotionInfo"].type[robot])]
