"""Scenario files: TOML -> a checked `Scenario`, with errors that name the file, the key and the line.

A scenario sets up a situation in the simulation (behavior, robots, ball, game state) and says what
must happen (`[expect]`); `docs/scenarios.md` describes every key. Everything is checked before any
game runs: unknown keys (with a suggestion), wrong types, values out of range, robot numbers, and
every `option.state` named in the expectations against the behavior's Model.
"""
from __future__ import annotations

import difflib
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

TEAMS = ("blue", "red")
GAME_STATES = ("initial", "ready", "set", "playing", "finished")


class ScenarioError(Exception):
    """A scenario that cannot run; the message starts with `file:line:col:` or `file:`."""


@dataclass(frozen=True)
class RobotPlacement:
    team: str
    number: int
    x: float                      # mm, world frame
    y: float
    angle: float                  # degrees
    home: tuple[float, float] | None = None    # passing-challenge circle (team frame, mm)
    penalized: bool = False


@dataclass(frozen=True)
class Expectations:
    within_s: float
    goal_by: str | None = None
    no_goal_by: str | None = None
    state_entered: tuple[str, ...] = ()
    never_entered: tuple[str, ...] = ()
    ball_held_by: str | None = None
    ball_in_box: tuple[float, float, float, float] | None = None
    events: tuple[str, ...] = ()
    no_events: tuple[str, ...] = ()


@dataclass(frozen=True)
class Scenario:
    """A loaded, checked scenario (paths resolved against the scenario file)."""

    path: Path
    name: str
    behavior: Path
    agent: str | None
    opponent: Path | None
    opponent_agent: str | None
    game_state: str
    seconds: float
    seeds: tuple[int, ...]
    pass_rate: float
    ball: tuple[float, float, float, float]     # x, y, vx, vy (mm, mm/s)
    robots: tuple[RobotPlacement, ...]
    expect: Expectations
    description: str = ""
    solutions: dict[str, str] = field(default_factory=dict)
    auto_game: bool = True

    def players(self, team: str) -> int:
        return sum(1 for r in self.robots if r.team == team)


# ---------------------------------------------------------------- the schema
# key -> (type tag, required). Type tags: str, int, number, bool, path, team, states, events,
# box, pair, table (a nested schema), robots (an array of tables).
_BALL = {"x": ("number", True), "y": ("number", True), "vx": ("number", False), "vy": ("number", False)}
_ROBOT = {"number": ("int", True), "team": ("team", False), "x": ("number", True), "y": ("number", True),
          "angle": ("number", False), "home": ("pair", False), "penalized": ("bool", False)}
_EXPECT = {"within_s": ("number", False), "goal_by": ("team", False), "no_goal_by": ("team", False),
           "state_entered": ("states", False), "never_entered": ("states", False),
           "ball_held_by": ("team", False), "ball_in_box": ("box", False), "events": ("events", False),
           "no_events": ("events", False)}
_TOP = {"name": ("str", True), "description": ("str", False), "behavior": ("path", True),
        "agent": ("str", False), "opponent": ("path", False), "opponent_agent": ("str", False),
        "game_state": ("str", False), "auto_game": ("bool", False), "seconds": ("number", True),
        "seeds": ("int", False), "first_seed": ("int", False), "pass_rate": ("number", False),
        "solutions": ("solutions", False), "ball": (_BALL, False), "robot": ("robots", True),
        "expect": (_EXPECT, True)}
_TABLES = ("ball", "robot", "expect")     # headers the locator looks for

# Event kinds of the simulation log (docs/sim-log.md).
EVENT_KINDS = ("state", "half", "goal", "kick", "grab", "release", "block", "penalty", "unpenalized",
               "ball_out", "placed", "fall")
_TYPE_WORDS = {"str": "a string", "int": "an integer", "number": "a number", "bool": "true or false",
               "path": "a path (string)", "team": '"blue" or "red"', "states": 'a list of "option.state" strings',
               "events": "a list of event kinds", "box": "[x1, y1, x2, y2] (numbers, mm)",
               "pair": "[x, y] (numbers, mm)", "solutions": "a table of module = solution",
               "robots": "[[robot]] tables"}


def _toml_type(value: Any) -> str:
    return {bool: "a boolean", int: "an integer", float: "a number", str: "a string", list: "an array",
            dict: "a table"}.get(type(value), type(value).__name__)


class _Locator:
    """Finds the line of a key in the TOML text, for error messages (tomllib keeps no positions)."""

    def __init__(self, text: str) -> None:
        self.lines = text.splitlines()

    def find(self, key: tuple) -> tuple[int, int] | None:
        """(line, column) of `key`, 1-based, or None."""
        section, index, name = _split_key(key)
        start = 0
        if section:
            headers = [i for i, line in enumerate(self.lines)
                       if re.match(rf"\s*\[\[?\s*{re.escape(section)}\s*\]\]?\s*(#.*)?$", line)]
            if index is not None:
                headers = headers[index:index + 1]
            if not headers:
                return None
            if name is None:
                return headers[0] + 1, 1
            start = headers[0] + 1
        for i in range(start, len(self.lines)):
            if re.match(r"\s*\[", self.lines[i]):
                return None          # the next table begins: the key is not written in this one
            m = re.match(rf"(\s*){re.escape(name)}\s*=", self.lines[i])
            if m:
                return i + 1, len(m.group(1)) + 1
        return None


