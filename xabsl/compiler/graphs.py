"""Graph builders: Graphviz DOT for option state machines, decision trees, agent option trees and
the call graph (editor plan, section 2 "Graphs"; language spec sections 4.3-4.5).

Shared by the documentation generator and the editor. Everything here reads only the `Model`.

Conventions (those of the XSL documentation and CABSL):

* states are drawn inside the cluster `cluster_states`; the initial state is an `Mcircle`, a
  target state a `doublecircle`, other states a `circle`;
* a transition edge goes from a state to every other state its decision tree can select;
  the common decision tree is one dashed node "any state" with a dashed edge to each state it
  selects (or, expanded, dashed edges from every state, as the XSL documentation drew it);
* called options (`box`) and basic behaviors (rounded box) are linked nodes.

Stability: DOT is emitted in source order only (states, then callees in order of first call), and
every node carries a stable `id` attribute (`state_<name>`, `option_<name>`, `behavior_<name>`,
`agent_<name>`; decision-tree nodes `dt_<state>_<id>` with the ids of `decision_paths`) that
Graphviz copies to the SVG `<g class="node">` element; `option_graph_nodes`, `decision_tree_nodes`
and `call_graph_nodes` say what each id stands for, so tools never take ids apart. An edit that adds
or removes one state therefore keeps the names and the relative order of all other nodes, and
the layout changes little. A rank hint puts the initial state on top.
"""
from __future__ import annotations

import functools
import re
import textwrap
from dataclasses import dataclass
from enum import Enum
from typing import Callable, Iterable, Iterator

from ..source import Span
from . import model as M
from .decision_paths import OWN_ROOT, DecisionNode, state_decision

__all__ = [
    "Links", "GraphvizMissing", "GraphvizError", "option_graph", "option_graph_dot", "OptionGraph", "GraphElement",
    "COMMON_NODE_ID", "decision_tree_dot", "decision_node_id", "agent_tree_dot",
    "call_graph_dot", "reachable_options", "render_svg", "render_svgs", "expression_text", "dot_quote", "html_escape",
    "state_node_id", "option_node_id", "behavior_node_id", "agent_node_id",
    "GraphNodeKind", "GraphNode", "option_graph_nodes", "decision_tree_nodes", "call_graph_nodes",
    "option_graph_id", "decision_graph_id", "transition_edge_id", "decision_edge_id",
]


# ---- links ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Links:
    """Where graph nodes link to: `str.format` templates or callables, None for no link.

    Templates receive `name` (the node's object name) and, for states, `option`. Examples:
    `Links(option="{name}.html", state="#state-{name}")`. The editor leaves them None and maps
    clicks through the stable node ids instead.
    """
    option: str | Callable[[str], str | None] | None = None
    behavior: str | Callable[[str], str | None] | None = None
    state: str | Callable[[str, str], str | None] | None = None
    agent: str | Callable[[str], str | None] | None = None

    def _resolve(self, template, *names: str, **fields: str) -> str | None:
        if template is None:
            return None
        if callable(template):
            return template(*names)
        return template.format(**fields)

    def option_url(self, name: str) -> str | None:
        """The link of an option node, or None."""
        return self._resolve(self.option, name, name=name)

    def behavior_url(self, name: str) -> str | None:
        """The link of a basic-behavior node, or None."""
        return self._resolve(self.behavior, name, name=name)

    def state_url(self, option: str, name: str) -> str | None:
        """The link of a state node (or decision-tree leaf) of `option`, or None."""
        return self._resolve(self.state, option, name, name=name, option=option)

    def agent_url(self, name: str) -> str | None:
        """The link of an agent node, or None."""
        return self._resolve(self.agent, name, name=name)


NO_LINKS = Links()

LABEL_WIDTH = 32
"""Edge labels are wrapped at this many characters."""


@functools.lru_cache(maxsize=4096)
def _wrapped(label: str) -> str:
    """An edge label broken into lines of LABEL_WIDTH (remembered: the editor draws the same
    labels again after every keystroke, and textwrap is slow)."""
    return textwrap.fill(label, LABEL_WIDTH, break_long_words=False)


# ---- node ids ------------------------------------------------------------------------------------

def state_node_id(name: str) -> str:
    """The node id of a state in an option graph."""
    return f"state_{name}"


def option_node_id(name: str) -> str:
    """The node id of an option in any graph."""
    return f"option_{name}"


def behavior_node_id(name: str) -> str:
    """The node id of a basic behavior in any graph."""
    return f"behavior_{name}"


def agent_node_id(name: str) -> str:
    """The node id of an agent in the agent tree and the call graph."""
    return f"agent_{name}"


# ---- escaping ------------------------------------------------------------------------------------

