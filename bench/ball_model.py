"""Ball-model benchmark (simulation design, Q5): the `rbpf`, `kalman` and `particle` ball models on
fixed seeds and scripted situations, against the simulation's ground truth.

    .venv/bin/python bench/ball_model.py [--seeds N] [--solutions rbpf,kalman,particle] [--json FILE]

Situations (robots driven by scripts through the `replay` controller; every head follows the
robot's own ball estimate, as a behavior's head control would):
  pass      a forward kick to a robot 1.8 m away, which stops the ball with its body;
  side      a head kick to the left, to a robot 1.2 m to the side;
  grab      a robot walks to the ball, grabs it, turns with it for a second and pushes it away;
  occlude   a rolling ball disappears for 3 s behind a robot that steps into the line of sight.

Figures per ball model, over every robot and frame after its first percept: position and
velocity RMSE, the mean error 0.5 s and 1 s after each kick, the share of frames with an error
under 300 mm, the re-acquisition time after the occlusion (until the error is under 300 mm
again), and microseconds per robot-frame of the ball model (in the situations, and in a 4 v 4
game of trivial controllers, 30 particles). Then P3: the full 4 v 4 stack (the soccer example
against the ball chaser) with each ball model on every robot, in simulated seconds per wall
second. The ball model's error is measured at the robot's true pose (localisation error left out).
Times are CPU time of this process (time.process_time), so that other work on the machine does
not count. Prints figures; asserts nothing.
"""
from __future__ import annotations

import argparse
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from xabsl.sim import SimConfig, Simulation, TeamSetup
from xabsl.sim.representations import MOTION, MotionRequest

ROOT = Path(__file__).resolve().parents[1]
SOCCER = ROOT / "examples" / "behaviors" / "soccer" / "agents.xabsl"
CHASER = ROOT / "examples" / "behaviors" / "ball_chaser" / "agents.xabsl"
SOLUTIONS = ("rbpf", "kalman", "particle")
COLUMN = {f: i for i, f in enumerate(MotionRequest.FIELDS)}
KICKS = ("kick_k", "head_kick_left", "head_kick_right", "chest_push", "soft_tap")


# ------------------------------------------------------------------------------------------ scripts

class Script:
    """Drives the robots of a simulation frame by frame: `requests(sim)` returns this frame's
    MotionRequest rows, fed to the `replay` controller. Heads follow the own ball estimates."""

    seconds = 8.0
    occlusion: tuple[float, float] | None = None     # seconds, when the ball is out of sight
    measured: tuple[int, ...] | None = None          # robots whose estimates count (None: all)

    def __init__(self, sim: Simulation) -> None:
        self.sim = sim
        self.rows = np.zeros((sim.world.robots, len(MotionRequest.FIELDS)))
        self.rows[:, COLUMN["type"]] = MOTION["stand"]

    def track_ball(self) -> None:
        ball = self.sim.board["BallModel"]
        known = ball.time_since_last_seen < 3000
        pan = np.where(known, np.clip(ball.angle, -1.5, 1.5), 0.0)
        dist = np.maximum(ball.distance, 150.0)
        tilt = np.where(known, np.clip(-np.arctan2(250.0, dist) + math.radians(15), -1.3, 0.0), -0.3)
        self.rows[:, COLUMN["pan"]] = pan
        self.rows[:, COLUMN["tilt"]] = tilt
        self.rows[:, COLUMN["nod"]] = 0.0

    def act(self, t: float) -> None:
        """This frame's actions at simulated time t (seconds)."""

    def requests(self) -> np.ndarray:
        self.rows[:, COLUMN["type"]] = MOTION["stand"]
        self.rows[:, COLUMN["walk_x"]:COLUMN["walk_rot"] + 1] = 0.0
        self.track_ball()
        self.act(self.sim.time_ms / 1000.0)
        # A kick moves the head with the legs: the kicker's camera is off the ball meanwhile.
        for r in range(self.sim.world.robots):
            if self.sim.motion_name(r) in KICKS:
                self.rows[r, COLUMN["pan"]] = 0.0
                self.rows[r, COLUMN["tilt"]] = math.radians(-75)
        return self.rows.copy()

    def request(self, robot: int, kind: str, walk=(0.0, 0.0, 0.0)) -> None:
        self.rows[robot, COLUMN["type"]] = MOTION[kind]
        self.rows[robot, COLUMN["walk_x"]], self.rows[robot, COLUMN["walk_y"]], \
            self.rows[robot, COLUMN["walk_rot"]] = walk