def _split_key(key: tuple) -> tuple[str | None, int | None, str | None]:
    """("robot", 2, "x") -> ("robot", 2, "x"); ("expect", "goal_by") -> ("expect", None, "goal_by")."""
    if len(key) == 1:
        return (key[0], None, None) if key[0] in _TABLES else (None, None, key[0])
    if isinstance(key[1], int):
        return key[0], key[1], key[2] if len(key) > 2 else None
    return key[0], None, key[1]


def _key_name(key: tuple) -> str:
    out = ""
    for part in key:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out


class _Checker:
    def __init__(self, path: Path, text: str) -> None:
        self.path = path
        self.locator = _Locator(text)

    def error(self, key: tuple, message: str) -> ScenarioError:
        at = self.locator.find(key) if key else None
        where = f"{self.path}:{at[0]}:{at[1]}" if at else f"{self.path}"
        name = f"key `{_key_name(key)}`: " if key else ""
        return ScenarioError(f"{where}: {name}{message}")

    def table(self, data: dict, schema: dict, prefix: tuple) -> dict:
        for k in data:
            if k not in schema:
                near = difflib.get_close_matches(k, list(schema), n=1)
                hint = f" (did you mean `{near[0]}`?)" if near else ""
                known = ", ".join(schema)
                raise self.error(prefix + (k,), f"unknown key{hint}; keys here: {known}")
        for k, (kind, required) in schema.items():
            if required and k not in data:
                raise self.error(prefix, f"missing key `{_key_name(prefix + (k,))}`")
        return {k: self.value(data[k], schema[k][0], prefix + (k,)) for k in data}

    def value(self, v: Any, kind, key: tuple) -> Any:
        if isinstance(kind, dict):
            if not isinstance(v, dict):
                raise self.error(key, f"expected a table, got {_toml_type(v)}")
            return self.table(v, kind, key)
        if kind == "robots":
            if not isinstance(v, list) or not all(isinstance(t, dict) for t in v) or not v:
                raise self.error(key, "expected one or more [[robot]] tables")
            return [self.table(t, _ROBOT, key + (i,)) for i, t in enumerate(v)]
        ok = {
            "str": isinstance(v, str), "path": isinstance(v, str),
            "int": isinstance(v, int) and not isinstance(v, bool),
            "number": isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v),
            "bool": isinstance(v, bool),
            "team": v in TEAMS,
            "states": isinstance(v, list) and all(isinstance(s, str) for s in v),
            "events": isinstance(v, list) and all(isinstance(s, str) for s in v),
            "box": _numbers(v, 4), "pair": _numbers(v, 2),
            "solutions": isinstance(v, dict) and all(isinstance(s, str) for s in v.values()),
        }[kind]
        if not ok:
            got = repr(v) if kind == "team" and isinstance(v, str) else _toml_type(v)
            raise self.error(key, f"expected {_TYPE_WORDS[kind]}, got {got}")
        if kind == "number":
            return float(v)
        if kind in ("box", "pair"):
            return tuple(float(x) for x in v)
        if kind == "states":
            for i, s in enumerate(v):
                if not re.fullmatch(r"[A-Za-z_][\w]*\.[A-Za-z_][\w]*", s):
                    raise self.error(key, f"element {i} is {s!r}, expected \"option.state\"")
            return tuple(v)
        if kind == "events":
            for s in v:
                if s not in EVENT_KINDS:
                    near = difflib.get_close_matches(s, EVENT_KINDS, n=1)
                    hint = f" (did you mean `{near[0]}`?)" if near else ""
                    raise self.error(key, f"unknown event kind {s!r}{hint}; kinds: {', '.join(EVENT_KINDS)}")
            return tuple(v)
        return v


def _numbers(v: Any, n: int) -> bool:
    return (isinstance(v, list) and len(v) == n and
            all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v))


