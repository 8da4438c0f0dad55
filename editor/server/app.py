"""The IDE's HTTP and websocket server (Starlette).

Routes:
  GET  /api/project          the project name and whether analysis is available
  GET  /api/files            the project tree (agents file, its includes, other sources)
  GET  /api/file?path=P      {path, text, encoding, sha256, mtime_ns}
  PUT  /api/file?path=P      body {text, encoding?, base_sha256?}; atomic save, 409 on conflict
  DELETE /api/file?path=P    removes the file (not the agents file)
  WS   /ws                   the editor protocol (see `EditorSocket`)
  WS   /ws/run               the run view's simulation channel (see `run_socket.RunSocket`)
  /                          the static front end (editor/static)

Every path is relative to the project root and checked by `Project.resolve` (403 outside it).
Every payload is checked by `payloads` first: a wrong one is a 400 (or an error reply on the
websocket) naming the field, one over `payloads.MAX_BODY_BYTES` a 413.
"""
from __future__ import annotations

import asyncio
import json
import logging
from contextlib import asynccontextmanager
from pathlib import Path
from typing import Any

import anyio
from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.middleware.trustedhost import TrustedHostMiddleware
from starlette.requests import Request
from starlette.responses import JSONResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from . import payloads
from .analysis import AnalysisSession
from .project import Project, ProjectError, SOURCE_SUFFIXES, digest
from .refactor import Plans
from .run_socket import RunSocket

STATIC_DIR = Path(__file__).resolve().parent.parent / "static"

# Refactoring requests of the protocol -> their plans (refactor.Plans), given the socket and fields.
REFACTORINGS = {
    "rename_target": lambda s, f: s.plans.rename_target(s._path(f), f["offset"]),
    "rename": lambda s, f: s.plans.rename(s._path(f), f["offset"], f["name"], f["rename_file"]),
    "add_state": lambda s, f: s.plans.add_state(s._path(f), f["name"]),
    "add_transition": lambda s, f: s.plans.add_transition(s._path(f), f["source"], f["target"]),
    "move_file": lambda s, f: s.plans.move_file(f["path"], f["to"]),
    "delete_file": lambda s, f: s.plans.delete_file(f["path"]),
    "new_option": lambda s, f: s.plans.new_option(f["name"], f["directory"]),
}
LOCAL_HOSTS = ["127.0.0.1", "localhost", "::1", "[::1]"]
log = logging.getLogger("xabsl.edit")


class DiskEvents:
    """Fans out external file changes (from watchfiles) to every open websocket."""

    def __init__(self, project: Project):
        self.project = project
        self.queues: set[asyncio.Queue] = set()

    def subscribe(self) -> asyncio.Queue:
        queue: asyncio.Queue = asyncio.Queue()
        self.queues.add(queue)
        return queue

    def unsubscribe(self, queue: asyncio.Queue) -> None:
        self.queues.discard(queue)

    def changed(self, paths: set[Path]) -> None:
        """Report changed source files, except those whose content the IDE itself wrote."""
        for path in sorted(paths):
            if path.suffix not in SOURCE_SUFFIXES:
                continue
            rel = self.project.relative(path)
            if rel is None:
                continue
            try:
                sha = digest(path.read_bytes()) if path.is_file() else None
            except OSError:
                sha = None
            if sha is not None and self.project.known.get(path) == sha:
                continue
            if sha is not None:
                self.project.known[path] = sha
            else:
                self.project.known.pop(path, None)
            event = {"type": "disk", "path": rel, "deleted": sha is None, "sha256": sha}
            for queue in list(self.queues):
                queue.put_nowait(("disk", path, event))

    async def watch(self, stop: asyncio.Event) -> None:
        try:
            from watchfiles import awatch
        except ImportError:  # pragma: no cover - watchfiles is a dependency
            return
        async for changes in awatch(self.project.root, stop_event=stop, debounce=100, step=50,
                                    recursive=True):
            self.changed({Path(p) for _, p in changes})


