"""Offsets between the analysis service and an LSP client.

Spans count characters (code points) from the start of the file; LSP positions are a 0-based
line plus a column in the client's code units (UTF-16 unless the client chose UTF-8 or UTF-32 at
initialisation). This is the only place the language server converts positions.
"""
from __future__ import annotations

import bisect

from lsprotocol import types as T

from ..source import Span


def _units(ch: str, encoding: str) -> int:
    if encoding == T.PositionEncodingKind.Utf8:
        return len(ch.encode("utf-8", "surrogatepass"))
    if encoding == T.PositionEncodingKind.Utf16:
        return 2 if ord(ch) > 0xFFFF else 1
    return 1


class TextPositions:
    """Converts between character offsets of one text and LSP positions in one encoding."""

    def __init__(self, text: str, encoding: str = T.PositionEncodingKind.Utf16):
        self.text = text
        self.encoding = encoding
        self._ascii = text.isascii()
        starts = [0]
        pos = text.find("\n")
        while pos >= 0:
            starts.append(pos + 1)
            pos = text.find("\n", pos + 1)
        self._line_starts = starts

    def position(self, offset: int) -> T.Position:
        offset = max(0, min(offset, len(self.text)))
        line = bisect.bisect_right(self._line_starts, offset) - 1
        start = self._line_starts[line]
        if self._ascii or self.encoding == T.PositionEncodingKind.Utf32:
            return T.Position(line, offset - start)
        return T.Position(line, sum(_units(ch, self.encoding) for ch in self.text[start:offset]))

    def offset(self, position: T.Position) -> int:
        """The character offset of a position; positions past a line's end or the text's end clamp."""
        if position.line >= len(self._line_starts):
            return len(self.text)
        start = self._line_starts[max(0, position.line)]
        end = self._line_starts[position.line + 1] - 1 if position.line + 1 < len(self._line_starts) else len(self.text)
        if self._ascii or self.encoding == T.PositionEncodingKind.Utf32:
            return min(start + max(0, position.character), end)
        units = 0
        for i in range(start, end):
            if units >= position.character:
                return i
            units += _units(self.text[i], self.encoding)
        return end

    def range(self, start: int, end: int) -> T.Range:
        return T.Range(self.position(start), self.position(end))

    def span_range(self, span: Span) -> T.Range:
        return self.range(span.start, span.end)