class Pass(Script):
    """A forward kick to a robot 1.8 m away."""

    def setup(self):
        self.sim.place_robot("blue", 1, -1000.0, 0.0, 0.0)
        self.sim.place_robot("blue", 2, 900.0, 0.0, math.pi)
        self.sim.place_ball(-890.0, 0.0)

    def act(self, t):
        if 1.0 <= t < 1.1:
            self.request(0, "kick_k")


class SidePass(Script):
    """A head kick to the left, to a robot 1.2 m to the side."""

    def setup(self):
        self.sim.place_robot("blue", 1, 0.0, -600.0, 0.0)
        self.sim.place_robot("blue", 2, 0.0, 700.0, -math.pi / 2)
        self.sim.place_ball(100.0, -600.0)

    def act(self, t):
        if 1.0 <= t < 1.1:
            self.request(0, "head_kick_left")


class Grab(Script):
    """Walk to the ball, grab it, turn with it for a second, push it away with the chest."""

    def setup(self):
        self.sim.place_robot("blue", 1, -1000.0, 0.0, 0.0)
        self.sim.place_robot("blue", 2, 800.0, 400.0, math.pi)
        self.sim.place_ball(-600.0, 50.0)
        self.phase, self.since = "walk", 0.0

    def act(self, t):
        truth = self.sim.truth()
        held = truth["ball"]["held_by"] is not None
        ball = self.sim.board["BallModel"]
        if self.phase == "walk":
            x, y = ball.x[0], ball.y[0]
            if ball.time_since_last_seen[0] > 500:
                pass                                  # look for it first
            elif math.hypot(x, y) < 130.0 and abs(math.atan2(y, x)) < 0.3:
                self.phase, self.since = "grab", t
            else:
                self.request(0, "walk", (min(150.0, 1.0 * (x - 100.0)), 0.0, 2.0 * math.atan2(y, x)))
        if self.phase == "grab":
            self.rows[0, COLUMN["tilt"]] = math.radians(-70)
            self.request(0, "grab")
            if held:
                self.phase, self.since = "turn", t
            elif t - self.since > 1.5:
                self.phase = "walk"
        if self.phase == "turn":
            self.rows[0, COLUMN["tilt"]] = math.radians(-70)
            self.rows[0, COLUMN["pan"]] = 0.0
            self.request(0, "walk", (0.0, 0.0, 1.2))
            if t - self.since > 1.0:
                self.phase = "push"
        if self.phase == "push":
            self.rows[0, COLUMN["tilt"]] = math.radians(-70)
            self.request(0, "chest_push")
            if not held:
                self.phase = "done"


class Occlusion(Script):
    """A ball rolling across; a robot steps into the line of sight for 3 s."""

    occlusion = (1.0, 4.0)
    measured = (0,)        # the occluder is placed frame by frame: its odometry means nothing

    def setup(self):
        self.sim.place_robot("blue", 1, -1500.0, 0.0, 0.0)
        self.sim.place_robot("blue", 2, 1500.0, 1500.0, 0.0)
        self.sim.place_ball(0.0, -700.0, 0.0, 450.0)

    def act(self, t):
        start, end = self.occlusion
        truth = self.sim.truth()
        if start <= t < end:
            # Stand in the line of sight, 0.6 m ahead of the observer.
            bx, by = truth["ball"]["x"], truth["ball"]["y"]
            a = math.atan2(by - 0.0, bx + 1500.0)
            self.sim.place_robot("blue", 2, -1500.0 + 600.0 * math.cos(a), 600.0 * math.sin(a), a + math.pi / 2)
        elif t >= end and truth["robots"][1]["y"] < 1400.0:
            self.sim.place_robot("blue", 2, 1500.0, 1500.0, 0.0)


SITUATIONS = {"pass": Pass, "side": SidePass, "grab": Grab, "occlude": Occlusion}


# ------------------------------------------------------------------------------------------ measuring

@dataclass
class Record:
    """Errors of one ball model, pooled over situations and seeds."""

    position: list = field(default_factory=list)
    velocity: list = field(default_factory=list)
    after_kick: dict = field(default_factory=lambda: {0.5: [], 1.0: []})       # the kicker's
    after_kick_all: dict = field(default_factory=lambda: {0.5: [], 1.0: []})   # every robot's
    reacquire: list = field(default_factory=list)
    model_seconds: float = 0.0
    robot_frames: int = 0


