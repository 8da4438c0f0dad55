"""The VS Code extension's directory and its npm tools (installed by scripts/setup with `npm ci`);
and the language-server test client, which the webview test drives too."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

EXTENSION = Path(__file__).resolve().parents[2] / "editors" / "vscode"
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "lsp"))   # lsp_client


def npm_tool(name: str) -> Path:
    tool = EXTENSION / "node_modules" / ".bin" / name
    if not tool.exists():
        pytest.fail(f"{tool} is missing: run scripts/setup (npm ci in editors/vscode)")
    return tool
