"""Diagnostics in protocol form: what the editor and the language server send for a `Diagnostic`.

A protocol diagnostic has its place as a `ProtocolSpan` (line and column in the client's
encoding, flat UTF-16 offsets, and the 1-based line:col the terminal shows), its related places
(the checker's secondary labels, such as "first declared here") as spans of their own, and
`unnecessary` for code that can never run (editors draw it faded).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from .. import diagnostics as D
from ..diagnostics import Diagnostic
from ..source import Span
from .positions import Range, TextPositions

UNNECESSARY_CODES = frozenset({D.UNREACHABLE_STATE, D.UNREACHABLE_OPTION, D.DEAD_BRANCH})

PositionsOf = Callable[[Path], TextPositions]
"""The positions of a file's text, as the client has it."""


@dataclass(frozen=True)
class ProtocolSpan:
    path: Path
    range: Range            # 0-based, in the client's encoding
    utf16_start: int        # flat offsets, for editors that count UTF-16 units from the start
    utf16_end: int
    line: int               # 1-based line and column of the start and end, as `xabsl check` prints
    col: int
    end_line: int
    end_col: int


@dataclass(frozen=True)
class RelatedPlace:
    span: ProtocolSpan
    message: str


@dataclass(frozen=True)
class ProtocolDiagnostic:
    code: str
    name: str
    severity: str                  # "error" or "warning"
    message: str
    hints: tuple[str, ...]
    path: Path | None              # the file (also for a diagnostic without a span)
    span: ProtocolSpan | None
    related: tuple[RelatedPlace, ...]
    unnecessary: bool


def protocol_span(span: Span, positions_of: PositionsOf) -> ProtocolSpan:
    positions = positions_of(Path(span.file))
    return ProtocolSpan(Path(span.file), positions.span_range(span), positions.to_utf16(span.start),
                        positions.to_utf16(span.end), span.line, span.col, span.end_line, span.end_col)


def to_protocol(diag: Diagnostic, positions_of: PositionsOf) -> ProtocolDiagnostic:
    """The protocol form of one diagnostic."""
    path = Path(diag.path) if diag.path is not None else None
    return ProtocolDiagnostic(
        code=diag.code, name=diag.name, severity=diag.severity.value, message=diag.message,
        hints=tuple(diag.hints), path=path,
        span=protocol_span(diag.span, positions_of) if diag.span is not None else None,
        related=tuple(RelatedPlace(protocol_span(label.span, positions_of), label.message)
                      for label in diag.related),
        unnecessary=diag.code in UNNECESSARY_CODES)
