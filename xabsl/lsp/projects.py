"""Which behavior a document belongs to, and one `Workspace` per behavior.

A document belongs to the compilation of an agents file: the one named on the command line or in
the client's initialisation options, else the nearest `agents.xabsl` above it (up to the
workspace folder) whose compilation includes it, else the document is a compilation of its own.
Open documents are unsaved buffers of every workspace, so they override the disk exactly as in
the IDE; everything else the server knows comes from `Workspace.analyze()`.
"""
from __future__ import annotations

from pathlib import Path

from ..compiler.project import normalise, read_disk
from ..compiler.workspace import Workspace
from ..lang.queries import Queries
from .positions import LspPositions

AGENTS_FILE_NAME = "agents.xabsl"


class Project:
    """One compilation: its Workspace and the latest analysis of it."""

    def __init__(self, root: Path, buffers: dict[Path, str]):
        self.root = root
        self.workspace = Workspace(root)
        for path, text in buffers.items():
            self.workspace.set_buffer(path, text)
        self._analysis: Queries | None = None
        # what was last published per file: (document version, LSP diagnostics)
        self.published: dict[Path, tuple[int | None, list]] = {}

    def analysis(self) -> Queries:
        """The queries over the snapshot of the current buffers and disk (cheap when nothing changed)."""
        result = self.workspace.analyze()
        if self._analysis is None or self._analysis.result is not result:
            self._analysis = Queries(result)
        return self._analysis

    def includes(self, path: Path) -> bool:
        return path == self.root or path in self.analysis().sources

    def included_last_time(self, path: Path) -> bool:
        """Whether the latest analysis read `path` (without analysing again: for every keystroke)."""
        return path == self.root or (self._analysis is not None and path in self._analysis.sources)


class Projects:
    """The compilations of the open documents, with the documents as unsaved buffers."""

    def __init__(self, agents_file: Path | None = None, folders: list[Path] | None = None):
        self.agents_file = normalise(agents_file) if agents_file else None
        self.folders = [normalise(f) for f in folders or []]
        self.buffers: dict[Path, str] = {}
        self.projects: dict[Path, Project] = {}
        self._positions: dict[Path, LspPositions] = {}   # line tables, rebuilt when a text changes

    # -- buffers ---------------------------------------------------------------------------------

    def set_buffer(self, path: Path, text: str) -> None:
        path = normalise(path)
        self.buffers[path] = text
        for project in self.projects.values():
            project.workspace.set_buffer(path, text)

    def drop_buffer(self, path: Path) -> None:
        """The editor closed the document: the disk is what counts again."""
        path = normalise(path)
        self.buffers.pop(path, None)
        for project in self.projects.values():
            project.workspace.drop_buffer(path)
            project.workspace.invalidate(path)

    def changed_on_disk(self, path: Path) -> None:
        path = normalise(path)
        for project in self.projects.values():
            project.workspace.invalidate(path)

    # -- projects --------------------------------------------------------------------------------

    def _project(self, root: Path) -> Project:
        project = self.projects.get(root)
        if project is None:
            project = self.projects[root] = Project(root, self.buffers)
        return project

    def _candidate_roots(self, path: Path) -> list[Path]:
        if self.agents_file is not None:
            return [self.agents_file]
        folder = next((f for f in self.folders if path.is_relative_to(f)), None)
        roots = []
        for directory in path.parents:
            candidate = directory / AGENTS_FILE_NAME
            if candidate.is_file() or candidate in self.buffers:
                roots.append(candidate)
            if directory == folder:
                break
        return roots

    def project_of(self, path: Path) -> Project:
        """The compilation `path` belongs to (created on first use)."""
        path = normalise(path)
        for project in self.projects.values():
            if project.included_last_time(path):
                return project
        for root in self._candidate_roots(path):
            project = self._project(root)
            if project.includes(path) or self.agents_file is not None:
                return project
        return self._project(path)

    def text(self, path: Path, analysis: Queries | None = None) -> str:
        """The text spans of `path` refer to: the open buffer, else what the analysis read, else disk."""
        path = normalise(path)
        if path in self.buffers:
            return self.buffers[path]
        source = analysis.sources.get(path) if analysis is not None else None
        if source is not None:
            return source.text
        content = read_disk(path)
        return content[0] if content is not None else ""

    def positions(self, path: Path, encoding: str, analysis: Queries | None = None) -> LspPositions:
        text = self.text(path, analysis)
        cached = self._positions.get(path)
        if cached is None or cached.encoding != encoding or cached.text != text:
            cached = self._positions[path] = LspPositions(text, encoding)
        return cached
