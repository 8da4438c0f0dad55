"""Shared helpers of the compiler back-end tests: the golden cases and how to compile them.

Golden files are refreshed with `XABSL_UPDATE_GOLDENS=1 pytest tests/compile` (then review the
diff); the tiny_soccer fixture's expected files are read-only and never rewritten.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from fixture_paths import TINY_SOCCER as FIXTURE

REPO = Path(__file__).resolve().parents[2]
GOLDEN = REPO / "tests" / "golden"
ENGINE = REPO / "build" / "cpp" / "xabsl-run"
UPDATE = os.environ.get("XABSL_UPDATE_GOLDENS") == "1"

# Our own compiled test behaviors, each `tests/golden/<case>/agents.xabsl` with `expected.ic`
# and `expected.syms`.
OWN_CASES = ["worked_example", "spec_fragments", "constructs", "untitled"]


def compile_ok(agents: Path):
    """The CompileResult of a behavior that must compile without errors."""
    from xabsl.compiler import compile_project
    from xabsl.diagnostics import render_text

    result = compile_project(agents)
    errors = [render_text(d, result.sources.get) for d in result.diagnostics if d.is_error]
    assert not errors, "\n".join(errors)
    return result


def case_paths(case: str) -> tuple[Path, Path, Path]:
    """(agents file, expected IC, expected symbol table) of a golden case."""
    if case == "tiny_soccer":
        return (FIXTURE / "agents.xabsl", FIXTURE / "expected" / "tiny_soccer.ic",
                FIXTURE / "expected" / "tiny_soccer.syms")
    d = GOLDEN / case
    return d / "agents.xabsl", d / "expected.ic", d / "expected.syms"


def check_golden(expected: Path, actual: bytes, writable: bool) -> None:
    """Compare bytes with a golden file (or rewrite it when updating our own goldens)."""
    if UPDATE and writable:
        expected.write_bytes(actual)
        return
    assert actual == expected.read_bytes()


def require_engine() -> None:
    """Fail (not skip) without the C++ driver: scripts/setup builds it, and a test that quietly
    does not run would hide that."""
    if not (ENGINE.is_file() and os.access(ENGINE, os.X_OK)):
        pytest.fail(f"{ENGINE.relative_to(REPO)} is not built: run scripts/cpp-build")


def copy_case(case: str, target: Path) -> Path:
    """A copy of a golden case's sources in `target`; returns the copied agents file."""
    agents, _, _ = case_paths(case)
    shutil.copytree(agents.parent, target, dirs_exist_ok=True)
    return target / "agents.xabsl"
