"""The Model: a compiled behavior, resolved and typed (language spec, sections 2-5).

Built by `xabsl.compiler.semantics` from the syntax trees of all files of a compilation. Every
reference is resolved to the object it names (a `goto` holds its `State`, a call its `Option`, an
expression its `InputSymbol` ...), every expression carries its `ValueType`, and every object
carries the `Span` of its source. The Model is source-faithful: canonical forms of the
intermediate code (folded literals, flattened `&&`) are the business of the back ends.

Consumers (back ends, docs, editor, runtime tools) read the Model and never the syntax tree.
Objects are plain dataclasses that are never changed once the Model is handed out: an edit gives a
new Model that shares what the edit did not touch (`xabsl.compiler.pipeline`). So that an edit
inside one option leaves its callers untouched, calls, agents and references hold the option's
`OptionHeader` (name, parameters, file), and the body is the `Option` of the Model at hand:
`model.option_of(call)`, `model.callees(option)`.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator, Union

from ..source import Span


class TypeKind(enum.Enum):
    DECIMAL = "decimal"
    BOOLEAN = "boolean"
    ENUM = "enumerated"

    @property
    def letter(self) -> str:
        """d, b or e: how the intermediate code and the symbol table write the type."""
        return self.value[0]


@dataclass(frozen=True, eq=True)
class ValueType:
    """decimal, boolean, or enumerated with a particular enumeration."""
    kind: TypeKind
    enum: "Enumeration | None" = field(default=None, compare=False)
    enum_name: str | None = None   # identity of the enumeration, for comparisons

    @staticmethod
    def of_enum(enumeration: "Enumeration") -> "ValueType":
        return ValueType(TypeKind.ENUM, enumeration, enumeration.name)

    @property
    def letter(self) -> str:
        """The type letter used by the intermediate code and the symbol table: d, b or e."""
        return self.kind.letter

    def __str__(self) -> str:
        if self.kind is TypeKind.ENUM:
            return f"enum {self.enum_name}"
        return {TypeKind.DECIMAL: "float", TypeKind.BOOLEAN: "bool"}[self.kind]


DECIMAL = ValueType(TypeKind.DECIMAL)
BOOLEAN = ValueType(TypeKind.BOOLEAN)


class SymbolKind(enum.Enum):
    INPUT = "input"
    OUTPUT = "output"
    INTERNAL = "internal"


class NamespaceKind(enum.Enum):
    SYMBOLS = "symbols"
    BEHAVIORS = "basic-behaviors"
    EMPTY = "empty"


# ---- declarations ------------------------------------------------------------------------------

class _Declaration:
    """Declarations refer to each other in cycles (an element to its enumeration, a call to its
    option); their repr names them instead of printing everything they reach."""

    def __repr__(self) -> str:
        name = getattr(self, "qualified", None) or getattr(self, "name", None) or getattr(self, "root_file", "")
        return f"<{type(self).__name__} {name}>"


@dataclass(eq=False, repr=False)
class Namespace(_Declaration):
    name: str
    title: str
    description: str
    kind: NamespaceKind
    file: Path
    span: Span
    name_span: Span
    members: list = field(default_factory=list)   # declarations in source order


@dataclass(eq=False, repr=False)
class EnumElement(_Declaration):
    name: str                      # short name, e.g. "playing"
    enumeration: "Enumeration"
    index: int                     # 0-based position in the declaration
    span: Span

    @property
    def qualified(self) -> str:
        return f"{self.enumeration.name}.{self.name}"

    name_span = property(lambda self: self.span)


@dataclass(eq=False, repr=False)
class Enumeration(_Declaration):
    name: str
    internal: bool
    description: str
    span: Span
    name_span: Span
    namespace: Namespace | None
    elements: list[EnumElement] = field(default_factory=list)

    def element(self, name: str) -> EnumElement | None:
        """Element by short or qualified name."""
        for e in self.elements:
            if e.name == name or e.qualified == name:
                return e
        return None


@dataclass(eq=False, repr=False)
class Parameter(_Declaration):
    """A parameter of an option, an input symbol or a basic behavior."""
    name: str                      # short name, without `@`
    owner: str                     # option, symbol or basic behavior name
    type: ValueType
    range: str | None
    measure: str | None
    description: str
    span: Span
    name_span: Span

    @property
    def qualified(self) -> str:
        return f"{self.owner}.{self.name}"


@dataclass(eq=False, repr=False)
class InputSymbol(_Declaration):
    name: str
    type: ValueType
    params: list[Parameter]
    range: str | None
    measure: str | None
    description: str
    span: Span
    name_span: Span
    namespace: Namespace | None
    has_param_list: bool = False
    kind: SymbolKind = SymbolKind.INPUT


@dataclass(eq=False, repr=False)
class OutputSymbol(_Declaration):
    """An output symbol (set by the behavior, read by the host) or an internal symbol."""
    name: str
    type: ValueType
    internal: bool
    range: str | None
    measure: str | None
    description: str
    span: Span
    name_span: Span
    namespace: Namespace | None

    @property
    def kind(self) -> SymbolKind:
        return SymbolKind.INTERNAL if self.internal else SymbolKind.OUTPUT


@dataclass(eq=False, repr=False)
class Constant(_Declaration):
    name: str
    text: str                      # the literal as written, with its sign ("-4500", "3.50")
    value: float
    measure: str | None
    description: str
    span: Span
    name_span: Span
    namespace: Namespace | None
    type: ValueType = DECIMAL


@dataclass(eq=False, repr=False)
class BasicBehavior(_Declaration):
    name: str
    params: list[Parameter]
    description: str
    span: Span
    name_span: Span
    namespace: Namespace | None


# ---- expressions -------------------------------------------------------------------------------
# Every expression has `type` (None after an error that was already reported) and `span`.

class Builtin(enum.Enum):
    STATE_TIME = "state_time"
    OPTION_TIME = "option_time"
    ACTION_DONE = "action_done"
    CONFLICT = "conflict"


@dataclass(eq=False)
class DecimalLiteral:
    text: str                      # as written, unsigned
    value: float
    span: Span
    type: ValueType = DECIMAL


@dataclass(eq=False)
class BooleanLiteral:
    value: bool
    span: Span
    type: ValueType = BOOLEAN


@dataclass(eq=False)
class ConstantRef:
    constant: Constant
    span: Span
    type: ValueType = DECIMAL


@dataclass(eq=False)
class Argument:
    """`param = value` in a call or an input-symbol reference."""
    param: Parameter
    value: "Expr"
    span: Span


@dataclass(eq=False)
class InputRef:
    symbol: InputSymbol
    args: list[Argument]
    span: Span

    @property
    def type(self) -> ValueType:
        return self.symbol.type


@dataclass(eq=False)
class OutputRef:
    symbol: OutputSymbol
    span: Span

    @property
    def type(self) -> ValueType:
        return self.symbol.type


@dataclass(eq=False)
class ParameterRef:
    """`@p`: a parameter of the enclosing option."""
    param: Parameter
    span: Span

    @property
    def type(self) -> ValueType:
        return self.param.type


@dataclass(eq=False)
class ElementRef:
    element: EnumElement
    span: Span

    @property
    def type(self) -> ValueType:
        return ValueType.of_enum(self.element.enumeration)


@dataclass(eq=False)
class BuiltinRef:
    builtin: Builtin
    span: Span

    @property
    def type(self) -> ValueType:
        return DECIMAL if self.builtin in (Builtin.STATE_TIME, Builtin.OPTION_TIME) else BOOLEAN


@dataclass(eq=False)
class Not:
    operand: "Expr"
    span: Span
    type: ValueType = BOOLEAN


@dataclass(eq=False)
class Negate:
    operand: "Expr"
    span: Span
    type: ValueType = DECIMAL


@dataclass(eq=False)
class Arithmetic:
    op: str                        # + - * / %
    left: "Expr"
    right: "Expr"
    span: Span
    type: ValueType = DECIMAL


@dataclass(eq=False)
class Comparison:
    """Decimal `< <= > >= == !=`, or enumerated `==` / `!=` (when `enumerated`)."""
    op: str
    left: "Expr"
    right: "Expr"
    span: Span
    enumerated: bool = False
    type: ValueType = BOOLEAN


@dataclass(eq=False)
class Logical:
    op: str                        # && or ||
    left: "Expr"
    right: "Expr"
    span: Span
    type: ValueType = BOOLEAN


@dataclass(eq=False)
class Conditional:
    condition: "Expr"
    then: "Expr"
    orelse: "Expr"
    span: Span
    type: ValueType | None = None


@dataclass(eq=False)
class InvalidExpr:
    """Stands for an expression whose error was reported; suppresses follow-up errors."""
    span: Span
    type: None = None


Expr = Union[DecimalLiteral, BooleanLiteral, ConstantRef, InputRef, OutputRef, ParameterRef,
             ElementRef, BuiltinRef, Not, Negate, Arithmetic, Comparison, Logical, Conditional,
             InvalidExpr]


def subexpressions(expr: Expr) -> Iterator[Expr]:
    """The direct operands of an expression (arguments of input references included)."""
    if isinstance(expr, InputRef):
        for a in expr.args:
            yield a.value
    elif isinstance(expr, (Not, Negate)):
        yield expr.operand
    elif isinstance(expr, (Arithmetic, Comparison, Logical)):
        yield expr.left
        yield expr.right
    elif isinstance(expr, Conditional):
        yield expr.condition
        yield expr.then
        yield expr.orelse


def walk_expression(expr: Expr) -> Iterator[Expr]:
    """The expression and all its sub-expressions, pre-order."""
    yield expr
    for sub in subexpressions(expr):
        yield from walk_expression(sub)


# ---- options -----------------------------------------------------------------------------------

@dataclass(eq=False)
class Transition:
    """`goto S;` or `stay;` (then `target` is the state the tree belongs to, `stay` is True).

    In the common decision tree a `stay` has no fixed target (`target` is None)."""
    target: "State | None"
    stay: bool
    span: Span


@dataclass(eq=False)
class IfNode:
    condition: Expr
    description: str
    then: "DecisionTree"
    orelse: "DecisionTree | None"  # None only at the end of the common decision chain
    span: Span


DecisionTree = Union[IfNode, Transition]


def transitions(tree: DecisionTree | None) -> Iterator[Transition]:
    if tree is None:
        return
    if isinstance(tree, Transition):
        yield tree
    else:
        yield from transitions(tree.then)
        yield from transitions(tree.orelse)


def decision_nodes(tree: DecisionTree | None) -> Iterator[IfNode]:
    """The `if` nodes of a decision tree, pre-order."""
    if isinstance(tree, IfNode):
        yield tree
        yield from decision_nodes(tree.then)
        yield from decision_nodes(tree.orelse)


@dataclass(eq=False)
class Assign:
    symbol: OutputSymbol
    value: Expr
    span: Span


@dataclass(eq=False)
class OptionCall:
    option: "OptionHeader"         # the callee; its body is `model.option_of(call)`
    args: list[Argument]
    span: Span


@dataclass(eq=False)
class BehaviorCall:
    behavior: BasicBehavior
    args: list[Argument]
    span: Span


Action = Union[Assign, OptionCall, BehaviorCall]


@dataclass(eq=False, repr=False)
class State(_Declaration):
    name: str
    is_initial: bool
    is_target: bool
    capacity: str | None           # the number token after `capacity`, as written
    synchronized: str | None       # the number after `synchronized` ("0" when omitted)
    decision: DecisionTree | None  # the state's own tree; None when the block is omitted
    actions: list[Action]          # the state's own actions (without the common action)
    span: Span
    name_span: Span
    leading_else: bool = False


@dataclass(eq=False, repr=False)
class OptionHeader(_Declaration):
    """What an option shows its callers: name, parameters, file. Calls, agent roots and
    references hold it; an edit inside the option's body keeps it, so they stay valid."""
    name: str
    params: list[Parameter]
    file: Path
    name_span: Span


