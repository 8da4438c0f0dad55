"""Positions as lsprotocol values: `xabsl.lang.positions` converts, this only changes the types."""
from __future__ import annotations

from lsprotocol import types as T

from ..lang.positions import TextPositions


class LspPositions(TextPositions):
    """`TextPositions` whose positions and ranges are lsprotocol's types."""

    def position(self, offset: int) -> T.Position:
        p = super().position(offset)
        return T.Position(p.line, p.character)

    def range(self, start: int, end: int) -> T.Range:
        return T.Range(self.position(start), self.position(end))


def lsp_range(r) -> T.Range:
    """A `xabsl.lang` range as an LSP range."""
    return T.Range(T.Position(r.start.line, r.start.character), T.Position(r.end.line, r.end.character))