def dot_quote(text: str) -> str:
    """A DOT double-quoted string: backslashes and quotes escaped, line breaks as `\\n`."""
    text = text.replace("\\", "\\\\").replace('"', '\\"')
    text = text.replace("\r\n", "\n").replace("\r", "\n").replace("\n", "\\n")
    return f'"{text}"'


def html_escape(text: str) -> str:
    """Escape text for a Graphviz HTML-like label (`&`, `<`, `>`, `"`); line breaks become `<BR/>`."""
    text = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")
    return "<BR/>".join(text.replace("\r\n", "\n").split("\n"))


def _attrs(**attrs: str | None) -> str:
    """`[k="v", ...]` in the order given; None values are left out; `label_html` is an HTML label."""
    parts = []
    for key, value in attrs.items():
        if value is None:
            continue
        if key == "label_html":
            parts.append(f"label=<{value}>")
        else:
            parts.append(f"{key}={dot_quote(value)}")
    return f" [{', '.join(parts)}]" if parts else ""


# ---- expressions as text -------------------------------------------------------------------------

# Precedence levels of language spec 5.2 (larger binds weaker); primaries are 0.
_LEVEL_UNARY, _LEVEL_MUL, _LEVEL_ADD, _LEVEL_CMP, _LEVEL_AND, _LEVEL_OR, _LEVEL_COND = range(1, 8)


def _level(expr: M.Expr) -> int:
    if isinstance(expr, (M.Not, M.Negate)):
        return _LEVEL_UNARY
    if isinstance(expr, M.Arithmetic):
        return _LEVEL_MUL if expr.op in ("*", "/", "%") else _LEVEL_ADD
    if isinstance(expr, M.Comparison):
        return _LEVEL_CMP
    if isinstance(expr, M.Logical):
        return _LEVEL_AND if expr.op == "&&" else _LEVEL_OR
    if isinstance(expr, M.Conditional):
        return _LEVEL_COND
    return 0


Decorate = Callable[[object, str], str]
"""`decorate(referenced_object, text) -> markup` for names; `escape(text)` for everything else."""


def expression_text(expr: M.Expr, decorate: Decorate | None = None,
                    escape: Callable[[str], str] | None = None) -> str:
    """An expression as XABSL source text, with the parentheses its precedence needs.

    `decorate(obj, name)` may wrap every name that refers to a declaration (the `InputSymbol`,
    `OutputSymbol`, `Constant`, `Parameter`, `EnumElement` or `Builtin`); `escape` is applied
    to all other text (operators, literals). Both default to the identity, giving plain text.
    The documentation generator uses them to turn names into links.
    """
    esc = escape or (lambda s: s)
    deco = decorate or (lambda obj, text: esc(text))

    def wrap(sub: M.Expr, parens: bool) -> str:
        text = go(sub)
        return f"{esc('(')}{text}{esc(')')}" if parens else text

    def args(arguments: list[M.Argument]) -> str:
        return esc(", ").join(f"{deco(a.param, a.param.name)}{esc(' = ')}{go(a.value)}"
                              for a in arguments)

    def go(e: M.Expr) -> str:
        if isinstance(e, M.DecimalLiteral):
            return esc(e.text)
        if isinstance(e, M.BooleanLiteral):
            return esc("true" if e.value else "false")
        if isinstance(e, M.ConstantRef):
            return deco(e.constant, e.constant.name)
        if isinstance(e, M.InputRef):
            name = deco(e.symbol, e.symbol.name)
            return f"{name}{esc('(')}{args(e.args)}{esc(')')}" if e.args else name
        if isinstance(e, M.OutputRef):
            return deco(e.symbol, e.symbol.name)
        if isinstance(e, M.ParameterRef):
            return deco(e.param, "@" + e.param.name)
        if isinstance(e, M.ElementRef):
            return deco(e.element, e.element.name)
        if isinstance(e, M.BuiltinRef):
            return deco(e.builtin, e.builtin.value)
        if isinstance(e, (M.Not, M.Negate)):
            op = "!" if isinstance(e, M.Not) else "-"
            return esc(op) + wrap(e.operand, _level(e.operand) > _LEVEL_UNARY)
        if isinstance(e, (M.Arithmetic, M.Comparison, M.Logical)):
            level = _level(e)
            left_parens = _level(e.left) > level or (level == _LEVEL_CMP and _level(e.left) == level)
            right_parens = _level(e.right) >= level
            return f"{wrap(e.left, left_parens)}{esc(f' {e.op} ')}{wrap(e.right, right_parens)}"
        if isinstance(e, M.Conditional):
            return (f"{wrap(e.condition, _level(e.condition) >= _LEVEL_COND)}{esc(' ? ')}"
                    f"{go(e.then)}{esc(' : ')}{wrap(e.orelse, _level(e.orelse) >= _LEVEL_COND)}")
        return esc("<invalid>")

    return go(expr)


