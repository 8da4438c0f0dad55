"""Unit tests of the DOM-free browser modules (reducer, diff), run with node's test runner."""
from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


def test_browser_module_units():
    if shutil.which("node") is None:
        pytest.fail("node is not installed (scripts/setup installs it)")
    units = HERE / "js" / "units.test.mjs"
    result = subprocess.run(["node", "--test", str(units)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    # every test of the file ran and passed: none skipped, none left as a todo
    declared = len(re.findall(r"^test\(", units.read_text(encoding="utf-8"), re.MULTILINE))
    summary = dict(re.findall(r"^# (tests|pass|fail|skipped|todo|cancelled) (\d+)$", result.stdout, re.MULTILINE))
    assert declared > 0 and summary == {"tests": str(declared), "pass": str(declared), "fail": "0",
                                        "skipped": "0", "todo": "0", "cancelled": "0"}, result.stdout
