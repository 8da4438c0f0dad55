"""A behavior as it was in a git revision, read through the `git` command.

The XABSL sources of the revision (every `.xabsl`/`.yabsl` file of its tree) are written into a
temporary directory with the repository's layout, so includes resolve as they did in that
revision, also across behavior directories; the Workspace then analyses that copy like any other
behavior.
"""
from __future__ import annotations

import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from ..compiler import CompileResult, compile_project
from ..compiler.project import SOURCE_SUFFIXES


class GitError(Exception):
    """git is missing, the path is not in a repository, or a revision or file does not exist."""


def _git(args: list[str], cwd: Path, data: bytes | None = None) -> bytes:
    try:
        proc = subprocess.run(["git", *args], cwd=cwd, input=data, capture_output=True, check=False)
    except FileNotFoundError:
        raise GitError("git is not installed (Debian: apt-get install git)") from None
    if proc.returncode != 0:
        raise GitError(proc.stderr.decode("utf-8", "replace").strip() or f"git {args[0]} failed")
    return proc.stdout


@dataclass(frozen=True)
class Behavior:
    """A behavior's root file inside a git repository."""
    repository: Path
    agents_file: Path        # relative to `repository`

    @staticmethod
    def of(agents_file: Path) -> "Behavior":
        """The repository holding `agents_file`; GitError when there is none."""
        agents_file = agents_file.resolve()
        directory = agents_file.parent
        if not directory.is_dir():
            raise GitError(f"{agents_file.parent}: no such directory")
        try:
            top = _git(["rev-parse", "--show-toplevel"], directory).decode().strip()
        except GitError:
            raise GitError(f"{agents_file} is not in a git repository") from None
        repository = Path(top).resolve()
        return Behavior(repository, agents_file.relative_to(repository))

    def commit(self, revision: str) -> str:
        """The commit id a revision names; GitError for an unknown revision."""
        if revision.startswith("-"):
            raise GitError(f"unknown revision {revision!r}")
        try:
            return _git(["rev-parse", "--verify", "--quiet", "--end-of-options", f"{revision}^{{commit}}"],
                        self.repository).decode().strip()
        except GitError:
            raise GitError(f"unknown revision {revision!r} in {self.repository}") from None

    def analyze_revision(self, revision: str) -> CompileResult:
        """The analysis of the behavior as committed in `revision`."""
        commit = self.commit(revision)
        listing = _git(["ls-tree", "-r", "-z", "--name-only", commit], self.repository)
        names = [n for n in listing.decode("utf-8", "surrogateescape").split("\0")
                 if n.endswith(SOURCE_SUFFIXES)]
        if self.agents_file.as_posix() not in names:
            raise GitError(f"{self.agents_file.as_posix()} does not exist in revision {revision}")
        scratch = Path(tempfile.mkdtemp(prefix="xabsl-diff-"))
        try:
            self._write_sources(commit, names, scratch)
            return compile_project(scratch / self.agents_file)
        finally:
            shutil.rmtree(scratch, ignore_errors=True)

    def analyze_working_tree(self) -> CompileResult:
        return compile_project(self.repository / self.agents_file)

    def _write_sources(self, commit: str, names: list[str], target: Path) -> None:
        """Every named file of `commit` under `target`, read with one `git cat-file --batch`."""
        request = "".join(f"{commit}:{name}\n" for name in names).encode("utf-8", "surrogateescape")
        out = _git(["cat-file", "--batch"], self.repository, request)
        pos = 0
        for name in names:
            header_end = out.index(b"\n", pos)
            header = out[pos:header_end].split()
            if len(header) != 3:
                raise GitError(f"git cat-file: cannot read {name} of {commit}")
            size = int(header[2])
            data = out[header_end + 1:header_end + 1 + size]
            pos = header_end + 1 + size + 1
            path = target / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
