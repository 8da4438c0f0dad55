"""No test may skip: a missing tool or fixture is a failure (the repository installs and ships
what its tests need), so the ways to skip or expect a failure are kept out of every suite, the
Python tests, the browser-module tests run by node and the C++ tests run by ctest."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
THIS = Path(__file__).resolve()

PYTHON = re.compile(r"pytest\.skip|mark\.skip|importorskip|xfail|unittest\.skip|SkipTest|skipTest\(")
NODE = re.compile(r"\b(?:test|it|describe|t)\.(?:skip|todo)\(|\{\s*(?:skip|todo)\s*:")
CPP = re.compile(r"GTEST_SKIP|\bDISABLED_")


def _files(root: Path, *suffixes: str) -> list[Path]:
    return sorted(p for p in root.rglob("*") if p.suffix in suffixes and p.is_file()
                  and "node_modules" not in p.parts and p.resolve() != THIS)


def _offenders(files: list[Path], pattern: re.Pattern) -> list[str]:
    found = []
    for path in files:
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if pattern.search(line):
                found.append(f"{path.relative_to(REPO)}:{number}: {line.strip()}")
    return found


def test_no_python_test_skips_or_expects_to_fail():
    files = _files(REPO / "tests", ".py")
    assert len(files) > 50
    assert _offenders(files, PYTHON) == []


def test_no_browser_module_test_is_skipped_or_left_to_do():
    files = _files(REPO / "tests", ".js", ".mjs", ".ts")
    assert files
    assert _offenders(files, NODE) == []


def test_no_cpp_test_is_skipped_or_disabled():
    files = _files(REPO / "runtime_cpp" / "tests", ".cpp", ".h") + _files(REPO / "tests", ".cpp")
    assert len(files) > 5
    assert _offenders(files, CPP) == []


def test_the_patterns_find_what_they_are_for():
    assert PYTHON.search("@pytest.mark.skipif(sys.platform == 'win32', reason='x')")
    assert PYTHON.search("pytest.importorskip('ray')") and PYTHON.search("@pytest.mark.xfail")
    assert NODE.search('test.skip("a", () => {})') and NODE.search('test("a", { skip: true }, () => {})')
    assert CPP.search("TEST(Engine, DISABLED_Loads)") and CPP.search("GTEST_SKIP() << \"no data\";")
    assert not PYTHON.search('pytest.fail("node is not installed")')


def test_a_skip_at_run_time_fails(tmp_path):
    """The hook in tests/conftest.py turns a skip raised while a test runs into a failure."""
    (tmp_path / "conftest.py").write_text((REPO / "tests" / "conftest.py").read_text(encoding="utf-8"))
    (tmp_path / "test_tool.py").write_text(
        "import pytest\n\ndef test_needs_a_tool():\n    getattr(pytest, 'sk' + 'ip')('the tool is missing')\n")
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(tmp_path)],
                         capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 1, run.stdout
    assert "1 failed" in run.stdout and "skipped, which counts as a failure" in run.stdout
