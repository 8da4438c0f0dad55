"""Shared paths for the runtime tests."""
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "runtime_cpp" / "tests" / "data"


@pytest.fixture(scope="session")
def tiny_soccer() -> Path:
    return DATA / "tiny_soccer"


@pytest.fixture(scope="session")
def worked_example_ic() -> str:
    return (DATA / "worked_example.ic").read_bytes().decode("ascii")
