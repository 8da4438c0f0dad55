"""Document symbols, workspace symbols and folding ranges, from the declarations of the Model."""
from __future__ import annotations

from pathlib import Path
from typing import Callable, Iterator

from lsprotocol import types as T

from ..compiler import model as M
from ..compiler.workspace import Analysis, _declarations, signature
from .positions import TextPositions

SYMBOL_KINDS: dict[type, T.SymbolKind] = {
    M.Agent: T.SymbolKind.Object,
    M.Option: T.SymbolKind.Function,
    M.State: T.SymbolKind.Event,
    M.Parameter: T.SymbolKind.Variable,
    M.InputSymbol: T.SymbolKind.Field,
    M.OutputSymbol: T.SymbolKind.Variable,
    M.Constant: T.SymbolKind.Constant,
    M.Enumeration: T.SymbolKind.Enum,
    M.EnumElement: T.SymbolKind.EnumMember,
    M.BasicBehavior: T.SymbolKind.Method,
    M.Namespace: T.SymbolKind.Namespace,
}


def _children(decl) -> list:
    if isinstance(decl, M.Option):
        return [*decl.params, *decl.states]
    if isinstance(decl, M.Namespace):
        return list(decl.members)
    if isinstance(decl, M.Enumeration):
        return list(decl.elements)
    if isinstance(decl, (M.InputSymbol, M.BasicBehavior)):
        return list(decl.params)
    return []


def _document_symbol(decl, positions: TextPositions, prefix: str = "") -> T.DocumentSymbol:
    span = decl.span
    name_span = decl.name_span
    rng = positions.range(min(span.start, name_span.start), max(span.end, name_span.end))
    return T.DocumentSymbol(
        name=prefix + decl.name, kind=SYMBOL_KINDS.get(type(decl), T.SymbolKind.Variable),
        range=rng, selection_range=positions.span_range(name_span), detail=signature(decl),
        children=[_document_symbol(c, positions, "@" if isinstance(decl, M.Option) and isinstance(c, M.Parameter)
                                   else "") for c in _children(decl)] or None)


def document_symbols(analysis: Analysis, path: Path, positions: TextPositions) -> list[T.DocumentSymbol]:
    """The declarations of one file, nested: options with parameters and states, namespaces with
    their members, enumerations with their elements."""
    model = analysis.model
    top = [*model.agents, *model.options.values(), *model.namespaces]
    return [_document_symbol(d, positions) for d in top if d.name_span.file == path]


def workspace_symbols(analysis: Analysis, query: str, location: Callable[[object], T.Location]
                      ) -> list[T.WorkspaceSymbol]:
    """Every declaration whose name contains `query` (case-insensitive)."""
    query = query.lower()
    found = []
    for decl in _declarations(analysis.model):
        name = getattr(decl, "qualified", None) or decl.name
        if query in name.lower():
            found.append(T.WorkspaceSymbol(name=name, kind=SYMBOL_KINDS.get(type(decl), T.SymbolKind.Variable),
                                           location=location(decl)))
    return found


def _decision_nodes(tree) -> Iterator[M.IfNode]:
    if isinstance(tree, M.IfNode):
        yield tree
        yield from _decision_nodes(tree.then)
        yield from _decision_nodes(tree.orelse)


def folding_ranges(analysis: Analysis, path: Path) -> list[T.FoldingRange]:
    """Options, states, their `if` branches, namespaces, enumerations and declarations with
    parameter lists: each from the line of its name to the line before its closing brace."""
    model = analysis.model
    blocks = []   # (first line, span), 1-based lines
    for option in model.options.values():
        if option.file != path:
            continue
        blocks.append((option.name_span.line, option.span))
        trees = [option.common_decision]
        for state in option.states:
            blocks.append((state.name_span.line, state.span))
            trees.append(state.decision)
        blocks += [(node.span.line, node.span) for tree in trees for node in _decision_nodes(tree)]
    for namespace in model.namespaces:
        if namespace.file == path:
            blocks.append((namespace.name_span.line, namespace.span))
            blocks += [(m.name_span.line, m.span) for m in namespace.members
                       if isinstance(m, (M.Enumeration, M.BasicBehavior, M.InputSymbol))]
    ranges = {}
    for first, span in blocks:
        last = span.end_line - 2   # 0-based line before the one that closes the block
        if span.file == path and last > first - 1:
            ranges[(first - 1, last)] = T.FoldingRange(start_line=first - 1, end_line=last)
    return [ranges[k] for k in sorted(ranges)]
