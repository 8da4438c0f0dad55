"""The browser modules type-check: `tsc` over the `// @ts-check` + JSDoc sources (npm run check)."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

FRONTEND = Path(__file__).resolve().parents[2] / "editor" / "frontend"


def test_browser_modules_type_check():
    tsc = FRONTEND / "node_modules" / "typescript" / "bin" / "tsc"
    vendor = FRONTEND.parent / "static" / "vendor" / "codemirror.d.ts"
    if not tsc.is_file() or not vendor.is_file() or shutil.which("node") is None:
        pytest.fail("front-end dependencies not installed: run scripts/setup "
                    "(or cd editor/frontend && npm ci && npm run build)")
    result = subprocess.run(["node", str(tsc), "-p", "tsconfig.json"], cwd=FRONTEND,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