def load_scenario(path: Path | str) -> Scenario:
    """Reads and checks a scenario file (not yet the states: see `check_states`); raises ScenarioError."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ScenarioError(f"{path}: cannot read: {getattr(e, 'strerror', None) or e}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"\(at line (\d+), column (\d+)\)", str(e))
        where = f"{path}:{m.group(1)}:{m.group(2)}" if m else str(path)
        raise ScenarioError(f"{where}: not valid TOML: {re.sub(r' [(]at .*[)]$', '', str(e))}") from None
    c = _Checker(path, text)
    d = c.table(data, _TOP, ())
    base = path.parent
    seconds = d["seconds"]
    if not 0 < seconds <= 3600:
        raise c.error(("seconds",), f"must be between 0 and 3600, got {seconds:g}")
    seeds = d.get("seeds", 10)
    first = d.get("first_seed", 1)
    if not 1 <= seeds <= 10000:
        raise c.error(("seeds",), f"must be between 1 and 10000, got {seeds}")
    rate = d.get("pass_rate", 1.0)
    if not 0 <= rate <= 1:
        raise c.error(("pass_rate",), f"must be between 0 and 1, got {rate:g}")
    state = d.get("game_state", "playing")
    if state not in GAME_STATES:
        raise c.error(("game_state",), f"expected one of {', '.join(GAME_STATES)}, got {state!r}")
    behavior = (base / d["behavior"]).resolve()
    opponent = (base / d["opponent"]).resolve() if d.get("opponent") else None
    for key, target in (("behavior", behavior), ("opponent", opponent)):
        if target is not None and not (target.is_file() or (target / "agents.xabsl").is_file()):
            raise c.error((key,), f"no behavior at {d[key]!r} (an agents file or a directory with agents.xabsl)")
    robots = tuple(_robot(c, i, r) for i, r in enumerate(d["robot"]))
    _check_numbers(c, robots)
    if opponent is None and any(r.team == "red" for r in robots):
        raise c.error(("opponent",), "robots of team red need an opponent behavior (`opponent = \"...\"`)")
    if opponent is not None and not any(r.team == "red" for r in robots):
        raise c.error(("opponent",), "an opponent needs at least one [[robot]] with team = \"red\"")
    ball = d.get("ball", {"x": 0.0, "y": 0.0})
    e = d["expect"]
    within = e.get("within_s", seconds)
    if not 0 < within <= seconds:
        raise c.error(("expect", "within_s"), f"must be between 0 and seconds ({seconds:g}), got {within:g}")
    if "ball_in_box" in e:
        x1, y1, x2, y2 = e["ball_in_box"]
        if x1 >= x2 or y1 >= y2:
            raise c.error(("expect", "ball_in_box"), "expected x1 < x2 and y1 < y2")
    expect = Expectations(within_s=within, **{k: v for k, v in e.items() if k != "within_s"})
    if not (expect.goal_by or expect.no_goal_by or expect.state_entered or expect.never_entered or
            expect.ball_held_by or expect.ball_in_box or expect.events or expect.no_events):
        raise c.error(("expect",), "expects nothing: give at least one expectation")
    return Scenario(path=path, name=d["name"], behavior=behavior, agent=d.get("agent") or None,
                    opponent=opponent, opponent_agent=d.get("opponent_agent") or None, game_state=state,
                    seconds=seconds, seeds=tuple(range(first, first + seeds)), pass_rate=rate,
                    ball=(ball["x"], ball["y"], ball.get("vx", 0.0), ball.get("vy", 0.0)), robots=robots,
                    expect=expect, description=d.get("description", ""), solutions=d.get("solutions", {}),
                    auto_game=d.get("auto_game", True))


def _robot(c: _Checker, i: int, r: dict) -> RobotPlacement:
    return RobotPlacement(team=r.get("team", "blue"), number=r["number"], x=r["x"], y=r["y"],
                          angle=r.get("angle", 0.0), home=r.get("home"), penalized=r.get("penalized", False))


def _check_numbers(c: _Checker, robots: tuple[RobotPlacement, ...]) -> None:
    for team in TEAMS:
        numbers = [(i, r.number) for i, r in enumerate(robots) if r.team == team]
        seen: set[int] = set()
        for i, n in numbers:
            if n in seen:
                raise c.error(("robot", i, "number"), f"robot {team} {n} is given twice")
            seen.add(n)
        if seen and seen != set(range(1, len(seen) + 1)):
            i = next(i for i, n in numbers if n > len(seen))
            raise c.error(("robot", i, "number"),
                          f"the robots of team {team} must be numbered 1 to {len(seen)} (player 1 is the goalie)")
        if len(seen) > 4:
            raise c.error(("robot",), f"team {team} has {len(seen)} robots; the profile allows 4")


def check_states(scenario: Scenario, model) -> None:
    """Every `option.state` of the expectations must exist in the team's behavior (its Model)."""
    c = _Checker(scenario.path, scenario.path.read_text(encoding="utf-8"))
    for key in ("state_entered", "never_entered"):
        for name in getattr(scenario.expect, key):
            option_name, state_name = name.split(".")
            option = model.options.get(option_name)
            if option is None:
                near = difflib.get_close_matches(option_name, list(model.options), n=1)
                hint = f" (did you mean `{near[0]}`?)" if near else ""
                raise c.error(("expect", key), f"the behavior has no option `{option_name}`{hint}")
            if option.state(state_name) is None:
                states = [s.name for s in option.states]
                near = difflib.get_close_matches(state_name, states, n=1)
                hint = f" (did you mean `{near[0]}`?)" if near else ""
                raise c.error(("expect", key), f"option `{option_name}` has no state `{state_name}`{hint}; "
                                               f"states: {', '.join(states)}")
