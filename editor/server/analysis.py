"""One browser's view of the project: a Workspace with its unsaved buffers, answered as JSON.

The analysis service (`xabsl.compiler.workspace.Workspace`) does all the language work; this module
only turns its values into the messages of the editor protocol: spans become project-relative paths
plus UTF-16 offsets (positions.py), diagnostics become plain objects, graphs become DOT with the
state table needed to link graph nodes and source. Every method is synchronous and must be called
from one thread at a time (the websocket session serialises them).
"""
from __future__ import annotations

import bisect
import importlib
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from xabsl.atomic import write_atomic
from xabsl.format import format_source

from .changes import HeadComparison
from .graph_nodes import call_graph_node_map, option_node_map
from .positions import OffsetMap
from .project import Project, ProjectError, decode

_SEARCH_LIMIT = 500  # matches returned by one project search


def _optional(module: str, name: str):
    """An attribute of an optional module of the toolchain, or None if it does not exist (yet)."""
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError):
        return None


def analysis_available() -> bool:
    """Whether the analysis service (xabsl.compiler.workspace) can be imported."""
    return _optional("xabsl.compiler.workspace", "Workspace") is not None


def _graph_builders():
    """The graph builders of the toolchain (xabsl.compiler.graphs), or Nones if absent."""
    return (_optional("xabsl.compiler.graphs", "option_graph_dot"),
            _optional("xabsl.compiler.graphs", "call_graph_dot"))


@dataclass
class _Text:
    text: str
    offsets: OffsetMap


