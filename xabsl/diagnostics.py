"""Diagnostics: the one place that defines codes, the `Diagnostic` value and its renderings.

Codes starting with `X` followed by four digits are the reference compiler's message numbers
(language spec, section 7); our own checks use `XB` codes from the same registry. Every layer
returns diagnostics as values; only `render_text` / `render_json` turn them into text.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Callable, Iterable

from .source import SourceFile, Span


class Severity(enum.Enum):
    ERROR = "error"
    WARNING = "warning"


@dataclass(frozen=True)
class Code:
    code: str
    name: str
    summary: str


_CODES: dict[str, Code] = {}


def _code(code: str, name: str, summary: str) -> str:
    _CODES[code] = Code(code, name, summary)
    return code


# Lexical and syntax (the reference: fatal)
SYNTAX = _code("X2537", "syntax-error", "A token that no grammar rule allows at this place.")
UNEXPECTED_EOF = _code("X2555", "unexpected-end-of-file", "The file ended inside an unfinished construct.")
ILLEGAL_CHAR = _code("X2573", "illegal-character", "A character that starts no token.")
COMMENT_END = _code("X3257", "comment-end-without-start", "`*/` outside a comment.")
COMMENT_OPEN = _code("X3275", "unterminated-comment", "A comment that is not closed before the end of the file.")
# Includes
DUPLICATE_INCLUDE = _code("X9001", "duplicate-include", "The same include path occurs twice in one file.")
INCLUDE_NOT_FOUND = _code("X2375", "include-not-found", "The included file does not exist.")
INCLUDE_EXTENSION = _code("X7253", "include-extension", "The included file name does not end in .xabsl or .yabsl.")
# Declarations and structure
NAMESPACE_MIX = _code("X3527", "namespace-mixes-kinds", "A namespace mixes symbol and basic-behavior declarations.")
EMPTY_NAMESPACE = _code("X3572", "empty-namespace", "A namespace without declarations.")
DUPLICATE = _code("X5372", "duplicate-definition", "A name declared twice within its kind.")
NO_INITIAL = _code("X5273", "missing-initial-state", "An option has no initial state.")
MULTIPLE_INITIAL = _code("X5327", "multiple-initial-states", "An option has more than one initial state.")
LEADING_ELSE = _code("X7352", "leading-else-without-common-decision", "A state decision tree starts with `else` but the option has no common decision tree.")
LEADING_ELSE_EXPECTED = _code("X7325", "leading-else-expected", "The option has a common decision tree, so state decision trees should start with `else`.")
FILE_NAME = _code("X7235", "file-name-mismatch", "The option or namespace name differs from the file name.")
# References and types
UNKNOWN_NAME = _code("X5552", "unknown-name", "A name that matches nothing of the kinds searched at this place.")
AMBIGUOUS_NAME = _code("X5723", "ambiguous-name", "A name that matches more than one declaration of the kinds searched.")
DUPLICATE_ARGUMENT = _code("X3725", "duplicate-argument", "The same parameter is set twice in one call.")
MISSING_ARGUMENT = _code("X3752", "missing-argument", "A parameter of the callee is not set in a call.")
WRONG_ENUMERATION = _code("X5255", "wrong-enumeration", "An enumerated value of another enumeration, or a parameter of another owner.")
OPERAND_TYPES = _code("X5525", "operand-types", "The operand types do not fit the operator.")
WRONG_TYPE = _code("X5732", "wrong-type", "An expression of the wrong type at this place.")
NOT_A_PARAMETER = _code("X5237", "not-a-parameter", "An argument name that is not a parameter.")
INTERNAL = _code("X2357", "internal-error", "An internal compiler error.")
# Ours (checks the reference does not make, or makes without counting)
RANGE_NOT_DECIMAL = _code("XB101", "range-on-non-decimal", "A range or measure on a boolean or enumerated symbol or parameter.")
BAD_ENUM_DECL = _code("XB102", "malformed-enumeration", "An enumeration declaration must be written `enum NAME [internal] { ... };`.")
PARAMS_ON_OUTPUT = _code("XB103", "parameters-on-output-symbol", "Only input symbols take parameters.")
MISPLACED_AT = _code("XB104", "misplaced-at", "`@` is allowed only in option parameter declarations and references.")
PARAM_WITHOUT_AT = _code("XB105", "option-parameter-without-at", "An option parameter must be declared with `@`.")
COOP_NOT_INTEGER = _code("XB106", "cooperation-number-not-integer", "The number after `capacity`/`synchronized` must be an integer.")
STAY_IN_COMMON = _code("XB107", "stay-in-common-decision", "`stay` is not allowed in the common decision tree.")
CALL_CYCLE = _code("XB108", "option-call-cycle", "Options that call each other in a cycle.")
NO_AGENTS = _code("XB109", "agents-file-count", "A compilation needs exactly one agents file.")
INCLUDE_CYCLE = _code("XB110", "include-cycle", "Files that include each other in a cycle.")
UNREADABLE = _code("XB111", "unreadable-file", "A file that cannot be read.")
BAD_INCLUDE_PATH = _code("XB112", "impossible-include-path", "An include path no file can have: a NUL byte, a character file names cannot hold, or a name too long.")
MISSING_KIND = _code("XB201", "missing-symbol-kind", "A symbol declared without `input`, `output` or `internal` (read as an input symbol).")
INTERNAL_ENUM_USE = _code("XB202", "internal-enumeration-outside", "An internal enumeration used by a host-provided symbol or parameter.")
SYMBOL_TWIN = _code("XB203", "symbol-name-twin", "Two constants or symbols share a name, so every use of it is ambiguous.")
UNREACHABLE_STATE = _code("XB204", "unreachable-state", "A state that no transition reaches from the initial state.")
UNREACHABLE_OPTION = _code("XB205", "unreachable-option", "An option that no agent reaches.")
DEAD_BRANCH = _code("XB206", "dead-branch", "A decision branch that can never be taken.")
ELEMENT_SHADOWS = _code("XB207", "element-shadows-symbol", "An enumeration element hides a symbol of the same name.")
BOOLEAN_CONDITIONAL = _code("XB208", "boolean-conditional", "A boolean `?:`, which the reference engine cannot load.")
EMPTY_FILE = _code("XB209", "empty-file", "A file that declares nothing.")
OPTION_TWICE = _code("XB211", "option-called-twice", "The same option is called twice from one state.")
LONG_NAME = _code("XB212", "name-too-long", "A name longer than 99 characters, which reference engines truncate or split.")
LONG_LITERAL = _code("XB213", "literal-too-precise", "A number with more than 15 significant digits, which the intermediate code rounds.")
CASE_COLLISION = _code("XB214", "names-differ-only-in-case", "Two options, internal enumerations or internal symbols whose names differ only in case.")
NESTED_SAME_INPUT = _code("XB215", "input-function-in-own-parameter", "An input function called in the value of one of its own parameters, which overwrites the parameters written before it.")
# Simulation: a behavior that the simulation profile cannot run
SIM_UNKNOWN_SYMBOL = _code("XB301", "symbol-not-in-profile", "A symbol the behavior uses that the simulation profile does not provide.")
SIM_UNKNOWN_BEHAVIOR = _code("XB302", "basic-behavior-not-in-profile", "A basic behavior the behavior uses that the simulation profile does not provide.")
SIM_TYPE_MISMATCH = _code("XB303", "profile-type-mismatch", "A symbol declared with another type, enumeration or parameters than the profile's.")
SIM_UNKNOWN_ELEMENT = _code("XB304", "element-not-in-profile", "An element of a profile enumeration that the simulation does not know.")
SIM_UNKNOWN_AGENT = _code("XB305", "unknown-agent", "The agent asked for is not defined by the behavior.")


def all_codes() -> list[Code]:
    return sorted(_CODES.values(), key=lambda c: c.code)


@dataclass(frozen=True)
class Label:
    """A secondary place a diagnostic points at ("first declared here")."""

    span: Span
    message: str

    def to_json(self) -> dict:
        return {"file": str(self.span.file), "span": self.span.to_json(), "message": self.message}


@dataclass(frozen=True)
class Diagnostic:
    """One finding: a code, a severity, a terse message, the most specific span, hints, and
    secondary labels at related places."""

    code: str
    severity: Severity
    message: str
    span: Span | None
    hints: tuple[str, ...] = ()
    file: object | None = field(default=None, compare=False)  # path for file-level messages
    related: tuple[Label, ...] = ()

    @property
    def name(self) -> str:
        return _CODES[self.code].name

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR

    @property
    def path(self):
        return self.span.file if self.span else self.file

    def sort_key(self):
        return (str(self.path or ""), self.span.start if self.span else -1, self.severity.value, self.code)

    def to_json(self) -> dict:
        return {
            "code": self.code,
            "name": self.name,
            "severity": self.severity.value,
            "message": self.message,
            "file": str(self.path) if self.path else None,
            "span": self.span.to_json() if self.span else None,
            "hints": list(self.hints),
            "related": [label.to_json() for label in self.related],
        }


def error(code: str, message: str, span: Span | None, *hints: str, file=None,
          related: Iterable[Label] = ()) -> Diagnostic:
    return Diagnostic(code, Severity.ERROR, message, span, tuple(h for h in hints if h), file, tuple(related))


def warning(code: str, message: str, span: Span | None, *hints: str, file=None,
            related: Iterable[Label] = ()) -> Diagnostic:
    return Diagnostic(code, Severity.WARNING, message, span, tuple(h for h in hints if h), file, tuple(related))


def sorted_diagnostics(diags: Iterable[Diagnostic]) -> list[Diagnostic]:
    return sorted(diags, key=Diagnostic.sort_key)


def _display_path(path, relative_to) -> str:
    if path is None:
        return "<unknown>"
    if relative_to is not None:
        try:
            import os
            rel = os.path.relpath(path, relative_to)
            if not rel.startswith(".."):
                return rel
        except ValueError:
            pass
    return str(path)


def _snippet(span: Span, source: SourceFile | None, mark: str) -> list[str]:
    """The source line of a span with `mark` characters under it."""
    if source is None:
        return []
    text = source.line_text(span.line)
    gutter = str(span.line)
    pad = " " * len(gutter)
    expanded = text.expandtabs(1)  # a tab counts as one column, like the column numbers
    width = (span.end_col - span.col) if span.end_line == span.line else len(expanded) - span.col + 1
    return [f"{pad} |", f"{gutter} | {expanded}", f"{pad} | {' ' * (span.col - 1)}{mark * max(1, width)}"]


def render_text(diag: Diagnostic, source_of: Callable[[object], SourceFile | None], relative_to=None) -> str:
    """`path:line:col: error[X5552]: message`, the source line with a caret under the span, each
    related place with its line (`-` under it), then the hints."""
    path = _display_path(diag.path, relative_to)
    head = f"{diag.severity.value}[{diag.code}]: {diag.message}"
    if diag.span is None:
        lines = [f"{path}: {head}"]
    else:
        span = diag.span
        lines = [f"{path}:{span.line}:{span.col}: {head}"]
        lines += _snippet(span, source_of(span.file), "^")
    for label in diag.related:
        where = _display_path(label.span.file, relative_to)
        lines.append(f"  --> {where}:{label.span.line}:{label.span.col}: {label.message}")
        lines += _snippet(label.span, source_of(label.span.file), "-")
    for hint in diag.hints:
        lines.append(f"  = help: {hint}")
    return "\n".join(lines)


def render_json(diags: Iterable[Diagnostic]) -> str:
    import json  # only JSON output needs it; a check's start-up does not

    return json.dumps([d.to_json() for d in diags], indent=2)


def summary_line(diags: Iterable[Diagnostic], files: int) -> str:
    diags = list(diags)
    errors = sum(d.is_error for d in diags)
    warnings = len(diags) - errors
    plural = lambda n, w: f"{n} {w}{'' if n == 1 else 's'}"
    return f"checked {plural(files, 'file')}: {plural(errors, 'error')}, {plural(warnings, 'warning')}"
