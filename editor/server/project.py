"""The project the IDE edits: a root directory, its agents file, and guarded file access.

Every path that comes from the browser is relative to the project root and passes through
`Project.resolve`, which refuses absolute paths, `..` components and symlinks that resolve outside
the root (`Forbidden`, HTTP 403). Saves are atomic: the text goes to a temporary file in the same
directory, is fsync'ed, and replaces the target with `os.replace`, so a crash leaves either the old
or the new file, never half of one.
"""
from __future__ import annotations

import errno
import hashlib
import os
import re
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from xabsl.atomic import write_atomic
from xabsl.compiler.project import SOURCE_SUFFIXES, ParseCache, load_project, read_disk

AGENTS_FILE_NAME = "agents.xabsl"

_AGENT = re.compile(r"^\s*agent\s+[A-Za-z_][\w.]*\s*\(", re.MULTILINE)
_SKIPPED_DIRS = {".git", "node_modules", "__pycache__", ".venv"}


class ProjectError(Exception):
    """A request the project refuses; `status` is the HTTP status to answer with."""

    status = 400


class Forbidden(ProjectError):
    """The path lies outside the project root or is not a source file."""

    status = 403


class NotFound(ProjectError):
    status = 404


class Conflict(ProjectError):
    """The file changed on disk since the client read it."""

    status = 409


class StorageError(ProjectError):
    """The file system refused a save for a reason of its own (disk full, I/O error)."""

    status = 500


def _refusal(rel: str, exc: OSError) -> ProjectError:
    """What the browser is told when the file system refuses `rel`: a 4xx for the requests that
    cannot work (no permission, a name too long, a directory), else a 500, always with a reason."""
    reason = exc.strerror or str(exc)
    rel = rel if len(rel) <= 80 else rel[:60] + "\u2026" + rel[-12:]
    if isinstance(exc, PermissionError):
        return Forbidden(f"{rel}: {reason}")
    if exc.errno in (errno.ENAMETOOLONG, errno.EISDIR, errno.ENOTDIR, errno.EINVAL, errno.ELOOP):
        return ProjectError(f"{rel}: {reason}")
    return StorageError(f"cannot save {rel}: {reason}")


class UsageError(Exception):
    """The command line named no usable project."""


@dataclass(frozen=True)
class FileContent:
    text: str
    encoding: str
    mtime_ns: int
    sha256: str


def decode(data: bytes) -> tuple[str, str]:
    """Source bytes to text: UTF-8 if valid, else Latin-1 (which never fails)."""
    try:
        return data.decode("utf-8"), "utf-8"
    except UnicodeDecodeError:
        return data.decode("latin-1"), "latin-1"


def digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def source_files(root: Path) -> list[Path]:
    """Every .xabsl/.yabsl file under `root`, sorted, skipping hidden and tool directories."""
    found = []
    for current, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d not in _SKIPPED_DIRS and not d.startswith("."))
        found.extend(Path(current) / name for name in files
                     if name.endswith(SOURCE_SUFFIXES) and not name.startswith("."))
    return sorted(found)


def find_agents_file(directory: Path) -> Path:
    """The agents file of a directory: `agents.xabsl`, else the single file declaring agents."""
    candidate = directory / AGENTS_FILE_NAME
    if candidate.is_file():
        return candidate
    found = []
    for path in source_files(directory):
        if not path.is_file():
            continue
        text, _ = decode(path.read_bytes())
        if _AGENT.search(text):
            found.append(path)
    if len(found) == 1:
        return found[0]
    if not found:
        raise UsageError(f"no {AGENTS_FILE_NAME} and no file declaring agents in {directory}")
    names = ", ".join(str(p.relative_to(directory)) for p in found)
    raise UsageError(f"several files declare agents in {directory} ({names}); name one of them")


