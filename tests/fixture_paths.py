"""The test fixtures, kept in the repository under tests/fixtures/.

This is the one copy: the Python suites import their paths from here and the C++ suite reads the
same files (runtime_cpp/tests/CMakeLists.txt). A missing file is an error at import, never a skip,
so a broken checkout fails loudly instead of quietly testing less.
"""
from __future__ import annotations

from pathlib import Path

FIXTURES = Path(__file__).resolve().parent / "fixtures"

# tiny_soccer: a small behavior with the reference compiler's intermediate code and symbol table
# and the reference engine's traces (expected/) for two agents, two seeds and two hold values.
TINY_SOCCER = FIXTURES / "tiny_soccer"
TINY_SOCCER_EXPECTED = TINY_SOCCER / "expected"
TINY_SOCCER_TRACES = [f"{agent}.seed{seed}.hold{hold}.txt"
                      for agent in ("soccer", "striker_test") for seed in (1, 2) for hold in (1, 30)]

REQUIRED = [
    TINY_SOCCER / "agents.xabsl",
    *(TINY_SOCCER / d / f for d, f in (("Options", "go_to_ball.xabsl"), ("Options", "kick_ball.xabsl"),
                                        ("Options", "play_soccer.xabsl"), ("Options", "play_striker.xabsl"),
                                        ("Symbols", "soccer_symbols.xabsl"),
                                        ("BasicBehaviors", "soccer_behaviors.xabsl"))),
    TINY_SOCCER_EXPECTED / "tiny_soccer.ic",
    TINY_SOCCER_EXPECTED / "tiny_soccer.syms",
    *(TINY_SOCCER_EXPECTED / name for name in TINY_SOCCER_TRACES),
]

_missing = [str(p.relative_to(FIXTURES.parent.parent)) for p in REQUIRED if not p.is_file()]
if _missing:
    raise FileNotFoundError("test fixture files are missing from the repository: " + ", ".join(_missing))
