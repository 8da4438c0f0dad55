"""A JSON-RPC client for the language server tests: `xabsl lsp` as a subprocess over stdio.

Messages are framed with Content-Length headers as the protocol says; a reader thread collects
responses by id and notifications in order, so a test can wait for the diagnostics of a given
document version. Requests and results are plain JSON (what an editor sends and receives).
"""
from __future__ import annotations

import json
import os
import queue
import subprocess
import sys
import threading
import time
from pathlib import Path

TIMEOUT_S = 30


def file_uri(path: Path) -> str:
    return Path(path).resolve().as_uri()


class ResponseError(Exception):
    def __init__(self, error: dict):
        super().__init__(error.get("message"))
        self.code = error.get("code")
        self.message = error.get("message", "")


class LspClient:
    """One server process; `request` waits for the answer, `notify` does not."""

    def __init__(self, *args: str, cwd: Path | None = None):
        env = {**os.environ, "PYTHONUNBUFFERED": "1"}
        self.process = subprocess.Popen(
            [sys.executable, "-m", "xabsl", "lsp", *args], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
            stderr=subprocess.PIPE, cwd=cwd, env=env)
        self._next_id = 0
        self._responses: dict[object, dict] = {}
        self._arrived = threading.Condition()
        self.notifications: queue.Queue[dict] = queue.Queue()
        self.requests_from_server: list[dict] = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        self.stderr_lines: list[str] = []
        threading.Thread(target=self._drain_stderr, daemon=True).start()

    # -- wire --------------------------------------------------------------------------------------

    def send_raw(self, body: bytes) -> None:
        self.process.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        self.process.stdin.flush()

    def _send(self, message: dict) -> None:
        self.send_raw(json.dumps({"jsonrpc": "2.0", **message}).encode("utf-8"))

    def _read(self) -> None:
        stream = self.process.stdout
        while True:
            length = None
            while True:
                line = stream.readline()
                if not line:
                    return
                if line in (b"\r\n", b"\n"):
                    break
                name, _, value = line.decode("ascii").partition(":")
                if name.strip().lower() == "content-length":
                    length = int(value)
            message = json.loads(stream.read(length))
            if "method" in message and "id" in message:
                self.requests_from_server.append(message)
                self._send({"id": message["id"], "result": None})
            elif "method" in message:
                self.notifications.put(message)
            else:
                with self._arrived:
                    self._responses[message.get("id")] = message
                    self._arrived.notify_all()

    def _drain_stderr(self) -> None:
        for line in self.process.stderr:
            self.stderr_lines.append(line.decode("utf-8", "replace"))

    # -- requests ------------------------------------------------------------------------------------

    def response(self, msg_id, timeout: float = TIMEOUT_S) -> dict:
        deadline = time.monotonic() + timeout
        with self._arrived:
            while msg_id not in self._responses:
                left = deadline - time.monotonic()
                if left <= 0 or self.process.poll() is not None:
                    raise TimeoutError(f"no response to request {msg_id!r}; server stderr:\n" + "".join(self.stderr_lines))
                self._arrived.wait(min(left, 0.5))
            return self._responses.pop(msg_id)

    def request(self, method: str, params=None):
        """The result of a request, or ResponseError."""
        self._next_id += 1
        msg_id = self._next_id
        self._send({"id": msg_id, "method": method, "params": params})
        answer = self.response(msg_id)
        if "error" in answer:
            raise ResponseError(answer["error"])
        return answer.get("result")

    def notify(self, method: str, params=None) -> None:
        self._send({"method": method, "params": params})

    def notification(self, method: str, match=lambda params: True, timeout: float = TIMEOUT_S) -> dict:
        """The next notification `method` whose params satisfy `match` (others are dropped)."""
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"no {method} notification; server stderr:\n" + "".join(self.stderr_lines))
            try:
                message = self.notifications.get(timeout=left)
            except queue.Empty:
                continue
            if message["method"] == method and match(message["params"]):
                return message["params"]

    # -- conveniences ----------------------------------------------------------------------------------

    def initialize(self, root: Path, **options) -> dict:
        result = self.request("initialize", {
            "processId": os.getpid(), "rootUri": file_uri(root),
            "workspaceFolders": [{"uri": file_uri(root), "name": root.name}],
            "capabilities": {
                "workspace": {"workspaceEdit": {"documentChanges": True, "resourceOperations": ["create", "rename", "delete"]}},
                "textDocument": {"publishDiagnostics": {"relatedInformation": True, "versionSupport": True},
                                 "rename": {"prepareSupport": True},
                                 "completion": {"completionItem": {"snippetSupport": True}}},
            },
            "initializationOptions": options or None,
        })
        self.notify("initialized", {})
        return result

    def open(self, path: Path, text: str | None = None, version: int = 1) -> str:
        uri = file_uri(path)
        self.notify("textDocument/didOpen", {"textDocument": {
            "uri": uri, "languageId": "xabsl", "version": version,
            "text": Path(path).read_text(encoding="utf-8") if text is None else text}})
        return uri

    def change(self, uri: str, version: int, text: str) -> None:
        self.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": version},
                                               "contentChanges": [{"text": text}]})

    def diagnostics(self, uri: str, version: int | None = None) -> list[dict]:
        """The diagnostics published for `uri` (for that document version, when given)."""
        return self.notification("textDocument/publishDiagnostics", lambda p: p["uri"] == uri and (
            version is None or p.get("version") == version))["diagnostics"]

    def close(self) -> int:
        """shutdown, exit; the process's exit status."""
        if self.process.poll() is None:
            try:
                self.request("shutdown")
                self.notify("exit")
            except (OSError, TimeoutError):
                self.process.kill()
        try:
            return self.process.wait(timeout=TIMEOUT_S)
        finally:
            for stream in (self.process.stdin, self.process.stdout, self.process.stderr):
                stream.close()


def position_of(text: str, needle: str, inside: int = 0, nth: int = 0) -> dict:
    """The LSP position `inside` characters into the `nth` occurrence of `needle` (ASCII text)."""
    index = -1
    for _ in range(nth + 1):
        index = text.index(needle, index + 1)
    offset = index + inside
    line = text.count("\n", 0, offset)
    return {"line": line, "character": offset - (text.rfind("\n", 0, offset) + 1)}


def text_at(text: str, rng: dict) -> str:
    """The text an LSP range covers (ASCII text)."""
    lines = text.split("\n")
    def offset(p):
        return sum(len(line) + 1 for line in lines[:p["line"]]) + p["character"]
    return text[offset(rng["start"]):offset(rng["end"])]
