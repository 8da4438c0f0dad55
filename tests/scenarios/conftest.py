"""Helpers for the scenario tests: scenario files written into a temporary directory."""
from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SOCCER = ROOT / "examples" / "behaviors" / "soccer" / "agents.xabsl"
SHIPPED = ROOT / "examples" / "behaviors" / "soccer" / "scenarios"

# The ball rolls fast into the goal at +x, which team blue attacks in the first half; the one
# robot stands far away, so the goal falls in every seed within about a second.
ROLLING_INTO_GOAL = f"""
name = "ball rolls into the goal"
behavior = "{SOCCER}"
agent = "soccer"
seconds = 4
seeds = 2
pass_rate = 1.0

[ball]
x = 2300.0
y = 0.0
vx = 1500.0

[[robot]]
number = 1
x = -2500.0
y = 0.0

[expect]
"""


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path
