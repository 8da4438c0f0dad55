"""Tests of the Pygments lexer ``xabsl.highlight.XabslLexer`` (language.md section 1)."""

from __future__ import annotations

import importlib.metadata
import subprocess
import sys
from pathlib import Path

import pytest
from pygments.token import (
    Comment,
    Error,
    Keyword,
    Literal,
    Name,
    Number,
    Operator,
    Punctuation,
    String,
    Whitespace,
)

from fixture_paths import TINY_SOCCER
from xabsl.highlight import KEYWORDS, XabslLexer

REPO = Path(__file__).resolve().parents[1]
SOCCER_EXAMPLE = REPO / "examples" / "behaviors" / "soccer"


def tokens(text: str) -> list[tuple[object, str]]:
    """Tokens of ``text`` without whitespace tokens."""
    return [
        (ttype, value)
        for ttype, value in XabslLexer().get_tokens(text)
        if ttype not in Whitespace
    ]


def source_files(root: Path) -> list[Path]:
    files = sorted(root.rglob("*.xabsl"))
    assert files, f"no .xabsl files under {root}"
    return files


def lex_file_cases() -> list[object]:
    cases: list[object] = []
    for label, root in (("tiny_soccer", TINY_SOCCER), ("soccer", SOCCER_EXAMPLE)):
        for path in source_files(root):
            cases.append(pytest.param(path, id=f"{label}/{path.relative_to(root)}"))
    return cases


@pytest.mark.parametrize("path", lex_file_cases())
def test_valid_files_have_no_error_tokens(path: Path) -> None:
    text = path.read_text(encoding="latin-1")
    toks = list(XabslLexer().get_tokens(text))
    errors = [value for ttype, value in toks if ttype in Error]
    assert errors == []
    # The token stream reproduces the text (Pygments adds a final newline if missing).
    assert "".join(value for _, value in toks).rstrip("\n") == text.rstrip("\n")


def test_example_behavior_is_present() -> None:
    assert len(source_files(SOCCER_EXAMPLE / "Options")) >= 20


@pytest.mark.parametrize("word", sorted(KEYWORDS))
def test_every_keyword_is_a_keyword(word: str) -> None:
    ((ttype, value),) = tokens(word)
    assert ttype in Keyword
    assert value == word


def test_there_are_31_keywords() -> None:
    assert len(KEYWORDS) == 31


@pytest.mark.parametrize(
    "text",
    ["state_time.x", "goto_ball", "initial_pose", "action.nothing", "True", "stays", "if2",
     "ball.state", "option_time_left"],
)
def test_keyword_needs_the_whole_word(text: str) -> None:
    assert tokens(text) == [(Name, text)]


def test_option_parameter_is_a_variable() -> None:
    assert tokens("@distance") == [(Name.Variable, "@distance")]
    assert tokens("@ball.x_offset") == [(Name.Variable, "@ball.x_offset")]
    # '@' is attached to keyword-spelled words too (then the compiler rejects it).
    assert tokens("@state") == [(Name.Variable, "@state")]


def test_keyword_followed_by_a_hyphen_is_a_name() -> None:
    # Keywords are decided on the [A-Za-z0-9_.-] run, as the parser does (the reference rule of
    # 1.4): `state_time-1000` is the name `state_time` (which the checker reports), `-`, `1000`.
    assert tokens("state_time-1000") == [
        (Name, "state_time"), (Operator, "-"), (Number.Float, "1000")]
    assert tokens("state_time - 1000") == [
        (Keyword.Pseudo, "state_time"), (Operator, "-"), (Number.Float, "1000")]


def test_empty_looking_doc_comment_swallows_code() -> None:
    toks = tokens("/**/ action { } /* x */ y")
    assert toks == [(String.Doc, "/**/ action { } /* x */"), (Name, "y")]


def test_empty_looking_header_comment_swallows_code() -> None:
    assert tokens("/***/ a */ b") == [(Comment.Special, "/***/ a */"), (Name, "b")]


