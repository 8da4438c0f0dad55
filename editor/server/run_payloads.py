"""What the run view sends on the simulation channel (`/ws/run`), checked before the run sees it.

Like `payloads` for the editing channel: each message type has a table of fields with their
checks, and a message of the wrong shape raises `payloads.BadRequest` naming the field. Numbers
are finite and inside bounds (a position on the carpet is the simulation's own check; here
anything beyond 100 m is refused already), lists are short, names are short strings.
"""
from __future__ import annotations

import math
from typing import Any, Callable

from .payloads import REQUIRED, BadRequest, _flag, _kind, _string, typed_message
from .run_breakpoints import KINDS
from .run_conditions import MAX_CONDITION

MAX_RUN_MESSAGE_BYTES = 1024 * 1024   # no run message needs more; the editing channel allows 16 MiB
MAX_LIST = 64                          # robots, watched symbols, breakpoints
MAX_NAME = 200
MAX_COORD = 100_000.0                  # mm
MAX_FRAME = 10 ** 9


def _name(name: str, value: Any) -> str:
    value = _string(name, value)
    if not value or len(value) > MAX_NAME:
        raise BadRequest(f"'{name}' must be a name of 1 to {MAX_NAME} characters")
    return value


def _optional_name(name: str, value: Any) -> str | None:
    return None if value is None else _name(name, value)


def _number(low: float, high: float) -> Callable[[str, Any], float]:
    def check(name: str, value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                or not low <= value <= high:
            raise BadRequest(f"'{name}' must be a number from {low:g} to {high:g}, not {_kind(value)}")
        return float(value)
    return check


def _whole(low: int, high: int) -> Callable[[str, Any], int]:
    def check(name: str, value: Any) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            raise BadRequest(f"'{name}' must be a whole number from {low} to {high}, not {_kind(value)}")
        return value
    return check


def _list_of(item: Callable[[str, Any], Any]) -> Callable[[str, Any], list]:
    def check(name: str, value: Any) -> list:
        if not isinstance(value, list) or len(value) > MAX_LIST:
            raise BadRequest(f"'{name}' must be a list of at most {MAX_LIST} items, not {_kind(value)}")
        return [item(f"{name}[{i}]", v) for i, v in enumerate(value)]
    return check


def _nullable_number(low: float, high: float) -> Callable[[str, Any], float | None]:
    check = _number(low, high)
    return lambda name, value: None if value is None else check(name, value)


def _breakpoint(name: str, value: Any) -> dict:
    """{id, kind: enter|transition|condition, option, state, source (the from-state of a
    transition), condition (the expression of a condition)}."""
    if not isinstance(value, dict):
        raise BadRequest(f"'{name}' must be an object, not {_kind(value)}")
    kind = value.get("kind")
    if kind not in KINDS:
        raise BadRequest(f"'{name}.kind' must be one of {', '.join(KINDS)}, not {_kind(kind)}")
    checked = {"id": _name(f"{name}.id", value.get("id")), "kind": kind}
    if kind == "condition":
        text = _string(f"{name}.condition", value.get("condition"))
        if len(text) > MAX_CONDITION:
            raise BadRequest(f"'{name}.condition' may have at most {MAX_CONDITION} characters")
        return {**checked, "condition": text}
    checked.update(option=_name(f"{name}.option", value.get("option")),
                   state=_name(f"{name}.state", value.get("state")))
    if kind == "transition":
        checked["source"] = _name(f"{name}.source", value.get("source"))
    return checked


def _parameters(name: str, value: Any) -> dict:
    """Option parameters by name: numbers (finite), booleans or element names."""
    if not isinstance(value, dict) or len(value) > MAX_LIST:
        raise BadRequest(f"'{name}' must be an object of at most {MAX_LIST} parameters, not {_kind(value)}")
    checked = {}
    for key, v in value.items():
        key = _name(f"{name} key", key)
        if isinstance(v, str):
            v = _name(f"{name}.{key}", v)
        elif not isinstance(v, bool):
            v = _number(-1e12, 1e12)(f"{name}.{key}", v)
        checked[key] = v
    return checked


_ROBOT = _whole(0, 63)
_COORD = _number(-MAX_COORD, MAX_COORD)
Field = tuple[Callable[[str, Any], Any], Any]

# The simulation channel (run_socket.RunSocket): the fields of each message type, besides `type`
# and the request `id`.
MESSAGES: dict[str, dict[str, Field]] = {
    "start": {"agent": (_optional_name, None), "opponent": (_name, "ball_chaser"),
              "opponent_agent": (_optional_name, None), "seed": (_whole(0, 2 ** 31), 1),
              "players": (_whole(1, 4), 4)},
    "play": {}, "pause": {},
    "step": {"frames": (_whole(1, 10_000), 1)},
    "speed": {"speed": (_number(0, 10), REQUIRED)},
    "seek": {"frame": (_whole(0, MAX_FRAME), REQUIRED)},
    "select": {"robots": (_list_of(_ROBOT), []), "inputs": (_list_of(_name), []),
               "outputs": (_list_of(_name), []), "reps": (_flag, False), "why": (_optional_name, None),
               "particles": (_flag, False), "profile": (_flag, False)},
    "place_ball": {"x": (_COORD, REQUIRED), "y": (_COORD, REQUIRED)},
    "place_robot": {"robot": (_ROBOT, REQUIRED), "x": (_COORD, REQUIRED), "y": (_COORD, REQUIRED),
                    "angle": (_nullable_number(-100.0, 100.0), None)},
    "game_state": {"state": (_name, REQUIRED), "kickoff": (_optional_name, None)},
    "penalize": {"robot": (_ROBOT, REQUIRED), "penalized": (_flag, True)},
    "solution": {"robot": (_ROBOT, REQUIRED), "module": (_name, REQUIRED), "solution": (_name, REQUIRED)},
    "override": {"robot": (_ROBOT, REQUIRED), "kind": (_name, REQUIRED), "symbol": (_name, REQUIRED),
                 "value": (_nullable_number(-1e12, 1e12), None)},
    "root_option": {"robot": (_ROBOT, REQUIRED), "option": (_optional_name, None),
                    "parameters": (_parameters, {}), "team": (_flag, False)},
    "save_log": {"path": (_name, REQUIRED)},
    "load_log": {"path": (_name, REQUIRED)},
    "breakpoints": {"items": (_list_of(_breakpoint), [])},
    "coverage": {"team": (_name, "blue")},
    "coverage_file": {"path": (_name, REQUIRED), "team": (_name, "blue")},
    "reload": {},
    "open_scenario": {"path": (_name, REQUIRED), "seed": (_whole(0, 2 ** 31), None)},
}


def run_message(message: Any) -> tuple[str, dict[str, Any]]:
    """The type and the checked fields of a simulation-channel message (see `MESSAGES`)."""
    return typed_message(message, MESSAGES)
