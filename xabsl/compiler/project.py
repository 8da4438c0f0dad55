"""Project loading: the root file and, transitively, every file it includes (language spec 2.2-2.3).

Files are identified by their normalised absolute path, so one file reached by two paths is one
file, and include cycles are reported and cut instead of looping. Parsing goes through a
`ParseCache` keyed by file content, so a re-check parses only files whose text changed. An include
path no file system can hold (a NUL byte, a name too long) is a diagnostic like any other.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from .. import diagnostics as D
from ..diagnostics import Diagnostic
from ..parser import ast as A
from ..parser import parse
from ..parser.incremental import reparse_state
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
    """Parsed files keyed by path, re-parsed only when their text changes (and then, after an edit
    inside one state of a file without errors, only that state: `reparse_state`)."""
    _entries: dict[Path, ParsedFile] = field(default_factory=dict)
    parse_count: int = 0   # how many parses were actually run (observable by tests)
    state_reparse_count: int = 0   # how many of them parsed one edited state only
    resolved: dict[tuple[Path, str], Path] = field(default_factory=dict)   # include -> normalised path

    def get(self, path: Path, text: str, encoding: str = "utf-8") -> ParsedFile:
        entry = self._entries.get(path)
        if entry is not None and entry.source.text == text:
            return entry
        source = SourceFile(path, text, encoding)
        # An edit inside one state of a file without errors (typing in the editor): only that
        # state is parsed again.
        tree = None
        if entry is not None and not entry.diagnostics and entry.source.encoding == encoding:
            tree = reparse_state(entry.source, entry.ast, source)
        if tree is not None:
            diags = []
            self.state_reparse_count += 1
        else:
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
    except (OSError, ValueError):   # ValueError: a path the OS cannot take (NUL, lone surrogate)
        return None


@dataclass
class LoadedProject:
    root: Path
    files: list[ParsedFile]            # include order: a file, then what it includes (pre-order)
    diagnostics: list[Diagnostic]      # include problems (syntax diagnostics stay with the files)


def normalise(path: Path) -> Path:
    return Path(path).expanduser().resolve()


def shown(raw: str) -> str:
    """An include path as messages quote it: control characters and lone surrogates escaped, so
    a message never carries a NUL or a terminal escape, and always prints."""
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in raw)


def include_target(directory: Path, raw: str) -> Path | str:
    """The normalised path an include names (relative to `directory`; a leading "/" is joined
    too, as the reference does), or why no file can have that path."""
    if "\0" in raw:
        return "it contains a NUL byte"
    try:
        target = normalise(directory / raw.lstrip("/"))
        target.lstat()  # what the OS refuses to look up (a name too long) is said here, once
    except (FileNotFoundError, NotADirectoryError):
        return target  # a missing file: reported where the include is read
    except UnicodeEncodeError:  # a lone surrogate, from an editor buffer
        return "it contains a character that file names cannot hold"
    except OSError as exc:
        return exc.strerror or str(exc)
    except ValueError as exc:
        return str(exc)
    return target


def load_project(root: Path, cache: ParseCache,
                 read: Callable[[Path], tuple[str, str] | None] = read_disk) -> LoadedProject:
    """Load `root` and every file reached through includes."""
    diags: list[Diagnostic] = []
    files: list[ParsedFile] = []
    done: set[Path] = set()
    visiting: list[Path] = []

    try:
        root = normalise(root)
        content = read(root)
    except (OSError, ValueError):   # a root path the OS cannot take
        content = None
    if content is None:
        diags.append(D.error(D.UNREADABLE, f"cannot read `{shown(str(root))}`", None, file=root))
        return LoadedProject(Path(root), files, diags)

    def visit(path: Path, content: tuple[str, str]) -> None:
        done.add(path)
        visiting.append(path)
        parsed = cache.get(path, *content)
        files.append(parsed)
        seen_strings: set[str] = set()
        for inc in parsed.ast.includes:
            raw = inc.path.value
            if raw in seen_strings:
                diags.append(D.error(D.DUPLICATE_INCLUDE, f'"{shown(raw)}" is included twice in this file', inc.span))
                continue
            seen_strings.add(raw)
            if not raw.endswith(SOURCE_SUFFIXES):
                diags.append(D.error(D.INCLUDE_EXTENSION,
                                     f'included file "{shown(raw)}" does not end in .xabsl or .yabsl', inc.path.span))
                continue
            key = (path.parent, raw)
            target = cache.resolved.get(key)
            if target is None:
                target = include_target(path.parent, raw)
                if isinstance(target, str):
                    diags.append(D.error(D.BAD_INCLUDE_PATH,
                                         f'include path "{shown(raw)}" cannot name a file: {target}', inc.path.span))
                    continue
                cache.resolved[key] = target
            if target in visiting:
                chain = " -> ".join(p.name for p in visiting[visiting.index(target):]) + f" -> {target.name}"
                diags.append(D.warning(D.INCLUDE_CYCLE, f"include cycle: {chain}", inc.span,
                                       "each file is compiled once; the cycle is cut here"))
                continue
            if target in done:
                continue
            try:
                sub = read(target)
            except (OSError, ValueError):   # a reader that does not catch what the OS refuses
                sub = None
            if sub is None:
                if os.path.exists(target):
                    diags.append(D.error(D.UNREADABLE, f'cannot read included file "{shown(raw)}"', inc.path.span))
                else:
                    diags.append(D.error(D.INCLUDE_NOT_FOUND, f'included file "{shown(raw)}" not found',
                                         inc.path.span, f"looked for {shown(str(target))}"))
                continue
            visit(target, sub)
        visiting.pop()

    visit(root, content)
    return LoadedProject(root, files, diags)