def test_comment_kinds() -> None:
    text = "/*** Title: T */\n/** doc */\n/* plain */\n// line\nx"
    assert tokens(text) == [
        (Comment.Special, "/*** Title: T */"),
        (String.Doc, "/** doc */"),
        (Comment.Multiline, "/* plain */"),
        (Comment.Single, "// line"),
        (Name, "x"),
    ]


def test_comments_do_not_nest() -> None:
    assert tokens("/* a /* b */ c") == [(Comment.Multiline, "/* a /* b */"), (Name, "c")]


def test_line_comment_at_end_of_file() -> None:
    assert tokens("x; // no newline") == [
        (Name, "x"), (Punctuation, ";"), (Comment.Single, "// no newline")]


def test_stray_comment_end_is_an_error() -> None:
    assert (Error, "*/") in tokens("a */ b")


def test_illegal_characters_are_errors() -> None:
    assert (Error, "&") in tokens("a & b")
    assert (Error, ".") in tokens(".5")


def test_numbers() -> None:
    assert tokens("42 3.14 5.") == [(Number.Float, "42"), (Number.Float, "3.14"),
                                    (Number.Float, "5.")]
    # No exponent: 1e3 is the number 1 followed by the identifier e3.
    assert tokens("1e3") == [(Number.Float, "1"), (Name, "e3")]


def test_strings_and_ranges_are_literals() -> None:
    toks = tokens('float input ball.distance [0..12000] "mm";')
    assert (String.Other, "[0..12000]") in toks
    assert (String.Double, '"mm"') in toks
    assert all(t in Literal for t, v in toks if v in ("[0..12000]", '"mm"'))
    assert tokens('"two\nlines"') == [(String.Double, '"two\nlines"')]


def test_operators() -> None:
    toks = tokens("a <= b && c != d || !e ? f % 2 : -g")
    ops = [v for t, v in toks if t in Operator]
    assert ops == ["<=", "&&", "!=", "||", "!", "?", "%", ":", "-"]


def test_declared_names() -> None:
    toks = tokens("option go_to_ball { initial state approach { decision { goto arrived; } "
                  "action { walk behavior(x = 1); } } }")
    assert (Name.Function, "go_to_ball") in toks
    assert (Name.Label, "approach") in toks
    assert (Name.Label, "arrived") in toks
    assert (Name.Function, "walk") in toks
    assert (Keyword, "behavior") in toks


def assert_lexer_entry_point() -> None:
    # The package is installed into the project's venv (scripts/setup), so a missing entry point
    # is a packaging bug, not a reason to skip.
    installed = any(
        ep.name == "xabsl" for ep in importlib.metadata.entry_points(group="pygments.lexers")
    )
    assert installed, "xabsl's pygments entry point is absent: is the package installed (pip install -e .)?"


def test_lexer_found_by_pygments() -> None:
    from pygments.lexers import find_lexer_class_for_filename, get_lexer_by_name

    assert_lexer_entry_point()
    assert isinstance(get_lexer_by_name("xabsl"), XabslLexer)
    assert find_lexer_class_for_filename("agents.xabsl").__name__ == "XabslLexer"


def test_pygmentize_command() -> None:
    assert_lexer_entry_point()
    result = subprocess.run(
        [sys.executable, "-m", "pygments", "-l", "xabsl", "-f", "html"],
        input="option o { initial state s { action { } } }\n",
        capture_output=True,
        text=True,
        check=True,
    )
    assert 'class="k"' in result.stdout


def test_lexer_class_directly() -> None:
    lexer = XabslLexer()
    assert lexer.name == "XABSL"
    assert lexer.aliases == ["xabsl"]
    assert lexer.filenames == ["*.xabsl", "*.yabsl"]


def test_only_ascii_is_significant_outside_comments() -> None:
    # Non-ASCII space or digits are illegal characters outside comments and strings (1.1).
    assert (Error, "\u00a0") in tokens("a\u00a0b")
    assert (Error, "\u0663") in tokens("\u0663")
    # ... but fine inside comments and strings.
    assert tokens('/** Schüsse */ "µs"') == [
        (String.Doc, "/** Schüsse */"), (String.Double, '"µs"')]