def _condition_label(node: M.IfNode) -> str:
    return node.description or expression_text(node.condition)


# ---- option graph --------------------------------------------------------------------------------

def _require_option(model: M.Model, option_name: str) -> M.Option:
    option = model.options.get(option_name)
    if option is None:
        raise KeyError(f"no option named {option_name!r}")
    return option


def _paths(tree: M.DecisionTree | None, conditions: tuple[M.IfNode, ...] = ()
           ) -> Iterator[tuple[M.Transition, tuple[M.IfNode, ...]]]:
    """Every transition of a tree with the `if` nodes whose then-branch leads to it."""
    if tree is None:
        return
    if isinstance(tree, M.Transition):
        yield tree, conditions
        return
    yield from _paths(tree.then, conditions + (tree,))
    yield from _paths(tree.orelse, conditions)


def _transition_edges(state: M.State, tree: M.DecisionTree | None) -> list[tuple[str, list[str]]]:
    """(target name, labels) for each state the tree can select other than `state`, in order."""
    edges: dict[str, list[str]] = {}
    for transition, conditions in _paths(tree):
        target = transition.target
        if transition.stay or target is None or target is state:
            continue
        labels = edges.setdefault(target.name, [])
        label = " and ".join(_condition_label(c) for c in conditions if _condition_label(c))
        if label and label not in labels:
            labels.append(label)
    return list(edges.items())


def _state_attrs(option: M.Option, state: M.State, links: Links) -> dict[str, str | None]:
    if state.is_initial:
        shape, peripheries = "Mcircle", ("2" if state.is_target else None)
    elif state.is_target:
        shape, peripheries = "doublecircle", None
    else:
        shape, peripheries = "circle", None
    url = links.state_url(option.name, state.name)
    return dict(id=state_node_id(state.name), label=state.name, shape=shape, peripheries=peripheries,
                style="bold" if state.is_initial else None, URL=url,
                tooltip=("initial " if state.is_initial else "") + ("target " if state.is_target else "")
                + "state " + state.name)


COMMON_NODE_ID = "common_decision"
"""The node id of the "any state" node that stands for the common decision in an option graph."""


@dataclass
class GraphElement:
    """One node or edge statement of an option graph: `head` is `"a"` or `"a" -> "b"`."""
    id: str
    head: str
    attrs: dict[str, str | None]
    in_cluster: bool = False


@dataclass
class OptionGraph:
    """An option's state machine before it is written as DOT: elements in drawing order.

    Tools that change the picture (the graph diff colours elements by id) work on this value;
    `option_graph_dot` is `option_graph(...).dot()`."""
    option: str
    cluster_url: str | None
    initial: str | None                       # node id of the initial state (the rank hint)
    elements: list[GraphElement]

    def dot(self) -> str:
        name = self.option
        out = [f"digraph {dot_quote('option_' + name)} {{",
               f"  graph{_attrs(id=option_graph_id(name), rankdir='TB', nodesep='0.4', ranksep='0.5', fontname='Helvetica', fontsize='10', tooltip=name)};",
               f"  node{_attrs(fontname='Helvetica', fontsize='10')};",
               f"  edge{_attrs(fontname='Helvetica', fontsize='9')};",
               "  subgraph cluster_states {",
               f"    graph{_attrs(id='cluster_states', label=name, style='rounded', color='#888888', URL=self.cluster_url)};"]
        out.extend(f"    {e.head}{_attrs(**e.attrs)};" for e in self.elements if e.in_cluster)
        if self.initial is not None:
            # rank hint (inside the cluster, so the state stays in it): the initial state on top
            out.append(f"    {{ rank=min; {dot_quote(self.initial)}; }}")
        out.append("  }")
        out.extend(f"  {e.head}{_attrs(**e.attrs)};" for e in self.elements if not e.in_cluster)
        out.append("}")
        return "\n".join(out) + "\n"


def option_graph_dot(model: M.Model, option_name: str, *, links: Links = NO_LINKS,
                     edge_labels: bool = True, show_calls: bool = True, expand_common: bool = False) -> str:
    """The state machine of an option as DOT; see `option_graph` for what it shows."""
    return option_graph(model, option_name, links=links, edge_labels=edge_labels, show_calls=show_calls,
                        expand_common=expand_common).dot()


