"""Every highlighter classifies every token as the parser's lexer does (language spec, section 1).

The parser's tokenizer (`xabsl.parser.lexer`, with `KEYWORDS`, the one written keyword list) is
the reference. The Pygments lexer (the documentation's listings), the CodeMirror language (the
IDE's editor, run under node with the vendored CodeMirror) and the TextMate grammar (the VS Code
extension, run under node with vscode-textmate and its oniguruma) each have their own vocabulary
of token types; each is mapped to six classes, and every non-blank character of the bundled
examples, the tiny_soccer fixture and a sample of lexical corner cases must get the same class
from all four.
"""
from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest
from pygments.token import Comment, Keyword, Name, Number, Operator, Punctuation, String, Whitespace

from fixture_paths import FIXTURES, TINY_SOCCER
from xabsl.compiler.backends import keywords as keyword_list_backend
from xabsl.highlight import XabslLexer
from xabsl.parser.lexer import KEYWORDS, tokenize
from xabsl.source import SourceFile

REPO = Path(__file__).resolve().parents[1]
RUNNER = Path(__file__).resolve().parent / "lexers" / "highlight_tokens.mjs"
# Tokens, not a behavior (so not a .xabsl file, which the parser tests expect to parse).
CORNER_CASES = FIXTURES / "lexers" / "corner_cases.txt"

KEYWORD, IDENTIFIER, NUMBER, STRING, COMMENT, PUNCTUATION = (
    "keyword", "identifier", "number", "string", "comment", "punctuation")

# The parser's terminals (spec Appendix B) by class; the rest are keywords or punctuation.
_PARSER_CLASSES = {"IDENTIFIER": IDENTIFIER, "NUMBER": NUMBER, "STRING": STRING, "RANGE": STRING,
                   "DOC_COMMENT": COMMENT, "INITIAL_COMMENT": COMMENT}
_KEYWORD_TYPES = {k.upper() for k in KEYWORDS}

# Pygments token types, most specific first (String.Doc is a doc comment).
_PYGMENTS_CLASSES = [(String.Doc, COMMENT), (Comment, COMMENT), (Keyword, KEYWORD), (Name, IDENTIFIER),
                     (Number, NUMBER), (String, STRING), (Operator, PUNCTUATION), (Punctuation, PUNCTUATION)]

# The CodeMirror language's token names (xabsl-language.js) as its syntax tree names them: keywords
# are split into the kinds it colours differently; its `builtin` (state_time & co.) is a legacy
# style name CodeMirror calls `variableName.standard`.
_CODEMIRROR_CLASSES = {
    "controlKeyword": KEYWORD, "definitionKeyword": KEYWORD, "modifier": KEYWORD, "typeName": KEYWORD,
    "bool": KEYWORD, "variableName.standard": KEYWORD,
    "variableName": IDENTIFIER, "stateName": IDENTIFIER, "definedName": IDENTIFIER, "parameter": IDENTIFIER,
    "number": NUMBER, "string": STRING, "range": STRING, "comment": COMMENT, "docComment": COMMENT,
    "operator": PUNCTUATION, "bracket": PUNCTUATION, "punctuation": PUNCTUATION,
}

# TextMate scope prefixes; the outermost scope that has a class decides (a comment's or string's
# delimiters are `punctuation.definition...` inside the comment or string scope).
_TEXTMATE_CLASSES = [
    ("comment.", COMMENT), ("string.", STRING), ("constant.other.range.", STRING),
    ("constant.numeric.", NUMBER), ("keyword.operator.", PUNCTUATION), ("punctuation.", PUNCTUATION),
    ("keyword.", KEYWORD), ("storage.", KEYWORD), ("constant.language.", KEYWORD),
    ("variable.language.", KEYWORD), ("entity.name.", IDENTIFIER), ("variable.", IDENTIFIER),
]


def _corpus() -> list[Path]:
    files = []
    for root in (REPO / "examples" / "behaviors", TINY_SOCCER):
        found = sorted(root.rglob("*.xabsl"))
        assert found, f"no sources under {root}"
        files += found
    assert CORNER_CASES.is_file(), f"{CORNER_CASES} is missing"
    return [*files, CORNER_CASES]