@dataclass(eq=False, repr=False)
class Option(_Declaration):
    header: OptionHeader
    description: str
    states: list[State]
    common_decision: DecisionTree | None
    common_action: list[Action]
    span: Span

    @property
    def name(self) -> str:
        return self.header.name

    @property
    def params(self) -> list[Parameter]:
        return self.header.params

    @property
    def file(self) -> Path:
        return self.header.file

    @property
    def name_span(self) -> Span:
        return self.header.name_span

    @property
    def initial_state(self) -> State | None:
        return next((s for s in self.states if s.is_initial), None)

    def state(self, name: str) -> State | None:
        return next((s for s in self.states if s.name == name), None)

    def actions_of(self, state: State) -> list[Action]:
        """What the state executes: the common action entries, then its own."""
        return self.common_action + state.actions

    def calls(self) -> Iterator[OptionCall | BehaviorCall]:
        for action in self.common_action:
            if not isinstance(action, Assign):
                yield action
        for state in self.states:
            for action in state.actions:
                if not isinstance(action, Assign):
                    yield action


@dataclass(eq=False, repr=False)
class Agent(_Declaration):
    name: str
    title: str
    root: OptionHeader | None      # the root option's body is `model.option_of(agent.root)`
    description: str
    span: Span
    name_span: Span


