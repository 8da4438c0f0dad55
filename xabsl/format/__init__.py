"""The XABSL formatter: one canonical layout for sources (`xabsl fmt`, the IDE, the language server).

`format_source(text)` returns the formatted text, or None with the syntax diagnostics when the
text does not parse (a file that does not parse is never rewritten). Formatting changes only
whitespace: the tokens are the source's own, in the same order (a trailing comma in an argument
list is the one token it drops), so the compiled intermediate code does not change; every comment
is kept; and formatting formatted text changes nothing. The layout rules are in printer.py.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..diagnostics import Diagnostic, Severity
from ..parser import parse_layout
from ..source import SourceFile
from .printer import LayoutPrinter
from .writer import LayoutMismatch, LayoutWriter

__all__ = ["FormatResult", "format_source", "LayoutMismatch"]


@dataclass(frozen=True)
class FormatResult:
    """The outcome of formatting one text.

    `text` is the formatted text, None when the source does not parse; `diagnostics` are then the
    syntax errors (empty when it formatted); `changed` says whether the text differs from the input.
    """
    text: str | None
    diagnostics: tuple[Diagnostic, ...] = ()
    changed: bool = False


def format_source(text: str, path: str | Path = "<input>") -> FormatResult:
    """Format the text of one XABSL file; `path` is used in the diagnostics' spans.

    Never raises for bad input. Raises `LayoutMismatch` only on a bug of the formatter (the layout
    rules lost track of the tokens); callers then leave the file as it is.
    """
    layout = parse_layout(SourceFile(Path(path), text))
    errors = tuple(d for d in layout.diagnostics if d.severity is Severity.ERROR)
    if errors:
        return FormatResult(None, errors)
    writer = LayoutWriter(layout)
    LayoutPrinter(writer).file(layout.tree)
    formatted = writer.finish(_line_end(text))
    return FormatResult(formatted, (), formatted != text)


def _line_end(text: str) -> str:
    """The line end the file uses (its first one), so a CR LF file stays CR LF."""
    first = text.find("\n")
    return "\r\n" if first > 0 and text[first - 1] == "\r" else "\n"
