"""Intermediate-code back end: Model -> IC text, byte-identical to the reference compiler.

Implements `spec/intermediate-code.md` (sections 1.3, 3-7) and the canonical forms of the language
spec (5.7): negative literals folded, `-x` as `0 - x`, `&&`/`||` chains merged into one n-ary node
through parentheses, enumerated `!=` as `! c`, constants inlined as their source text, the common
decision copied in front of every state's tree and the common action in front of every state's
actions.

The lowering builds typed nodes (`ic_nodes`); `ic_nodes.print_ic` writes them.

Boolean conditionals (`b = c ? x : y`): the reference compiler emits `q` in boolean context,
which the reference engine cannot load. Our engine accepts `q` there (a superset of the format),
so we emit `q` as the reference does and report warning XB208 at each such expression (unless
the front end has reported it there already).
"""
from __future__ import annotations

import math

from ... import diagnostics as diag
from .. import model as m
from ..decision_paths import StateDecision, state_decision
from . import ic_nodes as n

_DECIMAL_COMPARISON = {"==": "=", "!=": "n", "<": "<", "<=": "l", ">": ">", ">=": "g"}
_ARITHMETIC = {"+": "+", "-": "-", "*": "*", "/": "d", "%": "%"}
_BUILTIN = {
    m.Builtin.STATE_TIME: "s", m.Builtin.OPTION_TIME: "t",
    m.Builtin.ACTION_DONE: "t", m.Builtin.CONFLICT: "x",
}


def format_decimal(x: float) -> str:
    """A decimal literal as the reference compiler prints it (spec 1.3).

    Integral values: the exact integer, no exponent, `-0` as `0`. Otherwise Ruby 1.8's
    `Float#to_s`: `%#.15g`, reformatted with `%#.14e` when the mantissa ends in `.`, then trailing
    zeros of the mantissa removed while a digit precedes them.
    """
    if math.isinf(x):
        return "Infinity" if x > 0 else "-Infinity"
    if math.isnan(x):
        return "NaN"
    if x == math.trunc(x):
        return str(int(x))
    text = "%#.15g" % x
    e = text.find("e")
    if e < 0:
        e = len(text)
    if not text[e - 1].isdigit():
        text = "%#.14e" % x
        e = text.find("e")
        if e < 0:
            e = len(text)
    p = e
    while text[p - 1] == "0" and text[p - 2].isdigit():
        p -= 1
    return text[:p] + text[e:]


def _declaration(letter: str, vtype: m.ValueType, name: str) -> n.Declaration:
    return n.Declaration(letter, vtype.enum_name if letter == "e" else None, name)


