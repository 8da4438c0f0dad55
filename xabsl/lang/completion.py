"""Context-aware completion for the editor (design/editor.md, "Language and editor").

Works on the buffer text around the cursor plus the Model of the last analysis, so it keeps
working in a half-typed file: `goto ` offers the option's states, `@` its parameters, an argument
list the callee's parameters, an enumerated context its elements, the start of an action entry the
options, basic behaviors (with parameter placeholders) and output symbols, and any expression the
symbols, constants and built-ins.
"""
from __future__ import annotations

import enum
import re
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ..compiler import model as M
from ..parser.lexer import KEYWORDS
from .hover import signature

if TYPE_CHECKING:
    from .queries import Queries


class CompletionKind(str, enum.Enum):
    """What a completion proposal is (the values are what the editor protocol sends)."""
    OPTION = "option"
    BEHAVIOR = "behavior"
    STATE = "state"
    SYMBOL = "symbol"
    CONSTANT = "constant"
    ELEMENT = "element"
    PARAMETER = "parameter"
    BUILTIN = "builtin"
    KEYWORD = "keyword"


@dataclass(frozen=True)
class Completion:
    """A completion proposal. `insert_text` may hold snippet fields written `${name}`."""
    label: str
    kind: CompletionKind
    detail: str
    insert_text: str

_WORD_BEFORE = re.compile(r"[@A-Za-z0-9_.]*$")
_BUILTINS = [("state_time", "decimal: ms since the state was entered"),
             ("option_time", "decimal: ms since the option was activated"),
             ("action_done", "boolean: a subsequent option reached a target state"),
             ("conflict", "boolean: a capacity state is over-subscribed")]


def _call_snippet(name: str, params: list[M.Parameter]) -> str:
    args = ", ".join(f"{p.name} = ${{{p.name}}}" for p in params)
    return f"{name}({args});"


def _strip_comments(text: str) -> str:
    """Blank out comments and strings, keeping offsets, so the scanner sees only code."""
    def blank(m):
        return re.sub(r"[^\n]", " ", m.group())
    return re.sub(r'/\*.*?(\*/|$)|//[^\n]*|"[^"]*"', blank, text, flags=re.S)


_CALLEE = re.compile(r"([A-Za-z_][A-Za-z0-9_.]*)\s*(?:option|behavior)?\s*$")   # `name option(...)` too


def open_call(code: str) -> tuple[str, int] | None:
    """The callee of the innermost argument list still open at the end of `code` (a call or an
    input-symbol reference) and the offset of its `(`; None outside an argument list. `code`
    has its comments and strings blanked."""
    depth = 0
    for i in range(len(code) - 1, -1, -1):
        ch = code[i]
        if ch == ")":
            depth += 1
        elif ch == "(":
            if depth == 0:
                m = _CALLEE.search(code[:i])
                return (m.group(1), i) if m else None
            depth -= 1
        elif ch in ";{}" and depth == 0:
            return None
    return None


def _enclosing_call(code: str) -> str | None:
    """Name of the call or input-symbol reference whose argument list the cursor is in."""
    found = open_call(code)
    return found[0] if found else None


def _enum_context(analysis: Queries, code: str, option: M.Option | None) -> M.Enumeration | None:
    """The enumeration expected at the cursor: after `enum_symbol =`, `enum_expr ==`, `param = `."""
    m = re.search(r"(@?[A-Za-z_][A-Za-z0-9_.]*)\s*(==|!=|=)\s*(?:[^;=(){}]*[?:]\s*)?$", code)
    if not m:
        return None
    name, op = m.group(1), m.group(2)
    model = analysis.model
    if name.startswith("@") and option is not None:
        param = next((p for p in option.params if p.name == name[1:]), None)
        return param.type.enum if param else None
    if op == "=":
        call = _enclosing_call(code)
        if call is not None:
            callee = model.options.get(call) or model.basic_behaviors.get(call) or next(
                (s for s in model.input_symbols if s.name == call), None)
            if callee is not None:
                param = next((p for p in callee.params if p.name == name or p.qualified == name), None)
                return param.type.enum if param else None
        sym = next((s for s in model.output_symbols if s.name == name), None)
        return sym.type.enum if sym else None
    for sym in list(model.input_symbols) + list(model.output_symbols):
        if sym.name == name and sym.type.enum is not None:
            return sym.type.enum
    return None


def complete(analysis: Queries, path: Path, text: str, offset: int) -> list[Completion]:
    model = analysis.model
    code = _strip_comments(text[:offset])
    prefix = _WORD_BEFORE.search(code).group()
    before = code[: len(code) - len(prefix)]
    option_name = analysis.option_at(path)
    option = model.options.get(option_name) if option_name else None
    items: list[Completion] = []

    def add(label, kind, detail, insert=None):
        if label.startswith(prefix) or prefix.lstrip("@") and prefix.lstrip("@") in label:
            items.append(Completion(label, kind, detail, insert if insert is not None else label))

    if re.search(r"\bgoto\s*$", before):
        for s in (option.states if option else []):
            add(s.name, CompletionKind.STATE, signature(s))
        return items
    if prefix.startswith("@"):
        for p in (option.params if option else []):
            add(f"@{p.name}", CompletionKind.PARAMETER, signature(p))
        return items
    call = _enclosing_call(code)
    if call is not None and re.search(r"[(,]\s*$", before):
        callee = model.options.get(call) or model.basic_behaviors.get(call) or next(
            (s for s in model.input_symbols if s.name == call), None)
        if callee is not None:
            for p in callee.params:
                add(p.name, CompletionKind.PARAMETER, signature(p), f"{p.name} = ")
            return items
    enum = _enum_context(analysis, before, option)
    if enum is not None:
        for e in enum.elements:
            add(e.name, CompletionKind.ELEMENT, signature(e))
    in_action = _in_block(code, "action")
    at_statement_start = re.search(r"[{;]\s*$", before) is not None
    if in_action and at_statement_start:
        for o in model.options.values():
            add(o.name, CompletionKind.OPTION, signature(o), _call_snippet(o.name, o.params))
        for b in model.basic_behaviors.values():
            add(b.name, CompletionKind.BEHAVIOR, signature(b), _call_snippet(b.name, b.params))
        for s in model.output_symbols:
            add(s.name, CompletionKind.SYMBOL, signature(s), f"{s.name} = ")
        return items
    if enum is None or not re.search(r"(==|!=|=)\s*$", before):
        for s in model.input_symbols:
            add(s.name, CompletionKind.SYMBOL, signature(s), _call_snippet(s.name, s.params)[:-1] if s.params else s.name)
        for s in model.output_symbols:
            add(s.name, CompletionKind.SYMBOL, signature(s))
        for c in model.constants.values():
            add(c.name, CompletionKind.CONSTANT, signature(c))
        for p in (option.params if option else []):
            add(f"@{p.name}", CompletionKind.PARAMETER, signature(p))
        for name, detail in _BUILTINS:
            add(name, CompletionKind.BUILTIN, detail)
        for kw in sorted(KEYWORDS):
            if len(prefix) >= 2:
                add(kw, CompletionKind.KEYWORD, "keyword")
    return items


def _in_block(code: str, keyword: str) -> bool:
    """Whether the cursor is inside a `keyword { ... }` block (e.g. an action block)."""
    depth = 0
    for m in reversed(list(re.finditer(r"[{}]", code))):
        if m.group() == "}":
            depth += 1
        elif depth:
            depth -= 1
        else:
            head = code[: m.start()].rstrip()
            return head.endswith(keyword)
    return False
