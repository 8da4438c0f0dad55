"""A language server process per test, on a copy of the tiny_soccer fixture (rename and
formatting answers refer to files the test may change)."""
from __future__ import annotations

import shutil

import pytest

from fixture_paths import TINY_SOCCER
from lsp_client import LspClient


@pytest.fixture
def behavior(tmp_path):
    root = tmp_path / "tiny_soccer"
    shutil.copytree(TINY_SOCCER, root, ignore=shutil.ignore_patterns("expected"))
    return root


@pytest.fixture
def server(behavior):
    client = LspClient()
    client.initialize(behavior)
    yield client
    client.close()
