"""The syntax tree of one XABSL file (language spec, sections 2-5).

Frozen dataclasses, one per grammar rule of `xabsl.lark`, each with the `span` of its source text.
The tree records what was written (including things the checker rejects later, such as a range on
a boolean symbol or `@` in the wrong place); meaning is given by `xabsl.compiler`.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Union

from ..source import Span


@dataclass(frozen=True, slots=True)
class Name:
    """An identifier as written (with a leading `@` for option parameters)."""
    text: str
    span: Span


@dataclass(frozen=True, slots=True)
class Text:
    """A string, range or doc-comment value and where it was written."""
    value: str
    span: Span


class TypeKind(enum.Enum):
    DECIMAL = "float"
    BOOLEAN = "bool"
    ENUM = "enum"


@dataclass(frozen=True, slots=True)
class TypeRef:
    kind: TypeKind
    enum: Name | None
    span: Span


class SymbolKind(enum.Enum):
    INPUT = "input"
    OUTPUT = "output"
    INTERNAL = "internal"


@dataclass(frozen=True, slots=True)
class KindRef:
    kind: SymbolKind
    span: Span


# ---- files -------------------------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class Include:
    path: Text
    span: Span


@dataclass(frozen=True, slots=True)
class Agent:
    doc: Text | None
    name: Name
    title: Text
    root: Name
    span: Span


@dataclass(frozen=True, slots=True)
class ParamDecl:
    doc: Text | None
    type: TypeRef | None
    name: Name
    range: Text | None
    measure: Text | None
    span: Span


@dataclass(frozen=True, slots=True)
class ConstDecl:
    doc: Text | None
    name: Name
    value: Text          # the literal as written, with its sign (e.g. "-4500", "3.0")
    measure: Text | None
    span: Span


@dataclass(frozen=True, slots=True)
class SymbolDecl:
    doc: Text | None
    type: TypeRef | None
    kind: KindRef | None
    name: Name
    range: Text | None
    measure: Text | None
    params: tuple[ParamDecl, ...] | None   # None: no parameter list written
    span: Span


@dataclass(frozen=True, slots=True)
class EnumDecl:
    """`enum NAME [internal] { a, b };` — `type`/`kind` are checked by the compiler (spec 3.2)."""
    doc: Text | None
    type: TypeRef | None
    kind: KindRef | None
    elements: tuple[Name, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class BehaviorDecl:
    doc: Text | None
    name: Name
    params: tuple[ParamDecl, ...]
    span: Span


Member = Union[ConstDecl, SymbolDecl, EnumDecl, BehaviorDecl]


@dataclass(frozen=True, slots=True)
class Namespace:
    doc: Text | None
    name: Name
    title: Text
    members: tuple[Member, ...]
    span: Span


# ---- expressions -------------------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class Number:
    text: str
    span: Span


@dataclass(frozen=True, slots=True)
class Boolean:
    value: bool
    span: Span


class BuiltinKind(enum.Enum):
    STATE_TIME = "state_time"
    OPTION_TIME = "option_time"
    ACTION_DONE = "action_done"
    CONFLICT = "conflict"


@dataclass(frozen=True, slots=True)
class Builtin:
    kind: BuiltinKind
    span: Span


@dataclass(frozen=True, slots=True)
class NameRef:
    """A bare name in an expression: constant, symbol, enum element, or `@parameter`."""
    name: Name
    span: Span


@dataclass(frozen=True, slots=True)
class Arg:
    name: Name
    value: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class InputCall:
    """`name(args)`: an input symbol with (possibly no) arguments."""
    name: Name
    args: tuple[Arg, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Unary:
    op: str            # "!" or "-"
    operand: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class Binary:
    op: str            # "||", "&&", "<", "<=", ">", ">=", "==", "!=", "+", "-", "*", "/", "%"
    left: "Expr"
    right: "Expr"
    op_span: Span
    span: Span


@dataclass(frozen=True, slots=True)
class Conditional:
    condition: "Expr"
    then: "Expr"
    orelse: "Expr"
    colon_span: Span
    span: Span


@dataclass(frozen=True, slots=True)
class Paren:
    inner: "Expr"
    span: Span


Expr = Union[Number, Boolean, Builtin, NameRef, InputCall, Unary, Binary, Conditional, Paren]


# ---- options -----------------------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class Goto:
    target: Name
    span: Span


@dataclass(frozen=True, slots=True)
class Stay:
    span: Span


@dataclass(frozen=True, slots=True)
class IfElse:
    """`if (cond) then else orelse`; `orelse` is None only at the end of a common decision chain."""
    doc: Text | None
    condition: Expr
    then: "DecisionTree"
    else_doc: Text | None
    orelse: "DecisionTree | None"
    span: Span


@dataclass(frozen=True, slots=True)
class Braced:
    inner: "DecisionTree"
    span: Span


DecisionTree = Union[Goto, Stay, IfElse, Braced]


@dataclass(frozen=True, slots=True)
class Decision:
    leading_else: Text | None   # the `else` keyword (value: its doc comment or "") when written
    tree: DecisionTree
    span: Span


@dataclass(frozen=True, slots=True)
class Assignment:
    target: Name
    value: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class Call:
    callee: Name
    keyword: str | None      # "option", "behavior" or None
    args: tuple[Arg, ...]
    span: Span


ActionItem = Union[Assignment, Call]


@dataclass(frozen=True, slots=True)
class ActionBlock:
    items: tuple[ActionItem, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Cooperation:
    kind: str                # "capacity" or "synchronized"
    number: Text | None
    span: Span


@dataclass(frozen=True, slots=True)
class State:
    name: Name
    initial: Span | None
    target: Span | None
    cooperation: Cooperation | None
    decision: Decision | None
    action: ActionBlock
    span: Span


@dataclass(frozen=True, slots=True)
class Option:
    doc: Text | None
    name: Name
    params: tuple[ParamDecl, ...]
    common_decision: DecisionTree | None
    common_action: ActionBlock | None
    states: tuple[State, ...]
    span: Span


Body = Union[Option, Namespace, tuple]


@dataclass(frozen=True, slots=True)
class File:
    """One parsed file. `agents` is non-empty for the agents file; at most one of option/namespace/agents."""
    path: object
    header: Text | None
    includes: tuple[Include, ...]
    option: Option | None
    namespace: Namespace | None
    agents: tuple[Agent, ...]
    span: Span
