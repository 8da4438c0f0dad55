"""Semantic tokens in the LSP's encoding (the classification is `xabsl.lang.symbols`').

Keywords, numbers, strings and comments are the TextMate grammar's job; semantic tokens add what
only the analysis knows, such as whether `ball.distance` is an input symbol or an output symbol
and which names are states, options or enumeration elements.
"""
from __future__ import annotations

from pathlib import Path

from lsprotocol import types as T

from ..lang import symbols as S
from ..lang.queries import Queries
from .positions import LspPositions

TOKEN_TYPES = ["namespace", "enum", "enumMember", "function", "method", "variable", "property",
               "parameter", "event", "class"]
TOKEN_MODIFIERS = ["declaration", "readonly"]
LEGEND = T.SemanticTokensLegend(token_types=TOKEN_TYPES, token_modifiers=TOKEN_MODIFIERS)

_TYPE_OF: dict[S.DeclarationKind, int] = {kind: TOKEN_TYPES.index(name) for kind, name in {
    S.DeclarationKind.NAMESPACE: "namespace",
    S.DeclarationKind.ENUMERATION: "enum",
    S.DeclarationKind.ELEMENT: "enumMember",
    S.DeclarationKind.OPTION: "function",
    S.DeclarationKind.BASIC_BEHAVIOR: "method",
    S.DeclarationKind.OUTPUT_SYMBOL: "variable",
    S.DeclarationKind.CONSTANT: "variable",
    S.DeclarationKind.INPUT_SYMBOL: "property",
    S.DeclarationKind.PARAMETER: "parameter",
    S.DeclarationKind.STATE: "event",
    S.DeclarationKind.AGENT: "class",
}.items()}


def semantic_tokens(queries: Queries, path: Path, positions: LspPositions) -> list[int]:
    """The LSP's relative encoding (line delta, start delta, length, type, modifiers) per token."""
    data: list[int] = []
    last_line = last_char = 0
    for token in S.semantic_tokens(queries, path):
        begin, finish = positions.position(token.start), positions.position(token.end)
        if begin.line != finish.line:
            continue   # names never span lines; a client cannot take a multi-line token
        delta_line = begin.line - last_line
        delta_char = begin.character - (last_char if delta_line == 0 else 0)
        data += [delta_line, delta_char, finish.character - begin.character, _TYPE_OF[token.kind],
                 int(token.declaration) | (2 if token.readonly else 0)]
        last_line, last_char = begin.line, begin.character
    return data