def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8").replace("\r\n", "\n")


def _parser_spans(path: Path, text: str) -> list[tuple[int, int, str]]:
    """(start, end, class) of every token and comment of the parser's lexer."""
    diags: list = []
    comments: list = []
    tokens = tokenize(SourceFile(path, text), diags, comments)
    assert not diags, f"{path}: {diags[0]}"
    spans = [(t.span.start, t.span.end,
              _PARSER_CLASSES.get(t.type) or (KEYWORD if t.type in _KEYWORD_TYPES else PUNCTUATION)) for t in tokens]
    return spans + [(c.start, c.end, COMMENT) for c in comments]


def _parser_classes(path: Path, text: str) -> list[str | None]:
    """The class of every character by the parser's lexer (None: outside every token)."""
    classes: list[str | None] = [None] * len(text)
    for start, end, cls in _parser_spans(path, text):
        classes[start:end] = [cls] * (end - start)
    return classes


def _pygments_classes(text: str) -> list[str | None]:
    classes: list[str | None] = [None] * len(text)
    for start, ttype, value in XabslLexer().get_tokens_unprocessed(text):
        if ttype in Whitespace:
            continue
        cls = next((c for t, c in _PYGMENTS_CLASSES if ttype in t), f"unclassified {ttype}")
        classes[start:start + len(value)] = [cls] * len(value)
    return classes[:len(text)]


def _textmate_class(scopes: str) -> str | None:
    for scope in scopes.split()[1:]:
        for prefix, cls in _TEXTMATE_CLASSES:
            if scope.startswith(prefix):
                return cls
    return None


def _node_classes(mode: str, texts: dict[Path, str]) -> dict[Path, list[str | None]]:
    """The class of every character by the CodeMirror language or the TextMate grammar."""
    if shutil.which("node") is None:
        pytest.fail("node is not installed (scripts/setup installs it)")
    result = subprocess.run(["node", str(RUNNER), mode, *map(str, texts)], capture_output=True, text=True,
                            timeout=300, cwd=REPO)
    assert result.returncode == 0, result.stderr
    tokens = json.loads(result.stdout)
    classify = _CODEMIRROR_CLASSES.get if mode == "codemirror" else _textmate_class
    out = {}
    for path, text in texts.items():
        utf16 = _utf16_to_index(text)
        classes: list[str | None] = [None] * len(text)
        for start, end, name in tokens[str(path)]:
            cls = classify(name)
            if cls is None and text[utf16[start]:utf16[end]].strip():
                cls = f"unclassified {name!r}"
            classes[utf16[start]:utf16[end]] = [cls] * (utf16[end] - utf16[start])
        out[path] = classes
    return out


def _utf16_to_index(text: str) -> dict[int, int]:
    """UTF-16 offset -> code point index, for every code point boundary (and the end)."""
    table, unit = {}, 0
    for index, ch in enumerate(text):
        table[unit] = index
        unit += 2 if ord(ch) > 0xFFFF else 1
    table[unit] = len(text)
    return table


def _disagreements(path: Path, text: str, expected: list, actual: list, limit: int = 8) -> list[str]:
    """Runs of non-blank characters whose classes differ, as `file:line:col: text: parser X, highlighter Y`."""
    source = SourceFile(path, text)
    found, index = [], 0
    while index < len(text) and len(found) < limit:
        if text[index].isspace() or expected[index] == actual[index]:
            index += 1
            continue
        end = index
        while end < len(text) and not text[end].isspace() and (expected[end], actual[end]) == (expected[index], actual[index]):
            end += 1
        line, col = source.location(index)
        found.append(f"{path.relative_to(REPO)}:{line}:{col}: {text[index:end]!r}: "
                     f"parser {expected[index]}, highlighter {actual[index]}")
        index = end
    return found


@pytest.fixture(scope="module")
def corpus() -> dict[Path, tuple[str, list]]:
    return {path: (text, _parser_classes(path, text)) for path in _corpus() for text in [_read(path)]}