class _Lowering:
    """Model -> `ic_nodes.Program`. Warnings go to the list passed in."""

    def __init__(self, diagnostics: list | None) -> None:
        self.diagnostics = diagnostics
        self._expr = {
            m.DecimalLiteral: self._literal, m.BooleanLiteral: self._boolean,
            m.ConstantRef: self._constant, m.InputRef: self._input, m.OutputRef: self._output,
            m.ParameterRef: self._param, m.ElementRef: self._element, m.BuiltinRef: self._builtin,
            m.Not: self._not, m.Negate: self._negate, m.Arithmetic: self._arithmetic,
            m.Comparison: self._comparison, m.Logical: self._logical,
            m.Conditional: self._conditional, m.InvalidExpr: self._invalid,
        }
        # A boolean conditional inside the common decision is lowered once per state: warn once.
        # The front end may have reported XB208 at the same place already: then say nothing more.
        self._warned: set[int] = set()
        self._reported = {d.span for d in diagnostics or () if d.code == diag.BOOLEAN_CONDITIONAL}

    # -- expressions (spec 7)
    def expr(self, e: m.Expr) -> n.Expr:
        return self._expr[type(e)](e)

    def _literal(self, e: m.DecimalLiteral) -> n.Expr:
        return n.Value(format_decimal(e.value))

    def _boolean(self, e: m.BooleanLiteral) -> n.Expr:
        return n.Value("true" if e.value else "false")

    def _constant(self, e: m.ConstantRef) -> n.Expr:
        return n.ConstantValue(e.constant.text)

    def _input(self, e: m.InputRef) -> n.Expr:
        return n.InputValue(e.symbol.name, self.args(e.args))

    def _output(self, e: m.OutputRef) -> n.Expr:
        return n.OutputValue(e.symbol.name)

    def _param(self, e: m.ParameterRef) -> n.Expr:
        return n.OptionParamValue(e.param.qualified)

    def _element(self, e: m.ElementRef) -> n.Expr:
        return n.ElementValue(e.element.qualified)

    def _builtin(self, e: m.BuiltinRef) -> n.Expr:
        return n.Builtin(_BUILTIN[e.builtin])

    def _not(self, e: m.Not) -> n.Expr:
        return n.Negation(self.expr(e.operand))

    def _negate(self, e: m.Negate) -> n.Expr:
        folded = _folded_literal(e)
        if folded is not None:
            return n.Value(format_decimal(folded))
        return n.Binary("-", n.Value("0"), self.expr(e.operand))

    def _arithmetic(self, e: m.Arithmetic) -> n.Expr:
        return n.Binary(_ARITHMETIC[e.op], self.expr(e.left), self.expr(e.right))

    def _comparison(self, e: m.Comparison) -> n.Expr:
        if e.enumerated:
            equal = n.Binary("c", self.expr(e.left), self.expr(e.right))
            return equal if e.op == "==" else n.Negation(equal)
        return n.Binary(_DECIMAL_COMPARISON[e.op], self.expr(e.left), self.expr(e.right))

    def _logical(self, e: m.Logical) -> n.Expr:
        operands: list[m.Expr] = []
        _flatten(e, e.op, operands)
        return n.Junction("&" if e.op == "&&" else "|", tuple(self.expr(o) for o in operands))

    def _conditional(self, e: m.Conditional) -> n.Expr:
        if e.type is not None and e.type.kind is m.TypeKind.BOOLEAN and id(e) not in self._warned:
            self._warned.add(id(e))
            if self.diagnostics is not None and e.span not in self._reported:
                self.diagnostics.append(diag.warning(
                    diag.BOOLEAN_CONDITIONAL,
                    "boolean `?:` written as `q` in boolean context: our engine loads it, "
                    "the reference engine does not",
                    e.span,
                    "for the reference engine write `c && a || !c && b`"))
        return n.Choice(self.expr(e.condition), self.expr(e.then), self.expr(e.orelse))

    def _invalid(self, e: m.InvalidExpr) -> n.Expr:
        raise ValueError(f"invalid expression at {e.span.file}:{e.span.line}:{e.span.col}: "
                         "the back end runs only on a Model without errors")

    def args(self, args: list[m.Argument]) -> tuple[n.ParamValue, ...]:
        """A parameter list in call-site order (spec 5)."""
        out = []
        for a in args:
            vtype = a.param.type
            letter = vtype.letter
            out.append(n.ParamValue(letter, vtype.enum_name if letter == "e" else None,
                                    a.param.qualified, self.expr(a.value)))
        return tuple(out)

    # -- actions (spec 4)
    def action(self, a: m.Action) -> n.Action:
        if isinstance(a, m.Assign):
            return n.Assignment(a.symbol.type.letter, a.symbol.name, self.expr(a.value))
        if isinstance(a, m.OptionCall):
            return n.Call("o", a.option.name, self.args(a.args))
        return n.Call("a", a.behavior.name, self.args(a.args))

    # -- decision trees (spec 6)
    def decision(self, decision: StateDecision) -> n.Statement:
        """The tree of a state with the common tree in front (`decision_paths` gives its nodes in
        pre-order: a condition is followed by its then and then its else subtree)."""
        nodes = iter(decision.nodes)

        def build() -> n.Statement:
            node = next(nodes)
            if node.is_leaf:
                return n.Transition(node.target.name)
            condition = self.expr(node.node.condition)
            then = build()
            return n.If(condition, then, build())

        return build()

    def option(self, option: m.Option) -> n.OptionDef:
        heads = []
        bodies = []
        # The common action is the same for every state; lower it once (nodes are immutable).
        common_actions = tuple(self.action(a) for a in option.common_action)
        for state in option.states:
            if state.capacity is not None:
                heads.append(n.StateHead(state.name, "c", state.capacity))
            elif state.synchronized is not None:
                heads.append(n.StateHead(state.name, "s", state.synchronized or "0"))
            else:
                heads.append(n.StateHead(state.name, "n"))
            decision = self.decision(state_decision(option, state))
            actions = common_actions + tuple(self.action(a) for a in state.actions)
            bodies.append(n.StateBody(state.is_target, actions, decision))
        initial = option.initial_state
        return n.OptionDef(tuple(heads), initial.name if initial else "", tuple(bodies))

    # -- the file (spec 3)
    def program(self, model: m.Model) -> n.Program:
        # Case-insensitive order (spec 3.2-3.4). Names equal but for case have no defined
        # reference order (Ruby's sort is unstable); byte order decides, so the output does not
        # depend on declaration order.
        enums = sorted(model.internal_enumerations, key=_sort_key)
        symbols = sorted(model.internal_symbols, key=_sort_key)
        options = sorted(model.options.values(), key=_sort_key)
        return n.Program(
            title=model.title,
            enumerations=tuple(n.EnumerationDecl(e.name, tuple(el.qualified for el in e.elements))
                               for e in enums),
            symbols=tuple(_declaration(s.type.letter, s.type, s.name) for s in symbols),
            options=tuple(n.OptionDecl(o.name, tuple(_declaration(p.type.letter, p.type, p.qualified)
                                                     for p in o.params)) for o in options),
            definitions=tuple(self.option(o) for o in options),
            agents=tuple((a.name, a.root.name if a.root else "") for a in model.agents),
        )


def _sort_key(declaration) -> tuple[str, str]:
    return declaration.name.lower(), declaration.name


def _flatten(e: m.Expr, op: str, out: list[m.Expr]) -> None:
    """Operands of a chain of the same logical operator, in source order (spec 7.2)."""
    while isinstance(e, m.Logical) and e.op == op:
        _flatten(e.left, op, out)
        e = e.right
    out.append(e)


def _folded_literal(e: m.Negate) -> float | None:
    """The value of `-literal` (recursively `- -literal`), or None when the operand is no literal."""
    operand = e.operand
    if isinstance(operand, m.DecimalLiteral):
        return -operand.value
    if isinstance(operand, m.Negate):
        inner = _folded_literal(operand)
        return None if inner is None else -inner
    return None


def lower_ic(model: m.Model, diagnostics: list | None = None) -> n.Program:
    """The typed IC of a Model (without errors); warnings (XB208) are appended to `diagnostics`."""
    return _Lowering(diagnostics).program(model)


def emit_ic(model: m.Model, diagnostics: list | None = None) -> str:
    """The intermediate code of a Model without errors, byte-identical to the reference compiler.

    Returns the text with CR LF line ends; write it without newline translation. Warnings about
    what the reference engine cannot load (XB208) are appended to `diagnostics` when given.
    """
    return n.print_ic(lower_ic(model, diagnostics))