def create_app(project: Project, *, out_dir: Path | None = None, watch: bool = True,
               allowed_hosts: list[str] | None = None) -> Starlette:
    events = DiskEvents(project)

    @asynccontextmanager
    async def lifespan(app):
        stop = asyncio.Event()
        task = asyncio.create_task(events.watch(stop)) if watch else None
        try:
            yield
        finally:
            stop.set()
            if task is not None:
                task.cancel()
                try:
                    await task
                except (asyncio.CancelledError, Exception):
                    pass

    async def project_info(request: Request) -> Response:
        key = digest(str(project.root).encode("utf-8"))[:16]  # localStorage namespace of drafts
        return JSONResponse({"name": project.root.name, "agents": project.relative(project.agents_file),
                             "key": key, "analysis": True})

    async def files(request: Request) -> Response:
        return JSONResponse(project.tree())

    async def file_get(request: Request) -> Response:
        rel = request.query_params.get("path", "")
        try:
            content = project.read(rel)
        except ProjectError as exc:
            return JSONResponse({"error": str(exc)}, status_code=exc.status)
        return JSONResponse({"path": rel, "text": content.text, "encoding": content.encoding,
                             "sha256": content.sha256, "mtime_ns": content.mtime_ns})

    async def file_put(request: Request) -> Response:
        rel = request.query_params.get("path", "")
        try:
            project.resolve(rel, must_exist=False)  # refuse before reading the body
            body = payloads.file_body(await payloads.read_body(request))
            content = project.write(rel, body.text, encoding=body.encoding, base_sha=body.base_sha256)
        except ProjectError as exc:
            return JSONResponse({"error": str(exc)}, status_code=exc.status)
        return JSONResponse({"path": rel, "sha256": content.sha256, "mtime_ns": content.mtime_ns,
                             "encoding": content.encoding})

    async def file_delete(request: Request) -> Response:
        rel = request.query_params.get("path", "")
        try:
            project.delete(rel)
        except ProjectError as exc:
            return JSONResponse({"error": str(exc)}, status_code=exc.status)
        return JSONResponse({"path": rel, "deleted": True})

    def same_origin(websocket: WebSocket) -> bool:
        """A page of another origin may not drive the IDE."""
        origin = websocket.headers.get("origin")
        host = websocket.headers.get("host", "")
        return origin is None or origin in (f"http://{host}", f"https://{host}")

    async def socket(websocket: WebSocket) -> None:
        if not same_origin(websocket):
            await websocket.close(code=1008)
            return
        await websocket.accept()
        await EditorSocket(websocket, project, events, out_dir).run()

    async def run_socket(websocket: WebSocket) -> None:
        if not same_origin(websocket):
            await websocket.close(code=1008)
            return
        await websocket.accept()
        await RunSocket(websocket, project).run()

    routes = [
        Route("/api/project", project_info),
        Route("/api/files", files),
        Route("/api/file", file_get, methods=["GET"]),
        Route("/api/file", file_put, methods=["PUT"]),
        Route("/api/file", file_delete, methods=["DELETE"]),
        WebSocketRoute("/ws", socket),
        WebSocketRoute("/ws/run", run_socket),
        Mount("/", StaticFiles(directory=STATIC_DIR, html=True, check_dir=False), name="static"),
    ]
    hosts = allowed_hosts if allowed_hosts is not None else LOCAL_HOSTS
    middleware = [Middleware(TrustedHostMiddleware, allowed_hosts=hosts)] if "*" not in hosts else []
    return Starlette(routes=routes, middleware=middleware, lifespan=lifespan)


