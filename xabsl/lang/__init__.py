"""The language service: the one query layer over an analysis snapshot.

Every tool that asks what the source means — the editor server, the language server, the docs
preview, the run view — asks here, on a `CompileResult` from `xabsl.compiler` (the pipeline or the
`Workspace`):

- `positions`: character offsets <-> line/column in UTF-8/16/32 and flat UTF-16 offsets
- `diagnostics`: diagnostics in protocol form, related places as spans of their own
- `queries`: definition, references, hover, the option and state at a position
- `completion`, `rename` (edits, refusing clashes and bad names, moving an option's file)
- `symbols`: declaration kinds, document symbols, folding blocks, semantic tokens
"""
from .completion import Completion, CompletionKind
from .diagnostics import ProtocolDiagnostic, ProtocolSpan, to_protocol
from .positions import Encoding, Position, Range, TextPositions
from .queries import Queries, declarations
from .rename import RenamePlan, RenameRefused, TextEdit, plan_rename
from .symbols import DeclarationKind, kind_of

__all__ = ["Completion", "CompletionKind", "DeclarationKind", "Encoding", "Position", "ProtocolDiagnostic",
           "ProtocolSpan", "Queries", "Range", "RenamePlan", "RenameRefused", "TextEdit", "TextPositions",
           "declarations", "kind_of", "plan_rename", "to_protocol"]
