"""Fixtures for the documentation tests: the tiny_soccer fixture and the soccer example, compiled
once, and their generated sites."""
from __future__ import annotations

from pathlib import Path

import pytest

from fixture_paths import TINY_SOCCER as FIXTURE

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "behaviors" / "soccer"

BEHAVIORS = {"tiny_soccer": FIXTURE, "soccer_example": EXAMPLE}


class Compiled:
    """A compiled behavior (`result`, `model`, `sources`) and, once built, its site (`out`).

    Has a short repr: pytest prints test arguments on failure, and the repr of a Model (a web of
    cross-referencing dataclasses) takes practically forever."""

    def __init__(self, name: str, result, out: Path | None = None):
        self.name, self.result, self.out = name, result, out
        self.model, self.sources = result.model, result.sources

    def __repr__(self) -> str:
        return f"<{self.name}{' site ' + str(self.out) if self.out else ''}>"


def _compile(directory: Path):
    from xabsl.compiler import compile_project
    result = compile_project(directory / "agents.xabsl")
    assert not result.has_errors, [d.message for d in result.diagnostics]
    return Compiled(directory.name, result)


@pytest.fixture(scope="session", params=sorted(BEHAVIORS))
def behavior(request):
    """Each behavior, compiled."""
    return _compile(BEHAVIORS[request.param])


@pytest.fixture(scope="session")
def tiny_soccer():
    return _compile(FIXTURE)


@pytest.fixture(scope="session")
def site(behavior, tmp_path_factory):
    """Each behavior with its generated site in `out`."""
    import docs_gen
    out = tmp_path_factory.mktemp(f"site_{behavior.name}")
    docs_gen.generate_site(behavior.model, out, behavior.sources)
    return Compiled(behavior.name, behavior.result, out)
