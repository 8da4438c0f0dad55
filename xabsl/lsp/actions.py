"""Quick fixes for the diagnostics of the analysis.

Every "did you mean `x`?" hint becomes a fix that writes `x` in place of the misspelt name, and a
`goto` to a state the option does not have gets a fix that adds that state (with an empty action
block, which means "stay", spec 4.2) at the end of the option.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from .. import diagnostics as D
from ..lang.queries import Queries
from ..diagnostics import Diagnostic

_SUGGESTION = re.compile(r"`([^`]+)`")
_MISSING_STATE = re.compile(r"option `([^`]+)` has no state `([^`]+)`")


@dataclass
class QuickFix:
    title: str
    diagnostic: Diagnostic
    path: Path
    start: int
    end: int
    new_text: str
    preferred: bool = False


def _suggestions(diag: Diagnostic) -> list[str]:
    names = []
    for hint in diag.hints:
        if hint.startswith("did you mean "):
            names += _SUGGESTION.findall(hint)
    return names


def _new_state(analysis: Queries, diag: Diagnostic, text: str) -> QuickFix | None:
    match = _MISSING_STATE.fullmatch(diag.message)
    option = analysis.model.options.get(match.group(1)) if match else None
    if option is None or option.span.file != diag.span.file:
        return None
    closing = option.span.end - 1
    if text[closing:closing + 1] != "}":
        return None
    name = match.group(2)
    indent = re.match(r"[ \t]*", text[text.rfind("\n", 0, option.states[-1].span.start) + 1:]).group() \
        if option.states else "  "
    body = f"{indent}state {name} {{\n{indent}  action {{\n{indent}  }}\n{indent}}}\n"
    lead = "\n" if text[closing - 1:closing] == "\n" else "\n\n"   # a blank line before the new state
    return QuickFix(f"Create state `{name}` in option `{option.name}`", diag, diag.span.file,
                    closing, closing, lead + body)


def quick_fixes(analysis: Queries, path: Path, start: int, end: int, text: str) -> list[QuickFix]:
    """The fixes for the diagnostics of `path` that touch the character range [start, end]."""
    fixes = []
    for diag in analysis.diagnostics:
        span = diag.span
        if span is None or span.file != path or span.end < start or span.start > end:
            continue
        suggestions = _suggestions(diag)
        for rank, name in enumerate(suggestions):   # the checker lists the closest match first
            fixes.append(QuickFix(f"Change to `{name}`", diag, path, span.start, span.end, name, preferred=rank == 0))
        if diag.code == D.UNKNOWN_NAME:
            fix = _new_state(analysis, diag, text)
            if fix is not None:
                fixes.append(fix)
    return fixes
