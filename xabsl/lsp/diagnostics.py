"""Diagnostics of the analysis as LSP diagnostics: the codes, spans and hints of `xabsl check`.

Hints become part of the message (as `= help:` lines do in the terminal) and are kept in `data`
for the code actions. A message that points at a second place (`first declared at
go_to_ball.xabsl:12:3`, written by the checker's `location_of`) gets that place as related
information.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Callable

from lsprotocol import types as T

from .. import diagnostics as D
from ..diagnostics import Diagnostic, Severity
from .positions import TextPositions

SOURCE = "xabsl"
# Code that can never run: editors draw it faded.
_UNNECESSARY = {D.UNREACHABLE_STATE, D.UNREACHABLE_OPTION, D.DEAD_BRANCH}
_LOCATION = re.compile(r"([^\s`'\"]+\.[xy]absl):(\d+):(\d+)")


def _related(diag: Diagnostic, files: list[Path], positions_of: Callable[[Path], TextPositions],
             uri_of: Callable[[Path], str]) -> list[T.DiagnosticRelatedInformation]:
    related = []
    for text in (diag.message, *diag.hints):
        for match in _LOCATION.finditer(text):
            name, line, col = match.group(1), int(match.group(2)), int(match.group(3))
            candidates = [f for f in files if f.name == name]
            if len(candidates) != 1:
                continue   # the checker writes the file's name only; an ambiguous name stays text
            positions = positions_of(candidates[0])
            start = positions.offset(T.Position(line - 1, 0)) + col - 1
            end = start
            while end < len(positions.text) and (positions.text[end].isalnum() or positions.text[end] in "_.@"):
                end += 1
            related.append(T.DiagnosticRelatedInformation(
                T.Location(uri_of(candidates[0]), positions.range(start, end)), match.group(0)))
    return related


def to_lsp(diag: Diagnostic, positions: TextPositions, files: list[Path],
           positions_of: Callable[[Path], TextPositions], uri_of: Callable[[Path], str]) -> T.Diagnostic:
    """One LSP diagnostic; `positions` converts offsets of the diagnostic's own file."""
    rng = positions.span_range(diag.span) if diag.span is not None else T.Range(T.Position(0, 0), T.Position(0, 0))
    message = diag.message + "".join(f"\nhelp: {hint}" for hint in diag.hints)
    return T.Diagnostic(
        range=rng,
        message=message,
        severity=T.DiagnosticSeverity.Error if diag.severity is Severity.ERROR else T.DiagnosticSeverity.Warning,
        code=diag.code,
        source=SOURCE,
        related_information=_related(diag, files, positions_of, uri_of) or None,
        tags=[T.DiagnosticTag.Unnecessary] if diag.code in _UNNECESSARY else None,
        data={"name": diag.name, "hints": list(diag.hints)},
    )
