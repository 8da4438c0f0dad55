"""Re-parsing a file after an edit inside one state, without parsing the rest of it again.

Typing in the editor changes one place of a file at a time, and most of a large option file is
its states. When the text changed only strictly inside one state of a file that parsed without
a diagnostic, that state's text is lexed and parsed alone (with the grammar's `state` rule) and
put in place of the old one; the states after it are the old nodes with their spans moved by the
edit. The result equals what parsing the whole new text gives (checked node for node by
tests/frontend/test_incremental_parse.py); whenever that cannot be guaranteed (a diagnostic
anywhere, an edit touching a state's first or last character or reaching outside one state, a
`[` or `]` in the edit: they decide range tokens elsewhere, spec 1.8) it answers None and the
caller parses the whole file.
"""
from __future__ import annotations

import dataclasses
import enum
from bisect import bisect_right

from ..source import SourceFile, Span
from . import ast as A
from .lalr import ParseError
from .lexer import tokenize
from .parse import _tables


def reparse_state(old: SourceFile, tree: A.File, new: SourceFile) -> A.File | None:
    """The tree of `new`, made from `tree` (the error-free tree of `old`) when the two texts
    differ inside one state only; None when the whole file must be parsed."""
    option = tree.option
    if option is None or old.path != new.path:
        return None
    before, after = old.text, new.text
    prefix = _common_prefix(before, after)
    suffix = _common_suffix(before, after, limit=min(len(before), len(after)) - prefix)
    old_end, new_end = len(before) - suffix, len(after) - suffix
    if "[" in before[prefix:old_end] or "]" in before[prefix:old_end] \
            or "[" in after[prefix:new_end] or "]" in after[prefix:new_end]:
        return None
    starts = [state.span.start for state in option.states]
    index = bisect_right(starts, prefix) - 1
    if index < 0:
        return None
    state = option.states[index]
    if not (state.span.start < prefix and old_end < state.span.end):
        return None
    delta = new_end - old_end
    diagnostics: list = []
    tokens = tokenize(new, diagnostics, start=state.span.start, stop=state.span.end + delta)
    if diagnostics or not tokens or tokens[-1].span.end != state.span.end + delta:
        return None
    try:
        replacement = _tables().parse(tokens, "state", None)
    except ParseError:
        return None
    if not isinstance(replacement, A.State) or replacement.span.start != state.span.start:
        return None
    line_delta = after.count("\n", prefix, new_end) - before.count("\n", prefix, old_end)
    moved = _Mover(new, delta, line_delta, state.span.end_line)
    states = option.states[:index] + (replacement,) + tuple(moved(s) for s in option.states[index + 1:])
    option = dataclasses.replace(option, states=states, span=moved.end(option.span))
    return dataclasses.replace(tree, option=option, span=new.span(0, len(after)))


def _common_prefix(a: str, b: str) -> int:
    """Length of the longest common prefix (string comparisons in C, halving the range)."""
    low, high = 0, min(len(a), len(b))
    while low < high:
        middle = (low + high + 1) // 2
        if a[low:middle] == b[low:middle]:
            low = middle
        else:
            high = middle - 1
    return low


def _common_suffix(a: str, b: str, limit: int) -> int:
    """Length of the longest common suffix, at most `limit`."""
    low, high = 0, limit
    while low < high:
        middle = (low + high + 1) // 2
        if a[len(a) - middle:len(a) - low] == b[len(b) - middle:len(b) - low]:
            low = middle
        else:
            high = middle - 1
    return low


class _Mover:
    """Copies of syntax nodes that lie after the edit, with spans moved by the edit: `delta`
    characters and its number of lines; the column changes only on the line where the edited
    state ends, if anything else starts there."""

    def __init__(self, new: SourceFile, delta: int, line_delta: int, edited_line: int) -> None:
        self.new = new
        self.delta = delta
        self.line_delta = line_delta
        self.edited_line = edited_line   # the old line of the edited state's end

    def __call__(self, node):
        kind = type(node)
        if kind is Span:
            return self.span(node)
        if kind is tuple:
            return tuple([self(item) for item in node])
        copy = _COPIERS.get(kind)
        return node if copy is None else copy(node, self)

    def span(self, span: Span) -> Span:
        if span.line > self.edited_line:
            d, lines = self.delta, self.line_delta
            return _new_span(Span, (span.file, span.start + d, span.end + d, span.line + lines, span.col,
                                    span.end_line + lines, span.end_col))
        return self.new.span(span.start + self.delta, span.end + self.delta)

    def end(self, span: Span) -> Span:
        """A span that contains the edit: only its end moves."""
        return self.new.span(span.start, span.end + self.delta)


_new_span = tuple.__new__  # a Span without the named tuple's Python-level __new__
# Field types copied as they are: texts, numbers, the path, the enumerations of the syntax tree.
_KEPT = {"str", "str | None", "bool", "int", "float", "object"} | {
    name for name, value in vars(A).items() if isinstance(value, type) and issubclass(value, enum.Enum)}


def _copier(cls):
    """`copy(node, move)`: a new `cls` node of the moved fields. Generated from the field types,
    so that spans go straight to `move.span` and texts are not visited: a generic walk over the
    fields is most of the time an edit near the top of a large file takes."""
    arguments = []
    for f in dataclasses.fields(cls):
        value = f"node.{f.name}"
        if f.type == "Span":
            arguments.append(f"move.span({value})")
        elif f.type == "Span | None":
            arguments.append(f"None if {value} is None else move.span({value})")
        elif f.type in _KEPT:
            arguments.append(value)
        else:
            arguments.append(f"move({value})")
    namespace = {"cls": cls}
    exec(f"def copy(node, move):\n    return cls({', '.join(arguments)})\n", namespace)
    return namespace["copy"]


_COPIERS = {cls: _copier(cls) for cls in vars(A).values()
            if isinstance(cls, type) and dataclasses.is_dataclass(cls)}
