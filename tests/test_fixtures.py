"""The test fixtures are the repository's own: one copy under tests/fixtures/, read by the Python
and the C++ suites, and no test reads a fixture from outside the repository."""
from __future__ import annotations

import re

from fixture_paths import FIXTURES, REQUIRED, TINY_SOCCER_EXPECTED

REPO = FIXTURES.parents[1]


def test_every_fixture_file_is_inside_the_repository():
    for path in REQUIRED:
        assert path.is_file() and REPO in path.parents, path


def test_the_cpp_suite_reads_the_same_copy():
    cmake = (REPO / "runtime_cpp" / "tests" / "CMakeLists.txt").read_text()
    assert TINY_SOCCER_EXPECTED.relative_to(REPO).as_posix() in cmake
    assert not (REPO / "runtime_cpp" / "tests" / "data" / "tiny_soccer").exists()


def test_no_test_looks_for_fixtures_next_to_the_repository():
    # A fixture folder beside the checkout is what made a fresh clone skip and fail.
    outside = re.compile(r"""(REPO|ROOT)\.parent\b|["']shared["']""")
    this = FIXTURES.parent / "test_fixtures.py"
    offenders = [str(p.relative_to(REPO)) for p in sorted(FIXTURES.parent.rglob("*.py"))
                 if p != this and outside.search(p.read_text())]
    assert offenders == []
