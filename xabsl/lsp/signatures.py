"""Signature help: inside the parentheses of an option, basic-behavior or input-symbol call, the
callee's declaration with the parameter being written highlighted.

The text before the cursor only tells which call is open and which argument is being written (it
may not parse yet); the callee and its parameters come from the Model of the last analysis.
"""
from __future__ import annotations

import re

from lsprotocol import types as T

from ..compiler import model as M
from ..lang.completion import open_call
from ..lang.hover import signature
from ..lang.queries import Queries

_BLANKED = re.compile(r'/\*.*?(?:\*/|\Z)|//[^\n]*|"[^"\n]*"?', re.S)
_NAMED = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_.]*)\s*=(?!=)")


def _open_call(code: str) -> tuple[str, list[str]] | None:
    """The callee name of the innermost open argument list, and its arguments so far."""
    found = open_call(code)
    if found is None:
        return None
    name, paren = found
    return name, _split_arguments(code[paren + 1:])


def _split_arguments(text: str) -> list[str]:
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return parts


def _callee(model: M.Model, name: str):
    return (model.options.get(name) or model.basic_behaviors.get(name)
            or next((s for s in model.input_symbols if s.name == name and s.params), None))


def signature_help(analysis: Queries, text: str, offset: int) -> T.SignatureHelp | None:
    code = _BLANKED.sub(lambda m: " " * len(m.group()), text[:offset])
    call = _open_call(code)
    if call is None:
        return None
    name, arguments = call
    callee = _callee(analysis.model, name)
    if callee is None or not callee.params:
        return None
    label = signature(callee)
    parameters, position = [], label.find("(")
    for param in callee.params:
        written = f"{param.type} {'@' if isinstance(callee, M.Option) else ''}{param.name}"
        start = label.find(written, position)
        parameters.append(T.ParameterInformation(label=(start, start + len(written)),
                                                 documentation=param.description or None))
        position = start + len(written)
    named = [m.group(1) for m in map(_NAMED.match, arguments) if m]
    current = _NAMED.match(arguments[-1])
    names = [p.name for p in callee.params]
    if current is not None and current.group(1) in names:
        active = names.index(current.group(1))
    else:   # a name not written yet: the first parameter the call does not set
        active = next((i for i, n in enumerate(names) if n not in named), 0)
    return T.SignatureHelp(
        signatures=[T.SignatureInformation(label=label, documentation=callee.description or None,
                                           parameters=parameters)],
        active_signature=0, active_parameter=active)
