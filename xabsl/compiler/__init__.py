"""The XABSL compiler: project loading, semantic analysis into a `Model`, and back ends.

Front door: `compile_project(agents_file) -> CompileResult` for one-shot use (the pipeline of
`xabsl.compiler.pipeline`); the `Workspace` of `xabsl.compiler.workspace` for repeated analysis
with unsaved buffers (editor, language server). Both return immutable `CompileResult` snapshots.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from ..diagnostics import sorted_diagnostics

if TYPE_CHECKING:
    from .model import Model
    from .pipeline import CompileResult, compile_project

_LAZY = {"CompileResult": ("pipeline", "CompileResult"), "compile_project": ("pipeline", "compile_project"),
         "Model": ("model", "Model")}


def __getattr__(name: str):
    # Lazy, so that `xabsl --help` (which imports the subcommand modules) does not load the parser.
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        return getattr(importlib.import_module(f"{__name__}.{module}"), attr)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["CompileResult", "compile_project", "Model", "sorted_diagnostics"]