def option_graph(model: M.Model, option_name: str, *, links: Links = NO_LINKS,
                 edge_labels: bool = True, show_calls: bool = True, expand_common: bool = False) -> OptionGraph:
    """The state machine of an option.

    States form the cluster `cluster_states` (node ids `state_<name>`); transitions come from the
    state decision trees (solid). The common decision tree is drawn once: a dashed node "any
    state" (`common_decision`) inside the cluster with one dashed edge to each state it can select
    (`common_transition__<target>`); with `expand_common` its transitions are drawn instead from
    every state, as the XSL documentation did (`common_transition_<state>__<target>`). The options
    and basic behaviors a state calls are linked nodes `option_<name>` and `behavior_<name>` with
    edges from the calling states. Edge labels are the descriptions of the conditions leading to
    the transition (or the conditions themselves) unless `edge_labels` is False. Raises KeyError
    for an unknown option.
    """
    option = _require_option(model, option_name)
    elements = [GraphElement(state_node_id(s.name), dot_quote(state_node_id(s.name)),
                             _state_attrs(option, s, links), in_cluster=True) for s in option.states]

    def label_of(labels: list[str]) -> str | None:
        if not edge_labels or not labels:
            return None
        return "\nor ".join(_wrapped(label) for label in labels)

    def edge(src: str, dst: str, edge_id: str, **attrs: str | None) -> GraphElement:
        return GraphElement(edge_id, f"{dot_quote(src)} -> {dot_quote(dst)}", dict(id=edge_id, **attrs))

    common_edges = _transition_edges_common(option)
    if common_edges and not expand_common:
        elements.append(GraphElement(COMMON_NODE_ID, dot_quote(COMMON_NODE_ID), dict(
            id=COMMON_NODE_ID, label="any state", shape="box", style="dashed,rounded", color="#666666",
            tooltip="the common decision: tried first in every state"), in_cluster=True))
    for state in option.states:
        src = state_node_id(state.name)
        for target, labels in _transition_edges(state, state.decision):
            elements.append(edge(src, state_node_id(target), transition_edge_id(state.name, target, False),
                                 label=label_of(labels), **{"class": "transition"}))
        if expand_common:
            for target, labels in common_edges:
                if target != state.name:
                    elements.append(edge(src, state_node_id(target), transition_edge_id(state.name, target, True),
                                         style="dashed", label=label_of(labels), **{"class": "transition common"}))
    if not expand_common:
        for target, labels in common_edges:
            elements.append(edge(COMMON_NODE_ID, state_node_id(target), transition_edge_id(None, target, True),
                                 style="dashed", label=label_of(labels), **{"class": "transition common"}))

    if show_calls:
        callees: dict[str, GraphElement] = {}
        call_edges: dict[str, GraphElement] = {}
        for state in option.states:
            for action in option.actions_of(state):
                if isinstance(action, M.OptionCall):
                    name = action.option.name
                    node = option_node_id(name)
                    attrs = dict(id=node, label=name, shape="box", style="filled", fillcolor="#e8eef8",
                                 URL=links.option_url(name), tooltip="option " + name)
                elif isinstance(action, M.BehaviorCall):
                    name = action.behavior.name
                    node = behavior_node_id(name)
                    attrs = dict(id=node, label=name, shape="box", style="rounded,filled", fillcolor="#f4eee0",
                                 URL=links.behavior_url(name), tooltip="basic behavior " + name)
                else:
                    continue
                callees.setdefault(node, GraphElement(node, dot_quote(node), attrs))
                edge_id = f"call_{state.name}__{node}"
                call_edges.setdefault(edge_id, edge(state_node_id(state.name), node, edge_id, color="#7a8aa8",
                                                    arrowhead="vee", **{"class": "call"}))
        elements.extend(callees.values())
        elements.extend(call_edges.values())
    initial = option.initial_state
    return OptionGraph(option.name, links.option_url(option.name),
                       state_node_id(initial.name) if initial is not None else None, elements)


def _transition_edges_common(option: M.Option) -> list[tuple[str, list[str]]]:
    edges: dict[str, list[str]] = {}
    for transition, conditions in _paths(option.common_decision):
        if transition.target is None:
            continue
        labels = edges.setdefault(transition.target.name, [])
        label = " and ".join(_condition_label(c) for c in conditions if _condition_label(c))
        if label and label not in labels:
            labels.append(label)
    return list(edges.items())


# ---- decision tree -------------------------------------------------------------------------------

def option_graph_id(option_name: str) -> str:
    """The id of an option graph (Graphviz writes it on the SVG's top group)."""
    return "option_graph_" + option_name


def decision_graph_id(state_name: str) -> str:
    """The id of a state's decision-tree graph."""
    return "decision_graph_" + state_name


def transition_edge_id(source: str | None, target: str, common: bool) -> str:
    """The id of a transition edge of an option graph: of a state's own decision, of the common
    decision drawn from "any state" (`source` None), or of the common decision expanded into an
    edge from the state `source`."""
    if not common:
        return f"transition_{source}__{target}"
    return f"common_transition_{source}__{target}" if source is not None else f"common_transition__{target}"


def decision_edge_id(source_node: str, target_node: str) -> str:
    """The id of the edge between two nodes of a decision-tree graph (by their node ids)."""
    return f"{source_node}__{target_node}"


