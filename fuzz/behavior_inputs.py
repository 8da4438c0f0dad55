"""Fuzz inputs for the compiler: one source file of a seed behavior, replaced by arbitrary bytes.

An input is ``KEY\\n`` followed by the file's new bytes, where KEY names a file of one of the seed
behaviors (``tiny_soccer/Options/go_to_ball.xabsl``): the rest of that behavior stays as it is,
so a mutation of one option is checked against real symbols, behaviors and callers. Input that
does not start with a known key replaces the agents file of the first seed behavior whole.

`mutate` is the structure-aware mutator: token insertions (keywords, punctuation, the seeds'
own names and some hostile tokens), token deletions and replacements, swapped, duplicated and
deleted lines, a switch to another file, and now and then libFuzzer's own byte mutations.
"""
from __future__ import annotations

import random
import re
import shutil
from pathlib import Path
from typing import Callable

from xabsl.parser.lexer import KEYWORDS
from xabsl.source import decode

REPO = Path(__file__).resolve().parents[1]
SEED_BEHAVIORS = {
    "tiny_soccer": REPO / "tests" / "fixtures" / "tiny_soccer",
    "soccer": REPO / "examples" / "behaviors" / "soccer",
}
SOURCE_SUFFIX = ".xabsl"
DEFAULT_KEY = "tiny_soccer/agents.xabsl"

_TOKEN = re.compile(rb'[A-Za-z_][\w.]*|\d+(?:\.\d*)?|"[^"\n]*"|//[^\n]*|/\*|\*/|[<>=!]=|&&|\|\||\S')
_PUNCTUATION = [p.encode() for p in "{ } ( ) [ ] ; , = == != < <= > >= && || ! + - * / % ? : @ .. \" /* */ //".split()]
_HOSTILE = [b'include "a\x00b";', b'include "/";', b'include "' + b"n" * 300 + b'";', b"\xff\xfe", b"\xed\xa0\x80",
            b"\x00", b"\r", b"\t", b"\xef\xbb\xbf", b"1e999", b"-0", b"99999999999999999999", b"0x1F",
            b"(" * 40, b"!" * 40, b"/**/", b"/*", b"@", b"\\", b"\xc3\xa9", b"x" * 200]


def source_files(behavior: Path) -> list[Path]:
    return sorted(p for p in behavior.rglob("*" + SOURCE_SUFFIX) if p.is_file())


def seed_behaviors(names: list[str] | None = None) -> dict[str, Path]:
    """The seed behaviors by name: those named (all of them by default)."""
    if names is None:
        return dict(SEED_BEHAVIORS)
    unknown = sorted(set(names) - set(SEED_BEHAVIORS))
    if unknown:
        raise ValueError(f"unknown seed behaviors {', '.join(unknown)}; there are {', '.join(SEED_BEHAVIORS)}")
    if DEFAULT_KEY.split("/", 1)[0] not in names:
        raise ValueError(f"the seed behaviors must include {DEFAULT_KEY.split('/', 1)[0]}: input without a known "
                         f"key replaces {DEFAULT_KEY}")
    return {name: SEED_BEHAVIORS[name] for name in names}


def seed_files(names: list[str] | None = None) -> dict[str, bytes]:
    """Every source file of the seed behaviors (those named) by key."""
    return {f"{name}/{path.relative_to(root).as_posix()}": path.read_bytes()
            for name, root in seed_behaviors(names).items() for path in source_files(root)}


def split(data: bytes, known: dict[str, bytes]) -> tuple[str, bytes]:
    """(key, file bytes) of an input."""
    head, newline, body = data.partition(b"\n")
    key = head.decode("ascii", "replace")
    if newline and key in known:
        return key, body
    return DEFAULT_KEY, data


def join(key: str, body: bytes) -> bytes:
    return key.encode("ascii") + b"\n" + body


def seed_inputs(names: list[str] | None = None) -> list[bytes]:
    """The unmutated seeds: every file of every seed behavior (of those named)."""
    return [join(key, body) for key, body in seed_files(names).items()]


