""""Why": the path through an option's decision tree that fired in the last frame.

The engine reports, for every option it ran, which leaf of the decision tree fired
(`decision_leaf`: leaves numbered in pre-order over the state's tree with the common decision's
copy first, the tree of the state active before the decision). In an if / else-if tree the path
to a leaf is fixed, and so is the value of every condition on it: true where the path takes the
"yes" branch, false where it takes "no". This module walks the compiled behavior's Model the way
the decision-tree graph is built (`graphs.decision_tree_dot`, whose node ids it returns) and adds
the values, in this frame, of the symbols and parameters the conditions on the path read: input
symbols as the engine got them, output symbols as it left them, the option's parameters.
Input functions with parameters are computed inside the engine and are not reported by it.
"""
from __future__ import annotations

from typing import Any, Iterator

from xabsl.compiler import model as M
from xabsl.compiler.graphs import expression_text


def _steps(option: M.Option, state: M.State, leaf: int) -> tuple[list[tuple[str, M.IfNode, bool]], str, M.Transition] | None:
    """[(node path, condition node, value)], the leaf's path and transition of leaf `leaf`."""
    count = 0
    found = None

    def walk(tree: M.DecisionTree, path: str, steps: list, tail) -> None:
        nonlocal count, found
        if found is not None:
            return
        if isinstance(tree, M.Transition):
            if count == leaf:
                found = (steps, path, tree)
            count += 1
            return
        walk(tree.then, path + "t", steps + [(path, tree, True)], None)
        if tree.orelse is not None:
            walk(tree.orelse, path + "e", steps + [(path, tree, False)], tail)
        elif tail is not None:
            tail(steps + [(path, tree, False)])

    def own(steps: list) -> None:
        if state.decision is None:
            walk(M.Transition(state, True, state.span), "s", steps, None)
        else:
            walk(state.decision, "s", steps, None)

    if option.common_decision is not None:
        walk(option.common_decision, "c", [], own)
    else:
        own([])
    return found


def _reads(expr: Any) -> Iterator[Any]:
    """The symbol, parameter and built-in references of an expression, left to right."""
    if isinstance(expr, (M.InputRef, M.OutputRef, M.ParameterRef, M.BuiltinRef)):
        yield expr
        for arg in getattr(expr, "args", ()):
            yield from _reads(arg.value)
        return
    for name in ("operand", "left", "right", "condition", "then", "orelse"):
        child = getattr(expr, name, None)
        if child is not None:
            yield from _reads(child)


def _shown(ref: M.InputRef | M.OutputRef, value: Any, enumerations: dict[str, list[tuple[str, int]]]) -> Any:
    """An enumerated symbol's value as its element's name, by the values the engine was given
    (`enumerations`: name -> [(qualified element, value)], `CompiledBehavior.enumerations`)."""
    name = ref.symbol.type.enum_name
    if value is None or name not in enumerations:
        return value
    for element, v in enumerations[name]:
        if v == value:
            return element[len(name) + 1:] if element.startswith(name + ".") else element
    return value


def decision_path(model: M.Model, option_name: str, node: Any, values: dict[str, Any],
                  enumerations: dict[str, list[tuple[str, int]]]) -> dict | None:
    """The why of one activation-tree node of `option_name` (an `ActivationNode`): {option,
    state (whose tree was run), target, leaf (graph node id), steps: [{node, line, condition,
    description, value, reads: {name: value or null}}]}; `values` maps `in:NAME` / `out:NAME` to
    this frame's symbol values, shown by `enumerations` for enumerated ones. None when the Model does not have that option, state or leaf."""
    option = model.options.get(option_name)
    state = option.state(node.previous_state) if option is not None else None
    if state is None or node.decision_leaf < 0:
        return None
    found = _steps(option, state, node.decision_leaf)
    if found is None:
        return None
    steps, leaf_path, transition = found
    prefix = f"dt_{state.name}_"
    out = []
    for path, ifnode, value in steps:
        reads: dict[str, Any] = {}
        for ref in _reads(ifnode.condition):
            if isinstance(ref, M.InputRef):
                name = ref.symbol.name
                reads[name] = _shown(ref, values.get(f"in:{name}"), enumerations) if not ref.args else None
            elif isinstance(ref, M.OutputRef):
                reads[ref.symbol.name] = _shown(ref, values.get(f"out:{ref.symbol.name}"), enumerations)
            elif isinstance(ref, M.ParameterRef):
                reads[f"@{ref.param.name}"] = node.parameters.get(ref.param.name)
            elif ref.builtin is M.Builtin.OPTION_TIME:
                reads["option_time"] = node.time
            elif ref.builtin is M.Builtin.STATE_TIME:
                # after a transition the engine reports the new state's time, not the one read
                reads["state_time"] = None if node.transitioned else node.state_time
        out.append({"node": prefix + path, "line": ifnode.condition.span.line, "condition": expression_text(ifnode.condition),
                    "description": ifnode.description, "value": value, "reads": reads})
    target = state.name if transition.stay else (transition.target.name if transition.target else None)
    return {"option": option.name, "state": state.name, "target": target, "chosen": node.decision_target,
            "leaf": prefix + leaf_path, "leaf_line": transition.span.line, "steps": out}