def _assert_agree(corpus, classes_of) -> None:
    problems = []
    for path, (text, expected) in corpus.items():
        problems += _disagreements(path, text, expected, classes_of(path, text))
    assert not problems, "\n".join(problems)


def test_the_corpus_has_every_token_class(corpus) -> None:
    """The comparison means something: the sources contain each class, and every keyword."""
    seen = {cls for _, classes in corpus.values() for cls in classes}
    assert seen == {None, KEYWORD, IDENTIFIER, NUMBER, STRING, COMMENT, PUNCTUATION}
    words = set()
    for path, (text, _) in corpus.items():
        words |= {t.value for t in tokenize(SourceFile(path, text), []) if t.type in _KEYWORD_TYPES}
    assert words == KEYWORDS


def test_pygments_agrees_with_the_parser(corpus) -> None:
    _assert_agree(corpus, lambda path, text: _pygments_classes(text))


def test_codemirror_agrees_with_the_parser(corpus) -> None:
    classes = _node_classes("codemirror", {path: text for path, (text, _) in corpus.items()})
    _assert_agree(corpus, lambda path, text: classes[path])


def test_textmate_agrees_with_the_parser(corpus) -> None:
    classes = _node_classes("textmate", {path: text for path, (text, _) in corpus.items()})
    _assert_agree(corpus, lambda path, text: classes[path])


def test_the_editors_comment_test_agrees_with_the_parser(corpus) -> None:
    """inCommentOrString (no completion popping up in comments, strings and ranges) says "inside"
    exactly strictly between the ends of a comment, string or range token of the parser, checked
    at every token's ends, next to them and in the middle."""
    inside_kinds = {COMMENT, STRING}
    asked: dict[str, list[int]] = {}
    expected: dict[str, list[bool]] = {}
    for path, (text, _) in corpus.items():
        spans = _parser_spans(path, text)
        offsets = sorted({p for start, end, _ in spans for p in (start - 1, start, start + 1, (start + end) // 2,
                                                                   end - 1, end, end + 1) if 0 <= p <= len(text)})
        inner = [(start, end) for start, end, cls in spans if cls in inside_kinds]
        utf16 = {index: unit for unit, index in _utf16_to_index(text).items()}
        asked[str(path)] = [utf16[p] for p in offsets]
        expected[str(path)] = [any(start < p < end for start, end in inner) for p in offsets]
    result = subprocess.run(["node", str(RUNNER), "in-comment-or-string"], input=json.dumps(asked),
                            capture_output=True, text=True, timeout=300, cwd=REPO)
    assert result.returncode == 0, result.stderr
    answers = json.loads(result.stdout)
    wrong = [f"{Path(path).relative_to(REPO)} at UTF-16 offset {pos}: parser {want}, editor {got}"
             for path in asked for pos, want, got in zip(asked[path], expected[path], answers[path]) if want != got]
    assert not wrong, "\n".join(wrong[:20])


def test_a_misclassified_token_is_reported(corpus) -> None:
    """The comparison finds a disagreement: one keyword made an identifier, with its place."""
    path = CORNER_CASES
    text, expected = corpus[path]
    at = text.index("synchronized")
    wrong = list(expected)
    wrong[at:at + len("synchronized")] = [IDENTIFIER] * len("synchronized")
    (problem,) = _disagreements(path, text, expected, wrong)
    line, col = SourceFile(path, text).location(at)
    assert problem.endswith(f":{line}:{col}: 'synchronized': parser keyword, highlighter identifier")


def test_every_keyword_list_is_the_parsers() -> None:
    """The other lists of the reserved words (the keyword-list back end, the CodeMirror language's)
    hold exactly the parser's."""
    assert set(keyword_list_backend.KEYWORDS) == KEYWORDS
    script = ("import { KEYWORDS } from './editor/static/js/xabsl-language.js';"
              "process.stdout.write(JSON.stringify(KEYWORDS));")
    result = subprocess.run(["node", "--input-type=module", "-e", script], capture_output=True, text=True,
                            timeout=60, cwd=REPO)
    assert result.returncode == 0, result.stderr
    assert set(json.loads(result.stdout)) == KEYWORDS
