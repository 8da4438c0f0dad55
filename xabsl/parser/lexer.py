"""The XABSL tokenizer (language spec, section 1).

Written by hand because three rules do not fit a regular-expression lexer: keywords are decided on
the hyphen-including word (1.4), comment openers are tried longest first and search for `*/` only
after the opener (1.3), and `[` starts a range literal whenever a `]` follows anywhere later (1.8).
Lexical errors are reported as diagnostics and the offending text is skipped, so the parser always
gets a token stream.

One regular expression with a group per token class, tried in the order of spec 1.2, finds each
token; line numbers are tracked incrementally. This is the hot loop of a check: keep it lean.
"""
from __future__ import annotations

import re

from .. import diagnostics as D
from ..diagnostics import Diagnostic
from ..source import SourceFile, Span

KEYWORDS = frozenset(
    """action action_done agent behavior bool capacity common conflict const decision else enum
    false float function goto if include initial input internal namespace option option_time
    output state state_time stay synchronized target true""".split()
)
_KEYWORD_TYPES = {k: k.upper() for k in KEYWORDS}

PUNCTUATION = {
    "<=": "LE", ">=": "GE", "==": "EQ", "!=": "NEQ", "&&": "AND", "||": "OR",
    "%": "PERCENT", "!": "BANG", "<": "LT", ">": "GT", "[": "LBRACK", "]": "RBRACK",
    "{": "LBRACE", "}": "RBRACE", "(": "LPAR", ")": "RPAR", ";": "SEMI", "|": "PIPE",
    "+": "PLUS", "-": "MINUS", "*": "STAR", "/": "SLASH", "=": "ASSIGN", ",": "COMMA",
    "?": "QMARK", ":": "COLON",
}


class SpanToken(str):
    """A token: its text (the string itself), its terminal name `type` and its `span`.

    Not a `lark.Token`: the parser driver needs only `type`, and two attributes are much cheaper
    to set than a Lark token's eight (the lexer makes one per token)."""
    __slots__ = ("type", "span")

    @property
    def value(self) -> str:
        return str(self)


# ORDER: spec 1.2 — whitespace and line comments, word (keyword or identifier), number,
# `@`-identifier, string, comment openers, range, stray `*/`, two- then one-character operators.
# A line comment also ends at the end of the file (ours, 1.3).
_TOKEN = re.compile(r"""
    (?P<skip>(?:[ \t\r\n\f\v]+|//[^\r\n]*(?:\r\n|\r|\n)?)+)
  | (?P<word>[A-Za-z_][A-Za-z0-9_.\-]*)
  | (?P<number>[0-9]+(?:\.[0-9]*)?)
  | (?P<param>@[A-Za-z_][A-Za-z0-9_.]*)
  | (?P<string>"[^"]*")
  | (?P<comment>/\*\*\*|/\*\*|/\*)
  | (?P<range>\[)
  | (?P<comment_end>\*/)
  | (?P<op><=|>=|==|!=|&&|\|\||[%!<>\[\]{}();|+\-*/=,?:])
""", re.X)
_LINE_COMMENT = re.compile(r"//[^\r\n]*")
_ONE_LINE = {"word": None, "op": None, "number": "NUMBER", "param": "IDENTIFIER"}
_IDENT_PREFIX = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*")
_COMMENT_KIND = {"/***": "INITIAL_COMMENT", "/**": "DOC_COMMENT", "/*": None}