def decision_node_id(state_name: str, path: str) -> str:
    """The node id of the decision-tree node `path` (a `decision_paths` id) of a state."""
    return f"dt_{state_name}_{path}"


def decision_tree_dot(model: M.Model, option_name: str, state_name: str, *, links: Links = NO_LINKS,
                      include_common: bool = True, id_prefix: str | None = None) -> str:
    """The decision tree of a state as DOT: conditions as boxes, transitions as leaves.

    With `include_common` the option's common decision tree comes first (dashed nodes); the
    state's own tree is the missing final `else` of its chain (spec 4.4). Node ids are
    `<id_prefix><id>` with the ids of `decision_paths` (`c` common, `s` state tree, then `t`/`e`
    for then/else), so they are stable under edits elsewhere. The default prefix is `dt_<state>_`
    (`decision_node_id`), which keeps ids unique when several trees share a page.
    Raises KeyError for an unknown option or state.
    """
    option = _require_option(model, option_name)
    state = option.state(state_name)
    if state is None:
        raise KeyError(f"option {option_name!r} has no state {state_name!r}")
    prefix = decision_node_id(state.name, "") if id_prefix is None else id_prefix
    out = [f"digraph {dot_quote('decision_' + option.name + '_' + state.name)} {{",
           f"  graph{_attrs(id=decision_graph_id(state.name), rankdir='TB', nodesep='0.3', ranksep='0.35', fontname='Helvetica', fontsize='10')};",
           f"  node{_attrs(fontname='Helvetica', fontsize='10')};",
           f"  edge{_attrs(fontname='Helvetica', fontsize='9')};"]
    nodes: list[str] = []
    edges: list[str] = []
    decision = state_decision(option, state)

    def leaf(record: DecisionNode) -> None:
        node, transition, target = prefix + record.id, record.node, record.target
        label = "stay" if transition.stay else f"goto {target.name}" if target else "goto ?"
        url = links.state_url(option.name, target.name) if target else None
        nodes.append(f"  {dot_quote(node)}{_attrs(id=node, label=label, shape='ellipse', style='filled' + (',dashed' if record.common else ''), fillcolor='#eef6ee', URL=url)};")

    def cond(record: DecisionNode) -> None:
        node, node_obj = prefix + record.id, record.node
        expression = html_escape(expression_text(node_obj.condition))
        if node_obj.description:
            label = f"<B>{html_escape(node_obj.description)}</B><BR/>{expression}"
        else:
            label = expression
        nodes.append(f"  {dot_quote(node)}{_attrs(id=node, label_html=label, shape='box', style='rounded' + (',dashed' if record.common else ''))};")

    def draw(record: DecisionNode) -> None:
        # nodes in pre-order; the edge to a branch after the branch's own edges
        if record.is_leaf:
            leaf(record)
            return
        cond(record)
        src = prefix + record.id
        for branch in decision.branches(record):
            draw(branch)
            dst = prefix + branch.id
            edges.append(f"  {dot_quote(src)} -> {dot_quote(dst)}{_attrs(id=decision_edge_id(src, dst), label='yes' if branch.branch else 'no', style='dashed' if record.common else None)};")

    root = decision.root if include_common else decision.node(OWN_ROOT)
    draw(root)
    out.extend(nodes)
    out.extend(edges)
    out.append("}")
    return "\n".join(out) + "\n"


# ---- what the nodes stand for -------------------------------------------------------------------

class GraphNodeKind(Enum):
    STATE = "state"
    COMMON_DECISION = "common_decision"   # the "any state" node of an option graph
    OPTION = "option"
    BEHAVIOR = "behavior"
    AGENT = "agent"
    CONDITION = "condition"               # a decision-tree `if`
    LEAF = "leaf"                         # a decision-tree `goto` / `stay`
    TRANSITION = "transition"             # an edge of an option graph: `name` its source state
                                          # ("" for "any state"), `target` its target state
    OPTION_GRAPH = "option_graph"         # a graph as a whole: `name` its option
    DECISION_GRAPH = "decision_graph"     # `name` the state whose decision tree it draws


@dataclass(frozen=True)
class GraphNode:
    """What a graph node stands for: its `kind`, the `name` of the state, option, basic behavior or
    agent (for decision-tree nodes: the state whose tree it is), the `span` a click on it shows (a
    state's declaration, a callee's name, a condition's expression, a `goto` / `stay`), and for
    decision-tree nodes the `decision_paths` record."""
    kind: GraphNodeKind
    name: str
    span: Span | None
    decision: DecisionNode | None = None
    target: str | None = None             # a transition's target state


