"""Builds small behaviors on disk for front-end tests (the context of language spec 7.5)."""
from __future__ import annotations

from pathlib import Path

SYMBOLS = """namespace syms("Symbols") {
  bool input b;
  float input f;
  float input fn (float a; float c;);
  float output fo;
  bool output bo;
  enum color { red, green };
  enum shape { round };
  enum color input ci;
  enum color output co;
  enum shape input si;
}
"""

BEHAVIORS = """namespace behaviors("Behaviors") {
  behavior bb { float x; }
}
"""

O2 = """option o2 {
  float @p;
  initial state a {
    action { }
  }
}
"""

AGENTS = """include "syms.xabsl";
include "behaviors.xabsl";
include "o.xabsl";
include "o2.xabsl";
agent main("Main", o);
"""


def option_with(action: str = "", decision: str = "", params: str = "", extra_states: str = "") -> str:
    """Option `o` calling o2 (so it is reachable), with a snippet in its action or decision block."""
    decision_block = f"decision {{ {decision} }}" if decision else ""
    return (f"option o {{\n{params}"
            f"  initial state a {{\n    {decision_block}\n    action {{\n      o2();\n      {action}\n    }}\n  }}\n"
            f"{extra_states}}}\n")


def write_project(tmp: Path, option_text: str | None = None, files: dict[str, str] | None = None) -> Path:
    content = {"agents.xabsl": AGENTS, "syms.xabsl": SYMBOLS, "behaviors.xabsl": BEHAVIORS,
               "o2.xabsl": O2, "o.xabsl": option_text if option_text is not None else option_with()}
    content.update(files or {})
    for name, text in content.items():
        path = tmp / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp / "agents.xabsl"
