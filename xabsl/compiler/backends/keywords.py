"""Keyword-list back end (language spec 8.4): the words an editor offers for completion.

One entry per line, de-duplicated, sorted case-insensitively: the reserved words; options, basic
behaviors and input symbols as call templates `name(p1 = , p2 = )` (short parameter names,
`name()` without parameters); states, enumerations, enumeration elements, constants, output and
internal symbols and parameters by their short name. Agents and namespaces are not listed.

Decisions where the spec is silent: option parameters are listed as written in the option body
(`@distance`), since that is how they are typed there; lines end in LF.
"""
from __future__ import annotations

from ...parser.lexer import KEYWORDS   # language spec 1.4, the 31 reserved words
from .. import model as m


def _template(name: str, params: list[m.Parameter]) -> str:
    return f"{name}({', '.join(p.name + ' = ' for p in params)})"


def keyword_entries(model: m.Model) -> set[str]:
    """Every entry of the keyword list (unsorted)."""
    words: set[str] = set(KEYWORDS)
    for option in model.options.values():
        words.add(_template(option.name, option.params))
        words.update("@" + p.name for p in option.params)
        words.update(s.name for s in option.states)
    for behavior in model.basic_behaviors.values():
        words.add(_template(behavior.name, behavior.params))
        words.update(p.name for p in behavior.params)
    for symbol in model.input_symbols:
        words.add(_template(symbol.name, symbol.params))
        words.update(p.name for p in symbol.params)
    words.update(s.name for s in model.output_symbols)
    words.update(c.name for c in model.constants.values())
    for enumeration in model.enumerations.values():
        words.add(enumeration.name)
        words.update(e.name for e in enumeration.elements)
    return words


def emit_keywords(model: m.Model, existing: str = "") -> str:
    """The keyword list, merged with the non-empty lines of an `existing` list (LF line ends)."""
    words = keyword_entries(model)
    words.update(line.strip() for line in existing.splitlines() if line.strip())
    return "".join(w + "\n" for w in sorted(words, key=lambda w: (w.lower(), w)))
