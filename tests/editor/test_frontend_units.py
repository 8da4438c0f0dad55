"""Unit tests of the DOM-free browser modules (reducer, diff), run with node's test runner."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


def test_browser_module_units():
    if shutil.which("node") is None:
        pytest.fail("node is not installed (scripts/setup installs it)")
    result = subprocess.run(["node", "--test", str(HERE / "js" / "units.test.mjs")], capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
