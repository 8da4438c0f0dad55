"""The XABSL tokenizer (language spec, section 1).

Written by hand because three rules do not fit a regular-expression lexer: keywords are decided on
the hyphen-including word (1.4), comment openers are tried longest first and search for `*/` only
after the opener (1.3), and `[` starts a range literal whenever a `]` follows anywhere later (1.8).
Lexical errors are reported as diagnostics and the offending text is skipped, so the parser always
gets a token stream.
"""
from __future__ import annotations

import re

from lark import Token

from .. import diagnostics as D
from ..diagnostics import Diagnostic
from ..source import SourceFile, Span

KEYWORDS = frozenset(
    """action action_done agent behavior bool capacity common conflict const decision else enum
    false float function goto if include initial input internal namespace option option_time
    output state state_time stay synchronized target true""".split()
)

PUNCTUATION = {
    "<=": "LE", ">=": "GE", "==": "EQ", "!=": "NEQ", "&&": "AND", "||": "OR",
    "%": "PERCENT", "!": "BANG", "<": "LT", ">": "GT", "[": "LBRACK", "]": "RBRACK",
    "{": "LBRACE", "}": "RBRACE", "(": "LPAR", ")": "RPAR", ";": "SEMI", "|": "PIPE",
    "+": "PLUS", "-": "MINUS", "*": "STAR", "/": "SLASH", "=": "ASSIGN", ",": "COMMA",
    "?": "QMARK", ":": "COLON",
}

# One alternation tried at each position, in the order of spec section 1.2. Whitespace and line
# comments are skipped first; a line comment also ends at the end of the file (ours, 1.3).
class SpanToken(Token):
    """A Lark token that knows its source span (with the file)."""
    __slots__ = ("span",)


_SKIP = re.compile(r"(?:[ \t\r\n\f\v]+|//[^\r\n]*(?:\r\n|\r|\n)?)+")
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]*")
_NUMBER = re.compile(r"[0-9]+(?:\.[0-9]*)?")
_IDENT = re.compile(r"@?[A-Za-z_][A-Za-z0-9_.]*")
_STRING = re.compile(r'"[^"]*"')


def tokenize(source: SourceFile, diags: list[Diagnostic]) -> list[SpanToken]:
    """Split a file into Lark tokens (terminal names as in the spec's Appendix B)."""
    text = source.text
    n = len(text)
    tokens: list[Token] = []
    append = tokens.append
    pos = 0
    last_bracket = text.rfind("]")

    location = source.location
    path = source.path

    def make(kind: str, value: str, start: int, end: int) -> SpanToken:
        line, col = location(start)
        end_line, end_col = location(end)
        tok = SpanToken(kind, value, start, line, col, end_line, end_col, end)
        tok.span = Span(path, start, end, line, col, end_line, end_col)
        return tok

    while True:
        m = _SKIP.match(text, pos)
        if m:
            pos = m.end()
        if pos >= n:
            break
        ch = text[pos]
        if ch.isalpha() and ch.isascii() or ch == "_":
            word = _WORD.match(text, pos).group()
            if word in KEYWORDS:
                end = pos + len(word)
                append(make(word.upper(), word, pos, end))
                pos = end
                continue
            ident = _IDENT.match(text, pos).group()
            end = pos + len(ident)
            append(make("IDENTIFIER", ident, pos, end))
            pos = end
            continue
        if "0" <= ch <= "9":
            number = _NUMBER.match(text, pos).group()
            end = pos + len(number)
            append(make("NUMBER", number, pos, end))
            pos = end
            continue
        if ch == "@":
            m = _IDENT.match(text, pos)
            if m:
                end = m.end()
                append(make("IDENTIFIER", m.group(), pos, end))
                pos = end
                continue
        if ch == '"':
            m = _STRING.match(text, pos)
            if m:
                end = m.end()
                append(make("STRING", m.group()[1:-1], pos, end))
                pos = end
                continue
        if text.startswith("/*", pos):
            if text.startswith("/***", pos):
                kind, skip = "INITIAL_COMMENT", 4
            elif text.startswith("/**", pos):
                kind, skip = "DOC_COMMENT", 3
            else:
                kind, skip = None, 2
            close = text.find("*/", pos + skip)
            if close < 0:
                diags.append(D.error(D.COMMENT_OPEN, "comment is never closed", source.span(pos, pos + skip),
                                     "close it with `*/`"))
                break
            end = close + 2
            if kind is not None:
                append(make(kind, text[pos + skip:close].strip(), pos, end))
            pos = end
            continue
        if ch == "[" and last_bracket > pos:
            close = text.find("]", pos + 1)
            end = close + 1
            append(make("RANGE", text[pos + 1:close], pos, end))
            pos = end
            continue
        if text.startswith("*/", pos):
            diags.append(D.error(D.COMMENT_END, "`*/` without a comment opened before it", source.span(pos, pos + 2)))
            pos += 2
            continue
        two = text[pos:pos + 2]
        if two in PUNCTUATION:
            append(make(PUNCTUATION[two], two, pos, pos + 2))
            pos += 2
            continue
        if ch in PUNCTUATION:
            append(make(PUNCTUATION[ch], ch, pos, pos + 1))
            pos += 1
            continue
        # Illegal character: report the whole run of them once.
        end = pos + 1
        while end < n and not _can_start_token(text, end):
            end += 1
        shown = text[pos:end]
        hint = ""
        if ch == "&":
            hint = "the logical and is written `&&`"
        elif ch == "." and end < n and text[end].isdigit():
            hint = "write numbers with a leading digit, e.g. `0.5`"
        elif ch == '"':
            hint = "this string is never closed with `\"`"
        elif ch == "@":
            hint = "`@` must be directly followed by a parameter name"
        diags.append(D.error(D.ILLEGAL_CHAR, f"illegal character{'s' if len(shown) > 1 else ''} `{_printable(shown)}`",
                             source.span(pos, end), hint))
        pos = end
    return tokens


def _can_start_token(text: str, i: int) -> bool:
    ch = text[i]
    return ch.isspace() or ch.isascii() and (ch.isalnum() or ch in '_"/[]@') or ch in PUNCTUATION


def _printable(s: str) -> str:
    s = s if len(s) <= 30 else s[:30] + "..."
    return "".join(c if c.isprintable() else f"\\x{ord(c):02x}" for c in s)


def keyword_hyphen_positions(tokens: list[Token], text: str) -> list[Token]:
    """Identifier tokens that spell a keyword and were only read as names because a `-` follows."""
    return [t for t in tokens if t.type == "IDENTIFIER" and t.value in KEYWORDS
            and text.startswith("-", t.end_pos)]