def option_graph_nodes(model: M.Model, option_name: str) -> dict[str, GraphNode]:
    """What `option_graph` can draw for the option, by id: the graph itself, its states, the common
    decision's "any state", the transitions (drawn from "any state" or, expanded, from every
    state) and the options and basic behaviors its states call. KeyError for an unknown option."""
    option = _require_option(model, option_name)
    nodes = {option_graph_id(option.name): GraphNode(GraphNodeKind.OPTION_GRAPH, option.name, option.span)}
    nodes.update((state_node_id(s.name), GraphNode(GraphNodeKind.STATE, s.name, s.span)) for s in option.states)
    if option.common_decision is not None:
        nodes[COMMON_NODE_ID] = GraphNode(GraphNodeKind.COMMON_DECISION, option.name, option.common_decision.span)
    common_targets = [target for target, _ in _transition_edges_common(option)]
    for target in common_targets:   # drawn from "any state", or from every state when expanded
        nodes[transition_edge_id(None, target, True)] = GraphNode(GraphNodeKind.TRANSITION, "", None, target=target)
    for state in option.states:
        for target, _ in _transition_edges(state, state.decision):
            nodes[transition_edge_id(state.name, target, False)] = GraphNode(
                GraphNodeKind.TRANSITION, state.name, None, target=target)
        for target in common_targets:
            if target != state.name:
                nodes[transition_edge_id(state.name, target, True)] = GraphNode(
                    GraphNodeKind.TRANSITION, state.name, None, target=target)
    for call in option.calls():
        if isinstance(call, M.OptionCall):
            callee = model.options.get(call.option.name)
            nodes[option_node_id(call.option.name)] = GraphNode(
                GraphNodeKind.OPTION, call.option.name, callee.name_span if callee is not None else None)
        else:
            nodes[behavior_node_id(call.behavior.name)] = GraphNode(
                GraphNodeKind.BEHAVIOR, call.behavior.name, call.behavior.name_span)
    return nodes


def decision_tree_nodes(model: M.Model, option_name: str, state_name: str, *,
                        id_prefix: str | None = None) -> dict[str, GraphNode]:
    """The nodes of `decision_tree_dot` (same arguments), by node id. KeyError for an unknown option
    or state."""
    option = _require_option(model, option_name)
    state = option.state(state_name)
    if state is None:
        raise KeyError(f"option {option_name!r} has no state {state_name!r}")
    prefix = decision_node_id(state.name, "") if id_prefix is None else id_prefix
    nodes = {decision_graph_id(state.name): GraphNode(GraphNodeKind.DECISION_GRAPH, state.name, state.span)}
    for record in state_decision(option, state).nodes:
        if record.is_leaf:
            nodes[prefix + record.id] = GraphNode(GraphNodeKind.LEAF, state.name, record.span, record)
        else:
            nodes[prefix + record.id] = GraphNode(GraphNodeKind.CONDITION, state.name, record.node.condition.span,
                                                  record)
    return nodes


def call_graph_nodes(model: M.Model) -> dict[str, GraphNode]:
    """The nodes the agent tree and the call graph can draw, by node id: agents, options, basic
    behaviors, each at its name."""
    nodes = {agent_node_id(a.name): GraphNode(GraphNodeKind.AGENT, a.name, a.name_span) for a in model.agents}
    nodes.update((option_node_id(o.name), GraphNode(GraphNodeKind.OPTION, o.name, o.name_span))
                 for o in model.options.values())
    nodes.update((behavior_node_id(b.name), GraphNode(GraphNodeKind.BEHAVIOR, b.name, b.name_span))
                 for b in model.basic_behaviors.values())
    return nodes


# ---- agent tree and call graph -------------------------------------------------------------------

def _reachable(model: M.Model, root: M.OptionHeader) -> list[M.Option]:
    """Options reachable from `root`, depth-first in call order (cycles tolerated)."""
    seen: list[M.Option] = []
    stack = [model.option_of(root)]
    while stack:
        option = stack.pop()
        if any(o is option for o in seen):
            continue
        seen.append(option)
        stack.extend(reversed([c for c in model.callees(option) if isinstance(c, M.Option)]))
    return seen


def reachable_options(model: M.Model, root: M.OptionHeader) -> list[M.Option]:
    """The options reachable from the root option `root` names through calls (root first,
    depth-first in call order), as the agent tree shows them."""
    return _reachable(model, root)


def _option_node(option: M.Option, links: Links, **extra: str | None) -> str:
    node = option_node_id(option.name)
    attrs = dict(id=node, label=option.name, shape="box", style="filled", fillcolor="#e8eef8",
                 URL=links.option_url(option.name), tooltip=option.description or ("option " + option.name))
    attrs.update(extra)
    return f"  {dot_quote(node)}{_attrs(**attrs)};"