class SeedBehaviors:
    """Copies of the seed behaviors in a scratch directory; `apply` puts an input's bytes in place
    (and the file of the previous input back), so the compiler reads them as `xabsl check` would.
    `names`: only these seed behaviors (an input for another one replaces the default file)."""

    def __init__(self, scratch: Path, names: list[str] | None = None) -> None:
        self.scratch = scratch
        self.originals = seed_files(names)
        for name, root in seed_behaviors(names).items():
            for path in source_files(root):
                target = scratch / name / path.relative_to(root)
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(path, target)
        self._changed: str | None = None

    def original_text(self, path: Path) -> str:
        """The seed's text of a file of the scratch copy."""
        return decode(self.originals[path.relative_to(self.scratch).as_posix()])[0]

    def agents_file(self, key: str) -> Path:
        return self.scratch / key.split("/", 1)[0] / "agents.xabsl"

    def apply(self, data: bytes) -> tuple[Path, Path]:
        """Writes the input; returns (agents file, the file it replaced)."""
        key, body = split(data, self.originals)
        if self._changed is not None and self._changed != key:
            (self.scratch / self._changed).write_bytes(self.originals[self._changed])
        (self.scratch / key).write_bytes(body)
        self._changed = key
        return self.agents_file(key), self.scratch / key


def _vocabulary(files: dict[str, bytes]) -> list[bytes]:
    names = sorted({t for body in files.values() for t in _TOKEN.findall(body) if t[:1].isalpha()})
    return [k.encode() for k in sorted(KEYWORDS)] + _PUNCTUATION + names + _HOSTILE


class Mutator:
    """The structure-aware mutations; `byte_mutate(data, max_size)` is libFuzzer's (atheris.Mutate)."""

    def __init__(self, files: dict[str, bytes], byte_mutate: Callable[[bytes, int], bytes]) -> None:
        self.files = files
        self.keys = sorted(files)
        self.words = _vocabulary(files)
        self.byte_mutate = byte_mutate

    def __call__(self, data: bytes, max_size: int, seed: int) -> bytes:
        rng = random.Random(seed)
        key, body = split(data, self.files)
        if rng.random() < 0.05:  # another file of the seeds, mutated from its original
            key = rng.choice(self.keys)
            body = self.files[key]
        room = max(max_size - len(key) - 1, 1)
        if rng.random() < 0.2:
            body = self.byte_mutate(body, room)
        else:
            for _ in range(rng.randint(1, 4)):
                body = rng.choice(self._operations)(self, body, rng)
        return join(key, body[:room])

    def _insert_token(self, body: bytes, rng: random.Random) -> bytes:
        spans = [m.span() for m in _TOKEN.finditer(body)] or [(0, 0)]
        at = rng.choice(spans)[rng.randint(0, 1)]
        word = rng.choice(self.words)
        return body[:at] + b" " + word + b" " + body[at:]

    def _delete_token(self, body: bytes, rng: random.Random) -> bytes:
        spans = [m.span() for m in _TOKEN.finditer(body)]
        if not spans:
            return body
        start, end = rng.choice(spans)
        return body[:start] + body[end:]

    def _replace_token(self, body: bytes, rng: random.Random) -> bytes:
        spans = [m.span() for m in _TOKEN.finditer(body)]
        if not spans:
            return self._insert_token(body, rng)
        start, end = rng.choice(spans)
        return body[:start] + rng.choice(self.words) + body[end:]

    def _swap_lines(self, body: bytes, rng: random.Random) -> bytes:
        lines = body.split(b"\n")
        if len(lines) > 1:
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
        return b"\n".join(lines)

    def _duplicate_line(self, body: bytes, rng: random.Random) -> bytes:
        lines = body.split(b"\n")
        i = rng.randrange(len(lines))
        lines.insert(rng.randrange(len(lines) + 1), lines[i])
        return b"\n".join(lines)

    def _delete_line(self, body: bytes, rng: random.Random) -> bytes:
        lines = body.split(b"\n")
        if len(lines) > 1:
            del lines[rng.randrange(len(lines))]
        return b"\n".join(lines)

    _operations = [_insert_token, _insert_token, _delete_token, _replace_token, _swap_lines, _duplicate_line,
                   _delete_line]
