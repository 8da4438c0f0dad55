"""The LALR driver of xabsl.parser.lalr agrees with Lark's own parser on the same grammar."""
from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from lark import Lark
from lark.exceptions import UnexpectedToken

from xabsl.parser.build import AstBuilder
from xabsl.parser.lalr import ParseError, Tables
from xabsl.parser.lexer import tokenize
from xabsl.parser.parse import _STARTS, _tables
from xabsl.source import SourceFile

REPO = Path(__file__).resolve().parents[2]
SOURCES = sorted(REPO.glob("examples/**/*.xabsl")) + sorted(REPO.glob("tests/golden/**/*.xabsl")) + sorted(
    REPO.glob("tests/fixtures/**/*.xabsl"))
GRAMMAR = resources.files("xabsl.parser").joinpath("xabsl.lark").read_text()
LARK = Lark(GRAMMAR, parser="lalr", lexer="basic", start=_STARTS, transformer=AstBuilder(), maybe_placeholders=False)


def lark_parse(tokens, start="start"):
    parser = LARK.parse_interactive(start=start)
    try:
        for tok in tokens:
            parser.feed_token(tok)
        return parser.feed_eof(None), None
    except UnexpectedToken as e:
        return None, (None if e.token.type == "$END" else e.token, frozenset(x for x in e.expected))


def driver_parse(tokens, start="start"):
    try:
        return _tables().parse(tokens, start, None), None
    except ParseError as e:
        return None, (e.token, e.expected)


def tokens_of(text: str, name="x.xabsl"):
    return tokenize(SourceFile(Path(name), text), [])


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.name)
def test_same_tree_as_lark(path):
    tokens = tokens_of(path.read_text(), path.name)
    ours, lark = driver_parse(tokens), lark_parse(tokens)
    assert ours[1] is None and lark[1] is None
    assert ours[0] == lark[0]


@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_same_errors_as_lark(data):
    path = data.draw(st.sampled_from(SOURCES))
    tokens = tokens_of(path.read_text(), path.name)
    i = data.draw(st.integers(0, len(tokens) - 1))
    j = data.draw(st.integers(0, len(tokens) - 1))
    mutated = tokens[:i] + tokens[i + 1:] if i == j else tokens[:i] + [tokens[j]] + tokens[i:]
    ours, lark = driver_parse(mutated), lark_parse(mutated)
    assert ours[1] == lark[1]
    assert ours[0] == lark[0]


def test_tables_come_from_the_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    first = Tables.load(GRAMMAR, _STARTS, AstBuilder())
    [cached] = list((tmp_path / "xabsl").iterdir())
    second = Tables.load(GRAMMAR, _STARTS, AstBuilder())
    assert first.actions == second.actions
    cached.write_bytes(b"garbage")           # a damaged cache is analysed again
    third = Tables.load(GRAMMAR, _STARTS, AstBuilder())
    tokens = tokens_of(SOURCES[0].read_text())
    assert third.parse(tokens, "start", None) == first.parse(tokens, "start", None)
    assert marshal_ok(cached)


def marshal_ok(path) -> bool:
    import marshal
    return isinstance(marshal.loads(path.read_bytes()), dict)
