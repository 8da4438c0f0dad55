"""Semantic tokens: every name the analysis resolved, classified by what it names.

Keywords, numbers, strings and comments are the TextMate grammar's job; semantic tokens add what
only the analysis knows, such as whether `ball.distance` is an input symbol or an output symbol
and which names are states, options or enumeration elements.
"""
from __future__ import annotations

from pathlib import Path

from lsprotocol import types as T

from ..compiler import model as M
from ..compiler.workspace import Analysis, _declarations
from .positions import TextPositions

TOKEN_TYPES = ["namespace", "enum", "enumMember", "function", "method", "variable", "property",
               "parameter", "event", "class"]
TOKEN_MODIFIERS = ["declaration", "readonly"]
LEGEND = T.SemanticTokensLegend(token_types=TOKEN_TYPES, token_modifiers=TOKEN_MODIFIERS)

_TYPE_OF: dict[type, str] = {
    M.Namespace: "namespace",
    M.Enumeration: "enum",
    M.EnumElement: "enumMember",
    M.Option: "function",
    M.BasicBehavior: "method",
    M.OutputSymbol: "variable",
    M.Constant: "variable",
    M.InputSymbol: "property",
    M.Parameter: "parameter",
    M.State: "event",
    M.Agent: "class",
}
_READONLY = (M.Constant, M.EnumElement)


def _classified(analysis: Analysis, path: Path):
    """(start, end, what it names, 1 for a declaration else 0) of every resolved name in the file."""
    for ref in analysis.result.references:
        if ref.span.file == path and type(ref.target) in _TYPE_OF:
            yield ref.span.start, ref.span.end, ref.target, 0
    for decl in _declarations(analysis.model):
        span = decl.name_span
        if span.file == path and type(decl) in _TYPE_OF:
            yield span.start, span.end, decl, 1


def semantic_tokens(analysis: Analysis, path: Path, positions: TextPositions) -> list[int]:
    """The LSP's relative encoding (line delta, start delta, length, type, modifiers) per token."""
    data: list[int] = []
    last_line = last_char = 0
    covered_to = -1
    for start, end, target, modifiers in sorted(_classified(analysis, path), key=lambda t: (t[0], -t[1])):
        if start < covered_to:
            continue   # a declaration and its first reference can share a span
        begin, finish = positions.position(start), positions.position(end)
        if begin.line != finish.line:
            continue   # names never span lines; a client cannot take a multi-line token
        if isinstance(target, _READONLY):
            modifiers |= 2
        delta_line = begin.line - last_line
        delta_char = begin.character - (last_char if delta_line == 0 else 0)
        data += [delta_line, delta_char, finish.character - begin.character,
                 TOKEN_TYPES.index(_TYPE_OF[type(target)]), modifiers]
        last_line, last_char = begin.line, begin.character
        covered_to = end
    return data