def tokenize(source: SourceFile, diags: list[Diagnostic], comments: list[Span] | None = None, *,
             start: int = 0, stop: int | None = None) -> list[SpanToken]:
    """Split a file into Lark tokens (terminal names as in the spec's Appendix B).

    Plain comments (`//` and `/* */`) are not tokens; with a `comments` list, their spans are
    appended to it in source order (the formatter keeps them). `start` and `stop` lex only that
    part of the text, as if nothing came after `stop` (spans stay those of the whole file)."""
    text = source.text
    path = source.path
    n = len(text) if stop is None else stop
    tokens: list[SpanToken] = []
    append = tokens.append
    match = _TOKEN.match
    new = str.__new__
    new_span = tuple.__new__  # Span(...) without the named tuple's Python-level __new__
    pos = start
    line, col = source.location(start) if start else (1, 1)
    line_start = start - col + 1     # `line` is the line of `pos`, starting at `line_start`
    last_bracket = text.rfind("]", 0, n)

    def emit_lines(kind: str, value: str, start: int, end: int) -> None:
        """A token that may span lines (comments, strings, ranges)."""
        nonlocal line, line_start
        tok = new(SpanToken, value)
        col = start - line_start + 1
        newlines = text.count("\n", start, end)
        if newlines:
            end_line = line + newlines
            end_line_start = text.rfind("\n", start, end) + 1
            line_here = line
            line, line_start = end_line, end_line_start
        else:
            end_line, end_line_start, line_here = line, line_start, line
        tok.type = kind
        tok.span = new_span(Span, (path, start, end, line_here, col, end_line, end - end_line_start + 1))
        append(tok)

    def report(code: str, message: str, start: int, end: int, *hints: str) -> None:
        diags.append(D.error(code, message, source.span(start, end), *hints))

    while pos < n:
        m = match(text, pos, n)
        if m is None:
            end = pos + 1
            while end < n and match(text, end, n) is None:
                end += 1
            _illegal(text, pos, end, report)
            count = text.count("\n", pos, end)
            if count:
                line += count
                line_start = text.rfind("\n", pos, end) + 1
            pos = end
            continue
        kind = m.lastgroup
        end = m.end()
        if kind == "skip":
            if comments is not None and "/" in m.group():
                comments.extend(source.span(pos + c.start(), pos + c.end())
                                for c in _LINE_COMMENT.finditer(m.group()))
            count = text.count("\n", pos, end)
            if count:
                line += count
                line_start = text.rfind("\n", pos, end) + 1
        elif kind in _ONE_LINE:
            # words, numbers, operators: never more than one line, so the span is computed here
            value = m.group()
            if kind == "word":
                ttype = _KEYWORD_TYPES.get(value)
                if ttype is None:
                    ttype = "IDENTIFIER"
                    end = _IDENT_PREFIX.match(text, pos).end()
                    value = text[pos:end]
            elif kind == "op":
                ttype = PUNCTUATION[value]
            else:
                ttype = _ONE_LINE[kind]
            tok = new(SpanToken, value)
            tok.type = ttype
            col = pos - line_start + 1
            tok.span = new_span(Span, (path, pos, end, line, col, line, col + end - pos))
            append(tok)
        elif kind == "string":
            emit_lines("STRING", text[pos + 1:end - 1], pos, end)
        elif kind == "comment":
            opener = m.group()
            close = text.find("*/", end, n)
            if close < 0:
                report(D.COMMENT_OPEN, "comment is never closed", pos, end, "close it with `*/`")
                break
            comment_kind = _COMMENT_KIND[opener]
            end = close + 2
            if comment_kind is not None:
                emit_lines(comment_kind, text[pos + len(opener):close].strip(), pos, end)
            else:
                if comments is not None:
                    comments.append(source.span(pos, end))
                count = text.count("\n", pos, end)
                if count:
                    line += count
                    line_start = text.rfind("\n", pos, end) + 1
        elif kind == "range":
            if last_bracket > pos:
                end = text.find("]", pos + 1, n) + 1
                emit_lines("RANGE", text[pos + 1:end - 1], pos, end)
            else:
                emit_lines("LBRACK", "[", pos, end)
        else:  # comment_end
            report(D.COMMENT_END, "`*/` without a comment opened before it", pos, end)
        pos = end
    return tokens


def _illegal(text: str, start: int, end: int, report) -> None:
    """Report a run of characters that start no token (once for the whole run)."""
    shown = text[start:end]
    ch = shown[0]
    hint = ""
    if ch == "&":
        hint = "the logical and is written `&&`"
    elif ch == "." and end < len(text) and text[end].isdigit():
        hint = "write numbers with a leading digit, e.g. `0.5`"
    elif ch == '"':
        hint = "this string is never closed with `\"`"
    elif ch == "@":
        hint = "`@` must be directly followed by a parameter name"
    report(D.ILLEGAL_CHAR, f"illegal character{'s' if len(shown) > 1 else ''} `{_printable(shown)}`", start, end, hint)


def _printable(s: str) -> str:
    s = s if len(s) <= 30 else s[:30] + "..."
    return "".join(c if c.isprintable() else f"\\x{ord(c):02x}" for c in s)
