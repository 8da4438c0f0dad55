"""One browser's simulation run, driven off the event loop by a worker thread.

The worker thread owns the `Simulation`: every command of the run view (play, step, seek, place
the ball, ...) is handed to it through a queue and answered with a future, so nothing else ever
touches the simulation and the server's event loop never waits for a frame. While playing, the
thread paces frames to the chosen speed (0.1x to 10x, or as fast as it can), records them on the
timeline (`run_timeline.Timeline`) and publishes them; at most one frame per `PUBLISH_S` of wall
time goes out, the newest, which is enough for a page that draws 60 times a second.
"""
from __future__ import annotations

import concurrent.futures
import logging
import queue
import threading
import time
from pathlib import Path
from typing import Any, Callable

from xabsl.runtime.engine import RootActionError
from xabsl.scenarios.runner import build_simulation
from xabsl.scenarios.scenario import ScenarioError, load_scenario
from xabsl.sim.game_controller.game_controller import TEAMS
from xabsl.sim.representations import GAME_STATES
from xabsl.sim.robot.behavior_control.compiled_behavior import BehaviorError, compile_behavior
from xabsl.sim.coverage import CoverageFileError, CoverageRecorder
from xabsl.sim.simulation import SimConfig, SimError, Simulation, TeamSetup

from . import run_frames
from .run_breakpoints import Breakpoint, Breakpoints
from .run_conditions import Condition, ConditionError, compile_condition
from .run_coverage import file_report, live_report
from .project import Project, ProjectError
from .run_log import LogError, LogPlayback, save_log
from .run_timeline import Timeline

log = logging.getLogger("xabsl.edit.run")

BALL_CHASER = Path(__file__).resolve().parents[2] / "examples" / "behaviors" / "ball_chaser" / "agents.xabsl"
OPPONENTS = ("ball_chaser", "self", "walk_to_ball", "stand")
MAX_SPEED = 10.0
MIN_SPEED = 0.1
PUBLISH_S = 1 / 60          # the fastest frames go out (wall time)
MAX_BURST_FRAMES = 64       # a paced run that falls this far behind drops the backlog
FAST_SLICE_S = 0.02         # "as fast as possible": simulate this long between commands


class RunError(Exception):
    """A run command that cannot be carried out; `status` is the reply's (400 or 422)."""

    def __init__(self, message: str, status: int = 400, diagnostics: str | None = None) -> None:
        super().__init__(message)
        self.status = status
        self.diagnostics = diagnostics


