"""What the browser sends, checked in one place before any handler looks at it.

`read_body` reads the body of `PUT /api/file` up to `MAX_BODY_BYTES`, `file_body` checks it, and
`client_message` checks a websocket message against the field table of its type (`MESSAGES`).
A payload that does not fit raises `BadRequest` (HTTP 400, or an error reply on the websocket)
with a message naming the field; one over the size limit raises `TooLarge` (413). Handlers then
get fields of the documented types and never meet a Python error caused by a wrong one.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any, Callable

from starlette.requests import Request

from .project import ProjectError

# The largest PUT body and websocket message accepted. Behavior sources are kilobytes; 16 MiB
# is also uvicorn's default websocket limit, so both channels refuse at the same size.
MAX_BODY_BYTES = 16 * 1024 * 1024
ENCODINGS = ("utf-8", "latin-1")   # what GET /api/file reports, so what a save may ask for
_MAX_NUMBER = 2 ** 53              # JavaScript's exact integers: offsets and versions stay below


class BadRequest(ProjectError):
    """A payload of the wrong shape (HTTP 400); the message names the field."""

    status = 400


class TooLarge(ProjectError):
    """A body or message over `MAX_BODY_BYTES` (HTTP 413)."""

    status = 413


def _limit_text() -> str:
    return f"{MAX_BODY_BYTES // (1024 * 1024)} MiB"


async def read_body(request: Request) -> bytes:
    """The request body, refused with `TooLarge` past the limit without reading the rest."""
    declared = request.headers.get("content-length", "")
    if declared.isdigit() and int(declared) > MAX_BODY_BYTES:
        raise TooLarge(f"the body is larger than {_limit_text()}")
    chunks: list[bytes] = []
    size = 0
    async for chunk in request.stream():  # a chunked body declares no length: count it
        size += len(chunk)
        if size > MAX_BODY_BYTES:
            raise TooLarge(f"the body is larger than {_limit_text()}")
        chunks.append(chunk)
    return b"".join(chunks)


def parse_json(raw: str | bytes, what: str) -> Any:
    """JSON text to a value; size-checked, and any malformed input is a `BadRequest`."""
    if len(raw) > MAX_BODY_BYTES:
        raise TooLarge(f"the {what} is larger than {_limit_text()}")
    try:
        return json.loads(raw)
    except (ValueError, RecursionError):   # ValueError covers JSONDecodeError and bad UTF-8
        raise BadRequest(f"the {what} must be JSON") from None


# -- field checks: (name, value) -> the value, or BadRequest ----------------------------------

def _string(name: str, value: Any) -> str:
    if not isinstance(value, str):
        raise BadRequest(f"'{name}' must be a string, not {_kind(value)}")
    try:
        value.encode("utf-8")
    except UnicodeEncodeError as exc:  # JSON can carry "\ud800"; no file or path can hold it
        raise BadRequest(f"'{name}' contains a lone surrogate (U+{ord(value[exc.start]):04X}), "
                         "which is not text") from None
    return value


def _optional_string(name: str, value: Any) -> str | None:
    return None if value is None else _string(name, value)


def _count(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= _MAX_NUMBER:
        raise BadRequest(f"'{name}' must be a whole number from 0, not {_kind(value)}")
    return value


def _flag(name: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise BadRequest(f"'{name}' must be true or false, not {_kind(value)}")
    return value


def _encoding(name: str, value: Any) -> str:
    if value not in ENCODINGS:
        raise BadRequest(f"'{name}' must be one of {', '.join(ENCODINGS)}, not {_kind(value)}")
    return value


def _kind(value: Any) -> str:
    """A short description of a wrong value for messages (never the whole value)."""
    if isinstance(value, str):
        return "a string" if len(value) > 40 else json.dumps(value)
    if value is None or isinstance(value, (bool, int, float)):
        return json.dumps(value)
    return {list: "a list", dict: "an object"}.get(type(value), type(value).__name__)


REQUIRED = object()
Field = tuple[Callable[[str, Any], Any], Any]  # (check, default or REQUIRED); null counts as absent

_POSITION: dict[str, Field] = {"path": (_string, REQUIRED), "offset": (_count, 0)}
_BUFFER: dict[str, Field] = {"path": (_string, REQUIRED), "text": (_string, REQUIRED), "version": (_count, 0)}

# The websocket protocol (app.EditorSocket): the fields of each message type, besides `type` and
# the request `id`, which is echoed in the reply and otherwise not looked at.
MESSAGES: dict[str, dict[str, Field]] = {
    "open": _BUFFER,
    "change": _BUFFER,
    "close": {"path": (_string, REQUIRED)},
    "focus": {"path": (_string, REQUIRED), "view": (_string, "option"),
              "agent": (_optional_string, None), "state": (_optional_string, None),
              "expand_common": (_flag, False), "changes": (_flag, False)},
    "format": {"path": (_string, REQUIRED), "text": (_string, REQUIRED)},
    "complete": _POSITION, "hover": _POSITION, "definition": _POSITION, "references": _POSITION,
    "state": _POSITION,
    "search": {"query": (_string, ""), "regex": (_flag, False), "case": (_flag, False)},
    "compile": {},
    "doc": {"option": (_string, "")},
    "agents": {},
    "ping": {},
    # refactorings (refactor.Plans): each answers with edits for the browser to apply
    "rename_target": _POSITION,
    "rename": {**_POSITION, "name": (_string, REQUIRED), "rename_file": (_flag, True)},
    "add_state": {"path": (_string, REQUIRED), "name": (_string, REQUIRED)},
    "add_transition": {"path": (_string, REQUIRED), "source": (_string, REQUIRED), "target": (_string, REQUIRED)},
    "move_file": {"path": (_string, REQUIRED), "to": (_string, REQUIRED)},
    "delete_file": {"path": (_string, REQUIRED)},
    "new_option": {"name": (_string, REQUIRED), "directory": (_string, "Options")},
}

_FILE_BODY: dict[str, Field] = {"text": (_string, REQUIRED), "encoding": (_encoding, "utf-8"),
                                "base_sha256": (_optional_string, None)}


def _fields(message: dict, table: dict[str, Field]) -> dict[str, Any]:
    checked = {}
    for name, (check, default) in table.items():
        value = message.get(name)
        if value is None:
            if default is REQUIRED:
                raise BadRequest(f"'{name}' is required")
            checked[name] = default
        else:
            checked[name] = check(name, value)
    return checked  # fields not in the table are ignored, as newer clients may send more


@dataclass(frozen=True)
class FileBody:
    """The checked body of `PUT /api/file`."""

    text: str
    encoding: str
    base_sha256: str | None


def file_body(raw: bytes) -> FileBody:
    """The body of `PUT /api/file`: {text, encoding?, base_sha256?}."""
    body = parse_json(raw, "body")
    if not isinstance(body, dict):
        raise BadRequest("the body must be a JSON object with a 'text' string")
    return FileBody(**_fields(body, _FILE_BODY))


def typed_message(message: Any, tables: dict[str, dict[str, Field]]) -> tuple[str, dict[str, Any]]:
    """The type and the checked fields of a websocket message whose `type` names its table."""
    if not isinstance(message, dict):
        raise BadRequest("a message must be a JSON object")
    kind = message.get("type")
    if not isinstance(kind, str) or kind not in tables:
        raise BadRequest(f"unknown message type {_kind(kind)}")
    return kind, _fields(message, tables[kind])


def client_message(message: Any) -> tuple[str, dict[str, Any]]:
    """The type and the checked fields of an editing-channel message (see `MESSAGES`)."""
    return typed_message(message, MESSAGES)
