"""Positions: character offsets of the analysis <-> what editors count.

Spans count characters (code points) from the start of a file. Editors count differently: LSP
clients a 0-based line plus a column in UTF-16 code units (or UTF-8 bytes, or code points, as
negotiated), CodeMirror a flat UTF-16 offset. `TextPositions` converts for one text in one
encoding; it is the only place positions are converted, for the editor and the language server.
"""
from __future__ import annotations

import bisect
import enum
from dataclasses import dataclass

from ..source import Span


class Encoding(str, enum.Enum):
    """What a column counts (the values are LSP's `PositionEncodingKind`)."""
    UTF8 = "utf-8"
    UTF16 = "utf-16"
    UTF32 = "utf-32"


@dataclass(frozen=True)
class Position:
    line: int        # 0-based
    character: int   # 0-based, in the encoding's units


@dataclass(frozen=True)
class Range:
    start: Position
    end: Position


def _units(ch: str, encoding: Encoding) -> int:
    if encoding is Encoding.UTF8:
        return len(ch.encode("utf-8", "surrogatepass"))
    if encoding is Encoding.UTF16:
        return 2 if ord(ch) > 0xFFFF else 1
    return 1


class TextPositions:
    """Converts between character offsets of one text and positions in one encoding."""

    def __init__(self, text: str, encoding: Encoding | str = Encoding.UTF16):
        self.text = text
        self.encoding = Encoding(encoding)
        self._plain = text.isascii() or self.encoding is Encoding.UTF32
        starts = [0]
        pos = text.find("\n")
        while pos >= 0:
            starts.append(pos + 1)
            pos = text.find("\n", pos + 1)
        self._line_starts = starts
        # code-point offsets of the characters above U+FFFF (two UTF-16 units), for flat offsets
        self._wide = [i for i, ch in enumerate(text) if ord(ch) > 0xFFFF] if not text.isascii() else []

    # -- line and column -------------------------------------------------------------------------

    def position(self, offset: int) -> Position:
        offset = max(0, min(offset, len(self.text)))
        line = bisect.bisect_right(self._line_starts, offset) - 1
        start = self._line_starts[line]
        if self._plain:
            return Position(line, offset - start)
        return Position(line, sum(_units(ch, self.encoding) for ch in self.text[start:offset]))

    def offset(self, position: Position) -> int:
        """The character offset of a position; positions past a line's end or the text's end clamp."""
        if position.line >= len(self._line_starts):
            return len(self.text)
        start = self._line_starts[max(0, position.line)]
        end = self._line_starts[position.line + 1] - 1 if position.line + 1 < len(self._line_starts) else len(self.text)
        if self._plain:
            return min(start + max(0, position.character), end)
        units = 0
        for i in range(start, end):
            if units >= position.character:
                return i
            units += _units(self.text[i], self.encoding)
        return end

    def range(self, start: int, end: int) -> Range:
        return Range(self.position(start), self.position(end))

    def span_range(self, span: Span) -> Range:
        return self.range(span.start, span.end)

    # -- flat UTF-16 offsets (CodeMirror) --------------------------------------------------------

    def to_utf16(self, offset: int) -> int:
        if not self._wide:
            return offset
        return offset + bisect.bisect_left(self._wide, offset)

    def from_utf16(self, offset: int) -> int:
        if not self._wide:
            return max(0, min(offset, len(self.text)))
        lo, hi = 0, len(self.text)
        while lo < hi:  # the smallest code-point offset whose UTF-16 offset is >= offset
            mid = (lo + hi) // 2
            if self.to_utf16(mid) < offset:
                lo = mid + 1
            else:
                hi = mid
        return lo