class RunSession:
    """The run of one page. `call(name, fields)` runs command `name` in the worker thread and
    returns a concurrent future of its result; `publish(message)` is called from the worker
    thread with every message for the page (frames, pauses); `close()` ends the thread."""

    def __init__(self, project: Project, publish: Callable[[dict], None]) -> None:
        self.project = project
        self.root = project.root
        self.agents_file = project.agents_file
        self._publish = publish
        self.sim: Simulation | None = None
        self.playback: LogPlayback | None = None   # a loaded log instead of a simulation
        self.coverage = CoverageRecorder()
        self.breakpoints = Breakpoints()           # kept across runs: they name options and states
        self.timeline: Timeline | None = None
        self.table: dict | None = None
        self.playing = False
        self.speed = 1.0                     # 0: as fast as possible
        self.detail: dict[int, dict] = {}    # selected robot -> what its frames add
        self._base_wall = 0.0                # pacing: wall time and frame when playing began
        self._base_frame = 0
        self._last_publish = 0.0
        self._queue: queue.Queue = queue.Queue()
        self._closed = False
        self._thread = threading.Thread(target=self._loop, name="xabsl-run", daemon=True)
        self._thread.start()

    # ------------------------------------------------------------------ the thread
    def call(self, name: str, fields: dict) -> concurrent.futures.Future:
        future: concurrent.futures.Future = concurrent.futures.Future()
        handler = getattr(self, f"_cmd_{name}", None)
        if handler is None:
            future.set_exception(RunError(f"unknown run command {name!r}"))
            return future
        self._queue.put((handler, fields, future))
        return future

    def close(self) -> None:
        self._closed = True
        self._queue.put(None)
        self._thread.join(timeout=5)
        self._close_playback()

    def _loop(self) -> None:
        while not self._closed:
            try:
                item = self._queue.get(timeout=self._wait())
            except queue.Empty:
                item = False
            if item is None:
                return
            if item:
                handler, fields, future = item
                try:
                    future.set_result(handler(**fields))
                except (RunError, ProjectError) as exc:
                    future.set_exception(exc)
                except SimError as exc:
                    future.set_exception(RunError(str(exc)))
                except Exception as exc:  # a bug: report it, keep the run
                    log.exception("run command failed")
                    future.set_exception(exc)
                continue   # commands first, then frames
            if self.playing:
                try:
                    self._advance()
                except Exception as exc:
                    log.exception("simulation frame failed")
                    self._pause("error", error=f"{type(exc).__name__}: {exc}")

    @property
    def _position(self) -> int:
        """The frame shown: of the simulation, or of the replayed log."""
        if self.playback is not None:
            return self.playback.position
        return self.sim.frame if self.sim is not None else 0

    @property
    def _frame_s(self) -> float:
        frame_ms = self.table["frame_ms"] if self.table else 32
        return frame_ms / 1000 / self.speed

    def _wait(self) -> float | None:
        if not self.playing or self.table is None:
            return None
        if self.speed == 0:
            return 0
        due = self._base_wall + (self._position - self._base_frame + 1) * self._frame_s
        return max(0.0, due - time.monotonic())

    def _advance(self) -> None:
        start = time.monotonic()
        if self.speed == 0:
            while time.monotonic() - start < FAST_SLICE_S and self.playing:
                self._live_step()
        else:
            due = int((start - self._base_wall) / self._frame_s) - (self._position - self._base_frame)
            if due > MAX_BURST_FRAMES:  # far behind (a slow machine): go on from now
                self._rebase()
                due = 1
            for _ in range(due):
                if not self.playing:
                    break
                self._live_step()
        if time.monotonic() - self._last_publish >= PUBLISH_S or not self.playing:
            self._send_frame()

    def _live_step(self) -> None:
        playback = self.playback
        if playback is not None:
            if playback.position >= len(playback.offsets) - 1:
                self._pause("finished")
            else:
                playback.position += 1
            return
        sim, timeline = self.sim, self.timeline
        assert sim is not None and timeline is not None
        if sim.game.finished:
            self._pause("finished")
            return
        sim.step()
        timeline.recorded(sim)
        paths = self._paths(sim)
        self.coverage.frame(sim)
        hit = self.breakpoints.check(paths, self._reader)
        if hit is not None:
            bp = hit.breakpoint
            source = self._state_source(hit.team, bp.option, bp.state) if bp.kind != "condition" else None
            self._pause("breakpoint", breakpoint=bp.id, robot=hit.robot, team=hit.team, option=bp.option,
                        state=bp.state, condition=bp.condition, source=source)

    def _paths(self, sim: Simulation) -> dict[int, tuple[str, list[tuple[int, int]]]]:
        """Every XABSL robot's activation path of the last frame: robot -> (team, [(option, state)])."""
        control = sim.modules["behavior_control"]
        xabsl = control.instances["xabsl"]
        return {r: (TEAMS[int(sim.world.team[r])], [tuple(p) for p in xabsl.engine(r).active_states().tolist()])
                for r in xabsl.row_of if control.active[r] == "xabsl"}

    def _tables(self) -> dict[str, tuple[list[str], list[list[str]]]]:
        """Option and state names per XABSL team (team name -> (options, states per option))."""
        if self.table is None:
            return {}
        return {t["team"]: (t["options"], t["states"]) for t in self.table["teams"] if t["options"]}

    def _project_teams(self, sim: Simulation) -> list[int]:
        """The teams that play the project's behavior."""
        return [t for t, setup in enumerate(sim.team_setups) if setup.controller == "xabsl"
                and setup.behavior is not None and Path(setup.behavior).resolve() == self.agents_file.resolve()]

    def _resolve_breakpoints(self, items: list[Breakpoint] | None = None) -> list[dict]:
        """(Re)resolve the breakpoints against this run's behaviors; conditions against the
        project's behavior, watched on the robots that play it."""
        teams = self._project_teams(self.sim) if self.sim is not None and self.playback is None else []
        if not teams:
            return self.breakpoints.resolve(self._tables()) if items is None \
                else self.breakpoints.set(items, self._tables())
        sim = self.sim
        behavior = sim.behaviors[teams[0]]
        control = sim.modules["behavior_control"].instances["xabsl"]
        engines = control.row_of[next(r for r in range(sim.world.robots) if int(sim.world.team[r]) == teams[0])][0]

        def check(text: str) -> Condition:
            condition = compile_condition(self.agents_file, text, behavior.enumerations)
            unbound = [name for kind, name in sorted(condition.symbols)
                       if name not in (engines.input_index if kind == "input" else engines.output_index)]
            if unbound:
                raise ConditionError([{"message": f"`{name}` is not used by the behavior, so the simulation "
                                                  "does not provide its value", "col": 1, "end_col": 1}
                                      for name in unbound])
            return condition

        names = tuple(TEAMS[t] for t in teams)
        if items is None:
            return self.breakpoints.resolve(self._tables(), check, names)
        return self.breakpoints.set(items, self._tables(), check, names)

    def _reader(self, robot: int) -> Callable[[str, str], float | None]:
        """What robot `robot`'s engine read and wrote in the last frame, by symbol."""
        assert self.sim is not None
        team, i = self.sim.modules["behavior_control"].instances["xabsl"].row_of[robot]

        def read(kind: str, name: str) -> float | None:
            k = (team.input_index if kind == "input" else team.output_index).get(name)
            if k is None:
                return None
            return float(team.inputs[i, k] if kind == "input" else team.outputs[i, k])
        return read

    def _state_source(self, team: str, option: str, state: str) -> dict | None:
        """Where a state is written: {path, line, col} (project-relative), or None."""
        if self.sim is None:
            return None
        behavior = self.sim.behaviors.get(TEAMS.index(team))
        model = behavior.model if behavior else None
        o = model.options.get(option) if model else None
        for st in (o.states if o else ()):
            if st.name == state:
                rel = self.project.relative(Path(st.name_span.file))
                return None if rel is None else {"path": rel, "line": st.name_span.line, "col": st.name_span.col}
        return None

    def _rebase(self) -> None:
        self._base_wall = time.monotonic()
        self._base_frame = self._position

    def _pause(self, reason: str, **extra: Any) -> None:
        self.playing = False
        self._publish({"type": "paused", "reason": reason, **extra})

    def _send_frame(self) -> None:
        self._last_publish = time.monotonic()
        self._publish(self.frame())

    def frame(self) -> dict:
        """The current frame message (with the timeline's extent and the controls' state)."""
        if self.playback is not None:
            message = self.playback.frame()
        else:
            sim, timeline = self._need()
            message = run_frames.frame_message(sim, self.table["hash"], self.detail)
            message.update(first=timeline.first, last=timeline.last)
        message.update(playing=self.playing, speed=self.speed)
        return message

    def _need(self) -> tuple[Simulation, Timeline]:
        if self.playback is not None:
            raise RunError(f"{self.playback.display} is a replayed log, which cannot be changed: "
                           "start a new run to change the game", 409)
        if self.sim is None or self.timeline is None:
            raise RunError("no run yet: start one first", 409)
        return self.sim, self.timeline

    def _need_any(self) -> None:
        """A run or a replayed log (commands that only move in time)."""
        if self.playback is None:
            self._need()

    def _intervention(self, change: Callable[[Simulation], None]) -> dict:
        """Pause and apply `change` to the game at the shown frame, which becomes the end of the
        timeline (the frames after it were another future). `change` raises before changing
        anything when the request is wrong, and the timeline is then left as it was."""
        sim, timeline = self._need()
        self.playing = False
        change(sim)
        if sim.frame < timeline.last:
            timeline.truncate(sim.frame)
            self.coverage.restart_at(sim.frame)
        self.breakpoints.forget_previous()
        timeline.mark(sim)
        self._publish(self.frame())
        return {"frame": sim.frame}

    def _robot(self, robot: int) -> int:
        count = len(self.table["robots"]) if self.table else 0
        if not 0 <= robot < count:
            raise RunError(f"no robot {robot} (robots 0 to {count - 1})" if count else "no run yet: start one first",
                           400 if count else 409)
        return robot

    # ------------------------------------------------------------------ commands
    def _cmd_start(self, agent: str | None, opponent: str, opponent_agent: str | None, seed: int,
                   players: int) -> dict:
        """A new run, paused at its first frame; the behavior table and that frame go out."""
        if opponent not in OPPONENTS:
            raise RunError(f"opponent must be one of {', '.join(OPPONENTS)}")
        blue = TeamSetup(self.agents_file, agent, players)
        if opponent == "ball_chaser":
            red = TeamSetup(BALL_CHASER, opponent_agent, players)
        elif opponent == "self":
            red = TeamSetup(self.agents_file, opponent_agent or agent, players)
        else:
            red = TeamSetup(None, None, players, controller=opponent)
        return self._begin(lambda: Simulation(SimConfig(blue=blue, red=red, seed=seed)))

    def _cmd_open_scenario(self, path: str, seed: int | None) -> dict:
        """A new run set up as a scenario file (docs/scenarios.md) says, for `seed` (default: its
        first), paused at its first frame."""
        target = self.project.resolve(path, suffixes=(".toml",))   # 403 / 404
        try:
            scenario = load_scenario(target)
        except ScenarioError as exc:
            raise self._scenario_error(exc) from None
        result = self._begin(lambda: build_simulation(scenario, scenario.seeds[0] if seed is None else seed))
        return {**result, "scenario": scenario.name}

    def _scenario_error(self, exc: ScenarioError) -> RunError:
        """The loader's message, with the project's files named relative to it."""
        return RunError(str(exc).replace(f"{self.root}/", ""), 422)

    def _begin(self, make: Callable[[], Simulation]) -> dict:
        """A new run of the simulation `make()` builds: the table and the first frame go out."""
        try:
            sim = make()
        except BehaviorError as exc:
            raise RunError("the behavior has errors", 422, exc.render(self.root)) from None
        except ScenarioError as exc:
            raise self._scenario_error(exc) from None
        except (OSError, RuntimeError) as exc:
            raise RunError(str(exc), 422) from None
        self._close_playback()
        self.sim, self.playing = sim, False
        self.timeline = Timeline(sim)
        self.table = run_frames.behavior_table(sim, self.root)
        self.detail = {r: d for r, d in self.detail.items() if r < sim.world.robots}
        self._profile()
        self.coverage = CoverageRecorder()
        statuses = self._resolve_breakpoints()
        self._publish(self.table)
        self._publish(self.frame())
        return {"hash": self.table["hash"], "agents": sim.behaviors[0].agents if 0 in sim.behaviors else [],
                "breakpoints": statuses}

    def _cmd_reload(self) -> dict:
        """Hot reload: compile the project's behavior from disk and swap it into the robots that
        run it. With errors the old behavior keeps running and the reply carries the diagnostics.
        The timeline starts again at this frame (snapshots hold the engines of one behavior)."""
        sim, _ = self._need()
        teams = self._project_teams(sim)
        if not teams:
            raise RunError("no team of this run plays the project's behavior")
        compiled = {}
        for t in teams:
            agent = sim.behaviors[t].agent
            try:
                compiled[t] = compile_behavior(self.agents_file, agent)
            except BehaviorError as exc:
                raise RunError("the behavior has errors; the running one goes on", 422,
                               exc.render(self.root)) from None
            except OSError as exc:
                raise RunError(str(exc), 422) from None
        control = sim.modules["behavior_control"].instances["xabsl"]
        notices = []
        for t, behavior in compiled.items():
            robots = [r for r in range(sim.world.robots) if int(sim.world.team[r]) == t]
            notices += control.swap_behavior(behavior, robots)
        self.timeline = Timeline(sim)
        self.table = run_frames.behavior_table(sim, self.root)
        self.coverage = CoverageRecorder()
        statuses = self._resolve_breakpoints()
        self._publish(self.table)
        self._send_frame()
        return {"hash": self.table["hash"], "breakpoints": statuses, "frame": sim.frame, "notices": notices}

    def _cmd_breakpoints(self, items: list[dict]) -> dict:
        """Replace the breakpoints; each one's status against the run's behaviors."""
        return {"breakpoints": self._resolve_breakpoints([Breakpoint(**item) for item in items])}

    def _cmd_coverage(self, team: str) -> dict:
        report = live_report(self.coverage, self.sim, team, self.root)
        if report is None:
            raise RunError(f"team {team} runs no XABSL behavior in this run")
        return report

    def _cmd_coverage_file(self, path: str, team: str) -> dict:
        """A coverage file of the project (`xabsl test --coverage`): its entry for the behavior."""
        try:
            return file_report(self.project, path, team)
        except CoverageFileError as exc:
            raise RunError(str(exc), 422) from None

    def _cmd_play(self) -> dict:
        self._need_any()
        if self.sim is not None and self.playback is None and self.sim.game.finished:
            raise RunError("the game is over: start a new run or go back on the timeline")
        self.playing = True
        self._rebase()
        return {"frame": self._position}

    def _cmd_pause(self) -> dict:
        self._need_any()
        self.playing = False
        self._send_frame()
        return {"frame": self._position}

    def _cmd_step(self, frames: int) -> dict:
        self._need_any()
        self.playing = True   # _live_step pauses at the end of the game or of the log
        for _ in range(frames):
            if not self.playing:
                break
            self._live_step()
        self.playing = False
        self._send_frame()
        return {"frame": self._position}

    def _cmd_speed(self, speed: float) -> dict:
        if speed != 0 and not MIN_SPEED <= speed <= MAX_SPEED:
            raise RunError(f"speed must be from {MIN_SPEED:g} to {MAX_SPEED:g}, or 0 for as fast as possible")
        self.speed = speed
        self._rebase()
        return {"speed": speed}

    def _cmd_seek(self, frame: int) -> dict:
        self._need_any()
        self.playing = False
        if self.playback is not None:
            self.playback.position = min(frame, len(self.playback.offsets) - 1)
        else:
            sim, timeline = self._need()
            timeline.seek(sim, frame)
            self.breakpoints.forget_previous()
        self._send_frame()
        return {"frame": self._position}

    def _cmd_save_log(self, path: str) -> dict:
        sim, timeline = self._need()
        target = self._log_path(path)
        self.playing = False
        try:
            frames = save_log(sim, timeline, target)
        except LogError as exc:
            raise RunError(str(exc), 422) from None
        return {"path": self.project.relative(target), "frames": frames}

    def _cmd_load_log(self, path: str) -> dict:
        target = self._log_path(path, must_exist=True)
        try:
            playback = LogPlayback(target, self.project.relative(target) or target.name)
        except LogError as exc:
            raise RunError(str(exc), 422) from None
        self._close_playback()
        self.playback, self.playing = playback, False
        self.table = playback.table()
        self._publish(self.table)
        self._send_frame()
        return {"frames": len(playback.offsets)}

    def _log_path(self, rel: str, must_exist: bool = False) -> Path:
        if not rel.endswith(".jsonl"):
            raise RunError("a run log is a .jsonl file")
        target = self.project.resolve(rel, must_exist=must_exist, suffixes=(".jsonl",))   # 403 / 404
        if not must_exist:
            target.parent.mkdir(parents=True, exist_ok=True)
        return target

    def _close_playback(self) -> None:
        if self.playback is not None:
            self.playback.close()
            self.playback = None

    def _cmd_select(self, robots: list[int], inputs: list[str], outputs: list[str], reps: bool,
                    why: str | None, particles: bool, profile: bool) -> dict:
        for r in robots:
            self._robot(r)
        self.detail = {r: {"watch": (tuple(inputs), tuple(outputs)), "reps": reps, "why": why,
                           "particles": particles, "profile": profile} for r in robots}
        self._profile()
        if not self.playing:
            self._send_frame()
        return {"robots": robots}

    def _profile(self) -> None:
        """Only the engines of robots inspected with `profile` time their options."""
        if self.sim is not None:
            self.sim.modules["behavior_control"].instances["xabsl"].set_profiled(
                [r for r, d in self.detail.items() if d.get("profile")])

    def _cmd_place_ball(self, x: float, y: float) -> dict:
        return self._intervention(lambda sim: sim.place_ball(x, y))

    def _cmd_place_robot(self, robot: int, x: float, y: float, angle: float | None) -> dict:
        r = self._robot(robot)

        def place(sim: Simulation) -> None:
            heading = float(sim.world.pose[r, 2]) if angle is None else angle
            sim.place_robot(TEAMS[int(sim.world.team[r])], int(sim.world.number[r]), x, y, heading)
        return self._intervention(place)

    def _cmd_game_state(self, state: str, kickoff: str | None) -> dict:
        names = [s.lstrip("_") for s in GAME_STATES]
        if state not in names:
            raise RunError(f"game state must be one of {', '.join(names)}")
        if kickoff is not None and kickoff not in TEAMS:
            raise RunError("kick-off must be blue or red")
        return self._intervention(lambda sim: sim.game.set_state(state, None if kickoff is None else TEAMS.index(kickoff)))

    def _cmd_penalize(self, robot: int, penalized: bool) -> dict:
        r = self._robot(robot)

        def penalize(sim: Simulation) -> None:
            if penalized:
                sim.game.penalize(r)
            elif sim.game.penalty_end[r] > 0:
                sim.game.unpenalize(r)
        return self._intervention(penalize)

    def _cmd_solution(self, robot: int, module: str, solution: str) -> dict:
        r = self._robot(robot)
        return self._intervention(lambda sim: sim.switch_solution(module, solution, [r]))

    def _cmd_override(self, robot: int, kind: str, symbol: str, value: float | None) -> dict:
        r = self._robot(robot)
        if kind not in ("input", "output"):
            raise RunError("an override's kind is input or output")
        return self._intervention(lambda sim: (sim.set_input if kind == "input" else sim.set_output)(r, symbol, value))

    def _cmd_root_option(self, robot: int, option: str | None, parameters: dict, team: bool) -> dict:
        """Run `option` with `parameters` as the robot's root instead of its agent's (None: back
        to the agent's); with `team`, on every robot of its team that runs XABSL. Checked before
        anything changes (the robots of a team have the same engine)."""
        r = self._robot(robot)

        def change(sim: Simulation) -> None:
            control = sim.modules["behavior_control"].instances["xabsl"]
            if r not in control.row_of:
                raise RunError(f"robot {r} runs no XABSL behavior")
            robots = [int(x) for x in control.row_of[r][0].robots] if team else [r]
            try:
                for x in robots:
                    control.set_root_option(x, option, parameters)
            except RootActionError as exc:
                raise RunError(str(exc)) from None
        return self._intervention(change)