class AnalysisSession:
    """Buffers, the latest analysis and the editor-protocol answers derived from it."""

    def __init__(self, project: Project, out_dir: Path | None = None):
        self.project = project
        self.out_dir = out_dir or project.root / "build"
        workspace_class = _optional("xabsl.compiler.workspace", "Workspace")
        self.workspace = workspace_class(project.agents_file) if workspace_class else None
        self.buffers: dict[Path, str] = {}
        self.versions: dict[Path, int] = {}
        self.analysis = None
        self.stale = True
        # What the graph pane shows: "option" (state machine only), "agents" (plus the call
        # graph, of `agent` or of all agents) or "decision" (plus the decision tree of `state`).
        self.view = "agents"
        self.agent: str | None = None
        self.state: str | None = None
        # Option graph options: the common decision expanded into edges from every state, and
        # the graph of HEAD and the current text merged ("changes since HEAD", changes.py).
        self.expand_common = False
        self.changes = False
        self._head: HeadComparison | None = None
        self._texts: dict[Path, _Text] = {}

    @property
    def available(self) -> bool:
        return self.workspace is not None

    # -- buffers ------------------------------------------------------------------------------

    def set_buffer(self, path: Path, text: str, version: int) -> None:
        self.versions[path] = version
        if self.buffers.get(path) == text:
            return  # nothing to analyse again
        self.buffers[path] = text
        self._texts.pop(path, None)
        if self.workspace is not None:
            self.workspace.set_buffer(path, text)
        self.stale = True

    def drop_buffer(self, path: Path) -> None:
        self.buffers.pop(path, None)
        self.versions.pop(path, None)
        self._texts.pop(path, None)
        if self.workspace is not None:
            self.workspace.drop_buffer(path)
        self.stale = True

    def invalidate(self, path: Path) -> None:
        self._texts.pop(path, None)
        if self.workspace is not None:
            self.workspace.invalidate(path)
        self.stale = True

    def ensure_analyzed(self) -> bool:
        """Analyse if anything changed since the last analysis; True if it ran."""
        if not self.stale or self.workspace is None:
            return False
        self.analysis = self.workspace.analyze()
        self.stale = False
        return True

    # -- positions ----------------------------------------------------------------------------

    def _text(self, path: Path) -> _Text:
        """The text spans of `path` refer to: the buffer, else what the analysis read, else disk."""
        text = self.buffers.get(path)
        if text is None and self.analysis is not None:
            source = getattr(self.analysis, "sources", {}).get(path)
            text = source.text if source is not None else None
        cached = self._texts.get(path)
        if cached is not None and (text is None or cached.text is text or cached.text == text):
            return cached
        if text is None:
            try:
                text, _ = decode(path.read_bytes())
            except OSError:
                text = ""
        cached = self._texts[path] = _Text(text, OffsetMap(text))
        return cached

    def offset_in(self, path: Path, utf16_offset: int) -> int:
        return self._text(path).offsets.from_utf16(utf16_offset)

    def span_json(self, span) -> dict | None:
        if span is None:
            return None
        path = Path(span.file)
        offsets = self._text(path).offsets
        return {
            "path": self.project.relative(path),
            "from": offsets.to_utf16(span.start),
            "to": offsets.to_utf16(span.end),
            "line": span.line, "col": span.col, "end_line": span.end_line, "end_col": span.end_col,
        }

    # -- analysis results -----------------------------------------------------------------------

    def diagnostics_json(self, diagnostics=None) -> list[dict]:
        """The analysis' diagnostics (or the given ones) as protocol objects."""
        if diagnostics is None:
            diagnostics = self.analysis.diagnostics if self.analysis is not None else []
        result = []
        for diag in diagnostics:
            span = self.span_json(diag.span)
            path = getattr(diag, "path", None) if span is None else None
            result.append({
                "code": diag.code,
                "severity": diag.severity.value,
                "message": diag.message,
                "hints": list(diag.hints),
                "span": span,
                "path": span["path"] if span else (self.project.relative(Path(path)) if path else None),
            })
        return result

    def files(self) -> list[Path]:
        if self.analysis is None:
            return []
        return list(self.analysis.files)

    def analysis_message(self) -> dict:
        return {
            "type": "analysis",
            "available": self.available,
            "versions": {self.project.relative(p): v for p, v in self.versions.items()},
            "diagnostics": self.diagnostics_json(),
            "files": [self.project.relative(p) for p in self.files()],
            "options": self.options_json(),
            "nodes": self.graph_nodes_json(),
        }

    def graph_nodes_json(self) -> dict:
        """Where the call-graph nodes `option_X`, `behavior_X` and `agent_X` are declared."""
        model = self.analysis.model if self.analysis is not None else None
        if model is None:
            return {}
        nodes = {}
        for prefix, decls in (("option_", model.options.values()), ("behavior_", model.basic_behaviors.values()),
                              ("agent_", model.agents)):
            for decl in decls:
                span = getattr(decl, "name_span", None) or getattr(decl, "span", None)
                nodes[prefix + decl.name] = self.span_json(span)
        return nodes

    def options_json(self) -> dict:
        """Where each option is defined (for the call graph and navigation)."""
        model = self.analysis.model if self.analysis is not None else None
        if model is None:
            return {}
        return {name: self.span_json(option.span) for name, option in model.options.items()}

    def _file_has_errors(self, path: Path) -> bool:
        if self.analysis is None:
            return True
        for diag in self.analysis.diagnostics:
            diag_path = diag.span.file if diag.span else getattr(diag, "path", None)
            if diag.severity.value == "error" and diag_path and Path(diag_path) == path:
                return True
        return False

    def graph_message(self, path: Path) -> dict:
        """The state machine of the option defined in `path`, plus the agent call graph.

        `ok` is false while the file has errors (or the graph cannot be built): the browser then
        keeps the last good graph, dimmed. When the parser recovered the option despite the
        errors, its graph comes too, with `recovered` set: drawn when there is no good one.
        """
        message: dict[str, Any] = {"type": "graph", "path": self.project.relative(path),
                                   "version": self.versions.get(path), "ok": False}
        if self.analysis is None:
            message["error"] = "the analysis service is not available"
            return message
        option_graph, call_graph = _graph_builders()
        if option_graph is None or call_graph is None:
            message["error"] = "the graph builders are not available"
            return message
        model = self.analysis.model
        option = self.analysis.option_at(path, 0)
        message["option"] = option
        known = model is not None and option in model.options
        try:
            if self.view == "agents":
                agent = self.agent if model is not None and model.agent(self.agent or "") is not None else None
                message["call_dot"] = call_graph(model, agent, option if known else None)
                message["agent"] = agent
        except Exception as exc:  # a graph builder failing must not end the session
            message["call_error"] = f"{type(exc).__name__}: {exc}"
        message["node_map"] = call_graph_node_map(model, self.span_json)
        if option is None:
            message["error"] = "the file has errors" if self._file_has_errors(path) else "no option is defined in this file"
            return message
        definition = model.options.get(option) if model is not None else None
        if definition is None:
            message["error"] = "the file has errors" if self._file_has_errors(path) else f"option {option} is not in the model"
            return message
        recovered = self._file_has_errors(path)
        try:
            message["dot"] = option_graph(model, option, expand_common=self.expand_common)
            if self.changes:
                self._head = self._head or HeadComparison(self.project.agents_file)
                message.update(self._head.option_changes(model, option, self.expand_common))
        except Exception as exc:
            message["error"] = f"{type(exc).__name__}: {exc}"
            return message
        message["states"] = [
            {"name": s.name, "id": f"state_{s.name}", "span": self.span_json(s.span),
             "initial": bool(s.is_initial), "target": bool(s.is_target)}
            for s in definition.states
        ]
        if recovered:
            message["error"] = "the file has errors"
            message["recovered"] = True
        else:
            message["ok"] = True
        if self.view == "decision" and self.state and any(s.name == self.state for s in definition.states):
            decision_graph = _optional("xabsl.compiler.graphs", "decision_tree_dot")
            if decision_graph is not None:
                try:
                    message["decision_dot"] = decision_graph(model, option, self.state)
                    message["decision_state"] = self.state
                except Exception as exc:
                    message["decision_error"] = f"{type(exc).__name__}: {exc}"
        message["node_map"].update(option_node_map(model, option, message.get("decision_state"), self.span_json))
        return message

    def format(self, path: Path, text: str) -> dict:
        """The text of `path` in the canonical layout (`text` None when it does not parse)."""
        result = format_source(text, path)
        return {"text": result.text, "diagnostics": self.diagnostics_json(result.diagnostics)}

    # -- requests at a position ---------------------------------------------------------------

    def completions(self, path: Path, offset: int) -> list[dict]:
        if self.analysis is None:
            return []
        items = self.analysis.completions_at(path, self.offset_in(path, offset))
        return [{"label": c.label, "kind": getattr(c.kind, "value", c.kind), "detail": c.detail,
                 "insert_text": c.insert_text} for c in items]

    def hover(self, path: Path, offset: int) -> str | None:
        if self.analysis is None:
            return None
        return self.analysis.hover_at(path, self.offset_in(path, offset))

    def definition(self, path: Path, offset: int) -> dict | None:
        if self.analysis is None:
            return None
        return self.span_json(self.analysis.definition_at(path, self.offset_in(path, offset)))

    def references(self, path: Path, offset: int) -> list[dict]:
        if self.analysis is None:
            return []
        spans = self.analysis.references_at(path, self.offset_in(path, offset))
        found = []
        for span in spans:
            item = self.span_json(span)
            if item and item["path"]:
                text = self._text(Path(span.file)).text  # the line of code, for the References panel
                start = text.rfind("\n", 0, span.start) + 1
                end = text.find("\n", span.start)
                item["text"] = text[start:end if end >= 0 else None].strip()[:200]
                found.append(item)
        return found

    def state_at(self, path: Path, offset: int) -> str | None:
        if self.analysis is None:
            return None
        return self.analysis.state_at(path, self.offset_in(path, offset))

    # -- project-wide requests ------------------------------------------------------------------

    def search(self, query: str, *, regex: bool = False, case: bool = False) -> dict:
        """Matches of `query` in every source file of the project (open buffers win)."""
        if not query:
            return {"matches": [], "truncated": False}
        flags = 0 if case else re.IGNORECASE
        try:
            pattern = re.compile(query if regex else re.escape(query), flags)
        except re.error as exc:
            return {"matches": [], "truncated": False, "error": f"bad regular expression: {exc}"}
        matches: list[dict] = []
        for entry in self.project.tree(self.files())["files"]:
            try:
                path = self.project.resolve(entry["path"])
            except ProjectError:
                continue
            text = self._text(path)
            line_starts = [0] + [m.end() for m in re.finditer("\n", text.text)]
            for match in pattern.finditer(text.text):
                if match.end() == match.start():
                    continue
                line = _line_of(line_starts, match.start())
                start_of_line = line_starts[line - 1]
                end_of_line = text.text.find("\n", start_of_line)
                matches.append({
                    "path": entry["path"], "line": line, "col": match.start() - start_of_line + 1,
                    "from": text.offsets.to_utf16(match.start()), "to": text.offsets.to_utf16(match.end()),
                    "text": text.text[start_of_line:end_of_line if end_of_line >= 0 else None].strip()[:200],
                })
                if len(matches) >= _SEARCH_LIMIT:
                    return {"matches": matches, "truncated": True}
        return {"matches": matches, "truncated": False}

    def compile(self) -> dict:
        """Write the intermediate code and the symbol table of the current analysis."""
        if self.analysis is None:
            return {"ok": False, "message": "the analysis service is not available", "diagnostics": []}
        diagnostics = self.diagnostics_json()
        errors = [d for d in diagnostics if d["severity"] == "error"]
        if errors:
            return {"ok": False, "message": f"{len(errors)} error(s): nothing written", "diagnostics": diagnostics}
        emit_ic = _optional("xabsl.compiler.backends.ic", "emit_ic")
        emit_symtab = _optional("xabsl.compiler.backends.symtab", "emit_symtab")
        if emit_ic is None:
            return {"ok": False, "message": "the intermediate-code back end is not available",
                    "diagnostics": diagnostics}
        stem = self.project.root.name
        model = self.analysis.model
        backend_diagnostics: list = []  # what the IC back end reports (warnings)
        outputs = [(f"{stem}.ic", lambda: emit_ic(model, backend_diagnostics))]
        if emit_symtab is not None:
            outputs.append((f"{stem}.syms", lambda: emit_symtab(model)))
        texts = []
        for name, emit in outputs:  # everything is generated before anything is written
            try:
                texts.append((name, emit()))
            except Exception as exc:  # a bug in a back end, never a property of the behavior
                return {"ok": False, "message": f"{name}: internal error {type(exc).__name__}: {exc}",
                        "diagnostics": diagnostics}
        self.out_dir.mkdir(parents=True, exist_ok=True)
        written = []
        for name, text in texts:
            target = self.out_dir / name
            # The back end decides the line ends (CR LF for the IC); the text is written as is.
            write_atomic(target, text.encode("utf-8"))
            written.append(self.project.relative(target) or str(target))
        return {"ok": True, "message": "wrote " + ", ".join(written), "written": written,
                "diagnostics": diagnostics + self.diagnostics_json(backend_diagnostics)}

    def doc_preview(self, option: str) -> dict:
        render = _optional("docs_gen", "render_option_preview")
        if render is None:
            return {"available": False, "message": "documentation preview not available"}
        if self.analysis is None or self.analysis.model is None:
            return {"available": False, "message": "no model"}
        try:
            return {"available": True, "html": render(self.analysis.model, option)}
        except Exception as exc:
            return {"available": False, "message": f"{type(exc).__name__}: {exc}"}

    def agents(self) -> list[dict]:
        model = self.analysis.model if self.analysis is not None else None
        if model is None:
            return []
        return [{"name": a.name, "title": a.title, "root": getattr(a.root, "name", a.root)}
                for a in model.agents]


def _line_of(line_starts: list[int], offset: int) -> int:
    return bisect.bisect_right(line_starts, offset)