# ---- the whole compilation ---------------------------------------------------------------------

@dataclass(eq=False, repr=False)
class Model(_Declaration):
    root_file: Path
    files: list[Path]                                   # the compilation, in include order
    title: str = ""
    platform: str = ""
    software_environment: str = ""
    agents: list[Agent] = field(default_factory=list)
    options: dict[str, Option] = field(default_factory=dict)
    namespaces: list[Namespace] = field(default_factory=list)
    enumerations: dict[str, Enumeration] = field(default_factory=dict)
    input_symbols: list[InputSymbol] = field(default_factory=list)
    output_symbols: list[OutputSymbol] = field(default_factory=list)
    constants: dict[str, Constant] = field(default_factory=dict)
    basic_behaviors: dict[str, BasicBehavior] = field(default_factory=dict)
    agents_file: Path | None = None

    def agent(self, name: str) -> Agent | None:
        return next((a for a in self.agents if a.name == name), None)

    def option_of(self, ref: "OptionHeader | OptionCall | Option") -> Option:
        """The option of this Model that a call, an agent root or a header names."""
        header = ref.option if isinstance(ref, OptionCall) else ref
        return self.options[header.name]

    def callees(self, option: Option) -> "list[Option | BasicBehavior]":
        """Options and basic behaviors `option` calls, in order of first call."""
        result: list = []
        for call in option.calls():
            target = self.options.get(call.option.name) if isinstance(call, OptionCall) else call.behavior
            if target is not None and all(t is not target for t in result):
                result.append(target)
        return result

    @property
    def internal_enumerations(self) -> list[Enumeration]:
        return [e for e in self.enumerations.values() if e.internal]

    @property
    def internal_symbols(self) -> list[OutputSymbol]:
        return [s for s in self.output_symbols if s.internal]
