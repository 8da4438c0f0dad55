"""Diagnostics in protocol form: related places are spans of their own, not text in hints."""
from __future__ import annotations

from pathlib import Path

from xabsl import diagnostics as D
from xabsl.compiler import compile_project
from xabsl.lang import TextPositions, to_protocol


def _duplicate_state(tmp_path: Path):
    (tmp_path / "o.xabsl").write_text(
        "option o {\n  initial state a {\n    action { }\n  }\n  state \U0001F600b {}\n  state a {\n    action { }\n  }\n}\n")
    (tmp_path / "agents.xabsl").write_text('include "o.xabsl";\nagent x("X", o);\n')
    result = compile_project(tmp_path / "agents.xabsl")
    return result, next(d for d in result.diagnostics if d.code == D.DUPLICATE)


def test_a_duplicate_points_at_the_first_declaration(tmp_path):
    result, diag = _duplicate_state(tmp_path)
    assert not any("declared at" in h for h in diag.hints)
    [label] = diag.related
    assert (label.span.line, label.span.col, label.message) == (2, 17, "first declared here")
    text = D.render_text(diag, result.sources.get)
    assert "  --> " in text and "o.xabsl:2:17: first declared here" in text
    assert text.splitlines()[-1].strip().startswith("|") and "-" in text.splitlines()[-1]


def test_protocol_form_has_ranges_in_the_clients_units(tmp_path):
    result, diag = _duplicate_state(tmp_path)
    positions = {p: TextPositions(s.text) for p, s in result.sources.items()}
    p = to_protocol(diag, positions.__getitem__)
    assert p.severity == "error" and p.name == "duplicate-definition" and not p.unnecessary
    # the second `a` is on line 6 (0-based 5); the emoji before it on line 5 does not shift it
    assert (p.span.range.start.line, p.span.range.start.character) == (5, 8)
    [related] = p.related
    assert related.message == "first declared here"
    assert (related.span.range.start.line, related.span.range.start.character) == (1, 16)
    text = result.sources[p.path].text
    assert p.span.utf16_start == text.index("state a {\n    action { }\n  }\n}") + 6 + 1   # the emoji: 2 units