def _behavior_node(behavior: M.BasicBehavior, links: Links) -> str:
    node = behavior_node_id(behavior.name)
    return (f"  {dot_quote(node)}{_attrs(id=node, label=behavior.name, shape='box', style='rounded,filled', fillcolor='#f4eee0', URL=links.behavior_url(behavior.name), tooltip=behavior.description or ('basic behavior ' + behavior.name))};")


def _agent_node(agent: M.Agent, links: Links) -> str:
    node = agent_node_id(agent.name)
    return (f"  {dot_quote(node)}{_attrs(id=node, label=agent.title or agent.name, shape='house', style='filled', fillcolor='#dde8dd', URL=links.agent_url(agent.name), tooltip='agent ' + agent.name)};")


def _call_graph(model: M.Model, graph_name: str, agents: Iterable[M.Agent], options: list[M.Option],
                links: Links, behaviors: bool, focus: M.Option | None) -> str:
    out = [f"digraph {dot_quote(graph_name)} {{",
           f"  graph{_attrs(id=graph_name, rankdir='LR', nodesep='0.25', ranksep='0.6', fontname='Helvetica', fontsize='10')};",
           f"  node{_attrs(fontname='Helvetica', fontsize='10')};",
           f"  edge{_attrs(fontname='Helvetica', fontsize='9', color='#555555')};"]
    callers: set[int] = set()
    callees: set[int] = set()
    if focus is not None:
        for option in model.options.values():
            if any(c is focus for c in model.callees(option)):
                callers.add(id(option))
        callees = {id(c) for c in model.callees(focus)}
    agents = list(agents)
    for agent in agents:
        out.append(_agent_node(agent, links))
    for option in options:
        extra: dict[str, str | None] = {}
        if focus is not None:
            if option is focus:
                extra = dict(fillcolor="#f5c542", penwidth="2")
            elif id(option) in callers:
                extra = dict(fillcolor="#9fd3a8")
            elif id(option) in callees:
                extra = dict(fillcolor="#a8c8f0")
        out.append(_option_node(option, links, **extra))
    listed = {id(o) for o in options}
    behavior_nodes: list[M.BasicBehavior] = []
    edges: list[str] = []
    for agent in agents:
        if agent.root is not None and id(model.option_of(agent.root)) in listed:
            edges.append(f"  {dot_quote(agent_node_id(agent.name))} -> {dot_quote(option_node_id(agent.root.name))}"
                         f"{_attrs(id=f'root_{agent.name}', style='bold')};")
    for option in options:
        for callee in model.callees(option):
            if isinstance(callee, M.Option):
                if id(callee) not in listed:
                    continue
                dst = option_node_id(callee.name)
            else:
                if not behaviors:
                    continue
                if all(b is not callee for b in behavior_nodes):
                    behavior_nodes.append(callee)
                dst = behavior_node_id(callee.name)
            highlight = focus is not None and (option is focus or callee is focus)
            edges.append(f"  {dot_quote(option_node_id(option.name))} -> {dot_quote(dst)}"
                         f"{_attrs(id=f'call_{option.name}__{dst}', color='#c08000' if highlight else None, penwidth='2' if highlight else None)};")
    out.extend(_behavior_node(b, links) for b in behavior_nodes)
    out.extend(edges)
    out.append("}")
    return "\n".join(out) + "\n"


def agent_tree_dot(model: M.Model, agent_name: str, *, links: Links = NO_LINKS,
                   behaviors: bool = True) -> str:
    """The option tree of an agent as DOT: the agent, its root option and everything it calls.

    Options are `option_<name>` nodes, basic behaviors (unless `behaviors` is False)
    `behavior_<name>`, the agent `agent_<name>`. Raises KeyError for an unknown agent.
    """
    agent = model.agent(agent_name)
    if agent is None:
        raise KeyError(f"no agent named {agent_name!r}")
    options = _reachable(model, agent.root) if agent.root is not None else []
    return _call_graph(model, "agent_tree_" + agent.name, [agent], options, links, behaviors, None)


def _within(model: M.Model, focus: M.Option, depth: int) -> set[int]:
    """Ids of the options at most `depth` calls away from `focus`, as caller or callee."""
    callers: dict[int, list[M.Option]] = {}
    for option in model.options.values():
        for callee in model.callees(option):
            callers.setdefault(id(callee), []).append(option)
    seen = {id(focus)}
    frontier = [focus]
    for _ in range(depth):
        step = []
        for option in frontier:
            neighbours = [c for c in model.callees(option) if isinstance(c, M.Option)] + callers.get(id(option), [])
            for n in neighbours:
                if id(n) not in seen:
                    seen.add(id(n))
                    step.append(n)
        frontier = step
    return seen


