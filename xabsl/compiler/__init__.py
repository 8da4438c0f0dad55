"""The XABSL compiler: project loading, semantic analysis into a `Model`, and back ends.

Front door: `compile_project(agents_file) -> CompileResult` for one-shot use; the `Workspace` of
`xabsl.compiler.workspace` for repeated analysis with unsaved buffers (editor, language server).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..diagnostics import Diagnostic, sorted_diagnostics
from ..source import SourceFile
from .model import Model


@dataclass
class CompileResult:
    model: Model
    diagnostics: list[Diagnostic]
    sources: dict[Path, SourceFile] = field(default_factory=dict)
    references: list = field(default_factory=list)

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.diagnostics)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if not d.is_error]


def compile_project(root: Path, overlays: dict[Path, str] | None = None) -> CompileResult:
    """Load, parse and check the compilation rooted at `root` (normally the agents file)."""
    from .workspace import Workspace

    workspace = Workspace(root)
    for path, text in (overlays or {}).items():
        workspace.set_buffer(path, text)
    return workspace.analyze().result


__all__ = ["CompileResult", "compile_project", "Model", "sorted_diagnostics"]
