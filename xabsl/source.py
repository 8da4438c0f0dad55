"""Source files and spans.

A `Span` locates a piece of source text: character offsets into the file's text (end exclusive)
plus 1-based line and column numbers, so every consumer (CLI, editor, language server) can
point at it without re-reading the file.
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple


class Span(NamedTuple):
    """A range of source text in one file (character offsets, end exclusive; 1-based line/col).

    A named tuple rather than a dataclass because the lexer makes one per token: it must be cheap."""

    file: Path
    start: int
    end: int
    line: int
    col: int
    end_line: int
    end_col: int

    def to_json(self) -> dict:
        return {
            "file": str(self.file),
            "start": self.start,
            "end": self.end,
            "line": self.line,
            "column": self.col,
            "end_line": self.end_line,
            "end_column": self.end_col,
        }


def cover(first: Span, last: Span) -> Span:
    """The span from the start of `first` to the end of `last` (same file)."""
    # tuple.__new__ skips the named tuple's Python-level constructor (the parser calls this a lot)
    return tuple.__new__(Span, (first[0], first[1], last[2], first[3], first[4], last[5], last[6]))


def decode(data: bytes) -> tuple[str, str]:
    """Decode source bytes: UTF-8 if valid, else Latin-1 (which never fails). Returns (text, encoding)."""
    try:
        return data.decode("utf-8"), "utf-8"
    except UnicodeDecodeError:
        return data.decode("latin-1"), "latin-1"


@dataclass(frozen=True)
class SourceFile:
    """The text of one source file and a line table for offset -> line/column conversion."""

    path: Path
    text: str
    encoding: str = "utf-8"
    _line_starts: tuple[int, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        starts = [0]
        find = self.text.find
        pos = find("\n")
        while pos >= 0:
            starts.append(pos + 1)
            pos = find("\n", pos + 1)
        object.__setattr__(self, "_line_starts", tuple(starts))

    def location(self, offset: int) -> tuple[int, int]:
        """1-based (line, column) of a character offset."""
        index = bisect.bisect_right(self._line_starts, offset) - 1
        return index + 1, offset - self._line_starts[index] + 1

    def span(self, start: int, end: int) -> Span:
        line, col = self.location(start)
        end_line, end_col = self.location(end)
        return Span(self.path, start, end, line, col, end_line, end_col)

    def line_text(self, line: int) -> str:
        """The text of a 1-based line, without its line end."""
        if line < 1 or line > len(self._line_starts):
            return ""
        start = self._line_starts[line - 1]
        end = self._line_starts[line] - 1 if line < len(self._line_starts) else len(self.text)
        return self.text[start:end].rstrip("\r")
