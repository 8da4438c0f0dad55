""""Why": the path through an option's decision tree that fired in the last frame.

The engine reports, for every option it ran, which leaf of the decision tree fired
(`decision_leaf`: leaves numbered in pre-order over the state's tree with the common decision's
copy first, the tree of the state active before the decision). In an if / else-if tree the path
to a leaf is fixed, and so is the value of every condition on it: true where the path takes the
"yes" branch, false where it takes "no". This module finds the leaf in the decision's mapping
(`decision_paths`, whose ids make the decision-tree graph's node ids, `graphs.decision_node_id`)
and adds the values, in this frame, of the symbols and parameters the conditions on the path
read: input symbols as the engine got them, output symbols as it left them, the option's
parameters.
Input functions with parameters are computed inside the engine and are not reported by it.
"""
from __future__ import annotations

from typing import Any, Iterator

from xabsl.compiler import model as M
from xabsl.compiler.decision_paths import state_decision
from xabsl.compiler.graphs import decision_edge_id, decision_graph_id, decision_node_id, expression_text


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
    description, value, reads: {name: value or null}}], graph (the id of that state's decision-tree
    graph), edges (the ids of the graph's edges on the path)}; `values` maps `in:NAME` / `out:NAME` to
    this frame's symbol values, shown by `enumerations` for enumerated ones. None when the Model does not have that option, state or leaf."""
    option = model.options.get(option_name)
    state = option.state(node.previous_state) if option is not None else None
    if state is None or node.decision_leaf < 0:
        return None
    decision = state_decision(option, state)
    leaf = decision.leaf(node.decision_leaf)
    if leaf is None:
        return None
    out = []
    for step, value in decision.path_to(leaf):
        ifnode = step.node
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
        out.append({"node": decision_node_id(state.name, step.id), "line": ifnode.condition.span.line, "condition": expression_text(ifnode.condition),
                    "description": ifnode.description, "value": value, "reads": reads})
    ids = [step["node"] for step in out] + [decision_node_id(state.name, leaf.id)]
    return {"option": option.name, "state": state.name, "target": leaf.target.name if leaf.target else None,
            "chosen": node.decision_target, "leaf": ids[-1], "leaf_line": leaf.span.line, "steps": out,
            "graph": decision_graph_id(state.name),
            "edges": [decision_edge_id(a, b) for a, b in zip(ids, ids[1:])]}