class Project:
    """A project root plus its agents file; all file access of the IDE goes through here."""

    def __init__(self, root: Path, agents_file: Path):
        self.root = root.resolve()
        self.agents_file = agents_file.resolve()
        # sha256 of the content last read or written through the API, per absolute path; the
        # file watcher compares against it so the IDE's own saves are not reported as external.
        self.known: dict[Path, str] = {}

    @classmethod
    def open(cls, target: Path) -> "Project":
        """Open a project from a directory or an agents file."""
        target = target.expanduser()
        if target.is_dir():
            return cls(target, find_agents_file(target.resolve()))
        if target.is_file():
            if target.suffix not in SOURCE_SUFFIXES:
                raise UsageError(f"{target} is not a .xabsl file")
            return cls(target.resolve().parent, target)
        raise UsageError(f"{target} does not exist")

    # -- paths -------------------------------------------------------------------------------

    def resolve(self, rel: str, *, must_exist: bool = True, suffixes: tuple[str, ...] = SOURCE_SUFFIXES) -> Path:
        """The absolute, symlink-free path of a project-relative path with one of `suffixes`
        (the behavior sources unless told), or `Forbidden`."""
        if not rel or "\x00" in rel or "\\" in rel:
            raise Forbidden("invalid path")
        pure = PurePosixPath(rel)
        if pure.is_absolute() or rel.startswith("~") or re.match(r"^[A-Za-z]:", rel):
            raise Forbidden("absolute paths are not allowed")
        if any(part == ".." for part in pure.parts):
            raise Forbidden("'..' is not allowed in paths")
        path = (self.root / pure).resolve()
        if not path.is_relative_to(self.root):
            raise Forbidden("the path resolves outside the project")
        if path.suffix not in suffixes:
            raise Forbidden(f"only {' and '.join(suffixes)} files can be opened")
        try:
            is_dir = path.is_dir()
        except OSError as exc:  # a name too long, for one: is_dir raises for that
            raise _refusal(rel, exc) from None
        if is_dir:
            raise ProjectError(f"{rel} is a directory")
        if must_exist and not path.is_file():
            raise NotFound(f"{rel} does not exist")
        return path

    def relative(self, path: Path) -> str | None:
        """The project-relative POSIX path of an absolute path, or None if outside the root."""
        resolved = Path(os.path.normpath(path))
        try:
            return resolved.relative_to(self.root).as_posix()
        except ValueError:
            try:
                return resolved.resolve().relative_to(self.root).as_posix()
            except (ValueError, OSError):
                return None

    # -- reading and writing -----------------------------------------------------------------

    def read(self, rel: str) -> FileContent:
        path = self.resolve(rel)
        data = path.read_bytes()
        text, encoding = decode(data)
        sha = digest(data)
        self.known[path] = sha
        return FileContent(text, encoding, path.stat().st_mtime_ns, sha)

    def write(self, rel: str, text: str, *, encoding: str = "utf-8",
              base_sha: str | None = None) -> FileContent:
        """Save atomically. With `base_sha`, refuse (`Conflict`) if the disk content differs."""
        path = self.resolve(rel, must_exist=False)
        if not path.parent.is_dir():
            raise NotFound(f"directory of {rel} does not exist")
        try:
            data = text.encode(encoding)
        except (UnicodeEncodeError, LookupError):
            encoding, data = "utf-8", text.encode("utf-8")
        try:
            if base_sha is not None and path.exists() and digest(path.read_bytes()) != base_sha:
                raise Conflict(f"{rel} changed on disk")
            write_atomic(path, data)
        except OSError as exc:
            raise _refusal(rel, exc) from None
        sha = digest(data)
        self.known[path] = sha
        return FileContent(text, encoding, path.stat().st_mtime_ns, sha)

    def delete(self, rel: str) -> None:
        """Remove a source file of the project (never the agents file)."""
        path = self.resolve(rel)
        if path == self.agents_file:
            raise ProjectError("the agents file cannot be deleted")
        try:
            path.unlink()
        except OSError as exc:
            raise _refusal(rel, exc) from None
        self.known.pop(path, None)

    # -- the project tree --------------------------------------------------------------------

    def tree(self, compilation: list[Path] | None = None) -> dict:
        """The project tree: the agents file, its includes (transitively) and other sources.

        `compilation` (the analysis service's file list) wins when given; otherwise the includes
        are resolved by the compiler's own project loader, reading only files inside the root.
        """
        if compilation:
            included = [Path(os.path.normpath(p)) for p in compilation]
        else:
            def read_inside(path: Path):
                return read_disk(path) if self.relative(path) is not None else None

            loaded = load_project(self.agents_file, ParseCache(), read_inside)
            included = [f.path for f in loaded.files]
        files = []
        listed: set[str] = set()
        for path in included:
            rel = self.relative(path)
            if rel is None or rel in listed:
                continue
            listed.add(rel)
            files.append({"path": rel, "included": True, "exists": path.is_file(),
                          "agents": path == self.agents_file})
        for path in source_files(self.root):
            rel = path.relative_to(self.root).as_posix()
            if rel in listed or not path.is_file():
                continue
            try:
                self.resolve(rel)
            except ProjectError:
                continue  # e.g. a symlink pointing outside the root
            listed.add(rel)
            files.append({"path": rel, "included": False, "exists": True, "agents": False})
        return {"root": self.root.name, "agents": self.relative(self.agents_file), "files": files}

