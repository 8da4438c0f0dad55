"""Shared paths for the runtime tests."""
from pathlib import Path

import pytest

from fixture_paths import TINY_SOCCER_EXPECTED

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "runtime_cpp" / "tests" / "data"


@pytest.fixture(scope="session")
def tiny_soccer() -> Path:
    """The reference outputs of tiny_soccer: its intermediate code, symbol table and traces."""
    return TINY_SOCCER_EXPECTED


@pytest.fixture(scope="session")
def worked_example_ic() -> str:
    return (DATA / "worked_example.ic").read_bytes().decode("ascii")
