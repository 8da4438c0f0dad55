"""What a compile writes: the intermediate code (with its digest), the symbol table, the JSON
model, the keyword list and the C++ header, generated in memory first and then written atomically.

The one compile path for `xabsl compile` and the IDE's compile: nothing is written unless every
requested output was generated, and no output is ever left half-written (`xabsl.atomic`).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ..atomic import write_atomic
from ..diagnostics import Diagnostic
from . import model as M


@dataclass(frozen=True)
class OutputFiles:
    """Where each requested output goes (None: not requested)."""
    ic: Path | None = None             # also writes IC.sha256 beside it
    symbol_table: Path | None = None
    model: Path | None = None
    keywords: Path | None = None       # merged with the file's old lines
    cpp_header: Path | None = None

    def __bool__(self) -> bool:
        return any((self.ic, self.symbol_table, self.model, self.keywords, self.cpp_header))


def generate(model: M.Model, files: OutputFiles, diagnostics: list[Diagnostic],
             progress: Callable[[str], None] = lambda text: None) -> list[tuple[Path, str]]:
    """Every requested output as (path, text); back-end warnings are appended to `diagnostics`.
    Raises only on a bug in a back end."""
    artifacts: list[tuple[Path, str]] = []
    if files.ic:
        from .backends.digest import digest_path_for, emit_ic_digest
        from .backends.ic import emit_ic
        text = emit_ic(model, diagnostics)
        progress(f"emitted intermediate code: {text.count(chr(10))} lines")
        artifacts.append((files.ic, text))
        artifacts.append((digest_path_for(files.ic), emit_ic_digest(text, files.ic.name)))
    if files.symbol_table:
        from .backends.symtab import emit_symtab
        text = emit_symtab(model)
        progress(f"emitted symbol table: {text.count(chr(10))} lines")
        artifacts.append((files.symbol_table, text))
    if files.model:
        from .backends.model_json import emit_model_json
        artifacts.append((files.model, emit_model_json(model)))
        progress("emitted JSON model")
    if files.cpp_header:
        from .backends.cpp_header import emit_cpp_header, namespace_for
        artifacts.append((files.cpp_header, emit_cpp_header(model, namespace_for(files.cpp_header.name))))
        progress("emitted C++ header")
    if files.keywords:
        from .backends.keywords import emit_keywords
        try:
            existing = files.keywords.read_text(encoding="utf-8", errors="replace")
        except OSError:
            existing = ""
        text = emit_keywords(model, existing)
        progress(f"emitted keyword list: {text.count(chr(10))} entries")
        artifacts.append((files.keywords, text))
    return artifacts


class WriteFailed(Exception):
    """An output could not be written (the outputs before it were)."""

    def __init__(self, path: Path, error: OSError):
        super().__init__(f"cannot write {path}: {error.strerror or error}")
        self.path = path


def write(artifacts: list[tuple[Path, str]], *, make_folders: bool = False) -> list[Path]:
    """Write generated outputs atomically (creating missing folders with `make_folders`).
    The back ends decide the line ends (CR LF for the IC): texts are written as they are."""
    written = []
    for path, text in artifacts:
        try:
            if make_folders:
                path.parent.mkdir(parents=True, exist_ok=True)
            write_atomic(path, text.encode("utf-8"))
        except OSError as e:
            raise WriteFailed(path, e) from None
        written.append(path)
    return written