def truth_in_robot_frames(sim: Simulation) -> np.ndarray:
    """(robots, 4): the true ball (x, y, vx, vy) in each robot's true frame."""
    t = sim.truth()
    b = t["ball"]
    out = []
    for r in t["robots"]:
        c, s = math.cos(r["angle"]), math.sin(r["angle"])
        dx, dy = b["x"] - r["x"], b["y"] - r["y"]
        out.append((c * dx + s * dy, -s * dx + c * dy, c * b["vx"] + s * b["vy"], -s * b["vx"] + c * b["vy"]))
    return np.array(out)


def run_situation(name: str, solution: str, seed: int, record: Record) -> None:
    sim = Simulation(SimConfig(blue=TeamSetup(players=2, controller="replay"), seed=seed,
                               game_state="playing", auto_game=False, solutions={"ball_model": solution}))
    script = SITUATIONS[name](sim)
    script.setup()
    module = sim.modules["ball_model"]
    run = module.run

    def timed():
        t0 = time.process_time()
        run()
        record.model_seconds += time.process_time() - t0
    module.run = timed
    frame_ms = sim.profile.timing.frame_ms
    frames = int(script.seconds * 1000 / frame_ms)
    sim.replay = []
    seen_once = np.zeros(sim.world.robots, dtype=bool)
    errors = []
    kicks = []                      # (time, kicking robot)
    for _ in range(frames):
        sim.replay.extend([None] * (sim.frame - len(sim.replay)))
        sim.replay.append(script.requests())
        sim.step()
        kicks += [(e["t_ms"], sim.robot_index(e["team"], e["number"])) for e in sim.events if e["kind"] == "kick"]
        truth = truth_in_robot_frames(sim)
        b = sim.board["BallModel"]
        est = np.column_stack([b.x, b.y, b.vx, b.vy])
        seen_once |= sim.board["BallPercept"].seen > 0
        if script.measured is not None:
            seen_once[[r for r in range(sim.world.robots) if r not in script.measured]] = False
        pos = np.hypot(*(est[:, 0:2] - truth[:, 0:2]).T)
        vel = np.hypot(*(est[:, 2:4] - truth[:, 2:4]).T)
        errors.append((sim.time_ms, pos, vel, seen_once.copy()))
    record.robot_frames += frames * sim.world.robots
    for t_ms, pos, vel, valid in errors:
        record.position += pos[valid].tolist()
        record.velocity += vel[valid].tolist()
    by_time = {t: pos for t, pos, _, _ in errors}
    for k, kicker in kicks:
        for after in (0.5, 1.0):
            t = k + int(round(after * 1000 / frame_ms)) * frame_ms
            if t in by_time:
                record.after_kick[after].append(float(by_time[t][kicker]))
                record.after_kick_all[after] += by_time[t].tolist()
    if script.occlusion:
        end_ms = script.occlusion[1] * 1000
        observer = [(t, pos[0]) for t, pos, _, _ in errors if t >= end_ms]
        back = next((t for t, e in observer if e < 300.0), None)
        record.reacquire.append(None if back is None else (back - end_ms) / 1000.0)


def model_speed(solution: str, seconds: float = 10.0) -> float:
    """Microseconds per robot-frame of the ball model in a 4 v 4 game of trivial controllers."""
    sim = Simulation(SimConfig(blue=TeamSetup(controller="walk_to_ball"), red=TeamSetup(controller="walk_to_ball"),
                               seed=1, game_state="playing", solutions={"ball_model": solution}))
    sim.run(seconds=2)
    module = sim.modules["ball_model"]
    run, spent = module.run, [0.0]

    def timed():
        t0 = time.process_time()
        run()
        spent[0] += time.process_time() - t0
    module.run = timed
    frames = sim.run(seconds=seconds)
    return spent[0] / (frames * sim.world.robots) * 1e6


def full_stack_speed(solution: str, seconds: float) -> float:
    """P3: the soccer example against the ball chaser, this ball model on every robot."""
    sim = Simulation(SimConfig(blue=TeamSetup(SOCCER, "soccer"), red=TeamSetup(CHASER), seed=1,
                               game_state="playing", solutions={"ball_model": solution}))
    sim.run(seconds=2)
    start = time.process_time()
    sim.run(seconds=seconds)
    return seconds / (time.process_time() - start)


