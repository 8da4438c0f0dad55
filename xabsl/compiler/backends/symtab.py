"""Symbol-table back end: Model -> `.syms` text (spec/trace-format.md, "Symbol table").

Lists what a compiled behavior expects from its host: external enumerations, input symbols (with
their parameters), external output symbols and basic behaviors (with their parameters). Internal
enumerations and internal symbols are left out (the engine creates them from the IC); constants
never reach the engine.

Order: symbol namespaces in include order, then basic-behavior namespaces in include order, each
in declaration order; parameter lines directly after their owner, in declaration order. LF line
ends, one line per declaration, a final LF.
"""
from __future__ import annotations

import re

from .. import model as m

# A numeric range bound as the tokenizer writes it, with an optional sign.
_BOUND = re.compile(r"\s*(-?\s*\d+(?:\.\d*)?)\s*")
_BLANKS = re.compile(r"\s+")   # any between the sign and the digits: tabs and line breaks too


def range_bounds(text: str | None) -> tuple[str, str] | None:
    """(lo, hi) of a declared range `[lo..hi]` when both bounds are numbers, else None.

    The bounds keep their source spelling (without blanks); the engine parses them as decimals.
    """
    if not text:
        return None
    inner = text.strip()
    if inner.startswith("[") and inner.endswith("]"):
        inner = inner[1:-1]
    lo, sep, hi = inner.partition("..")
    if not sep:
        return None
    a, b = _BOUND.fullmatch(lo), _BOUND.fullmatch(hi)
    if a is None or b is None:
        return None
    return _BLANKS.sub("", a.group(1)), _BLANKS.sub("", b.group(1))


def _param_lines(params: list[m.Parameter], out: list[str]) -> None:
    for p in params:
        if p.type.kind is m.TypeKind.ENUM:
            out.append(f"pe {p.type.enum_name} {p.qualified}")
        else:
            out.append(f"p{p.type.letter} {p.qualified}")


def _member_lines(member, out: list[str]) -> None:
    if isinstance(member, m.Enumeration):
        if not member.internal:
            out.append(" ".join(["enum", member.name] + [e.qualified for e in member.elements]))
    elif isinstance(member, m.InputSymbol):
        kind = member.type.kind
        if kind is m.TypeKind.DECIMAL:
            bounds = range_bounds(member.range) or ("-", "-")
            out.append(f"din {member.name} {bounds[0]} {bounds[1]}")
        elif kind is m.TypeKind.BOOLEAN:
            out.append(f"bin {member.name}")
        else:
            out.append(f"ein {member.type.enum_name} {member.name}")
        _param_lines(member.params, out)
    elif isinstance(member, m.OutputSymbol):
        if not member.internal:
            if member.type.kind is m.TypeKind.ENUM:
                out.append(f"eout {member.type.enum_name} {member.name}")
            else:
                out.append(f"{member.type.letter}out {member.name}")
    elif isinstance(member, m.BasicBehavior):
        out.append(f"bb {member.name}")
        _param_lines(member.params, out)
    # Constants: nothing, their values are inlined into the IC.


def symtab_lines(model: m.Model) -> list[str]:
    """The declaration lines of the symbol table, in file order (without line ends)."""
    out: list[str] = []
    symbol_spaces = [ns for ns in model.namespaces if ns.kind is not m.NamespaceKind.BEHAVIORS]
    behavior_spaces = [ns for ns in model.namespaces if ns.kind is m.NamespaceKind.BEHAVIORS]
    for ns in symbol_spaces + behavior_spaces:
        for member in ns.members:
            _member_lines(member, out)
    return out


def emit_symtab(model: m.Model) -> str:
    """The `.syms` symbol table of a Model without errors (LF line ends, final LF)."""
    lines = symtab_lines(model)
    return "".join(line + "\n" for line in lines)
