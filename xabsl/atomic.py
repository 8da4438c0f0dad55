"""Atomic file replacement: readers see either the old file or the complete new one, never a part.

The data goes to a temporary file in the target's directory (so `os.replace` stays on one file
system), is flushed and fsynced, and then renamed over the target. On any failure the temporary
file is removed and the target is left untouched.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path


def write_atomic(path: Path, data: str | bytes) -> None:
    """Replace `path` with `data` atomically. Text is written as UTF-8 without newline translation.

    Keeps the permission bits of an existing target; a new file gets the usual umask defaults.
    Raises OSError when the directory is not writable (the target is then unchanged).
    """
    path = Path(path)
    payload = data.encode("utf-8") if isinstance(data, str) else data
    directory = path.parent if str(path.parent) else Path(".")
    # The name is cut: a target whose name is near the file system's limit must still be savable.
    fd, tmp = tempfile.mkstemp(prefix="." + path.name[:48] + ".", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(payload)
            f.flush()
            os.fsync(f.fileno())
        try:
            mode = os.stat(path).st_mode & 0o7777
        except FileNotFoundError:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    # The rename itself is durable only once the directory entry is synced (POSIX).
    try:
        dir_fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dir_fd)
    except OSError:
        pass
    finally:
        os.close(dir_fd)
