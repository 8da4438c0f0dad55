"""The decision of a state node by node, in the engine's order: the one mapping between a decision
tree's source, its graph nodes and the leaf numbers the engine reports.

A state decides with the option's common decision tree first; the state's own tree is the missing
final `else` of the common chain (language spec 4.4); a state without a decision block stays
(4.3). The intermediate code copies the common tree in front of every state's tree, and the
engine numbers the leaves of that copy in pre-order (`decision_leaf`, docs/engine-trace.md).
`state_decision` walks this once and gives one `DecisionNode` per node, in the same pre-order;
the IC back end, the decision-tree graph, the pseudo code and the run view's "why" read it.

Node ids are paths from the root: `c` is the root of the common tree, `s` the root of the state's
own tree (wherever the common chain ends), then `t` / `e` for each then / else branch taken
(`cte`, `st`, ...). An id depends only on the node's place in its tree, so edits elsewhere (other
states, other options, other branches' subtrees) keep it.
"""
from __future__ import annotations

from enum import Enum
from typing import NamedTuple

from ..source import Span
from . import model as M

__all__ = ["COMMON_ROOT", "OWN_ROOT", "DecisionNodeKind", "DecisionNode", "StateDecision", "state_decision", "leaf_id"]

COMMON_ROOT = "c"
"""The id of the root of the common decision tree."""
OWN_ROOT = "s"
"""The id of the root of the state's own tree."""


class DecisionNodeKind(Enum):
    CONDITION = "condition"   # an `if`: two branches
    LEAF = "leaf"             # a `goto` or `stay`


class DecisionNode(NamedTuple):
    """One node of a state's decision.

    `parent` is the id of the condition whose branch this node is (None for the root) and
    `branch` which branch: True the then ("yes"), False the else ("no"). Leaves have the engine's
    `leaf_index` and the `target` state (the state itself for `stay`; None for a `goto` whose
    state does not exist). An `implicit` leaf is not written in the source: the `stay` of a state
    without a decision block (its span is the state's name), or of an `if` missing its `else`
    (only in a behavior with errors; its span is the `if`'s).
    """
    id: str
    kind: DecisionNodeKind
    node: M.IfNode | M.Transition
    span: Span
    common: bool
    parent: str | None
    branch: bool | None
    leaf_index: int | None = None
    target: M.State | None = None
    implicit: bool = False

    @property
    def is_leaf(self) -> bool:
        return self.kind is DecisionNodeKind.LEAF


class StateDecision:
    """The decision of one state of an option: its nodes in the engine's (pre-)order, with look-ups
    by leaf index, by id and by source offset."""

    def __init__(self, option: M.Option, state: M.State, nodes: list[DecisionNode]) -> None:
        self.option = option
        self.state = state
        self.nodes: tuple[DecisionNode, ...] = tuple(nodes)
        self.leaves: tuple[DecisionNode, ...] = tuple(n for n in nodes if n.is_leaf)
        self._by_id: dict[str, DecisionNode] = {}
        self._children: dict[str, list[DecisionNode]] = {}
        for n in nodes:
            self._by_id.setdefault(n.id, n)
            if n.parent is not None:
                self._children.setdefault(n.parent, []).append(n)

    @property
    def root(self) -> DecisionNode:
        return self.nodes[0]

    def node(self, node_id: str) -> DecisionNode | None:
        """The node with this id, or None."""
        return self._by_id.get(node_id)

    def leaf(self, index: int) -> DecisionNode | None:
        """The leaf the engine reports as `decision_leaf` `index`, or None."""
        return self.leaves[index] if 0 <= index < len(self.leaves) else None

    def branches(self, node: DecisionNode) -> tuple[DecisionNode, ...]:
        """The then and the else node of a condition (nothing for a leaf)."""
        return tuple(self._children.get(node.id, ()))

    def path_to(self, node: DecisionNode) -> list[tuple[DecisionNode, bool]]:
        """The conditions from the root down to `node`, each with the branch taken (True: then)."""
        steps: list[tuple[DecisionNode, bool]] = []
        while node.parent is not None:
            parent = self._by_id[node.parent]
            steps.append((parent, bool(node.branch)))
            node = parent
        steps.reverse()
        return steps

    def node_at(self, offset: int) -> DecisionNode | None:
        """The innermost node whose span contains the source offset (end inclusive), or None."""
        best = None
        for n in self.nodes:
            if not n.implicit and n.span.start <= offset <= n.span.end and (
                    best is None or n.span.end - n.span.start < best.span.end - best.span.start):
                best = n
        return best


def state_decision(option: M.Option, state: M.State) -> StateDecision:
    """The decision of `state` of `option`, walked once in the engine's order (module docstring)."""
    nodes: list[DecisionNode] = []
    leaves = 0

    def leaf(transition: M.Transition, node_id: str, common: bool, parent: str | None, branch: bool | None,
             span: Span | None = None, implicit: bool = False) -> None:
        nonlocal leaves
        target = state if transition.stay else transition.target
        nodes.append(DecisionNode(node_id, DecisionNodeKind.LEAF, transition, span or transition.span, common,
                                  parent, branch, leaves, target, implicit))
        leaves += 1

    def tree(node: M.DecisionTree, node_id: str, common: bool, parent: str | None, branch: bool | None,
             tail) -> None:
        if isinstance(node, M.Transition):
            leaf(node, node_id, common, parent, branch)
            return
        nodes.append(DecisionNode(node_id, DecisionNodeKind.CONDITION, node, node.span, common, parent, branch))
        tree(node.then, node_id + "t", common, node_id, True, None)
        if node.orelse is not None:
            tree(node.orelse, node_id + "e", common, node_id, False, tail)
        elif tail is not None:
            tail(node_id)          # the end of the common chain: the state's own tree
        else:                      # an `if` without `else` (a behavior with errors): the engine stays
            leaf(M.Transition(state, True, node.span), node_id + "e", common, node_id, False, implicit=True)

    def own(parent: str | None) -> None:
        branch = False if parent is not None else None
        if state.decision is None:
            leaf(M.Transition(state, True, state.name_span), OWN_ROOT, False, parent, branch, implicit=True)
        else:
            tree(state.decision, OWN_ROOT, False, parent, branch, None)

    if option.common_decision is not None:
        tree(option.common_decision, COMMON_ROOT, True, None, None, own)
    else:
        own(None)
    return StateDecision(option, state, nodes)


def leaf_id(model: M.Model, option_name: str, state_name: str, index: int) -> str | None:
    """The id of the leaf the engine reported as `decision_leaf` `index` for the decision `option_name`
    made in `state_name`, or None when the Model has no such option, state or leaf."""
    option = model.options.get(option_name)
    state = option.state(state_name) if option is not None else None
    if state is None:
        return None
    found = state_decision(option, state).leaf(index)
    return found.id if found is not None else None
