"""What the semantic passes share: how they name types, point at places and suggest names."""
from __future__ import annotations

import functools
from dataclasses import dataclass

from ... import diagnostics as D
from ...parser import ast as A
from ...source import Span
from .. import model as M

TYPE_NAMES = {M.TypeKind.DECIMAL: "decimal", M.TypeKind.BOOLEAN: "boolean", M.TypeKind.ENUM: "enumerated"}


def type_word(t: M.ValueType | None) -> str:
    if t is None:
        return "invalid"
    if t.kind is M.TypeKind.ENUM:
        return f"`{t.enum_name}` value"
    return f"{TYPE_NAMES[t.kind]} value"


def did_you_mean(name: str, candidates) -> str:
    """A hint naming up to three candidates close to `name`, or ""."""
    return _suggestion(name, tuple(sorted(set(candidates))))


@functools.lru_cache(maxsize=1024)
def _suggestion(name: str, pool: tuple[str, ...]) -> str:
    # Remembered because a broken declaration makes the same unknown names come back on every
    # re-analysis (each keystroke in the editor), and difflib compares against the whole pool.
    import difflib  # only on errors

    matches = difflib.get_close_matches(name, pool, n=3, cutoff=0.6)
    if not matches:
        return ""
    return "did you mean " + " or ".join(f"`{m}`" for m in matches) + "?"


def first_declared(span: Span) -> D.Label:
    """The related place of a duplicate declaration."""
    return D.Label(span, "first declared here")


def doc_of(text: A.Text | None) -> str:
    return text.value if text is not None else ""


def text_of(t: A.Text | None) -> str | None:
    return t.value if t is not None else None


def describe_decl(d) -> str:
    if isinstance(d, M.Constant):
        return "a constant"
    if isinstance(d, M.InputSymbol):
        return f"a {d.type} input symbol"
    return f"a {d.type} {d.kind.value} symbol"


@dataclass
class Reference:
    """A use of a declared thing: where it is written and what it denotes."""
    span: Span
    target: object
