"""Checks over the whole Model that the reference does not make (language spec 4.5, 7.3):
option call cycles, unreachable options and states, decision branches that can never be taken, and
input functions called inside their own parameters.
"""
from __future__ import annotations

from .. import diagnostics as D
from ..diagnostics import Diagnostic
from . import model as M


def check_model(model: M.Model) -> list[Diagnostic]:
    """All checks: `check_graph` plus `check_option` for every option."""
    diags = check_graph(model)
    for option in model.options.values():
        diags.extend(check_option(option))
    return diags


def check_graph(model: M.Model) -> list[Diagnostic]:
    """Checks of the option graph as a whole: call cycles and options no agent reaches."""
    diags: list[Diagnostic] = []
    _call_cycles(model, diags)
    _unreachable_options(model, diags)
    return diags


def check_option(option: M.Option) -> list[Diagnostic]:
    """Checks inside one option: unreachable states, dead decision branches and input functions
    called inside their own parameters."""
    diags: list[Diagnostic] = []
    _unreachable_states(option, diags)
    _dead_branches(option, diags)
    _nested_input_calls(option, diags)
    return diags


def _callees(option: M.Option) -> list[M.OptionCall]:
    return [c for c in option.calls() if isinstance(c, M.OptionCall)]


def _reachable(model: M.Model) -> set[str]:
    seen: set[str] = set()
    stack = [a.root.name for a in model.agents if a.root is not None]
    while stack:
        name = stack.pop()
        if name in seen:
            continue
        seen.add(name)
        stack.extend(c.option.name for c in _callees(model.options[name]))
    return seen


def _call_cycles(model: M.Model, diags: list[Diagnostic]) -> None:
    """Report each elementary cycle once, at the call that closes it (DFS over options in order)."""
    reachable = _reachable(model)
    color: dict[str, int] = {}   # 1: on the DFS path, 2: finished
    path: list[str] = []

    def visit(option: M.Option) -> None:
        color[option.name] = 1
        path.append(option.name)
        for call in _callees(option):
            target = call.option.name
            if color.get(target) == 1:
                chain = path[path.index(target):] + [target]
                text = " -> ".join(chain)
                if target in reachable:
                    diags.append(D.error(D.CALL_CYCLE, f"options call each other in a cycle: {text}", call.span,
                                         "the engine refuses to load a behavior whose option graph has a cycle"))
                else:
                    diags.append(D.warning(D.CALL_CYCLE, f"options call each other in a cycle: {text}", call.span,
                                           "no agent reaches this cycle yet; the engine would refuse it"))
            elif target not in color:
                visit(model.option_of(call))
        path.pop()
        color[option.name] = 2

    for option in model.options.values():
        if option.name not in color:
            visit(option)


def _unreachable_options(model: M.Model, diags: list[Diagnostic]) -> None:
    if not model.agents:
        return
    reachable = _reachable(model)
    for option in model.options.values():
        if option.name not in reachable:
            diags.append(D.warning(D.UNREACHABLE_OPTION, f"no agent reaches option `{option.name}`", option.name_span,
                                   "call it from a reachable option or make it an agent's root"))


def _unreachable_states(option: M.Option, diags: list[Diagnostic]) -> None:
    initial = option.initial_state
    if initial is None:
        return
    every = list(M.transitions(option.common_decision))
    for state in option.states:
        every.extend(M.transitions(state.decision))
    if any(t.target is None and not t.stay for t in every):
        return  # a `goto` to an unknown state was reported; where it should lead is unknown
    common_targets = [t.target for t in M.transitions(option.common_decision) if t.target is not None]
    seen = {initial.name}
    stack = [initial]
    while stack:
        state = stack.pop()
        targets = common_targets + [t.target for t in M.transitions(state.decision) if t.target is not None]
        for target in targets:
            if target.name not in seen:
                seen.add(target.name)
                stack.append(target)
    for state in option.states:
        if state.name not in seen:
            diags.append(D.warning(D.UNREACHABLE_STATE, f"state `{state.name}` of option `{option.name}` can never "
                                   "be reached", state.name_span,
                                   f"no transition from the initial state `{initial.name}` leads here"))


def _constant_value(expr) -> bool | None:
    if isinstance(expr, M.BooleanLiteral):
        return expr.value
    if isinstance(expr, M.Not):
        inner = _constant_value(expr.operand)
        return None if inner is None else not inner
    return None


