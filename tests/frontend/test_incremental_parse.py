"""Re-parsing one edited state (xabsl/parser/incremental.py) gives exactly the tree of a whole parse."""
from __future__ import annotations

import dataclasses
import random
import shutil
from pathlib import Path

import pytest

from fixture_paths import TINY_SOCCER
from xabsl.compiler.workspace import Workspace
from xabsl.parser.incremental import reparse_state
from xabsl.parser.lexer import SpanToken
from xabsl.parser.parse import parse
from xabsl.source import SourceFile

REPO = Path(__file__).resolve().parents[2]
OPTION_FILES = sorted((REPO / "examples" / "behaviors" / "soccer" / "Options").glob("*.xabsl")) + \
    sorted((TINY_SOCCER / "Options").glob("*.xabsl"))
INSERTIONS = ["x", " ", "\n", "\n\n  ", "state_time", "1", ";", "}", "{", "/*", "*/", "//", '"', "-", "@p",
              "&&", "stay", "if (a) goto b; else stay;", "a = 1;", "/** d */", "\t", "é", "goto", ""]


def difference(a, b, where="tree") -> str | None:
    """Where two syntax trees differ (types, texts, spans: also of tokens kept in the tree), or None."""
    if type(a) is not type(b):
        return f"{where}: {type(a).__name__} vs {type(b).__name__}"
    if isinstance(a, SpanToken) and (a != b or a.span != b.span):
        return f"{where}: token {a!r} at {a.span} vs {b!r} at {b.span}"
    if isinstance(a, tuple) and not hasattr(a, "_fields"):
        if len(a) != len(b):
            return f"{where}: {len(a)} vs {len(b)} items"
        return next((d for i, (x, y) in enumerate(zip(a, b)) if (d := difference(x, y, f"{where}[{i}]"))), None)
    if dataclasses.is_dataclass(a):
        return next((d for f in dataclasses.fields(a)
                     if (d := difference(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}"))), None)
    return None if a == b else f"{where}: {a!r} vs {b!r}"


def test_the_option_files_are_there_and_parse_without_errors():
    assert len(OPTION_FILES) >= 20
    for path in OPTION_FILES:
        assert not parse(SourceFile(path, path.read_text()))[1], path


@pytest.mark.parametrize("line_end", ["\n", "\r\n"], ids=["LF", "CRLF"])
def test_random_edits_give_the_tree_of_a_whole_parse(line_end):
    rng = random.Random(7)
    used = 0
    for path in OPTION_FILES:
        text = path.read_text().replace("\n", line_end)
        old = SourceFile(path, text)
        tree, _ = parse(old)
        for _ in range(40):
            at = rng.randrange(len(text))
            end = min(len(text), at + rng.choice([0, 0, 1, 2, 7]))
            new = SourceFile(path, text[:at] + rng.choice(INSERTIONS) + text[end:])
            incremental = reparse_state(old, tree, new)
            if incremental is None:
                continue
            used += 1
            whole, diagnostics = parse(new)
            assert not diagnostics, (path, at, new.text[at - 10:at + 10])
            assert difference(incremental, whole) is None, (path, at, difference(incremental, whole))
    # about a quarter; the others break the syntax (then the whole file is parsed, for its
    # diagnostics) or lie outside states
    assert used > len(OPTION_FILES) * 40 // 5


def option_text(states: int) -> str:
    body = "".join(f"  {'initial ' if i == 0 else ''}state s{i} {{\n    decision {{\n"
                   f"      if (x == {i}) goto s{(i + 1) % states};\n      else stay;\n    }}\n"
                   f"    action {{\n      y = {i};\n    }}\n  }}\n" for i in range(states))
    return "option big {\n" + body + "}\n"


@pytest.mark.parametrize("old_part, new_part", [
    ("y = 1;", "y = 1; /* never closed"),          # a comment would run past the state
    ("y = 1;", 'y = "1;'),                          # so would a string
    ("y = 1;", "y = 1 [0..1];"),                    # `[` decides range tokens elsewhere
    ("    }\n  }\n  state s2", "    }\n  state s2"),  # the edit reaches from one state into the next
    ("  state s1 {", "  xstate s1 {"),              # the state's first character
    ("y = 1;\n    }\n  }", "y = 1;\n    }\n  "),    # its last one
    ("goto s2;", "goto s2; else"),                  # the state alone no longer parses
])
def test_edits_the_state_reparse_cannot_vouch_for_are_left_to_a_whole_parse(old_part, new_part):
    path = Path("big.xabsl")
    text = option_text(4)
    assert old_part in text
    old = SourceFile(path, text)
    tree, _ = parse(old)
    assert reparse_state(old, tree, SourceFile(path, text.replace(old_part, new_part, 1))) is None


def test_a_file_with_errors_is_parsed_whole(tmp_path):
    shutil.copytree(TINY_SOCCER, tmp_path / "tiny", ignore=shutil.ignore_patterns("expected"))
    ws = Workspace(tmp_path / "tiny" / "agents.xabsl")
    ws.analyze()
    option = tmp_path / "tiny" / "Options" / "kick_ball.xabsl"
    text = option.read_text()
    ws.set_buffer(option, text.replace("state_time > 400", "state_time > > 400"))
    assert ws.analyze().has_errors
    ws.set_buffer(option, text.replace("state_time > 400", "state_time > > 401"))
    ws.analyze()
    assert ws.cache.state_reparse_count == 0


def test_typing_in_a_state_reparses_that_state_and_analyses_as_a_fresh_workspace_does(tmp_path):
    shutil.copytree(TINY_SOCCER, tmp_path / "tiny", ignore=shutil.ignore_patterns("expected"))
    agents = tmp_path / "tiny" / "agents.xabsl"
    ws = Workspace(agents)
    ws.analyze()
    option = tmp_path / "tiny" / "Options" / "kick_ball.xabsl"
    text = option.read_text()
    assert "state_time > 400" in text
    for typed in ("state_time > 4000", "state_time > 40001", "state_time >\n 40001 && unknown_name"):
        edited = text.replace("state_time > 400", typed)
        ws.set_buffer(option, edited)
        result = ws.analyze()
        fresh = Workspace(agents)
        fresh.set_buffer(option, edited)
        expected = fresh.analyze()
        assert [d.to_json() for d in result.diagnostics] == [d.to_json() for d in expected.diagnostics]
        assert difference(ws.cache.get(option, edited).ast, parse(SourceFile(option, edited))[0]) is None
    assert ws.cache.state_reparse_count == 3
    assert result.has_errors  # an unknown name: the analysis's error, the parse has none
