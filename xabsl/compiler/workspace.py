"""The analysis service: files (disk or unsaved buffers) -> diagnostics, Model and a reference index.

One `Workspace` per project root. `analyze()` re-parses only files whose text changed since the
last analysis (the `ParseCache` is keyed by content) and then re-runs the semantic passes, which
are cheap compared with parsing. The CLI, the editor, the language server and the documentation
generator all go through it.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .. import diagnostics as D
from ..diagnostics import Diagnostic, sorted_diagnostics
from ..gc_pause import paused_gc
from ..source import Span
from . import CompileResult
from . import model as M
from .checks import check_graph, check_option
from .project import ParseCache, load_project, normalise, read_disk
from .semantics import IncrementalAnalysis, Reference


@dataclass(frozen=True)
class Completion:
    """A completion proposal. `insert_text` may hold snippet fields written `${name}`."""
    label: str
    kind: str          # option, behavior, state, symbol, constant, element, parameter, builtin, keyword
    detail: str
    insert_text: str


SYNTAX_CODES = {D.SYNTAX, D.UNEXPECTED_EOF, D.ILLEGAL_CHAR, D.COMMENT_END, D.COMMENT_OPEN}


class Workspace:
    """Analysis of one compilation, with unsaved editor buffers overriding files on disk."""

    def __init__(self, root_file: Path):
        self.root = normalise(root_file)
        self.cache = ParseCache()
        self._buffers: dict[Path, str] = {}
        self._last: Analysis | None = None
        self._last_texts: dict[Path, str] | None = None
        self._disk: dict[Path, tuple[float, int, tuple[str, str] | None]] = {}
        self._semantics = IncrementalAnalysis()
        self._option_checks: dict[str, list[Diagnostic]] = {}

    def _flow_diagnostics(self, semantic) -> list[Diagnostic]:
        """Graph checks every time; per-option checks only for options that were re-resolved."""
        model = semantic.model
        if semantic.changed_options is None:
            self._option_checks = {}
        diags = check_graph(model)
        for name, option in model.options.items():
            if name not in self._option_checks or name in (semantic.changed_options or ()):
                self._option_checks[name] = check_option(option)
            diags.extend(self._option_checks[name])
        return diags

    def set_buffer(self, path: Path, text: str) -> None:
        """An unsaved buffer: analysis uses `text` instead of the file on disk."""
        self._buffers[normalise(path)] = text

    def drop_buffer(self, path: Path) -> None:
        self._buffers.pop(normalise(path), None)

    def invalidate(self, path: Path | None = None) -> None:
        """Forget what was read from disk (a file changed outside the editor); None forgets everything."""
        if path is None:
            self._disk.clear()
        else:
            self._disk.pop(normalise(path), None)

    def _read(self, path: Path) -> tuple[str, str] | None:
        if path in self._buffers:
            return self._buffers[path], "utf-8"
        try:
            st = path.stat()
        except OSError:
            return None
        cached = self._disk.get(path)
        if cached is not None and cached[0] == st.st_mtime and cached[1] == st.st_size:
            return cached[2]
        content = read_disk(path)
        self._disk[path] = (st.st_mtime, st.st_size, content)
        return content

    def analyze(self) -> "Analysis":
        with paused_gc():
            return self._analyze()

    def _analyze(self) -> "Analysis":
        texts: dict[Path, str] = {}

        def read(path: Path):
            content = self._read(path)
            if content is not None:
                texts[path] = content[0]
            return content

        project = load_project(self.root, self.cache, read)
        if self._last is not None and texts == self._last_texts:
            return self._last
        semantic = self._semantics.analyze(project.files, self.root)
        diags: list[Diagnostic] = list(project.diagnostics)
        for f in project.files:
            diags.extend(f.diagnostics)
        diags.extend(semantic.diagnostics)
        # Flow warnings on a partly parsed file would be guesses (a state body that did not parse
        # calls nothing), so they wait until the syntax is right.
        if not any(d.code in SYNTAX_CODES for d in diags):
            diags.extend(self._flow_diagnostics(semantic))
        sources = {f.path: f.source for f in project.files}
        result = CompileResult(semantic.model, sorted_diagnostics(_dedupe(diags)), sources, semantic.references)
        self._last = Analysis(result, semantic.changed_options)
        # Include strings and the files they name, for tools that move files (the IDE's rename).
        self._last.includes = [(inc.path.span, self.cache.resolved.get((f.path.parent, inc.path.value)))
                               for f in project.files for inc in f.ast.includes]
        self._last_texts = texts
        return self._last


def _dedupe(diags: list[Diagnostic]) -> list[Diagnostic]:
    seen = set()
    out = []
    for d in diags:
        key = (d.code, d.message, d.span.start if d.span else None, str(d.path))
        if key not in seen:
            seen.add(key)
            out.append(d)
    return out


class Analysis:
    """The result of one analysis, with the queries an editor needs (offsets are character offsets)."""

    def __init__(self, result: CompileResult, reanalysed_options: set[str] | None = None):
        self.result = result
        self.reanalysed_options = reanalysed_options   # None: everything was analysed afresh
        self.model = result.model
        self.diagnostics = result.diagnostics
        self.files = list(result.model.files)
        self.sources = result.sources
        self.includes: list[tuple[Span, Path | None]] = []   # (include string, the file it names)
        self._index: tuple[dict, dict] | None = None

    def _indexes(self) -> tuple[dict[Path, list[Reference]], dict[Path, list[tuple[Span, object]]]]:
        """References and declarations by file, built on the first query (most analyses get none)."""
        if self._index is None:
            refs: dict[Path, list[Reference]] = {}
            for r in self.result.references:
                refs.setdefault(r.span.file, []).append(r)
            decls: dict[Path, list[tuple[Span, object]]] = {}
            for decl in _declarations(self.model):
                decls.setdefault(decl.name_span.file, []).append((decl.name_span, decl))
            self._index = (refs, decls)
        return self._index

    @property
    def has_errors(self) -> bool:
        return self.result.has_errors

    def target_at(self, path: Path, offset: int):
        """The declaration named at this position (by a reference or by the declaration itself)."""
        path = normalise(path)
        refs, decls = self._indexes()
        for r in refs.get(path, ()):
            if r.span.start <= offset <= r.span.end:
                return r.target
        for span, decl in decls.get(path, ()):
            if span.start <= offset <= span.end:
                return decl
        return None

    def definition_at(self, path: Path, offset: int) -> Span | None:
        target = self.target_at(path, offset)
        return target.name_span if target is not None else None

    def references_at(self, path: Path, offset: int) -> list[Span]:
        """Every place that names the declaration at this position, the declaration first."""
        target = self.target_at(path, offset)
        if target is None:
            return []
        spans = [target.name_span]
        for refs in self._indexes()[0].values():
            spans.extend(r.span for r in refs if r.target is target)
        return spans

    def includes_of(self, path: Path) -> list[Span]:
        """The include strings (quotes included) that name the file `path`."""
        path = normalise(path)
        return [span for span, target in self.includes if target == path]

    def hover_at(self, path: Path, offset: int) -> str | None:
        target = self.target_at(path, offset)
        return describe(target) if target is not None else None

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

    def completions_at(self, path: Path, offset: int) -> list[Completion]:
        from .completion import complete

        path = normalise(path)
        source = self.sources.get(path)
        text = source.text if source is not None else ""
        return complete(self, path, text, offset)


def _declarations(model: M.Model):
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


def signature(decl) -> str:
    """A one-line declaration of a Model object, as it would be written in source."""
    def extras(d):
        out = ""
        if getattr(d, "range", None) is not None:
            out += f" [{d.range}]"
        if getattr(d, "measure", None) is not None:
            out += f' "{d.measure}"'
        return out

    if isinstance(decl, M.Option):
        params = ", ".join(f"{p.type} @{p.name}" for p in decl.params)
        return f"option {decl.name}" + (f"({params})" if params else "")
    if isinstance(decl, M.BasicBehavior):
        return f"behavior {decl.name}(" + ", ".join(f"{p.type} {p.name}" for p in decl.params) + ")"
    if isinstance(decl, M.InputSymbol):
        params = "(" + ", ".join(f"{p.type} {p.name}" for p in decl.params) + ")" if decl.has_param_list else ""
        return f"{decl.type} input {decl.name}{extras(decl)}{params}"
    if isinstance(decl, M.OutputSymbol):
        return f"{decl.type} {decl.kind.value} {decl.name}{extras(decl)}"
    if isinstance(decl, M.Constant):
        return f"float const {decl.name} = {decl.text}" + (f' "{decl.measure}"' if decl.measure else "")
    if isinstance(decl, M.Parameter):
        return f"{decl.type} {decl.qualified}{extras(decl)}"
    if isinstance(decl, M.Enumeration):
        return f"enum {decl.name}{' internal' if decl.internal else ''} {{ " + ", ".join(
            e.name for e in decl.elements) + " }"
    if isinstance(decl, M.EnumElement):
        return f"{decl.qualified} (element {decl.index} of enum {decl.enumeration.name})"
    if isinstance(decl, M.State):
        kind = ("initial " if decl.is_initial else "") + ("target " if decl.is_target else "")
        coop = f" capacity {decl.capacity}" if decl.capacity else (
            f" synchronized {decl.synchronized}" if decl.synchronized else "")
        return f"{kind}state {decl.name}{coop}"
    if isinstance(decl, M.Agent):
        return f'agent {decl.name}("{decl.title}", {decl.root.name if decl.root else "?"})'
    if isinstance(decl, M.Namespace):
        return f'namespace {decl.name}("{decl.title}")'
    return str(decl)


def describe(decl) -> str:
    """Hover text: the signature, then the doc comment."""
    text = signature(decl)
    doc = getattr(decl, "description", "")
    if isinstance(decl, M.EnumElement):
        doc = decl.enumeration.description
    return text + ("\n\n" + doc if doc else "")
