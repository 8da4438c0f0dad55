"""Pygments lexer for XABSL source files (``*.xabsl``, ``*.yabsl``).

Implements the token rules of the language specification, section 1 (lexical structure):

* keywords (1.4) are recognised on the whole maximal run of ``[A-Za-z0-9_.-]`` only, as the
  parser does, so ``state_time.x``, ``goto_ball`` and ``initial_pose`` are names, not keywords,
  and so is ``state_time`` in ``state_time-1000`` (a name the checker reports as unknown);
* identifiers (1.5) contain dots and may start with ``@`` (option parameters);
* numbers (1.6) are ``digits [ '.' digits ]`` without exponent;
* strings (1.7) and ranges (1.8) are single tokens that may span lines;
* comments (1.3): ``/***`` opens a header comment, ``/**`` a doc comment and ``/*`` a plain
  block comment, tried in that order; the search for the closing ``*/`` starts after the
  opener, so ``/**/`` opens a doc comment that runs to the next ``*/`` of the file;
* operators and punctuation (1.9).

The lexer never emits ``Error`` for valid XABSL; it does for the lexical errors of 1.10 (a stray
``*/``, a character that starts no token).  Unterminated comments and strings are highlighted up
to the end of the text, which keeps listings of files that are being edited readable.

Registered as the Pygments lexer ``xabsl`` through the ``pygments.lexers`` entry point.
"""

from __future__ import annotations

from pygments.lexer import RegexLexer, bygroups, words
from pygments.token import (
    Comment,
    Error,
    Keyword,
    Name,
    Number,
    Operator,
    Punctuation,
    String,
    Whitespace,
)

from .parser.lexer import KEYWORDS  # the 31 reserved words of language.md 1.4

__all__ = ["XabslLexer", "KEYWORDS"]


# Keyword groups, only for the choice of token type (all of them are in the Keyword tree).
_TYPES = ("bool", "enum", "float")
_CONSTANTS = ("true", "false")
_BUILTINS = ("state_time", "option_time", "action_done", "conflict")
_DECLARATIONS = ("input", "output", "internal", "const", "function")
_NAMESPACE = ("include",)
_OTHER = tuple(
    sorted(KEYWORDS - set(_TYPES + _CONSTANTS + _BUILTINS + _DECLARATIONS + _NAMESPACE))
)

# The keyword rule: the keyword must be the whole run of identifier characters and hyphens.
_WORD_END = r"(?![A-Za-z0-9_.\-])"
_IDENT = r"[A-Za-z_][A-Za-z0-9_.]*"
# Only ASCII is significant outside comments and strings (1.1): no Unicode \s or \d.
_SPACE = r"[ \t\r\n\f\v]+"


def _keywords(group: tuple[str, ...]) -> object:
    return words(group, suffix=_WORD_END)


class XabslLexer(RegexLexer):
    """Lexer for XABSL, the Extensible Agent Behavior Specification Language."""

    name = "XABSL"
    aliases = ["xabsl"]
    filenames = ["*.xabsl", "*.yabsl"]
    mimetypes = ["text/x-xabsl"]
    url = "https://www.xabsl.de"

    tokens = {
        "root": [
            (_SPACE, Whitespace),
            # Line comment: up to the end of the line (or of the text).
            (r"//[^\r\n]*", Comment.Single),
            # Comments, longest opener first; the closing */ is searched after the opener.
            (r"/\*\*\*[\s\S]*?\*/", Comment.Special),
            (r"/\*\*[\s\S]*?\*/", String.Doc),
            (r"/\*[\s\S]*?\*/", Comment.Multiline),
            # Unterminated comments (X3275) run to the end of the text.
            (r"/\*\*\*[\s\S]*", Comment.Special),
            (r"/\*\*[\s\S]*", String.Doc),
            (r"/\*[\s\S]*", Comment.Multiline),
            (r"\*/", Error),  # X3257: end of comment without start
            # Declarations and state names: highlight the declared name.
            (r"(option|agent|behavior)(" + _SPACE + ")(" + _IDENT + ")",
             bygroups(Keyword, Whitespace, Name.Function)),
            (r"(namespace)(" + _SPACE + ")(" + _IDENT + ")",
             bygroups(Keyword.Namespace, Whitespace, Name.Namespace)),
            (r"(state|goto)(" + _SPACE + ")(" + _IDENT + ")",
             bygroups(Keyword, Whitespace, Name.Label)),
            (_keywords(_TYPES), Keyword.Type),
            (_keywords(_CONSTANTS), Keyword.Constant),
            (_keywords(_BUILTINS), Keyword.Pseudo),
            (_keywords(_DECLARATIONS), Keyword.Declaration),
            (_keywords(_NAMESPACE), Keyword.Namespace),
            (_keywords(_OTHER), Keyword),
            (r"[0-9]+(?:\.[0-9]*)?", Number.Float),
            (r"@" + _IDENT, Name.Variable),
            # A call: name [option|behavior] ( ...
            (_IDENT + r"(?=[ \t\r\n\f\v]*(?:(?:option|behavior)[ \t\r\n\f\v]*)?\()",
             Name.Function),
            (_IDENT, Name),
            (r'"[^"]*"', String.Double),
            (r'"[\s\S]*', String.Double),  # unterminated string
            (r"\[[^\]]*\]", String.Other),  # range literal, documentation only
            (r"<=|>=|==|!=|&&|\|\|", Operator),
            (r"[%!<>+\-*/=?:|]", Operator),
            (r"[{}()\[\];,]", Punctuation),
            (r".", Error),  # X2573: a character that starts no token
        ],
    }

    def analyse_text(text: str) -> float:  # type: ignore[override]
        """Recognise option files and symbol files by their characteristic keywords."""
        score = 0.0
        if "option " in text and "state " in text and "action" in text:
            score += 0.3
        if "namespace " in text and ("input " in text or "behavior " in text):
            score += 0.2
        if "agent " in text and "include " in text:
            score += 0.2
        return min(score, 0.9)
