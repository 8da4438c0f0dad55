"""Diagnostics of the analysis as LSP diagnostics (from their protocol form, `xabsl.lang.diagnostics`).

Hints become part of the message (as `= help:` lines do in the terminal) and are kept in `data`
for the code actions; the checker's related places ("first declared here") are related information.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable

from lsprotocol import types as T

from ..diagnostics import Diagnostic
from ..lang.diagnostics import PositionsOf, to_protocol
from .positions import lsp_range

SOURCE = "xabsl"
_NO_RANGE = T.Range(T.Position(0, 0), T.Position(0, 0))


def to_lsp(diag: Diagnostic, positions_of: PositionsOf, uri_of: Callable[[Path], str]) -> T.Diagnostic:
    """One LSP diagnostic; `positions_of` gives the client's positions of any file."""
    p = to_protocol(diag, positions_of)
    return T.Diagnostic(
        range=lsp_range(p.span.range) if p.span is not None else _NO_RANGE,
        message=p.message + "".join(f"\nhelp: {hint}" for hint in p.hints),
        severity=T.DiagnosticSeverity.Error if p.severity == "error" else T.DiagnosticSeverity.Warning,
        code=p.code,
        source=SOURCE,
        related_information=[T.DiagnosticRelatedInformation(T.Location(uri_of(r.span.path), lsp_range(r.span.range)),
                                                             r.message) for r in p.related] or None,
        tags=[T.DiagnosticTag.Unnecessary] if p.unnecessary else None,
        data={"name": p.name, "hints": list(p.hints)},
    )
