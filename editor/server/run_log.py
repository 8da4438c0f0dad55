"""Runs of the run view as simulation logs (docs/sim-log.md): saving one, and replaying one.

Saving re-simulates the run's timeline from its first frame and writes the log's header and every
frame and event, atomically. A loaded log is replayed as it was recorded: `LogPlayback` indexes
the byte offset of each frame line once (and collects the option and state names of the
activation paths, which become the behavior table), then reads single frames on demand, so a
long log is never held in memory as a whole.
"""
from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path

from xabsl.atomic import write_atomic
from xabsl.sim.log import LogWriter
from xabsl.sim.profiles import get_profile
from xabsl.sim.simulation import Simulation

from .run_timeline import Timeline

MAX_LOG_BYTES = 2 * 1024 ** 3


class LogError(Exception):
    """A log that cannot be read or written (the message says why, with the line)."""


def save_log(sim: Simulation, timeline: Timeline, path: Path) -> int:
    """Writes the timeline from its first to its last frame to `path`; returns the frames written.
    `sim` is back at the frame it was at afterwards."""
    here = sim.frame
    out = io.StringIO()
    writer: LogWriter | None = None

    def each(s: Simulation) -> None:
        nonlocal writer
        if writer is None:
            writer = LogWriter(out, s, extra={"run": {"first_frame": timeline.first}})
            s.events = []   # the restored first frame: its events belong to an earlier pass
        writer(s)

    timeline.replay(sim, each)
    frames = timeline.last - timeline.first + 1
    timeline.seek(sim, here)
    try:
        write_atomic(path, out.getvalue())
    except OSError as exc:
        raise LogError(f"{path.name}: cannot write: {exc.strerror or exc}") from None
    return frames


class LogPlayback:
    """A log file replayed frame by frame (see the module docstring)."""

    def __init__(self, path: Path, display: str) -> None:
        try:
            size = path.stat().st_size
        except OSError as exc:
            raise LogError(f"{display}: cannot read: {exc.strerror or exc}") from None
        if size > MAX_LOG_BYTES:
            raise LogError(f"{display}: larger than {MAX_LOG_BYTES // 1024 ** 3} GiB")
        self.offsets: list[int] = []
        names: list[dict[str, dict[str, int]]] = []   # per robot team: option -> {state: index}
        header = None
        with open(path, "rb") as f:
            offset = 0
            for number, line in enumerate(f, 1):
                try:
                    obj = json.loads(line)
                except ValueError:
                    raise LogError(f"{display}:{number}: not a JSON line") from None
                if number == 1:
                    if not isinstance(obj, dict) or obj.get("type") != "header" or \
                            not str(obj.get("schema", "")).startswith("xabsl-sim-log/"):
                        raise LogError(f"{display}:1: not a simulation log (no xabsl-sim-log header)")
                    header = obj
                    names = [{} for _ in obj.get("teams", [])]
                elif isinstance(obj, dict) and obj.get("type") == "frame":
                    try:
                        for robot in obj["robots"]:
                            team = 0 if robot["team"] == "blue" else 1
                            for option, state in robot.get("active", []):
                                names[team].setdefault(option, {}).setdefault(state, 0)
                    except (KeyError, TypeError, IndexError, ValueError):
                        raise LogError(f"{display}:{number}: a frame without robots of the header's teams") from None
                    self.offsets.append(offset)
                offset += len(line)
        if header is None or not self.offsets:
            raise LogError(f"{display}: no frames")
        self.header = header
        self.display = display
        self._file = open(path, "rb")
        self.position = 0
        self.teams = []
        for t, team in enumerate(header["teams"]):
            options = sorted(names[t])
            self.teams.append({"options": options, "states": [sorted(names[t][o]) for o in options]})
        self._index = [({o: i for i, o in enumerate(t["options"])},
                        [{s: k for k, s in enumerate(states)} for states in t["states"]]) for t in self.teams]
        digest = "|".join(str(t.get("ic_sha256")) for t in header["teams"]) + f"|{display}"
        self.hash = hashlib.sha256(digest.encode()).hexdigest()[:16]

    def close(self) -> None:
        self._file.close()

    def table(self) -> dict:
        h = self.header
        first = self._read(0)
        teams = []
        for t, team in enumerate(h["teams"]):
            teams.append({"team": team["team"], "controller": team.get("controller"), "agent": team.get("agent"),
                          "behavior": Path(str(team.get("behavior"))).name if team.get("behavior") else None,
                          "ic_sha256": team.get("ic_sha256"), **self.teams[t], "inputs": [], "outputs": []})
        return {"type": "run", "hash": self.hash, "frame_ms": h.get("frame_ms", 32), "field": h["field"],
                "teams": teams, "robots": [{"team": r["team"], "number": r["number"]} for r in first["robots"]],
                "camera": {"hfov": self._hfov()}, "modules": {}, "log": self.display}

    def _hfov(self) -> float:
        """The camera opening of the log's profile (the aibo one for an unknown profile)."""
        try:
            return get_profile(self.header.get("profile", "aibo")).camera.hfov
        except KeyError:
            return get_profile("aibo").camera.hfov

    def _read(self, k: int) -> dict:
        self._file.seek(self.offsets[k])
        return json.loads(self._file.readline())

    def frame(self) -> dict:
        """The frame at `position` in the run view's form."""
        f = self._read(self.position)
        robots, active = [], []
        for r in f["robots"]:
            t = 0 if r["team"] == "blue" else 1
            options, states = self._index[t]
            est = r.get("ball_estimate")
            flags = int(bool(r.get("penalized"))) | int(bool(r.get("fallen"))) << 1 | int(bool(r.get("ball_seen"))) << 2
            robots.append([r["x"], r["y"], r["angle"], r.get("head_pan", 0.0), flags,
                           None if not est else [est["x"], est["y"], est["sd"]]])
            path = []
            for option, state in r.get("active", []):
                o = options[option]
                path += [o, states[o][state]]
            active.append(path)
        b = f["ball"]
        g = f["game"]
        return {"type": "frame", "hash": self.hash, "frame": self.position, "t_ms": f["t_ms"],
                "game": {"state": g["state"], "half": g["half"], "score": g["score"], "kickoff": g.get("kickoff", ""),
                         "secs_remaining": g.get("secs_remaining", 0)},
                "ball": [b["x"], b["y"], b["vx"], b["vy"]], "robots": robots, "active": active,
                "first": 0, "last": len(self.offsets) - 1, "log": self.display}