class EditorSocket:
    """The editor protocol over one websocket.

    Browser to server (JSON objects with a `type`):
      open/change {path, text, version}   set the unsaved buffer of a file
      close {path}                        drop it (the disk content counts again)
      focus {path, view, agent?, state?, expand_common?, changes?}  the file whose option graph is
                                          shown; the call graph (of `agent`) only while view ==
                                          "agents", the decision tree of `state` only while view ==
                                          "decision"; the common decision expanded, HEAD merged in
      format {id, path, text}             the text in the canonical layout: {text|null, diagnostics}
      complete|hover|definition|references|state {id, path, offset}
      search {id, query, regex, case}; compile {id}; doc {id, option}; agents {id}
    Server to browser:
      analysis {versions, diagnostics, files, options}
      graph {path, version, option, ok, error, dot, states, call_dot?, decision_dot?, changes?,
             changes_error?}
      reply {id, result} or {id, error, status}; disk {path, deleted, sha256}
    Messages are handled in order by one worker; edits that arrive while an analysis runs are
    coalesced, so the next analysis sees the newest text of every buffer. Every change of the
    focused file is answered with a graph of that version or a newer one (the browser lays out
    only graphs of the newest text it sent, and counts on the answer).
    """

    def __init__(self, websocket: WebSocket, project: Project, events: DiskEvents,
                 out_dir: Path | None):
        self.websocket = websocket
        self.project = project
        self.events = events
        self.session = AnalysisSession(project, out_dir)
        self.plans = Plans(self.session)
        self.focus: Path | None = None
        self.inbox: asyncio.Queue = events.subscribe()
        self._failure: str | None = None  # the last analysis crash, not yet reported
        # the browser is owed the results: the last analysis was not sent, since newer input had
        # come, or the focused file has a new version whose text was analysed already
        self._unsent = False
        # buffers read from the socket and not yet handled: an analysis still running when one
        # waits stops after the parse (read from its worker thread; only the event loop writes)
        self._edits_waiting = 0

    async def run(self) -> None:
        reader = asyncio.create_task(self._read())
        try:
            await self._work()
        except WebSocketDisconnect:
            pass
        except Exception as exc:  # the browser went away mid-send, or a bug: end this socket only
            log.debug("websocket session ended: %s", exc)
        finally:
            reader.cancel()
            self.events.unsubscribe(self.inbox)

    async def _read(self) -> None:
        try:
            while True:
                raw = await self.websocket.receive_text()
                try:
                    message = payloads.parse_json(raw, "message")
                except ProjectError as exc:  # answered in order, by the worker
                    await self.inbox.put(("invalid", None, exc))
                    continue
                if isinstance(message, dict) and message.get("type") in ("open", "change"):
                    self._edits_waiting += 1
                await self.inbox.put(("client", None, message))
        except WebSocketDisconnect:
            await self.inbox.put(("closed", None, None))
        except Exception:
            await self.inbox.put(("closed", None, None))

    async def _send(self, message: dict) -> None:
        await self.websocket.send_text(json.dumps(message))

    async def _work(self) -> None:
        while True:
            kind, path, message = await self.inbox.get()
            if kind == "closed":
                return
            if kind == "disk":
                await anyio.to_thread.run_sync(self.session.invalidate, path)
                await self._send(message)
            elif kind == "invalid":
                await self._send({"type": "error", "error": str(message), "status": message.status})
            else:
                if isinstance(message, dict) and message.get("type") in ("open", "change"):
                    self._edits_waiting -= 1
                await self._handle(message)
            if self.inbox.empty() and (self.session.stale or self._unsent):
                await self._publish(overtakable=True)

    async def _publish(self, overtakable: bool = False) -> None:
        """Analyse and send diagnostics and the graph of the focused file. `overtakable`: the
        analysis stops after the parse when a newer buffer came in meanwhile (never for requests,
        which are answered from the analysis of the texts they were asked about)."""
        ran = await anyio.to_thread.run_sync(self._analyze, overtakable)
        if self._failure is not None:
            failure, self._failure = self._failure, None
            await self._send({"type": "error", "request": "analysis", "status": 500,
                              "error": f"internal error, please report: {failure}"})
        if self.session.stale:
            return  # overtaken by a buffer that came in meanwhile: analysed next, then sent
        if not ran and not self._unsent:
            return
        if not self.inbox.empty() and not self._unsent:
            # Newer input came in during the analysis (typing in a burst): its analysis follows at
            # once, so these results, already old, are not sent; every other one is, at least.
            self._unsent = True
            return
        self._unsent = False
        # The graph first: the browser lays it out in a worker while it applies the diagnostics.
        if self.focus is not None:
            await self._send(await anyio.to_thread.run_sync(self.session.graph_message, self.focus))
        await self._send(self.session.analysis_message())

    def _analyze(self, overtakable: bool) -> bool:
        try:
            return self.session.ensure_analyzed((lambda: self._edits_waiting > 0) if overtakable else None)
        except Exception as exc:  # a bug in the analysis service: keep the session, tell the browser
            log.exception("analysis failed")
            self._failure = f"{type(exc).__name__}: {exc}"
            self.session.stale = False
            return False

    def _path(self, fields: dict) -> Path:
        return self.project.resolve(fields["path"], must_exist=False)

    async def _handle(self, message: Any) -> None:
        kind = message.get("type") if isinstance(message, dict) else None
        request_id = message.get("id") if isinstance(message, dict) else None
        try:
            kind, fields = payloads.client_message(message)
            result = await self._dispatch(kind, fields)
        except ProjectError as exc:
            await self._send({"type": "reply" if request_id is not None else "error", "id": request_id,
                              "error": str(exc), "status": exc.status, "request": kind})
            return
        except Exception as exc:
            log.exception("request %s failed", kind)
            await self._send({"type": "reply" if request_id is not None else "error", "id": request_id,
                              "error": f"{type(exc).__name__}: {exc}", "status": 500, "request": kind})
            return
        if request_id is not None:
            await self._send({"type": "reply", "id": request_id, "result": result})

    async def _dispatch(self, kind: str, fields: dict) -> Any:
        """Answer one message; `fields` are checked by `payloads.client_message`."""
        session = self.session
        if kind in ("open", "change"):
            path = self._path(fields)
            if not session.set_buffer(path, fields["text"], fields["version"]) and path == self.focus:
                self._unsent = True  # no new analysis, but a graph of the new version
            if kind == "open" and self.focus is None:
                self.focus = path
            return None
        if kind == "close":
            session.drop_buffer(self._path(fields))
            return None
        if kind == "focus":
            self.focus = self._path(fields)
            session.view = fields["view"]
            session.agent = fields["agent"]
            session.state = fields["state"]
            session.expand_common = fields["expand_common"]
            session.changes = fields["changes"]
            if session.stale:
                await self._publish()  # sends the graph of the new focus too
            else:
                await self._send(await anyio.to_thread.run_sync(session.graph_message, self.focus))
            return None
        if kind in ("complete", "hover", "definition", "references", "state"):
            path = self._path(fields)
            offset = fields["offset"]
            if session.stale:
                await self._publish()
            handler = {"complete": session.completions, "hover": session.hover,
                       "definition": session.definition, "references": session.references,
                       "state": session.state_at}[kind]
            return await anyio.to_thread.run_sync(handler, path, offset)
        if kind == "search":
            return await anyio.to_thread.run_sync(
                lambda: session.search(fields["query"], regex=fields["regex"], case=fields["case"]))
        if kind == "compile":
            if session.stale:
                await self._publish()
            return await anyio.to_thread.run_sync(session.compile)
        if kind == "doc":
            if session.stale:
                await self._publish()
            return await anyio.to_thread.run_sync(session.doc_preview, fields["option"])
        if kind == "agents":
            if session.stale:
                await self._publish()
            return session.agents()
        if kind == "format":
            return await anyio.to_thread.run_sync(session.format, self._path(fields), fields["text"])
        if kind in REFACTORINGS:
            if session.stale:
                await self._publish()
            return await anyio.to_thread.run_sync(lambda: REFACTORINGS[kind](self, fields))
        if kind == "ping":
            return "pong"
        raise payloads.BadRequest(f"unknown message type {kind!r}")  # in MESSAGES but not here
