"""Fixtures for the IDE tests: a copy of the example behavior, a running `xabsl edit`, Chromium.

The browser is the session's Debian chromium (`chromium` in tests/conftest.py); tests that need it
are marked `browser` and fail when it or the front-end bundle is missing (scripts/setup makes both).
"""
from __future__ import annotations

from pathlib import Path

import pytest

from bench.ide_server import IdeServer, copy_example

REPO = Path(__file__).resolve().parents[2]
BUNDLE = REPO / "editor" / "static" / "vendor" / "codemirror.js"


@pytest.fixture
def behavior_copy(tmp_path) -> Path:
    return copy_example(tmp_path / "behavior")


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
