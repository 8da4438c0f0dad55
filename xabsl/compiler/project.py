"""Project loading: the root file and, transitively, every file it includes (language spec 2.2-2.3).

Files are identified by their normalised absolute path, so one file reached by two paths is one
file, and include cycles are reported and cut instead of looping. Parsing goes through a
`ParseCache` keyed by file content, so a re-check parses only files whose text changed.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from .. import diagnostics as D
from ..diagnostics import Diagnostic
from ..parser import ast as A
from ..parser import parse
from ..source import SourceFile, decode

SOURCE_SUFFIXES = (".xabsl", ".yabsl")


@dataclass
class ParsedFile:
    path: Path
    source: SourceFile
    ast: A.File
    diagnostics: list[Diagnostic]


@dataclass
class ParseCache:
    """Parsed files keyed by path, re-parsed only when their text changes."""
    _entries: dict[Path, ParsedFile] = field(default_factory=dict)
    parse_count: int = 0   # how many parses were actually run (observable by tests)
    resolved: dict[tuple[Path, str], Path] = field(default_factory=dict)   # include -> normalised path

    def get(self, path: Path, text: str, encoding: str = "utf-8") -> ParsedFile:
        entry = self._entries.get(path)
        if entry is not None and entry.source.text == text:
            return entry
        source = SourceFile(path, text, encoding)
        tree, diags = parse(source)
        self.parse_count += 1
        entry = ParsedFile(path, source, tree, diags)
        self._entries[path] = entry
        return entry

    def forget(self, path: Path) -> None:
        self._entries.pop(path, None)


def read_disk(path: Path) -> tuple[str, str] | None:
    """The text and encoding of a file on disk, or None when it cannot be read."""
    try:
        return decode(path.read_bytes())
    except OSError:
        return None


@dataclass
class LoadedProject:
    root: Path
    files: list[ParsedFile]            # include order: a file, then what it includes (pre-order)
    diagnostics: list[Diagnostic]      # include problems (syntax diagnostics stay with the files)


def normalise(path: Path) -> Path:
    return Path(path).expanduser().resolve()


def load_project(root: Path, cache: ParseCache,
                 read: Callable[[Path], tuple[str, str] | None] = read_disk) -> LoadedProject:
    """Load `root` and every file reached through includes."""
    root = normalise(root)
    diags: list[Diagnostic] = []
    files: list[ParsedFile] = []
    done: set[Path] = set()
    visiting: list[Path] = []

    content = read(root)
    if content is None:
        diags.append(D.error(D.UNREADABLE, f"cannot read `{root}`", None, file=root))
        return LoadedProject(root, files, diags)

    def visit(path: Path, content: tuple[str, str]) -> None:
        done.add(path)
        visiting.append(path)
        parsed = cache.get(path, *content)
        files.append(parsed)
        seen_strings: set[str] = set()
        for inc in parsed.ast.includes:
            raw = inc.path.value
            if raw in seen_strings:
                diags.append(D.error(D.DUPLICATE_INCLUDE, f'"{raw}" is included twice in this file', inc.span))
                continue
            seen_strings.add(raw)
            if not raw.endswith(SOURCE_SUFFIXES):
                diags.append(D.error(D.INCLUDE_EXTENSION, f'included file "{raw}" does not end in .xabsl or .yabsl',
                                     inc.path.span))
                continue
            # Relative to the including file; a leading "/" is joined too, as the reference does.
            key = (path.parent, raw)
            target = cache.resolved.get(key)
            if target is None:
                target = cache.resolved[key] = normalise(path.parent / raw.lstrip("/"))
            if target in visiting:
                chain = " -> ".join(p.name for p in visiting[visiting.index(target):]) + f" -> {target.name}"
                diags.append(D.warning(D.INCLUDE_CYCLE, f"include cycle: {chain}", inc.span,
                                       "each file is compiled once; the cycle is cut here"))
                continue
            if target in done:
                continue
            sub = read(target)
            if sub is None:
                if target.exists():
                    diags.append(D.error(D.UNREADABLE, f'cannot read included file "{raw}"', inc.path.span))
                else:
                    diags.append(D.error(D.INCLUDE_NOT_FOUND, f'included file "{raw}" not found', inc.path.span,
                                         f"looked for {target}"))
                continue
            visit(target, sub)
        visiting.pop()

    visit(root, content)
    return LoadedProject(root, files, diags)