def call_graph_dot(model: M.Model, agent_name: str | None = None, focus_option: str | None = None, *,
                   links: Links = NO_LINKS, behaviors: bool = False, depth: int | None = None) -> str:
    """The call graph of the behavior as DOT (agents -> root options -> called options).

    Without `agent_name` every agent and every option (reachable or not) appears; with it, only
    that agent and the options reachable from its root. With `focus_option`, that option is
    coloured (gold), its direct callers (green) and callees (blue) get their own
    colours and the edges touching it are highlighted. Basic behaviors are included when
    `behaviors` is True. With `focus_option` and `depth`, only options at most `depth` calls
    away from the focus (up or down) are kept, and agents whose root is among them. Raises
    KeyError for an unknown agent or focus option.
    """
    focus = _require_option(model, focus_option) if focus_option is not None else None
    if agent_name is None:
        agents = list(model.agents)
        options = list(model.options.values())
    else:
        agent = model.agent(agent_name)
        if agent is None:
            raise KeyError(f"no agent named {agent_name!r}")
        agents = [agent]
        options = _reachable(model, agent.root) if agent.root is not None else []
    if focus is not None and depth is not None:
        near = _within(model, focus, depth)
        options = [o for o in options if id(o) in near]
        agents = [a for a in agents if a.root is not None and id(model.option_of(a.root)) in near]
    return _call_graph(model, "call_graph", agents, options, links, behaviors, focus)


# ---- rendering -----------------------------------------------------------------------------------

class GraphvizMissing(RuntimeError):
    """Graphviz `dot` is not installed (Debian: `apt-get install graphviz`)."""


class GraphvizError(RuntimeError):
    """Graphviz rejected its input (the message is its error output)."""


_MISSING = ("Graphviz 'dot' was not found on PATH; install Graphviz "
            "(Debian/Ubuntu: apt-get install graphviz) to render graphs")


def _pipe(dot_text: str, engine: str) -> str:
    """Run Graphviz on DOT text and return its SVG output.

    Runs `dot` directly with `communicate` (the `graphviz` package writes all input before
    reading any output, which deadlocks once a batch of graphs outputs more than a pipe holds).
    """
    import shutil
    import subprocess
    executable = shutil.which("dot")
    if executable is None:
        raise GraphvizMissing(_MISSING)
    proc = subprocess.run([executable, f"-K{engine}", "-Tsvg"], input=dot_text.encode("utf-8"),
                          capture_output=True, check=False)
    if proc.returncode != 0:
        raise GraphvizError(proc.stderr.decode("utf-8", "replace").strip()
                            or f"dot exited with status {proc.returncode}")
    return proc.stdout.decode("utf-8")


_SVG_START = "<?xml"


def _strip_prolog(svg: str) -> str:
    """The `<svg>` element alone, without the XML declaration, doctype and generator comments."""
    start = svg.find("<svg")
    return svg[start:].strip() + "\n" if start >= 0 else svg


def render_svg(dot_text: str, *, engine: str = "dot", inline: bool = False) -> str:
    """Render DOT to SVG with Graphviz (`dot` 2.43 on Debian).

    With `inline`, only the `<svg>` element is returned (for embedding into HTML). Raises
    `GraphvizMissing` when the `dot` executable is not installed, and `GraphvizError` when
    Graphviz rejects the input.
    """
    svg = _pipe(dot_text, engine)
    return _strip_prolog(svg) if inline else svg


def _render_batch(dots: list[str], engine: str) -> list[str]:
    """Render several graphs in one Graphviz process: `dot` lays out every graph of its input
    and writes one SVG document per graph, in input order."""
    if not dots:
        return []
    combined = _pipe("".join(dots), engine)
    parts = [p for p in combined.split(_SVG_START) if p.strip()]
    if len(parts) != len(dots):
        # NOTE(docs): should not happen; fall back to one process per graph.
        return [_pipe(d, engine) for d in dots]
    # dot prefixes the graph ids of every graph after the first with "page0,1_": undo it, so a
    # graph renders to the same bytes alone and in a batch.
    return [_PAGE_PREFIX.sub(r'id="\1', _SVG_START + p) for p in parts]


_PAGE_PREFIX = re.compile(r'id="(a_)?page\d+,\d+_')


def render_svgs(dots: list[str], *, engine: str = "dot", inline: bool = False, jobs: int = 2,
                batch: int = 40) -> list[str]:
    """Render many DOT graphs to SVG, in order, batching `batch` graphs per Graphviz process and
    running up to `jobs` processes in parallel. Same errors as `render_svg`."""
    chunks = [dots[i:i + batch] for i in range(0, len(dots), batch)]
    if jobs > 1 and len(chunks) > 1:
        from concurrent.futures import ThreadPoolExecutor
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            results = list(pool.map(lambda c: _render_batch(c, engine), chunks))
    else:
        results = [_render_batch(c, engine) for c in chunks]
    svgs = [svg for chunk in results for svg in chunk]
    return [_strip_prolog(s) for s in svgs] if inline else svgs
