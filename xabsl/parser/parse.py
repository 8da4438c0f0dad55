"""The parser's front door: `parse(source) -> (ast.File, diagnostics)`.

The whole file is parsed with the LALR grammar. On a syntax error the file is parsed again piece
by piece (includes, agents, namespace members, option parameters, common decision/action and
states, each with its own start rule), so one error does not hide the rest of the file: the result
is a partial tree plus every syntax diagnostic found. A state whose body does not parse is kept
with its name and an empty body, so names and graphs stay available to the editor.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from .. import diagnostics as D
from ..diagnostics import Diagnostic
from ..source import SourceFile, Span, cover
from . import ast as A
from .build import AstBuilder
from .lalr import ParseError, Tables
from .lexer import SpanToken, tokenize

_STARTS = ["start", "include", "agent", "member", "param_decl", "common", "state"]


@lru_cache(maxsize=1)
def _tables() -> Tables:
    grammar = Path(__file__).with_name("xabsl.lark").read_text()
    return Tables.load(grammar, _STARTS, AstBuilder())


def parse(source: SourceFile) -> tuple[A.File, list[Diagnostic]]:
    """Parse one file. Never raises for bad input: problems come back as diagnostics."""
    diags: list[Diagnostic] = []
    return _parse(source, tokenize(source, diags), diags), diags


@dataclass(frozen=True)
class SourceLayout:
    """One parsed file with what its syntax tree leaves out: every token and every plain comment
    (`//`, `/* */`), in source order. For tools that rewrite source text, such as the formatter."""
    source: SourceFile
    tree: A.File
    tokens: tuple[SpanToken, ...]
    comments: tuple[Span, ...]
    diagnostics: tuple[Diagnostic, ...]


def parse_layout(source: SourceFile) -> SourceLayout:
    """Parse one file like `parse`, keeping its tokens and comments."""
    diags: list[Diagnostic] = []
    comments: list[Span] = []
    tokens = tokenize(source, diags, comments)
    tree = _parse(source, tokens, diags)
    return SourceLayout(source, tree, tuple(tokens), tuple(comments), tuple(diags))


def _parse(source: SourceFile, tokens: list[SpanToken], diags: list[Diagnostic]) -> A.File:
    result, error = _run(tokens, "start", source)
    if error is None:
        return _file(source, result)
    diags.append(error)
    return _recover(source, tokens, diags)


def _run(tokens, start: str, source: SourceFile):
    """Run the LALR parser from rule `start`; returns (result, None) or (None, diagnostic)."""
    try:
        return _tables().parse(tokens, start, None), None
    except ParseError as e:
        return None, _syntax_error(e, tokens, source)


def _file(source: SourceFile, parts) -> A.File:
    header = None
    includes: list[A.Include] = []
    option = namespace = None
    agents: tuple = ()
    for part in parts:
        if isinstance(part, SpanToken):
            header = A.Text(str(part), part.span)
        elif isinstance(part, A.Include):
            includes.append(part)
        elif isinstance(part, A.Option):
            option = part
        elif isinstance(part, A.Namespace):
            namespace = part
        elif isinstance(part, tuple):
            agents = part
    return A.File(source.path, header, tuple(includes), option, namespace, agents,
                  source.span(0, len(source.text)))


# ---- error messages ----------------------------------------------------------------------------

_PRETTY = {
    "IDENTIFIER": "a name", "NUMBER": "a number", "STRING": "a string", "RANGE": "a range `[..]`",
    "DOC_COMMENT": "a doc comment", "INITIAL_COMMENT": "a header comment", "$END": "the end of the file",
    "LPAR": "`(`", "RPAR": "`)`", "LBRACE": "`{`", "RBRACE": "`}`", "SEMI": "`;`", "COMMA": "`,`",
    "ASSIGN": "`=`", "QMARK": "`?`", "COLON": "`:`", "PLUS": "`+`", "MINUS": "`-`", "STAR": "`*`",
    "SLASH": "`/`", "PERCENT": "`%`", "BANG": "`!`", "LT": "`<`", "GT": "`>`", "LE": "`<=`",
    "GE": "`>=`", "EQ": "`==`", "NEQ": "`!=`", "AND": "`&&`", "OR": "`||`", "PIPE": "`|`",
    "LBRACK": "`[`", "RBRACK": "`]`",
}
_COMPARISONS = {"LT", "GT", "LE", "GE", "EQ", "NEQ"}
_EXPRESSION_CONTINUATIONS = _COMPARISONS | {"PLUS", "MINUS", "STAR", "SLASH", "PERCENT", "AND", "OR", "QMARK"}


def _pretty(kind: str) -> str:
    return _PRETTY.get(kind, f"`{kind.lower()}`")


def _describe(tok) -> str:
    if tok is None or tok.type == "$END":
        return "the end of the file"
    if tok.type == "DOC_COMMENT":
        return "doc comment `/** ... */`"
    if tok.type == "INITIAL_COMMENT":
        return "header comment `/*** ... */`"
    if tok.type == "STRING":
        return f'string "{tok}"'
    if tok.type == "RANGE":
        return f"range `[{tok}]`"
    return f"`{tok}`"


def _syntax_error(e: ParseError, tokens, source: SourceFile) -> Diagnostic:
    tok = e.token
    expected = {x for x in e.expected if not x.startswith("__")}
    hints: list[str] = []
    if expected:
        names = sorted(_pretty(x) for x in expected - {"DOC_COMMENT"})
        if len(names) <= 6:
            hints.append("expected " + (names[0] if len(names) == 1 else "one of " + ", ".join(names)))
    at_end = tok is None or tok.type == "$END"
    if at_end:
        end = len(source.text)
        span = tokens[-1].span if tokens else source.span(end, end)
        opener = _unclosed_opener(tokens)
        if opener is not None:
            hints.insert(0, f"`{opener}` opened at line {opener.span.line}, column {opener.span.col} is never closed")
        return D.error(D.UNEXPECTED_EOF, "the file ends inside an unfinished construct", span, *hints)
    kind = tok.type
    if kind == "DOC_COMMENT":
        hints = ["doc comments may only precede an option, namespace, agent, declaration, parameter, "
                 "`if` or `else`; use `/* ... */` or `//` for other comments"]
    elif kind == "INITIAL_COMMENT":
        hints = ["a header comment `/*** ... */` is allowed only as the first thing in a file"]
    elif _previous(tokens, tok) == "DOC_COMMENT":
        hints = ["a doc comment must be directly followed by what it describes: an option, namespace, agent, "
                 "declaration, parameter, `if` or `else`"]
    elif "ELSE" in expected and kind not in expected:
        hints.append("every `if` in a state decision tree needs an `else` branch, e.g. `else stay;`")
    elif kind in _COMPARISONS and _prev_is_comparison_operand(tokens, tok):
        hints = ["comparison operators cannot be chained; combine comparisons with `&&`"]
    elif kind == "QMARK":
        hints = ["a conditional after `:` or as an operand must be in parentheses: `a ? 1 : (b ? 2 : 3)`"]
    elif kind == "IDENTIFIER" and "SEMI" in expected:
        hints.append("is a `;` missing before it?")
    elif kind == "FUNCTION":
        hints = ["`function` is a reserved word; declare host functions as parameterized input symbols"]
    return D.error(D.SYNTAX, f"unexpected {_describe(tok)}", tok.span, *hints)


def _previous(tokens, tok) -> str | None:
    import bisect
    i = bisect.bisect_left([t.span.start for t in tokens], tok.span.start)
    return tokens[i - 1].type if i > 0 else None


def _prev_is_comparison_operand(tokens, tok) -> bool:
    return any(t.type in _COMPARISONS for t in tokens if t.span.end <= tok.span.start and t.span.line == tok.span.line)


def _unclosed_opener(tokens):
    stack = []
    for t in tokens:
        if t.type in ("LBRACE", "LPAR"):
            stack.append(t)
        elif t.type in ("RBRACE", "RPAR") and stack:
            stack.pop()
    return stack[-1] if stack else None


# ---- recovery ----------------------------------------------------------------------------------

_STATE_START = {"INITIAL", "TARGET", "STATE"}


def _recover(source: SourceFile, tokens: list[SpanToken], diags: list[Diagnostic]) -> A.File:
    seen = {(d.code, d.span.start if d.span else -1) for d in diags}

    def sub(segment, start):
        if not segment:
            return None
        result, error = _run(segment, start, source)
        if error is not None and (error.code, error.span.start if error.span else -1) not in seen:
            seen.add((error.code, error.span.start if error.span else -1))
            diags.append(error)
        return result

    i, n = 0, len(tokens)
    header = None
    if n and tokens[0].type == "INITIAL_COMMENT":
        header = A.Text(str(tokens[0]), tokens[0].span)
        i = 1
    includes = []
    while i < n and tokens[i].type == "INCLUDE":
        j = _until(tokens, i, "SEMI")
        inc = sub(tokens[i:j + 1], "include")
        if inc is not None:
            includes.append(inc)
        i = j + 1
    body_kind = next((t.type for t in tokens[i:] if t.type != "DOC_COMMENT"), None)
    option = namespace = None
    agents: list = []
    if body_kind == "OPTION":
        option = _recover_option(tokens, i, sub)
    elif body_kind == "NAMESPACE":
        namespace = _recover_namespace(tokens, i, sub)
    elif body_kind == "AGENT":
        while i < n:
            j = _until(tokens, i, "SEMI")
            agent = sub(tokens[i:j + 1], "agent")
            if agent is not None:
                agents.append(agent)
            i = j + 1
    return A.File(source.path, header, tuple(includes), option, namespace, tuple(agents),
                  source.span(0, len(source.text)))


def _until(tokens, i: int, kind: str) -> int:
    """Index of the next token of `kind` at nesting depth 0 from i (or the last index)."""
    depth = 0
    for j in range(i, len(tokens)):
        t = tokens[j].type
        if t in ("LBRACE", "LPAR"):
            depth += 1
        elif t in ("RBRACE", "RPAR"):
            depth -= 1
        elif t == kind and depth <= 0:
            return j
    return len(tokens) - 1


def _segments(tokens, i: int, *, resync=frozenset(), block_starts=frozenset()):
    """Split the members of a `{ ... }` body starting after index i into token lists.

    A member ends at `;` on the body's level, or at the `}` that closes a block when the member
    starts with one of `block_starts` and has no `;` ending; a token in `resync` (e.g. `state`)
    always starts a new member, which keeps one missing `}` from swallowing the rest of the file.
    """
    segments, current, depth = [], [], 0
    n = len(tokens)
    while i < n:
        tok = tokens[i]
        t = tok.type
        if t in resync and depth > 0 and not (current and current[-1].type in resync):
            if current:
                segments.append(current)
            current, depth = [], 0
        if depth == 0 and t == "RBRACE":
            break
        current.append(tok)
        if t in ("LBRACE", "LPAR"):
            depth += 1
        elif t in ("RBRACE", "RPAR"):
            depth -= 1
            if depth == 0 and t == "RBRACE" and _first_kind(current) in block_starts:
                if not (i + 1 < n and tokens[i + 1].type == "SEMI"):
                    segments.append(current)
                    current = []
        elif t == "SEMI" and depth == 0:
            segments.append(current)
            current = []
        i += 1
    if current:
        segments.append(current)
    return segments, i


def _first_kind(segment) -> str | None:
    return next((t.type for t in segment if t.type != "DOC_COMMENT"), None)


def _recover_option(tokens, i: int, sub) -> A.Option | None:
    doc = None
    if tokens[i].type == "DOC_COMMENT":
        doc = A.Text(str(tokens[i]), tokens[i].span)
        i += 1
    if i + 2 >= len(tokens) or tokens[i + 1].type != "IDENTIFIER" or tokens[i + 2].type != "LBRACE":
        return None
    name = A.Name(str(tokens[i + 1]), tokens[i + 1].span)
    first = tokens[i]
    segments, end = _segments(tokens, i + 3, resync=_STATE_START,
                              block_starts={"INITIAL", "TARGET", "STATE", "COMMON"})
    params, states = [], []
    common_decision = common_action = None
    for seg in segments:
        kind = _first_kind(seg)
        if kind in _STATE_START:
            state = sub(seg, "state")
            states.append(state if state is not None else _state_shell(seg))
        elif kind == "COMMON":
            part = sub(seg, "common")
            if part is not None:
                common_decision = part[0] or common_decision
                common_action = part[1] or common_action
        else:
            param = sub(seg, "param_decl")
            if param is not None:
                params.append(param)
    last = tokens[min(end, len(tokens) - 1)]
    return A.Option(doc, name, tuple(params), common_decision, common_action,
                    tuple(s for s in states if s is not None), cover(first.span, last.span))


def _state_shell(seg) -> A.State | None:
    """A state whose body did not parse: keep its name and modifiers, with an empty body."""
    names = [t for t in seg if t.type == "IDENTIFIER"]
    stay_kw = next((t for t in seg if t.type == "STATE"), None)
    if not names or stay_kw is None or names[0].span.start < stay_kw.span.start:
        return None
    name = names[0]
    initial = next((t.span for t in seg if t.type == "INITIAL"), None)
    target = next((t.span for t in seg if t.type == "TARGET"), None)
    span = cover(seg[0].span, seg[-1].span)
    return A.State(A.Name(str(name), name.span), initial, target, None, None,
                   A.ActionBlock((), span), span)


def _recover_namespace(tokens, i: int, sub) -> A.Namespace | None:
    doc = None
    if tokens[i].type == "DOC_COMMENT":
        doc = A.Text(str(tokens[i]), tokens[i].span)
        i += 1
    kinds = [t.type for t in tokens[i:i + 6]]
    if kinds[:6] != ["NAMESPACE", "IDENTIFIER", "LPAR", "STRING", "RPAR", "LBRACE"]:
        return None
    first = tokens[i]
    name = A.Name(str(tokens[i + 1]), tokens[i + 1].span)
    title = A.Text(str(tokens[i + 3]), tokens[i + 3].span)
    segments, end = _segments(tokens, i + 6, block_starts={"BEHAVIOR"})
    members = [m for m in (sub(seg, "member") for seg in segments) if m is not None]
    last = tokens[min(end, len(tokens) - 1)]
    return A.Namespace(doc, name, title, tuple(members), cover(first.span, last.span))
