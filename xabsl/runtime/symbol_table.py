"""Reading a `.syms` symbol table (the format `xabsl compile --symbol-table` writes).

One declaration per line, its kind first (`enum`, `din`, `bin`, `ein`, `dout`, ...); the parameter
lines of an input function (`pd`, `pb`, `pe`) follow their symbol's line.
"""
from __future__ import annotations


def read_declarations(syms: str) -> list[tuple[str, str, list[str], list[str]]]:
    """(kind, name, remaining words, parameter names) per declaration of a `.syms` text."""
    decls: list[tuple[str, str, list[str], list[str]]] = []
    for line in syms.splitlines():
        kind, *words = line.split()
        if kind in ("pd", "pb", "pe"):
            decls[-1][3].append(words[-1])
        else:
            # Enumerated symbols name their enumeration before the symbol.
            name, rest = (words[1], words[:1]) if kind in ("ein", "eout") else (words[0], words[1:])
            decls.append((kind, name, rest, []))
    return decls
