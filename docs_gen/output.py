"""Writing the site into a directory without ever losing a user's files.

A directory is written only if it does not exist, is empty, or holds a previous output, which
is recognised by the marker file `MARKER` that lists the files written last time. Files of the
previous output that the new one no longer has are removed; anything else is never touched.
"""
from __future__ import annotations

from pathlib import Path

MARKER = ".xabsl-doc"
_HEADER = "xabsl doc output; files of the last run follow, one per line\n"


class OutputDirectoryError(Exception):
    """The output directory cannot be used (not empty and not a previous output, or a file)."""


def check_output_dir(out: Path) -> list[str]:
    """Raise `OutputDirectoryError` unless `out` may be written; return the files of the
    previous output (empty for a new or empty directory)."""
    if out.exists() and not out.is_dir():
        raise OutputDirectoryError(f"{out} exists and is not a directory")
    if not out.exists():
        return []
    marker = out / MARKER
    if marker.is_file():
        lines = marker.read_text(encoding="utf-8").splitlines()[1:]
        return [line for line in lines if line and not line.startswith("/") and ".." not in line.split("/")]
    if any(out.iterdir()):
        raise OutputDirectoryError(
            f"{out} is not empty and is not the output of a previous 'xabsl doc' "
            f"(no {MARKER} marker); choose another directory or empty it first")
    return []


def write_site(out: Path, files: dict[str, bytes]) -> None:
    """Write `files` (root-relative POSIX paths) into `out` under the rules of this module."""
    previous = check_output_dir(out)
    out.mkdir(parents=True, exist_ok=True)
    for rel, data in files.items():
        target = out / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        if target.is_file() and target.read_bytes() == data:
            continue
        target.write_bytes(data)
    stale = [rel for rel in previous if rel not in files]
    for rel in stale:
        target = out / rel
        if target.is_file():
            target.unlink()
    for rel in sorted({str(Path(r).parent) for r in stale}, key=len, reverse=True):
        directory = out / rel
        while directory != out and directory.is_dir() and not any(directory.iterdir()):
            directory.rmdir()
            directory = directory.parent
    listing = "".join(f"{rel}\n" for rel in sorted(files))
    (out / MARKER).write_text(_HEADER + listing, encoding="utf-8")
