""""Used by" cross references: which options (and states) call, read or write each declaration.

One traversal over all options; the result maps declarations (by identity) to `Use`s in source
order: option calls and basic-behavior calls, symbols and constants read in decision trees and
actions, output symbols written by assignments, enumerations whose elements are named.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass, field

from xabsl.compiler import model as M


class UseKind(enum.Enum):
    """How an option uses a declaration."""
    CALL = "calls"
    READ = "reads"
    WRITE = "writes"


@dataclass
class Use:
    """All uses of one declaration by one option: the states involved (None = common part)."""
    option: M.Option
    kinds: list[UseKind] = field(default_factory=list)
    states: list[M.State | None] = field(default_factory=list)


class UsageIndex:
    """Uses of every declaration of a Model, grouped by using option."""

    def __init__(self, model: M.Model):
        self.model = model
        self._uses: dict[int, list[Use]] = {}
        self._typed: dict[int, list] = {}
        self._keep: list[object] = []
        for option in model.options.values():
            self._scan_option(option)
        for symbol in list(model.input_symbols) + list(model.output_symbols):
            if symbol.type is not None and symbol.type.enum is not None:
                self._typed.setdefault(id(symbol.type.enum), []).append(symbol)

    def _record(self, target: object, option: M.Option, state: M.State | None, kind: UseKind) -> None:
        uses = self._uses.get(id(target))
        if uses is None:
            uses = self._uses[id(target)] = []
            self._keep.append(target)
        use = next((u for u in uses if u.option is option), None)
        if use is None:
            use = Use(option)
            uses.append(use)
        if kind not in use.kinds:
            use.kinds.append(kind)
        if all(s is not state for s in use.states):
            use.states.append(state)

    def _scan_expr(self, expr: M.Expr, option: M.Option, state: M.State | None) -> None:
        for e in M.walk_expression(expr):
            if isinstance(e, M.InputRef):
                self._record(e.symbol, option, state, UseKind.READ)
            elif isinstance(e, M.OutputRef):
                self._record(e.symbol, option, state, UseKind.READ)
            elif isinstance(e, M.ConstantRef):
                self._record(e.constant, option, state, UseKind.READ)
            elif isinstance(e, M.ElementRef):
                self._record(e.element.enumeration, option, state, UseKind.READ)

    def _scan_tree(self, tree: M.DecisionTree | None, option: M.Option, state: M.State | None) -> None:
        if isinstance(tree, M.IfNode):
            self._scan_expr(tree.condition, option, state)
            self._scan_tree(tree.then, option, state)
            self._scan_tree(tree.orelse, option, state)

    def _scan_actions(self, actions: list[M.Action], option: M.Option, state: M.State | None) -> None:
        for action in actions:
            if isinstance(action, M.Assign):
                self._record(action.symbol, option, state, UseKind.WRITE)
                self._scan_expr(action.value, option, state)
            else:
                target = self.model.option_of(action) if isinstance(action, M.OptionCall) else action.behavior
                self._record(target, option, state, UseKind.CALL)
                for arg in action.args:
                    self._scan_expr(arg.value, option, state)

    def _scan_option(self, option: M.Option) -> None:
        self._scan_tree(option.common_decision, option, None)
        self._scan_actions(option.common_action, option, None)
        for state in option.states:
            self._scan_tree(state.decision, option, state)
            self._scan_actions(state.actions, option, state)

    def uses(self, obj: object) -> list[Use]:
        """The options using `obj`, in source order of the options."""
        return self._uses.get(id(obj), [])

    def typed_with(self, enumeration: M.Enumeration) -> list:
        """Symbols whose type is this enumeration."""
        return self._typed.get(id(enumeration), [])
