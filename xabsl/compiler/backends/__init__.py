"""Back ends: pure functions of the Model, `emit_*(model) -> artifact text`.

Each back end reads only the `Model` (never the syntax tree, never another back end's output) and
runs only on a Model without errors. The names below are imported on first use, so a command
pays only for the back ends it runs.
"""
from __future__ import annotations

import importlib

_EXPORTS = {
    "emit_ic": ".ic",
    "emit_symtab": ".symtab",
    "emit_model_json": ".model_json",
    "emit_keywords": ".keywords",
}

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(module, __name__), name)
