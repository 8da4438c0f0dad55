"""Document symbols, workspace symbols and folding ranges as LSP values (`xabsl.lang.symbols`)."""
from __future__ import annotations

from pathlib import Path
from typing import Callable

from lsprotocol import types as T

from ..lang import symbols as S
from ..lang.queries import Queries
from .positions import LspPositions

SYMBOL_KINDS: dict[S.DeclarationKind, T.SymbolKind] = {
    S.DeclarationKind.AGENT: T.SymbolKind.Object,
    S.DeclarationKind.OPTION: T.SymbolKind.Function,
    S.DeclarationKind.STATE: T.SymbolKind.Event,
    S.DeclarationKind.PARAMETER: T.SymbolKind.Variable,
    S.DeclarationKind.INPUT_SYMBOL: T.SymbolKind.Field,
    S.DeclarationKind.OUTPUT_SYMBOL: T.SymbolKind.Variable,
    S.DeclarationKind.CONSTANT: T.SymbolKind.Constant,
    S.DeclarationKind.ENUMERATION: T.SymbolKind.Enum,
    S.DeclarationKind.ELEMENT: T.SymbolKind.EnumMember,
    S.DeclarationKind.BASIC_BEHAVIOR: T.SymbolKind.Method,
    S.DeclarationKind.NAMESPACE: T.SymbolKind.Namespace,
}


def _lsp_symbol(symbol: S.DocumentSymbol, positions: LspPositions) -> T.DocumentSymbol:
    return T.DocumentSymbol(
        name=symbol.name, kind=SYMBOL_KINDS[symbol.kind], range=positions.range(*symbol.extent),
        selection_range=positions.span_range(symbol.name_span), detail=symbol.detail,
        children=[_lsp_symbol(c, positions) for c in symbol.children] or None)


def document_symbols(queries: Queries, path: Path, positions: LspPositions) -> list[T.DocumentSymbol]:
    return [_lsp_symbol(s, positions) for s in S.document_symbols(queries, path)]


def workspace_symbols(queries: Queries, query: str, location: Callable[[object], T.Location]
                      ) -> list[T.WorkspaceSymbol]:
    """Every declaration whose name contains `query` (case-insensitive)."""
    return [T.WorkspaceSymbol(name=name, kind=SYMBOL_KINDS[S.kind_of(decl)], location=location(decl))
            for name, decl in S.matching_declarations(queries, query)]


def folding_ranges(queries: Queries, path: Path) -> list[T.FoldingRange]:
    return [T.FoldingRange(start_line=first, end_line=last) for first, last in S.folding_blocks(queries, path)]
