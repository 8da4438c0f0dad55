"""Typed nodes of the intermediate code and the one printer that writes them.

Implements the layout of the intermediate-code spec (sections 3-7 and the grammar of section 9).
The nodes say *what* is written (codes, names, numbers already in their final text); the printer
`print_ic` alone decides *how* (one token group per line, single spaces, CR LF after every line,
the trailing space of enumerated value lines, the blank lines between sections). Nothing else in
the code base concatenates IC text.

Number texts in the nodes are final: the lowering (`ic.py`) formats literals (spec 1.3) before
building nodes, so the printer never looks at values.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Union

# The line terminator of every IC line, the last one included (spec 1.1).
NL = "\r\n"


# ---- expressions (spec 7) ----------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class Value:
    """`v <text>`: a decimal literal (normalized text) or a boolean literal (`true`/`false`)."""
    text: str


@dataclass(frozen=True, slots=True)
class ElementValue:
    """`v <enum>.<element>␠`: an enumerated literal; the trailing space is part of the format."""
    qualified: str


@dataclass(frozen=True, slots=True)
class ConstantValue:
    """`c <text>`: an inlined constant, its source text unchanged (spec 1.3)."""
    text: str


@dataclass(frozen=True, slots=True)
class InputValue:
    """`i <symbol>` then a parameter list (always with its count line)."""
    symbol: str
    args: tuple["ParamValue", ...]


@dataclass(frozen=True, slots=True)
class OutputValue:
    """`o <symbol>`: the value of an output or internal symbol."""
    symbol: str


@dataclass(frozen=True, slots=True)
class OptionParamValue:
    """`p <option>.<param>`: a parameter of the option that contains the expression."""
    qualified: str


@dataclass(frozen=True, slots=True)
class Builtin:
    """A built-in without operands: `s` state_time, `t` option_time / action_done, `x` conflict."""
    code: str


@dataclass(frozen=True, slots=True)
class Binary:
    """A two-operand operator, code first: `+ - * d %` (decimal), `= n < l > g` (decimal
    comparison), `c` (enumerated equality)."""
    code: str
    left: "Expr"
    right: "Expr"


@dataclass(frozen=True, slots=True)
class Junction:
    """`& N` / `| N` then N boolean operands (N >= 2)."""
    code: str
    operands: tuple["Expr", ...]


@dataclass(frozen=True, slots=True)
class Negation:
    """`!` then one boolean operand."""
    operand: "Expr"


@dataclass(frozen=True, slots=True)
class Choice:
    """`q` then the condition and the two branches (`c ? a : b`)."""
    condition: "Expr"
    then: "Expr"
    orelse: "Expr"


Expr = Union[Value, ElementValue, ConstantValue, InputValue, OutputValue, OptionParamValue,
             Builtin, Binary, Junction, Negation, Choice]


@dataclass(frozen=True, slots=True)
class ParamValue:
    """One entry of a parameter list (spec 5): `d|b <name>` or `e <enum> <name>`, then the value."""
    letter: str
    enum: str | None          # only for `e`
    name: str                 # fully qualified parameter name
    value: Expr


# ---- actions and statements (spec 4, 6) --------------------------------------------------------

@dataclass(frozen=True, slots=True)
class Call:
    """`o <option>` / `a <basic-behavior>` then a parameter list."""
    code: str
    name: str
    args: tuple[ParamValue, ...]


@dataclass(frozen=True, slots=True)
class Assignment:
    """`d|b|e <symbol>` then the expression."""
    letter: str
    symbol: str
    value: Expr


Action = Union[Call, Assignment]


@dataclass(frozen=True, slots=True)
class Transition:
    """`t <state>`."""
    state: str


@dataclass(frozen=True, slots=True)
class If:
    """`i` then condition, then-statement, else-statement."""
    condition: Expr
    then: "Statement"
    orelse: "Statement"


Statement = Union[Transition, If]


# ---- declarations and the file (spec 3) --------------------------------------------------------

@dataclass(frozen=True, slots=True)
class Declaration:
    """A typed name in a declaration list: `d <name>`, `b <name>` or `e <enum> <name>`."""
    letter: str
    enum: str | None
    name: str


@dataclass(frozen=True, slots=True)
class EnumerationDecl:
    """An internal enumeration: name and fully qualified element names."""
    name: str
    elements: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class OptionDecl:
    name: str
    params: tuple[Declaration, ...]


@dataclass(frozen=True, slots=True)
class StateHead:
    """A state list entry: name and cooperation code (`n`, `c N`, `s N`; N as source text)."""
    name: str
    coop: str
    number: str | None = None


@dataclass(frozen=True, slots=True)
class StateBody:
    target: bool
    actions: tuple[Action, ...]
    decision: Statement


@dataclass(frozen=True, slots=True)
class OptionDef:
    states: tuple[StateHead, ...]
    initial: str
    bodies: tuple[StateBody, ...]  # same order as `states`


@dataclass(frozen=True, slots=True)
class Program:
    """A whole IC file. Lists are in output order already (sorting is the lowering's job)."""
    title: str
    enumerations: tuple[EnumerationDecl, ...]
    symbols: tuple[Declaration, ...]
    options: tuple[OptionDecl, ...]
    definitions: tuple[OptionDef, ...]   # same order as `options`
    agents: tuple[tuple[str, str], ...]  # (agent, root option) in source order


# ---- the printer -------------------------------------------------------------------------------

def _declaration(d: Declaration) -> str:
    return f"e {d.enum} {d.name}" if d.letter == "e" else f"{d.letter} {d.name}"


class _Printer:
    """Collects lines (without terminator); `text()` joins them with CR LF."""

    __slots__ = ("lines", "_expr")

    def __init__(self) -> None:
        self.lines: list[str] = []
        # ORDER IC-EXPR: one writer per expression node type.
        self._expr = {
            Value: self._value, ElementValue: self._element, ConstantValue: self._constant,
            InputValue: self._input, OutputValue: self._output, OptionParamValue: self._param,
            Builtin: self._builtin, Binary: self._binary, Junction: self._junction,
            Negation: self._negation, Choice: self._choice,
        }

    def text(self) -> str:
        return NL.join(self.lines) + NL

    # expressions
    def expr(self, e: Expr) -> None:
        self._expr[type(e)](e)

    def _value(self, e: Value) -> None:
        self.lines.append("v " + e.text)

    def _element(self, e: ElementValue) -> None:
        self.lines.append("v " + e.qualified + " ")

    def _constant(self, e: ConstantValue) -> None:
        self.lines.append("c " + e.text)

    def _input(self, e: InputValue) -> None:
        self.lines.append("i " + e.symbol)
        self.params(e.args)

    def _output(self, e: OutputValue) -> None:
        self.lines.append("o " + e.symbol)

    def _param(self, e: OptionParamValue) -> None:
        self.lines.append("p " + e.qualified)

    def _builtin(self, e: Builtin) -> None:
        self.lines.append(e.code)

    def _binary(self, e: Binary) -> None:
        self.lines.append(e.code)
        self.expr(e.left)
        self.expr(e.right)

    def _junction(self, e: Junction) -> None:
        self.lines.append(f"{e.code} {len(e.operands)}")
        for operand in e.operands:
            self.expr(operand)

    def _negation(self, e: Negation) -> None:
        self.lines.append("!")
        self.expr(e.operand)

    def _choice(self, e: Choice) -> None:
        self.lines.append("q")
        self.expr(e.condition)
        self.expr(e.then)
        self.expr(e.orelse)

    def params(self, args: tuple[ParamValue, ...]) -> None:
        lines = self.lines
        lines.append(str(len(args)))
        for a in args:
            lines.append(f"e {a.enum} {a.name}" if a.letter == "e" else f"{a.letter} {a.name}")
            self.expr(a.value)

    # actions and statements
    def action(self, a: Action) -> None:
        if isinstance(a, Call):
            self.lines.append(f"{a.code} {a.name}")
            self.params(a.args)
        else:
            self.lines.append(f"{a.letter} {a.symbol}")
            self.expr(a.value)

    def statement(self, s: Statement) -> None:
        while isinstance(s, If):       # the else-chain iteratively: chains can be long
            self.lines.append("i")
            self.expr(s.condition)
            self.statement(s.then)
            s = s.orelse
        self.lines.append("t " + s.state)

    # the file (spec 3)
    def program(self, p: Program) -> None:
        lines = self.lines
        lines.append("// Intermediate code for the agents of " + p.title)
        lines.append("")
        lines.append(str(len(p.enumerations)))
        for e in p.enumerations:
            lines.append(" ".join((e.name, str(len(e.elements))) + e.elements))
        lines.append(str(len(p.symbols)))
        for s in p.symbols:
            lines.append(_declaration(s))
        lines.append("")
        lines.append(str(len(p.options)))
        for o in p.options:
            lines.append(" ".join([o.name, str(len(o.params))] + [_declaration(d) for d in o.params]))
        lines.append("")
        for d in p.definitions:
            lines.append(str(len(d.states)))
            for h in d.states:
                lines.append(f"{h.name} {h.coop}" if h.number is None else f"{h.name} {h.coop} {h.number}")
            lines.append("")
            lines.append(d.initial)
            for body in d.bodies:
                lines.append("1" if body.target else "0")
                lines.append(str(len(body.actions)))
                for a in body.actions:
                    self.action(a)
                self.statement(body.decision)
            lines.extend(("", "", ""))
        lines.append(str(len(p.agents)))
        lines.append(" ".join(f"{agent} {root}" for agent, root in p.agents))


def print_ic(program: Program) -> str:
    """The text of an IC file (CR LF line ends, the last line included)."""
    printer = _Printer()
    printer.program(program)
    return printer.text()
