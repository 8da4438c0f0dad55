"""The simulation channel: websocket `/ws/run`, one `RunSession` per connection.

Browser to server (JSON objects with a `type` and an optional request `id`; fields in
`run_payloads.MESSAGES`): start, play, pause, step, speed, seek, select, place_ball, place_robot,
game_state, penalize, solution, override, save_log, load_log.
Server to browser:
  run {hash, frame_ms, field, teams, robots, camera, modules}   the behavior table of a new run
  frame {hash, frame, t_ms, game, ball, robots, active, detail?, first, last, playing, speed}
  paused {reason, ...}; reply {id, result} or {id, error, status, diagnostics?}; error {error, status}
Messages are handled one after the other, each after the previous one's answer, so a flood of
messages waits for the simulation instead of piling up. Frames are coalesced: when the page reads
slower than frames come, it gets the newest one (each frame is complete, none depends on another).
"""
from __future__ import annotations

import asyncio
import json
import logging
from typing import Any

from starlette.websockets import WebSocket, WebSocketDisconnect

from . import run_payloads
from .payloads import TooLarge, parse_json
from .project import Project, ProjectError
from .run_session import RunError, RunSession

log = logging.getLogger("xabsl.edit.run")
_FRAME = object()   # in the outbox: "send the newest frame"


class RunSocket:
    """One page's simulation channel (see the module docstring)."""

    def __init__(self, websocket: WebSocket, project: Project) -> None:
        self.websocket = websocket
        self.project = project
        self._outbox: asyncio.Queue = asyncio.Queue()
        self._frame: dict | None = None
        self.session: RunSession | None = None

    async def run(self) -> None:
        loop = asyncio.get_running_loop()
        self.session = RunSession(self.project, lambda message: loop.call_soon_threadsafe(self._post, message))
        sender = asyncio.create_task(self._send_all())
        try:
            await self._read_all()
        except WebSocketDisconnect:
            pass
        except Exception as exc:  # the page went away mid-send, or a bug: end this channel only
            log.debug("run channel ended: %s", exc)
        finally:
            sender.cancel()
            await asyncio.to_thread(self.session.close)

    def _post(self, message: dict) -> None:
        if message.get("type") == "frame":
            pending = self._frame is not None
            self._frame = message
            if not pending:
                self._outbox.put_nowait(_FRAME)
        else:
            self._outbox.put_nowait(message)

    async def _send_all(self) -> None:
        while True:
            item = await self._outbox.get()
            if item is _FRAME:
                item, self._frame = self._frame, None
                if item is None:
                    continue
            await self.websocket.send_text(json.dumps(item, separators=(",", ":"), allow_nan=False))

    async def _read_all(self) -> None:
        while True:
            event = await self.websocket.receive()
            if event["type"] == "websocket.disconnect":
                return
            raw = event.get("text")
            if raw is None:
                raw = event.get("bytes") or b""
            await self._handle(raw)

    async def _handle(self, raw: str | bytes) -> None:
        request_id: Any = None
        kind: str | None = None
        try:
            if len(raw) > run_payloads.MAX_RUN_MESSAGE_BYTES:
                raise TooLarge(f"a run message may have at most {run_payloads.MAX_RUN_MESSAGE_BYTES // 1024} kB")
            message = parse_json(raw, "message")
            if isinstance(message, dict):
                request_id = message.get("id")
                if not isinstance(request_id, (int, str)) or isinstance(request_id, bool):
                    request_id = None
            kind, fields = run_payloads.run_message(message)
            assert self.session is not None
            result = await asyncio.wrap_future(self.session.call(kind, fields))
        except (ProjectError, RunError) as exc:
            reply = {"error": str(exc), "status": exc.status, "request": kind}
            if isinstance(exc, RunError) and exc.diagnostics:
                reply["diagnostics"] = exc.diagnostics
            self._answer(request_id, reply)
            return
        except Exception as exc:
            log.exception("run request %s failed", kind)
            self._answer(request_id, {"error": f"internal error, please report: {type(exc).__name__}: {exc}",
                                            "status": 500, "request": kind})
            return
        if request_id is not None:
            self._post({"type": "reply", "id": request_id, "result": result})

    def _answer(self, request_id: Any, reply: dict) -> None:
        self._post({"type": "reply" if request_id is not None else "error", "id": request_id, **reply})

