"""Semantic analysis: syntax trees of a compilation -> `Model` + diagnostics (language spec 3-5, 7).

`declarations` runs the passes over a compilation (and re-runs one option's body after an edit),
`resolution` resolves and types what is inside an option, `common` holds what both share.
Every resolved name is recorded as a `Reference`, which the query layer (`xabsl.lang`) turns into
go-to-definition and find-references.
"""
from .common import Reference
from .declarations import Analyzer, IncrementalAnalysis, SemanticResult, analyze

__all__ = ["Analyzer", "IncrementalAnalysis", "Reference", "SemanticResult", "analyze"]