def summary(record: Record) -> dict:
    pos, vel = np.array(record.position), np.array(record.velocity)
    done = [t for t in record.reacquire if t is not None]
    return {
        "position_rmse_mm": float(np.sqrt((pos ** 2).mean())),
        "velocity_rmse_mm_s": float(np.sqrt((vel ** 2).mean())),
        "error_0_5s_after_kick_mm": float(np.mean(record.after_kick[0.5])) if record.after_kick[0.5] else None,
        "error_1s_after_kick_mm": float(np.mean(record.after_kick[1.0])) if record.after_kick[1.0] else None,
        "error_1s_after_kick_all_robots_mm":
            float(np.mean(record.after_kick_all[1.0])) if record.after_kick_all[1.0] else None,
        "share_under_300mm": float((pos < 300.0).mean()),
        "reacquisition_s": float(np.mean(done)) if done else None,
        "reacquired": f"{len(done)}/{len(record.reacquire)}",
        "us_per_robot_frame_situations": record.model_seconds / max(record.robot_frames, 1) * 1e6,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=10, help="seeds 1..N per situation (default 10)")
    ap.add_argument("--solutions", default=",".join(SOLUTIONS))
    ap.add_argument("--game-seconds", type=float, default=30.0, help="simulated seconds for P3 (default 30)")
    ap.add_argument("--json", type=Path, help="also write the figures as JSON")
    args = ap.parse_args()
    solutions = args.solutions.split(",")
    results = {}
    for solution in solutions:
        record = Record()
        for name in SITUATIONS:
            for seed in range(1, args.seeds + 1):
                run_situation(name, solution, seed, record)
        results[solution] = summary(record)
        results[solution]["us_per_robot_frame_4v4"] = model_speed(solution)
        results[solution]["full_stack_x_real_time"] = full_stack_speed(solution, args.game_seconds)
    rows = [("position RMSE (mm)", "position_rmse_mm", "{:.0f}"),
            ("velocity RMSE (mm/s)", "velocity_rmse_mm_s", "{:.0f}"),
            ("kicker's error 0.5 s after a kick (mm)", "error_0_5s_after_kick_mm", "{:.0f}"),
            ("kicker's error 1 s after a kick (mm)", "error_1s_after_kick_mm", "{:.0f}"),
            ("  the same, every robot (mm)", "error_1s_after_kick_all_robots_mm", "{:.0f}"),
            ("frames with error < 300 mm", "share_under_300mm", "{:.1%}"),
            ("re-acquisition after 3 s occlusion (s)", "reacquisition_s", "{:.2f}"),
            ("re-acquired", "reacquired", "{}"),
            ("us per robot-frame (situations)", "us_per_robot_frame_situations", "{:.1f}"),
            ("us per robot-frame (4 v 4, 8 robots)", "us_per_robot_frame_4v4", "{:.1f}"),
            ("full 4 v 4 stack (x real time)", "full_stack_x_real_time", "{:.1f}")]
    print(f"ball models on {len(SITUATIONS)} situations x {args.seeds} seeds "
          f"({', '.join(SITUATIONS)})")
    print(f"{'':42s}" + "".join(f"{s:>12s}" for s in solutions))
    for label, key, fmt in rows:
        cells = [results[s][key] for s in solutions]
        print(f"{label:42s}" + "".join(f"{'-' if c is None else fmt.format(c):>12s}" for c in cells))
    if "rbpf" in results and "kalman" in results:
        r, k = results["rbpf"], results["kalman"]
        if r["error_1s_after_kick_mm"] and k["error_1s_after_kick_mm"]:
            print(f"rbpf error 1 s after a kick: {1 - r['error_1s_after_kick_mm'] / k['error_1s_after_kick_mm']:.0%} "
                  "lower than kalman (target >= 30 %)")
        print(f"rbpf position RMSE: {r['position_rmse_mm'] / k['position_rmse_mm'] - 1:+.0%} against kalman "
              "(target: no worse); targets: <= 100 us per robot-frame, full stack >= 50x")
    if args.json:
        import subprocess
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
        args.json.write_text(json.dumps({"benchmark": "ball_model", "seeds": list(range(1, args.seeds + 1)),
                                         "situations": list(SITUATIONS), "profile": "aibo", "git_revision": rev,
                                         "results": results}, indent=2) + "\n")


if __name__ == "__main__":
    main()
