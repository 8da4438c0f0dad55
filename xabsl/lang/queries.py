"""Queries over one analysis snapshot: what is named where, and what a position means.

`Queries(result)` answers for one `CompileResult` (offsets are character offsets of the texts
that snapshot analysed). It only reads the snapshot, so any number of them may be used at once,
from any thread, while the Workspace moves on to newer snapshots. The indexes are built on the
first query that needs them.
"""
from __future__ import annotations

from pathlib import Path
from typing import Iterator

from ..compiler import model as M
from ..compiler.pipeline import CompileResult
from ..compiler.project import normalise
from ..compiler.semantics import Reference
from ..source import Span
from .hover import describe


def declarations(model: M.Model) -> Iterator[object]:
    """Every declaration of a Model: options with their parameters and states, agents,
    namespaces, enumerations with their elements, symbols, constants, basic behaviors."""
    yield from model.options.values()
    for option in model.options.values():
        yield from option.params
        yield from option.states
    yield from model.agents
    yield from model.namespaces
    for enum in model.enumerations.values():
        yield enum
        yield from enum.elements
    for sym in model.input_symbols:
        yield sym
        yield from sym.params
    yield from model.output_symbols
    yield from model.constants.values()
    for bb in model.basic_behaviors.values():
        yield bb
        yield from bb.params


class Queries:
    """The editor and language-server queries over one snapshot."""

    def __init__(self, result: CompileResult):
        self.result = result
        self.model = result.model
        self._index: tuple[dict, dict] | None = None

    @property
    def diagnostics(self):
        return self.result.diagnostics

    @property
    def sources(self):
        return self.result.sources

    @property
    def files(self) -> list[Path]:
        return self.result.files

    @property
    def has_errors(self) -> bool:
        return self.result.has_errors

    @property
    def includes(self):
        return self.result.includes

    # -- identity ------------------------------------------------------------------------------

    def declaration(self, target):
        """The declaration a reference target stands for in this snapshot: a call's option
        header is the option of this snapshot's Model."""
        if isinstance(target, M.OptionHeader):
            return self.model.options.get(target.name, target)
        return target

    @staticmethod
    def _identity(target):
        """What references to the same declaration share (an option's header outlives its body)."""
        return target.header if isinstance(target, M.Option) else target

    def _indexes(self) -> tuple[dict[Path, list[Reference]], dict[Path, list[tuple[Span, object]]]]:
        if self._index is None:
            refs: dict[Path, list[Reference]] = {}
            for r in self.result.references:
                refs.setdefault(r.span.file, []).append(r)
            decls: dict[Path, list[tuple[Span, object]]] = {}
            for decl in declarations(self.model):
                decls.setdefault(decl.name_span.file, []).append((decl.name_span, decl))
            self._index = (refs, decls)
        return self._index

    # -- at a position ---------------------------------------------------------------------------

    def target_at(self, path: Path, offset: int):
        """The declaration named at this position (by a reference or by the declaration itself)."""
        path = normalise(path)
        refs, decls = self._indexes()
        for r in refs.get(path, ()):
            if r.span.start <= offset <= r.span.end:
                return self.declaration(r.target)
        for span, decl in decls.get(path, ()):
            if span.start <= offset <= span.end:
                return decl
        return None

    def definition_at(self, path: Path, offset: int) -> Span | None:
        target = self.target_at(path, offset)
        return target.name_span if target is not None else None

    def references_to(self, target) -> list[Span]:
        """Every place that names `target`, its declaration first."""
        key = self._identity(target)
        spans = [target.name_span]
        for refs in self._indexes()[0].values():
            spans.extend(r.span for r in refs if self._identity(r.target) is key)
        return spans

    def references_at(self, path: Path, offset: int) -> list[Span]:
        """Every place that names the declaration at this position, the declaration first."""
        target = self.target_at(path, offset)
        return self.references_to(target) if target is not None else []

    def name_span_at(self, path: Path, offset: int) -> Span | None:
        """The span of the name at this position (a reference or a declaration's name)."""
        path = normalise(path)
        return next((s for s in self.references_at(path, offset)
                     if s.file == path and s.start <= offset <= s.end), None)

    def hover_at(self, path: Path, offset: int) -> str | None:
        target = self.target_at(path, offset)
        return describe(target) if target is not None else None

    def includes_of(self, path: Path) -> list[Span]:
        """The include strings (quotes included) that name the file `path`."""
        path = normalise(path)
        return [span for span, target in self.result.includes if target == path]

    def option_at(self, path: Path, offset: int = 0) -> str | None:
        """The option defined in this file (one option per file)."""
        path = normalise(path)
        for option in self.model.options.values():
            if option.file == path:
                return option.name
        return None

    def state_at(self, path: Path, offset: int) -> str | None:
        name = self.option_at(path)
        if name is None:
            return None
        for state in self.model.options[name].states:
            if state.span.start <= offset <= state.span.end:
                return state.name
        return None

    def text(self, path: Path) -> str:
        """The text of `path` this snapshot analysed ("" for a file not in it)."""
        source = self.result.sources.get(normalise(path))
        return source.text if source is not None else ""

    def completions_at(self, path: Path, offset: int, text: str | None = None):
        """Completion proposals at this position (of `text`, by default the analysed one)."""
        from .completion import complete

        path = normalise(path)
        return complete(self, path, self.text(path) if text is None else text, offset)
