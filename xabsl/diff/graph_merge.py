"""The option graphs of both sides of a diff drawn as one: additions green, removals red, changes amber.

Both graphs come from the one option-graph builder (`xabsl.compiler.graphs.option_graph`), whose
elements have stable ids; the merged graph has every element of the newer side plus the removed
elements of the older side, coloured by what the `ModelDiff` says about the state or transition
they stand for (a state also counts as changed when its actions changed). Called options and basic
behaviors are coloured by whether they are on one side only.
"""
from __future__ import annotations

from dataclasses import replace

from ..compiler import model as M
from ..compiler import graphs as G
from .model_diff import ChangeKind, ModelDiff

COLOURS = {ChangeKind.ADDED: "#2e7d32", ChangeKind.REMOVED: "#c62828", ChangeKind.CHANGED: "#e69500"}


def element_changes(diff: ModelDiff, option: str) -> dict[str, ChangeKind]:
    """Graph element ids of `option` that the diff touches, and how."""
    result: dict[str, ChangeKind] = {}
    for change in diff.of_option(option):
        noun, _, rest = change.what.partition(" ")
        if noun == "state":
            result[G.state_node_id(rest)] = change.kind
        elif change.what.startswith("action in "):
            result.setdefault(G.state_node_id(change.what[len("action in "):].split(":")[0]), ChangeKind.CHANGED)
        elif noun == "transition":
            source, _, target = rest.partition(" -> ")
            if source == "any state":
                result[f"common_transition__{target}"] = change.kind
                result.setdefault(G.COMMON_NODE_ID, ChangeKind.CHANGED)
            else:
                result[f"transition_{source}__{target}"] = change.kind
    return result


def _kind_of(element: G.GraphElement, changes: dict[str, ChangeKind]) -> ChangeKind | None:
    if element.id in changes:
        return changes[element.id]
    if element.id.startswith("common_transition_") and not element.id.startswith("common_transition__"):
        # an expanded common edge `common_transition_<state>__<target>`: as its collapsed edge
        target = element.id.rsplit("__", 1)[1]
        return changes.get(f"common_transition__{target}")
    return None


def _coloured(element: G.GraphElement, kind: ChangeKind) -> G.GraphElement:
    colour = COLOURS[kind]
    attrs = dict(element.attrs, color=colour, fontcolor=colour, penwidth="2.5")
    attrs["class"] = " ".join(filter(None, [attrs.get("class"), f"diff_{kind.value}"]))
    attrs["tooltip"] = f"{kind.value}: " + (attrs.get("tooltip") or element.id)
    return replace(element, attrs=attrs)


def merged_option_graph(before: M.Model | None, after: M.Model | None, option: str, diff: ModelDiff, *,
                        expand_common: bool = False, edge_labels: bool = True) -> G.OptionGraph:
    """The option graph of `option` over both sides (either side may lack the option)."""
    def graph(model: M.Model | None) -> G.OptionGraph | None:
        if model is None or option not in model.options:
            return None
        return G.option_graph(model, option, expand_common=expand_common, edge_labels=edge_labels)

    old, new = graph(before), graph(after)
    if old is None and new is None:
        raise KeyError(f"no option named {option!r} on either side")
    base = new or old
    changes = element_changes(diff, option)
    new_ids = {e.id for e in new.elements} if new is not None else set()
    old_ids = {e.id for e in old.elements} if old is not None else set()
    elements = []
    for element in (new.elements if new is not None else []) + [
            e for e in (old.elements if old is not None else []) if e.id not in new_ids]:
        kind = _kind_of(element, changes)
        if element.id not in old_ids:
            kind = ChangeKind.ADDED
        elif element.id not in new_ids:
            kind = ChangeKind.REMOVED
        elements.append(_coloured(element, kind) if kind is not None else element)
    return G.OptionGraph(base.option, None, base.initial, elements)
