"""Fixtures for the IDE tests: a copy of the example behavior, a running `xabsl edit`, Chromium.

The browser is the session's Debian chromium (`chromium` in tests/conftest.py); tests that need it
are marked `browser` and fail when it or the front-end bundle is missing (scripts/setup makes both).
"""
from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "behaviors" / "soccer"
BUNDLE = REPO / "editor" / "static" / "vendor" / "codemirror.js"


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


class IdeServer:
    """`xabsl edit DIR` as a child process on a loopback port (a free one unless given)."""

    def __init__(self, root: Path, log: Path, port: int | None = None):
        self.root = root
        self.log_path = log
        self._log = open(log, "w")
        self.port = port or free_port()
        self.url = f"http://127.0.0.1:{self.port}/"
        env = {**os.environ, "PYTHONPATH": str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", "")}
        self.process = subprocess.Popen(
            [sys.executable, "-m", "editor.server.edit_command", str(root), "--port", str(self.port),
             "--no-browser"], cwd=REPO, env=env, stdout=self._log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 20
        while True:
            try:
                urllib.request.urlopen(self.url + "api/project", timeout=1).read()
                return
            except OSError:
                if self.process.poll() is not None or time.monotonic() > deadline:
                    self.stop()
                    raise RuntimeError(f"xabsl edit did not start: {self.log_path.read_text()}")
                time.sleep(0.1)

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self._log.close()


def copy_behavior(target: Path) -> Path:
    shutil.copytree(EXAMPLE, target, ignore=shutil.ignore_patterns("expected", "build"))
    return target


@pytest.fixture
def behavior_copy(tmp_path) -> Path:
    return copy_behavior(tmp_path / "behavior")


@pytest.fixture
def start_ide(tmp_path):
    """`start_ide(root, port=None)` starts `xabsl edit` on `root`; every server is stopped at the end."""
    servers: list[IdeServer] = []

    def start(root: Path, port: int | None = None) -> IdeServer:
        servers.append(IdeServer(root, tmp_path / f"server{len(servers)}.log", port))
        return servers[-1]

    yield start
    for server in servers:
        server.stop()


@pytest.fixture
def ide(behavior_copy, tmp_path):
    if not BUNDLE.is_file():
        pytest.fail("front-end bundle not built: run scripts/setup (or cd editor/frontend && npm ci && npm run build)")
    server = IdeServer(behavior_copy, tmp_path / "server.log")
    yield server
    server.stop()


@pytest.fixture
def ide_page(chromium, ide):
    """A fresh browser context on the IDE; fails the test if the page asks for anything remote."""
    context = chromium.new_context(viewport={"width": 1400, "height": 900})
    page = context.new_page()
    outside: list[str] = []
    errors: list[str] = []
    local = (f"http://127.0.0.1:{ide.port}", f"ws://127.0.0.1:{ide.port}", "data:", "blob:")
    page.on("request", lambda r: None if r.url.startswith(local) else outside.append(r.url))
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(ide.url)
    page.wait_for_selector("body[data-ready=true]", timeout=15000)
    yield page
    context.close()
    assert not outside, f"requests outside 127.0.0.1: {outside}"
    assert not errors, f"page errors: {errors}"
