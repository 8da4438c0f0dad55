"""Coverage of behaviors in the simulation: how often each state was active, each transition taken.

    from xabsl.sim.coverage import Coverage, CoverageRecorder
    recorder = CoverageRecorder()
    sim.add_observer(recorder)
    sim.run(seconds=60)
    total = Coverage()
    total.merge(recorder.coverage)            # ... and the coverage of further runs
    document = total.document(relative_to=Path("."))

A `CoverageRecorder` observes one simulation. After each frame it counts, for every robot running
an XABSL agent, the active state of every option in the robot's activation tree (a state's count
is in robot frames), and every transition: an option active in two counted frames in a row with
another state in the second. A frame number seen before (a seek back, a replay) is not counted
again, and no transition is counted across a gap in the frame numbers.

The counts are kept per behavior (agents file) and team side in numpy arrays indexed by the
engine's option and state indices: a frame costs one `active_states()` call per robot, and the
counting, a few array operations, is done for 64 frames at once. Coverages add up
(`Coverage.merge`): the merged counts of several runs are the sums of theirs, in any order. `Coverage.document()` is the coverage file (schema
`xabsl-coverage/1`, docs/scenarios.md), `read_document()` reads one back, checked.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from .game_controller.game_controller import TEAMS

SCHEMA = "xabsl-coverage/1"
MAX_FILE_BYTES = 32 * 1024 * 1024
BLOCK_FRAMES = 64       # frames a recorder reads before it counts them
SUMMARY_NAMES = 24      # never-visited states a summary names (the file has them all)


class TeamCoverage:
    """The counts of one behavior on one team side, over any number of runs."""

    def __init__(self, behavior: Path, team: str, options: list[str], states: list[list[str]]) -> None:
        self.behavior = behavior           # the agents file, absolute
        self.team = team
        self.agents: set[str] = set()
        self.runs = 0
        self.frames = 0
        self.options = list(options)
        self.states = [list(s) for s in states]
        sizes = np.array([len(s) for s in self.states], dtype=np.int64)
        self._sizes = sizes
        # state (o, s) is visits[state_base[o] + s]; transition (o, a -> b) is
        # transitions[pair_base[o] + a * sizes[o] + b]
        self._state_base = np.concatenate(([0], np.cumsum(sizes)[:-1])).astype(np.int64)
        self._pair_base = np.concatenate(([0], np.cumsum(sizes * sizes)[:-1])).astype(np.int64)
        self.visits = np.zeros(int(sizes.sum()), dtype=np.int64)
        self.transitions = np.zeros(int((sizes * sizes).sum()), dtype=np.int64)

    def count(self, previous: np.ndarray | None, frames: np.ndarray) -> None:
        """Consecutive frames: `frames[k, robot, option]` is the option's active state in frame k
        (-1: not active), `previous` the same of the frame before the first (None: none counted)."""
        self.frames += len(frames)
        active = frames >= 0
        options = np.nonzero(active)[2]
        self.visits += np.bincount(self._state_base[options] + frames[active], minlength=len(self.visits))
        before = np.empty_like(frames)
        before[0] = -1 if previous is None else previous
        before[1:] = frames[:-1]
        changed = active & (before >= 0) & (before != frames)
        if changed.any():
            options = np.nonzero(changed)[2]
            taken = self._pair_base[options] + before[changed] * self._sizes[options] + frames[changed]
            self.transitions += np.bincount(taken, minlength=len(self.transitions))

    def merge(self, other: "TeamCoverage") -> None:
        """Adds the counts of `other` (the same behavior's tables) to these."""
        if other.options != self.options or other.states != self.states:
            raise ValueError(f"{self.behavior}: coverage of another version of the behavior "
                             "(its options or states differ)")
        self.visits += other.visits
        self.transitions += other.transitions
        self.runs += other.runs
        self.frames += other.frames
        self.agents |= other.agents

    def copy(self) -> "TeamCoverage":
        twin = TeamCoverage(self.behavior, self.team, self.options, self.states)
        twin.merge(self)
        return twin

    def never(self) -> list[tuple[str, str]]:
        """(option, state) of every state never active, in option and state order."""
        return [(self.options[o], self.states[o][s]) for o in range(len(self.options))
                for s in range(len(self.states[o])) if not self.visits[self._state_base[o] + s]]

    def entry(self, relative_to: Path) -> dict:
        """The counts as one entry of the coverage file (the behavior named relative to `relative_to`)."""
        options = {}
        for o, name in enumerate(self.options):
            names = self.states[o]
            base, n = int(self._state_base[o]), len(names)
            taken = self.transitions[self._pair_base[o]:self._pair_base[o] + n * n]
            options[name] = {
                "states": {s: int(self.visits[base + k]) for k, s in enumerate(names)},
                "transitions": [[names[int(i) // n], names[int(i) % n], int(taken[i])] for i in np.flatnonzero(taken)],
            }
        return {"behavior": Path(os.path.relpath(self.behavior, relative_to)).as_posix(), "team": self.team,
                "agents": sorted(self.agents), "runs": self.runs, "frames": self.frames,
                "options": options, "never": [list(p) for p in self.never()]}

    def summary(self, relative_to: Path, listed: int = SUMMARY_NAMES) -> str:
        """Two lines: states visited of all, transitions taken, and the first `listed` states
        never visited (the behavior named relative to `relative_to` when it lies inside)."""
        try:
            shown = self.behavior.relative_to(Path(relative_to).resolve()).as_posix()
        except ValueError:
            shown = str(self.behavior)
        never = [f"{o}.{s}" for o, s in self.never()]
        names = ", ".join(never[:listed]) or "none"
        if len(never) > listed:
            names += f" and {len(never) - listed} more"
        runs = f"{self.runs} run{'s' if self.runs != 1 else ''}"
        return (f"coverage of {shown}, team {self.team}: {np.count_nonzero(self.visits)} of {len(self.visits)} "
                f"states visited, {np.count_nonzero(self.transitions)} transitions taken ({runs}, {self.frames} frames)\n"
                f"  never visited: {names}")


class Coverage:
    """Counts per (agents file, team side); see the module docstring."""

    def __init__(self) -> None:
        self.teams: dict[tuple[Path, str], TeamCoverage] = {}

    def merge(self, other: "Coverage") -> None:
        """Adds every count of `other` to these."""
        for key, counts in other.teams.items():
            if key in self.teams:
                self.teams[key].merge(counts)
            else:
                self.teams[key] = counts.copy()

    def team(self, team: str) -> TeamCoverage | None:
        """The counts of team side `team` (the first behavior that played it)."""
        return next((c for (_, side), c in self.teams.items() if side == team), None)

    def ordered(self) -> list[TeamCoverage]:
        """Every behavior's and side's counts, by agents file and side."""
        return [self.teams[k] for k in sorted(self.teams, key=lambda k: (str(k[0]), k[1]))]

    def summary(self, relative_to: Path) -> str:
        """Each behavior's and side's summary (`TeamCoverage.summary`), a line break after each."""
        return "".join(t.summary(relative_to) + "\n" for t in self.ordered())

    def document(self, relative_to: Path) -> dict:
        """The coverage file's contents; behavior paths relative to `relative_to` (the file's directory)."""
        from xabsl import __version__

        entries = [t.entry(relative_to) for t in self.ordered()]
        return {"schema": SCHEMA, "xabsl_version": __version__, "coverage": entries}

    def write(self, path: Path) -> None:
        """The coverage file at `path`, written atomically (raises OSError)."""
        from xabsl.atomic import write_atomic

        path = Path(path)
        write_atomic(path, json.dumps(self.document(path.resolve().parent), indent=1) + "\n")


class _TeamFrames:
    """One team's engines as a recorder sees them: the counts they add to, their robots, and the
    frames read but not counted yet (counting a block of frames at once costs less per frame)."""

    def __init__(self, team, counts: TeamCoverage) -> None:
        self.team = team
        self.counts = counts
        self.robots = [int(r) for r in team.robots]
        self.block = np.full((BLOCK_FRAMES, len(self.robots), len(counts.options)), -1, dtype=np.int64)
        self.filled = 0
        self.previous: np.ndarray | None = None     # the states of the frame before the block

    def read(self, active: list[str]) -> None:
        """The active states of this frame (`active`: each robot's behavior-control solution)."""
        now = self.block[self.filled]
        now[:] = -1
        for i, r in enumerate(self.robots):
            if active[r] == "xabsl":
                path = self.team.engines[i].active_states()
                now[i, path[:, 0]] = path[:, 1]
        self.filled += 1
        if self.filled == BLOCK_FRAMES:
            self.flush()

    def flush(self) -> None:
        if self.filled:
            frames = self.block[:self.filled]
            self.counts.count(self.previous, frames)
            self.previous = frames[-1].copy()
            self.filled = 0


class CoverageRecorder:
    """Observer (`sim.add_observer(recorder)`) that counts each new frame into `coverage`."""

    def __init__(self, coverage: Coverage | None = None) -> None:
        self._coverage = coverage if coverage is not None else Coverage()
        self.until = -1                       # the newest frame counted
        self._teams: dict[int, _TeamFrames] = {}      # id(team engines) -> what this run reads of them
        self._used: list[TeamCoverage] = []           # the counts this run has added a run to

    @property
    def coverage(self) -> Coverage:
        """The counts of every frame seen so far."""
        for frames in self._teams.values():
            frames.flush()
        return self._coverage

    def __call__(self, sim) -> None:
        self.frame(sim)

    def frame(self, sim) -> None:
        """Counts the frame `sim` has just run, unless it was counted before."""
        if sim.frame <= self.until:
            return
        if sim.frame != self.until + 1:
            self._forget_previous()       # after a gap (a new future): no transitions across it
        self.until = sim.frame
        control = sim.modules["behavior_control"]
        for team in control.instances["xabsl"].teams:
            self._frames(sim, team).read(control.active)

    def track(self, sim) -> None:
        """Every XABSL team of `sim` gets its counts (all zero before its first frame)."""
        for team in sim.modules["behavior_control"].instances["xabsl"].teams:
            self._frames(sim, team)

    def restart_at(self, frame: int) -> None:
        """The run goes on from `frame` in another future: count again from there (the counts stay)."""
        self.until = min(self.until, frame)
        self._forget_previous()

    def _forget_previous(self) -> None:
        for frames in self._teams.values():
            frames.flush()
            frames.previous = None

    def _frames(self, sim, team) -> _TeamFrames:
        known = self._teams.get(id(team))
        if known is not None and known.team is team:
            return known
        if known is not None:         # another team's engines under a reused id
            known.flush()
        behavior = team.behavior
        key = (Path(behavior.agents_file).resolve(), TEAMS[int(sim.world.team[team.robots[0]])])
        counts = self._coverage.teams.get(key)
        if counts is None or counts.options != team.option_names or counts.states != team.state_names:
            counts = self._coverage.teams[key] = TeamCoverage(key[0], key[1], team.option_names, team.state_names)
        if not any(c is counts for c in self._used):
            counts.runs += 1
            self._used.append(counts)
        counts.agents.add(behavior.agent)
        self._teams[id(team)] = _TeamFrames(team, counts)
        return self._teams[id(team)]


class CoverageFileError(Exception):
    """A coverage file that cannot be read or is not one (the message names the file and the key)."""


def read_document(path: Path, name: str | None = None) -> dict:
    """The coverage file at `path`, checked against the schema (raises CoverageFileError with
    messages that call the file `name`, by default its path)."""
    path = Path(path)
    name = name or str(path)
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise CoverageFileError(f"{name}: larger than {MAX_FILE_BYTES // (1024 * 1024)} MB, not a coverage file")
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise CoverageFileError(f"cannot read {name}: {e.strerror or e}") from None
    except UnicodeDecodeError as e:
        raise CoverageFileError(f"{name}: not a coverage file (not UTF-8 text: {e.reason})") from None
    except json.JSONDecodeError as e:
        raise CoverageFileError(f"{name}:{e.lineno}:{e.colno}: not a coverage file (not JSON: {e.msg})") from None
    check_document(data, name)
    return data


def check_document(data, name: str) -> None:
    """Raises CoverageFileError naming the first part of `data` that is not as the schema says."""
    def fail(where: str, what: str):
        raise CoverageFileError(f"{name}: `{where}`: {what}" if where else f"{name}: {what}")

    def count(value, where: str) -> None:
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            fail(where, f"expected a whole number of at least 0, got {json.dumps(value)[:40]}")

    def text(value, where: str) -> None:
        if not isinstance(value, str) or not value:
            fail(where, f"expected a name, got {json.dumps(value)[:40]}")

    if not isinstance(data, dict) or data.get("schema") != SCHEMA:
        fail("", f"not a coverage file (`schema` must be {SCHEMA!r})")
    entries = data.get("coverage")
    if not isinstance(entries, list):
        fail("coverage", "expected a list of entries")
    for i, e in enumerate(entries):
        at = f"coverage[{i}]"
        if not isinstance(e, dict):
            fail(at, "expected an object")
        missing = [k for k in ("behavior", "team", "runs", "frames", "options", "never") if k not in e]
        if missing:
            fail(at, f"lacks {', '.join(missing)}")
        text(e["behavior"], f"{at}.behavior")
        if e["team"] not in TEAMS:
            fail(f"{at}.team", f"expected {' or '.join(TEAMS)}")
        count(e["runs"], f"{at}.runs")
        count(e["frames"], f"{at}.frames")
        if not isinstance(e["options"], dict):
            fail(f"{at}.options", "expected an object: option -> {states, transitions}")
        for option, o in e["options"].items():
            where = f"{at}.options.{option}"
            if not isinstance(o, dict) or not isinstance(o.get("states"), dict) or not isinstance(o.get("transitions"), list):
                fail(where, "expected {states: {state: visits}, transitions: [[from, to, times], ...]}")
            for state, visits in o["states"].items():
                count(visits, f"{where}.states.{state}")
            for k, t in enumerate(o["transitions"]):
                if not (isinstance(t, list) and len(t) == 3 and all(isinstance(x, str) and x in o["states"] for x in t[:2])):
                    fail(f"{where}.transitions[{k}]", "expected [from state, to state, times] of the option's states")
                count(t[2], f"{where}.transitions[{k}]")
        if not isinstance(e["never"], list):
            fail(f"{at}.never", "expected a list of [option, state]")
        for k, p in enumerate(e["never"]):
            if not (isinstance(p, list) and len(p) == 2 and all(isinstance(x, str) for x in p)
                    and p[0] in e["options"] and p[1] in e["options"][p[0]]["states"]):
                fail(f"{at}.never[{k}]", "expected [option, state] of the entry's options")
