"""What each node of the graphs the IDE shows stands for, sent with every graph: node id -> {kind,
name, span} and, for decision-tree nodes, the decision mapping's record (`decision_paths`). The
browser resolves clicks, highlights and breakpoints with it and never takes node ids apart."""
from __future__ import annotations

from typing import Callable

from xabsl.compiler import graphs as G
from xabsl.compiler import model as M


def _node_json(node: G.GraphNode, span_json: Callable) -> dict:
    out = {"kind": node.kind.value, "name": node.name, "span": span_json(node.span)}
    if node.target is not None:
        out["target"] = node.target
    record = node.decision
    if record is not None:
        target = record.target.name if record.is_leaf and record.target is not None else None
        out["decision"] = {"id": record.id, "leaf": record.is_leaf, "common": record.common,
                           "implicit": record.implicit, "leaf_index": record.leaf_index, "target": target,
                           "target_node": G.state_node_id(target) if target is not None else None}
    return out


def call_graph_node_map(model: M.Model | None, span_json: Callable) -> dict[str, dict]:
    """The nodes of the agent tree and the call graph, by node id, spans in protocol form."""
    nodes = G.call_graph_nodes(model) if model is not None else {}
    return {node_id: _node_json(node, span_json) for node_id, node in nodes.items()}


def option_node_map(model: M.Model, option: str, decision_state: str | None, span_json: Callable) -> dict[str, dict]:
    """The nodes of `option`'s graph and, when given, of `decision_state`'s decision tree, by node
    id, spans in protocol form."""
    nodes = G.option_graph_nodes(model, option)
    if decision_state is not None:
        nodes.update(G.decision_tree_nodes(model, option, decision_state))
    return {node_id: _node_json(node, span_json) for node_id, node in nodes.items()}