# What identifies each kind of expression, besides its operands (`_expression_key`).
_KEY_PARTS = {
    M.DecimalLiteral: lambda e: e.value,
    M.BooleanLiteral: lambda e: e.value,
    M.ConstantRef: lambda e: e.constant.name,
    M.OutputRef: lambda e: e.symbol.name,
    M.ParameterRef: lambda e: e.param.qualified,
    M.ElementRef: lambda e: e.element.qualified,
    M.BuiltinRef: lambda e: e.builtin,
    M.Arithmetic: lambda e: e.op,
    M.Comparison: lambda e: e.op,
    M.Logical: lambda e: e.op,
}


def _expression_key(expr) -> tuple:
    """A structural key of an expression, to recognise a condition repeated in an else-if chain."""
    kind = type(expr)
    if kind is M.InputRef:
        return (kind, expr.symbol.name, *((a.param.name, _expression_key(a.value)) for a in expr.args))
    if kind is M.InvalidExpr:
        return (kind, id(expr))  # an expression that did not resolve equals no other
    part = _KEY_PARTS.get(kind)
    head = (kind,) if part is None else (kind, part(expr))
    return head + tuple(_expression_key(sub) for sub in M.subexpressions(expr))


def _dead_branches(option: M.Option, diags: list[Diagnostic]) -> None:
    def visit(tree, earlier: list[tuple]) -> None:
        if not isinstance(tree, M.IfNode):
            return
        value = _constant_value(tree.condition)
        key = _expression_key(tree.condition)
        if value is True and tree.orelse is not None:
            diags.append(D.warning(D.DEAD_BRANCH, "the `else` branch can never be taken: the condition is always true",
                                   tree.orelse.span if hasattr(tree.orelse, "span") else tree.span))
        elif value is False:
            diags.append(D.warning(D.DEAD_BRANCH, "this branch can never be taken: the condition is always false",
                                   tree.condition.span))
        elif key in earlier:
            diags.append(D.warning(D.DEAD_BRANCH, "this condition was already tested earlier in the same "
                                   "else-if chain, so its branch can never be taken", tree.condition.span))
        visit(tree.then, [])
        visit(tree.orelse, earlier + [key])

    visit(option.common_decision, [])
    for state in option.states:
        visit(state.decision, [])


def _option_expressions(option: M.Option):
    """Every expression written in the option: conditions, assigned values, call arguments."""
    for tree in [option.common_decision, *(state.decision for state in option.states)]:
        yield from (node.condition for node in M.decision_nodes(tree))
    for action in option.common_action + [a for s in option.states for a in s.actions]:
        if isinstance(action, M.Assign):
            yield action.value
        else:
            yield from (a.value for a in action.args)


def _evaluation_order(params: list[M.Parameter]) -> list[M.Parameter]:
    """The order in which the engine evaluates and writes parameters: decimal ones first, then
    booleans, then enumerated ones, each in declaration order (docs/engine.md 6.1)."""
    group = {M.DECIMAL: 0, M.BOOLEAN: 1}
    return sorted(params, key=lambda p: group.get(p.type, 2))  # stable: declaration order within a group


def _nested_input_calls(option: M.Option, diags: list[Diagnostic]) -> None:
    """An input function called in the value of its own parameter p: that inner call writes all
    of the function's parameters, so the outer call sees the inner call's values of those
    written before p (both engines do so)."""
    for expr in _option_expressions(option):
        for ref in M.walk_expression(expr):
            if not isinstance(ref, M.InputRef) or not ref.args:
                continue
            order = _evaluation_order(ref.symbol.params)
            for arg in ref.args:
                earlier = order[:order.index(arg.param)] if arg.param in order else []
                if not earlier:
                    continue
                for inner in M.walk_expression(arg.value):
                    if isinstance(inner, M.InputRef) and inner.symbol is ref.symbol:
                        names = ", ".join(f"`{p.name}`" for p in earlier)
                        diags.append(D.warning(
                            D.NESTED_SAME_INPUT,
                            f"`{ref.symbol.name}` is called again in the value of its parameter `{arg.param.name}`: "
                            f"that call writes all of its parameters, so the outer call gets the inner call's {names}, "
                            f"not the value given here", inner.span,
                            f"parameters are written as they are evaluated ({names} before `{arg.param.name}`), "
                            "in the reference engine too; compute the inner value in an earlier action, or pass "
                            "it in a parameter that is evaluated first"))
                        break
