"""What each declaration is (`DeclarationKind`), and the per-file views built on it: document
symbols (an outline), folding blocks and semantic tokens (every resolved name, by kind).

Protocol-free: the language server and the editor turn these values into their own messages.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass
from pathlib import Path

from ..compiler import model as M
from ..source import Span
from .hover import signature
from .queries import Queries, declarations


class DeclarationKind(enum.Enum):
    """What a declaration is; the value is the word messages use."""
    AGENT = "agent"
    OPTION = "option"
    STATE = "state"
    PARAMETER = "parameter"
    INPUT_SYMBOL = "input symbol"
    OUTPUT_SYMBOL = "output symbol"
    CONSTANT = "constant"
    ENUMERATION = "enumeration"
    ELEMENT = "enumeration element"
    BASIC_BEHAVIOR = "basic behavior"
    NAMESPACE = "namespace"


_KINDS: dict[type, DeclarationKind] = {
    M.Agent: DeclarationKind.AGENT, M.Option: DeclarationKind.OPTION, M.OptionHeader: DeclarationKind.OPTION,
    M.State: DeclarationKind.STATE, M.Parameter: DeclarationKind.PARAMETER,
    M.InputSymbol: DeclarationKind.INPUT_SYMBOL, M.OutputSymbol: DeclarationKind.OUTPUT_SYMBOL,
    M.Constant: DeclarationKind.CONSTANT, M.Enumeration: DeclarationKind.ENUMERATION,
    M.EnumElement: DeclarationKind.ELEMENT, M.BasicBehavior: DeclarationKind.BASIC_BEHAVIOR,
    M.Namespace: DeclarationKind.NAMESPACE,
}


def kind_of(decl) -> DeclarationKind | None:
    """The kind of a Model declaration (None for anything else)."""
    return _KINDS.get(type(decl))


# -- document symbols ------------------------------------------------------------------------------

@dataclass(frozen=True)
class DocumentSymbol:
    name: str                      # as written at the declaration (`@speed` for option parameters)
    kind: DeclarationKind
    detail: str                    # the declaration in one line of source
    span: Span                     # the whole declaration (for an option parameter, without its name)
    name_span: Span

    @property
    def extent(self) -> tuple[int, int]:
        """Character offsets of everything the symbol covers, its name included."""
        return min(self.span.start, self.name_span.start), max(self.span.end, self.name_span.end)
    children: tuple["DocumentSymbol", ...] = ()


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


def _symbol(decl, prefix: str = "") -> DocumentSymbol:
    at = "@" if isinstance(decl, M.Option) else ""
    return DocumentSymbol(prefix + decl.name, kind_of(decl), signature(decl), decl.span, decl.name_span,
                          tuple(_symbol(c, at if isinstance(c, M.Parameter) else "") for c in _children(decl)))


def document_symbols(queries: Queries, path: Path) -> list[DocumentSymbol]:
    """The declarations of one file, nested: options with parameters and states, namespaces with
    their members, enumerations with their elements."""
    model = queries.model
    top = [*model.agents, *model.options.values(), *model.namespaces]
    return [_symbol(d) for d in top if d.name_span.file == path]


def matching_declarations(queries: Queries, query: str) -> list[tuple[str, object]]:
    """(qualified name, declaration) of every declaration whose name contains `query`
    (case-insensitive)."""
    query = query.lower()
    found = []
    for decl in declarations(queries.model):
        name = getattr(decl, "qualified", None) or decl.name
        if query in name.lower():
            found.append((name, decl))
    return found


# -- folding -----------------------------------------------------------------------------------------

def folding_blocks(queries: Queries, path: Path) -> list[tuple[int, int]]:
    """(first, last) 0-based lines of the blocks of a file: options, states, their `if`
    branches, namespaces, enumerations and declarations with parameter lists, each from the line
    of its name to the line before its closing brace."""
    model = queries.model
    blocks = []   # (first line, span), 1-based lines
    for option in model.options.values():
        if option.file != path:
            continue
        blocks.append((option.name_span.line, option.span))
        trees = [option.common_decision]
        for state in option.states:
            blocks.append((state.name_span.line, state.span))
            trees.append(state.decision)
        blocks += [(node.span.line, node.span) for tree in trees for node in M.decision_nodes(tree)]
    for namespace in model.namespaces:
        if namespace.file == path:
            blocks.append((namespace.name_span.line, namespace.span))
            blocks += [(m.name_span.line, m.span) for m in namespace.members
                       if isinstance(m, (M.Enumeration, M.BasicBehavior, M.InputSymbol))]
    ranges = set()
    for first, span in blocks:
        last = span.end_line - 2   # 0-based line before the one that closes the block
        if span.file == path and last > first - 1:
            ranges.add((first - 1, last))
    return sorted(ranges)


# -- semantic tokens -----------------------------------------------------------------------------------

@dataclass(frozen=True)
class SemanticToken:
    start: int                     # character offsets
    end: int
    kind: DeclarationKind
    declaration: bool              # the name of a declaration (else a use)
    readonly: bool                 # constants and enumeration elements


def semantic_tokens(queries: Queries, path: Path) -> list[SemanticToken]:
    """Every name of the file that the analysis resolved, in text order, without overlaps (a
    declaration and a reference sharing a span count once)."""
    found = []
    for ref in queries.result.references:
        if ref.span.file == path and kind_of(ref.target) is not None:
            found.append((ref.span.start, ref.span.end, ref.target, False))
    for decl in declarations(queries.model):
        span = decl.name_span
        if span.file == path and kind_of(decl) is not None:
            found.append((span.start, span.end, decl, True))
    tokens = []
    covered_to = -1
    for start, end, target, is_declaration in sorted(found, key=lambda t: (t[0], -t[1])):
        if start < covered_to:
            continue
        tokens.append(SemanticToken(start, end, kind_of(target), is_declaration,
                                    isinstance(target, (M.Constant, M.EnumElement))))
        covered_to = end
    return tokens
