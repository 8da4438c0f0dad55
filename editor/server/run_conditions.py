"""Conditions of breakpoints: an expression in XABSL syntax, checked by the project's front end.

The text is put, as the condition of a decision, into an option of its own in a file that exists
only as a buffer of a `Workspace` of the project (its agents file includes it in another buffer),
so the parser and the semantic analysis check it exactly as they check a behavior: syntax, names,
types. Diagnostics in that file are reported at their column in the condition. The resolved
expression of the Model is then evaluated every frame against what the robot's engine read:
input symbols the simulation binds and output symbols, enumeration elements by the values the
engine was given, constants. Input functions with parameters, option parameters and the
built-ins have no value outside an option, and are refused.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Callable

from xabsl.compiler import model as M
from xabsl.compiler.workspace import Workspace

_OPTION = "__breakpoint_condition"
_FILE = "__breakpoint_condition.xabsl"
_BEFORE = f"option {_OPTION} {{\n  initial state s {{\n    decision {{\n      if (\n"
_AFTER = "\n      )\n        goto s;\n      else\n        stay;\n    }\n    action { }\n  }\n}\n"
_LINE = _BEFORE.count("\n") + 1      # the line of the condition in the scratch file
MAX_CONDITION = 2000
_INCLUDE = re.compile(r'^\s*include\s+"[^"]*"\s*;', re.M)


class ConditionError(Exception):
    """A condition that does not check: `problems` are [{message, col, end_col}] (1-based)."""

    def __init__(self, problems: list[dict]) -> None:
        super().__init__("; ".join(f"{p['col']}: {p['message']}" for p in problems))
        self.problems = problems


def _problem(message: str, col: int = 1, end_col: int | None = None) -> dict:
    return {"message": message, "col": col, "end_col": end_col if end_col is not None else col}


class Condition:
    """A checked condition; `evaluate(read)` with `read(kind, name)` -> value or None."""

    def __init__(self, text: str, expr: Any, enumerations: dict[str, list[tuple[str, int]]]) -> None:
        self.text = text
        self.expr = expr
        self.symbols = {(k, n) for k, n in _symbols(expr)}
        self._enumerations = enumerations

    def evaluate(self, read: Callable[[str, str], float | None]) -> bool:
        return bool(self._value(self.expr, read))

    def _value(self, e: Any, read) -> float:
        if isinstance(e, (M.DecimalLiteral, M.BooleanLiteral)):
            return float(e.value)
        if isinstance(e, M.ConstantRef):
            return e.constant.value
        if isinstance(e, M.InputRef):
            return read("input", e.symbol.name) or 0.0
        if isinstance(e, M.OutputRef):
            return read("output", e.symbol.name) or 0.0
        if isinstance(e, M.ElementRef):
            enum = e.element.enumeration
            for name, v in self._enumerations.get(enum.name, ()):
                if name == e.element.name or name == f"{enum.name}.{e.element.name}":
                    return float(v)
            return float([el.name for el in enum.elements].index(e.element.name))
        if isinstance(e, M.Not):
            return float(not self._value(e.operand, read))
        if isinstance(e, M.Negate):
            return -self._value(e.operand, read)
        if isinstance(e, M.Logical):
            left = bool(self._value(e.left, read))
            if e.op == "&&":
                return float(left and bool(self._value(e.right, read)))
            return float(left or bool(self._value(e.right, read)))
        if isinstance(e, M.Conditional):
            return self._value(e.then if self._value(e.condition, read) else e.orelse, read)
        a, b = self._value(e.left, read), self._value(e.right, read)
        if isinstance(e, M.Comparison):
            return float({"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b, "==": a == b, "!=": a != b}[e.op])
        if e.op == "/":
            return a / b if b else 0.0
        if e.op == "%":
            return a % b if b else 0.0
        return {"+": a + b, "-": a - b, "*": a * b}[e.op]


def _symbols(e: Any):
    if isinstance(e, M.InputRef):
        yield ("input", e.symbol.name)
    elif isinstance(e, M.OutputRef):
        yield ("output", e.symbol.name)
    for name in ("operand", "left", "right", "condition", "then", "orelse"):
        child = getattr(e, name, None)
        if child is not None:
            yield from _symbols(child)


def _refusals(e: Any) -> list[dict]:
    out = []
    if isinstance(e, M.InputRef) and e.args:
        out.append(_problem(f"input function `{e.symbol.name}` is computed inside the engine and has no value "
                            "for a breakpoint", e.span.col, e.span.end_col))
    elif isinstance(e, M.ParameterRef):
        out.append(_problem(f"`@{e.param.name}` is a parameter of an option, which a breakpoint is not in",
                            e.span.col, e.span.end_col))
    elif isinstance(e, M.BuiltinRef):
        out.append(_problem(f"`{e.builtin.value}` belongs to an option, which a breakpoint is not in",
                            e.span.col, e.span.end_col))
    for name in ("operand", "left", "right", "condition", "then", "orelse"):
        child = getattr(e, name, None)
        if child is not None:
            out += _refusals(child)
    for arg in getattr(e, "args", ()) or ():
        out += _refusals(arg.value)
    return out


def compile_condition(agents_file: Path, text: str, enumerations: dict[str, list[tuple[str, int]]]) -> Condition:
    """Check `text` against the behavior of `agents_file` (raises ConditionError)."""
    if not text.strip():
        raise ConditionError([_problem("the condition is empty")])
    if "\n" in text or "\r" in text or len(text) > MAX_CONDITION:
        raise ConditionError([_problem(f"a condition is one line of at most {MAX_CONDITION} characters")])
    agents_file = Path(agents_file).resolve()
    scratch = agents_file.parent / _FILE
    workspace = Workspace(agents_file)
    # After the agents file's last include: includes come first in it, and a file sees the
    # declarations of the files included before it. Diagnostics of its own lines are not looked at.
    source = agents_file.read_text(encoding="utf-8")
    last = max((m.end() for m in _INCLUDE.finditer(source)), default=0)
    workspace.set_buffer(agents_file, f'{source[:last]}\ninclude "{_FILE}";\n{source[last:]}')
    workspace.set_buffer(scratch, _BEFORE + text + _AFTER)
    result = workspace.analyze()
    def where(span) -> tuple[int, int | None]:
        if span.line == _LINE:
            return span.col, span.end_col if span.end_line == _LINE else len(text) + 1
        return (len(text) + 1, None) if span.line > _LINE else (1, None)   # after it: at its end

    problems = [_problem(d.message + "".join(f" ({h})" for h in d.hints), *where(d.span))
                for d in result.diagnostics
                if d.is_error and d.span is not None and Path(d.span.file).resolve() == scratch]
    if problems:
        raise ConditionError(problems)
    option = result.model.options.get(_OPTION) if result.model else None
    decision = option.states[0].decision if option is not None and option.states else None
    if not isinstance(decision, M.IfNode):
        raise ConditionError([_problem("not a condition")])
    expr = decision.condition
    if expr.type is None or expr.type.kind is not M.TypeKind.BOOLEAN:
        raise ConditionError([_problem("a breakpoint's condition must be boolean", 1, len(text) + 1)])
    refused = _refusals(expr)
    if refused:
        raise ConditionError(refused)
    return Condition(text, expr, enumerations)
