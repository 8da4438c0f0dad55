"""What changed between two Models of a behavior: options, states, transitions (with their
conditions), actions, symbols, basic behaviors, agents and parameters, added, removed or changed.

Things are matched by name (a state by its option and name, a transition by its source and
target state), so a renamed thing is one removal and one addition. Each thing is summarised as a
one-line text in source syntax (an expression as `xabsl.compiler.graphs.expression_text` writes
it); two things differ when their summaries do. Layout, comments and doc comments are not
compared: formatting a behavior changes nothing here.
"""
from __future__ import annotations

import enum
from collections import Counter
from dataclasses import dataclass, field
from typing import Iterable

from ..compiler import model as M
from ..compiler.graphs import expression_text


class ChangeKind(enum.Enum):
    ADDED = "added"
    REMOVED = "removed"
    CHANGED = "changed"


@dataclass(frozen=True)
class Change:
    """One difference. `option` is the option it belongs to (None for declarations and agents);
    `what` names the thing (`state approach`, `transition approach -> turn`); `before`/`after`
    summarise it on each side (None where it does not exist)."""
    kind: ChangeKind
    option: str | None
    what: str
    before: str | None = None
    after: str | None = None


@dataclass
class ModelDiff:
    """Every change between two Models, options in the order of the newer side."""
    changes: list[Change] = field(default_factory=list)

    def __bool__(self) -> bool:
        return bool(self.changes)

    def options(self) -> dict[str, ChangeKind]:
        """Options that differ and how: added, removed, or changed inside."""
        result: dict[str, ChangeKind] = {}
        for change in self.changes:
            if change.option is None:
                continue
            if change.what == f"option {change.option}" and change.kind is not ChangeKind.CHANGED:
                result[change.option] = change.kind
            else:
                result.setdefault(change.option, ChangeKind.CHANGED)
        return result

    def of_option(self, name: str) -> list[Change]:
        return [c for c in self.changes if c.option == name]

    def declarations(self) -> list[Change]:
        return [c for c in self.changes if c.option is None]


def diff_models(before: M.Model, after: M.Model) -> ModelDiff:
    """The changes that turn `before` into `after`."""
    diff = ModelDiff()
    _compare(diff, None, "agent", _by_name(before.agents), _by_name(after.agents), _agent)
    for name in list(after.options) + [n for n in before.options if n not in after.options]:
        _option_changes(diff, before.options.get(name), after.options.get(name))
    _compare(diff, None, "basic behavior", before.basic_behaviors, after.basic_behaviors, _behavior)
    _compare(diff, None, "enumeration", before.enumerations, after.enumerations, _enumeration)
    _compare(diff, None, "input symbol", _by_name(before.input_symbols), _by_name(after.input_symbols), _input)
    _compare(diff, None, "output symbol", _by_name(before.output_symbols), _by_name(after.output_symbols), _output)
    _compare(diff, None, "constant", before.constants, after.constants, _constant)
    return diff


def diff_option(before: M.Model, after: M.Model, name: str) -> ModelDiff:
    """The changes of one option only (what the IDE shows for the option being edited)."""
    diff = ModelDiff()
    _option_changes(diff, before.options.get(name), after.options.get(name))
    return diff


def _by_name(items: Iterable) -> dict[str, object]:
    return {item.name: item for item in items}


def _compare(diff: ModelDiff, option: str | None, noun: str, old: dict, new: dict, summary) -> None:
    """Added, removed and changed things of one kind, in the order of the newer side."""
    for name in list(new) + [n for n in old if n not in new]:
        a = summary(old[name]) if name in old else None
        b = summary(new[name]) if name in new else None
        if a == b:
            continue
        kind = ChangeKind.ADDED if a is None else ChangeKind.REMOVED if b is None else ChangeKind.CHANGED
        if (a or b) == name:   # the name says it all (an action is named by its text)
            diff.changes.append(Change(kind, option, f"{noun}: {name}"))
        else:
            diff.changes.append(Change(kind, option, f"{noun} {name}", a, b))


# ---- options ------------------------------------------------------------------------------------

def _option_changes(diff: ModelDiff, old: M.Option | None, new: M.Option | None) -> None:
    if old is None or new is None:
        if old is not None or new is not None:
            name = (old or new).name
            diff.changes.append(Change(ChangeKind.ADDED if old is None else ChangeKind.REMOVED, name,
                                       f"option {name}", None if old is None else _option(old),
                                       None if new is None else _option(new)))
        return
    name = new.name
    _compare(diff, name, "parameter", _by_name(old.params), _by_name(new.params), _parameter)
    _compare(diff, name, "state", _by_name(old.states), _by_name(new.states), _state)
    _compare(diff, name, "transition", _transitions(old), _transitions(new), lambda conditions: conditions)
    _compare(diff, name, "common action", *(_lines(o.common_action) for o in (old, new)), lambda n: n)
    for state in new.states:
        before = old.state(state.name)
        if before is not None:
            _compare(diff, name, f"action in {state.name}", _lines(before.actions), _lines(state.actions),
                     lambda n: n)


def _lines(actions: list[M.Action]) -> dict[str, str]:
    """Actions by their text (a repeated action gets a count), so they compare as a multiset."""
    counts = Counter(action_text(a) for a in actions)
    names = [text if n == 1 else f"{text} (x{n})" for text, n in counts.items()]
    return {name: name for name in names}


def action_text(action: M.Action) -> str:
    """An action as it is written: `symbol = expression` or `callee(name = value, ...)`."""
    if isinstance(action, M.Assign):
        return f"{action.symbol.name} = {expression_text(action.value)}"
    callee = action.option.name if isinstance(action, M.OptionCall) else action.behavior.name
    return f"{callee}({', '.join(f'{a.param.name} = {expression_text(a.value)}' for a in action.args)})"


def _paths(tree: M.DecisionTree | None, conditions: tuple[str, ...] = ()):
    if tree is None:
        return
    if isinstance(tree, M.Transition):
        yield tree, conditions
        return
    yield from _paths(tree.then, conditions + (expression_text(tree.condition),))
    yield from _paths(tree.orelse, conditions)


def _transitions(option: M.Option) -> dict[str, str]:
    """`source -> target` (the common decision's source is `any state`) to the conditions of the
    `if`s whose then-branch leads to it (as the option graph labels them), one alternative per
    path through the tree, joined by ` or `."""
    result: dict[str, list[str]] = {}
    trees = [("any state", option.common_decision)] + [(s.name, s.decision) for s in option.states]
    for source, tree in trees:
        for transition, conditions in _paths(tree):
            if transition.stay or transition.target is None:
                continue
            condition = " && ".join(conditions) if conditions else "always"
            result.setdefault(f"{source} -> {transition.target.name}", []).append(condition)
    return {key: " or ".join(conditions) for key, conditions in result.items()}


def _option(option: M.Option) -> str:
    params = "; ".join(_parameter(p) for p in option.params)
    return f"{len(option.states)} states" + (f", parameters {params}" if params else "")


def _state(state: M.State) -> str:
    words = ["initial"] if state.is_initial else []
    words += ["target"] if state.is_target else []
    words.append("state")
    if state.capacity is not None:
        words.append(f"capacity {state.capacity}")
    if state.synchronized is not None:
        words.append(f"synchronized {state.synchronized}")
    return " ".join(words)


# ---- declarations ---------------------------------------------------------------------------------

def _extras(decl) -> str:
    out = f" [{decl.range}]" if decl.range is not None else ""
    return out + (f' "{decl.measure}"' if decl.measure is not None else "")


def _parameter(p: M.Parameter) -> str:
    return f"{p.type} {p.name}{_extras(p)}"


def _params(params: list[M.Parameter]) -> str:
    return "(" + "; ".join(_parameter(p) for p in params) + ")"


def _input(s: M.InputSymbol) -> str:
    return f"{s.type} input{_extras(s)}" + (_params(s.params) if s.has_param_list else "")


def _output(s: M.OutputSymbol) -> str:
    return f"{s.type} {'internal' if s.internal else 'output'}{_extras(s)}"


def _constant(c: M.Constant) -> str:
    return f"= {c.text}" + (f' "{c.measure}"' if c.measure else "")


def _enumeration(e: M.Enumeration) -> str:
    return ("internal " if e.internal else "") + "{ " + ", ".join(x.name for x in e.elements) + " }"


def _behavior(b: M.BasicBehavior) -> str:
    return _params(b.params)


def _agent(a: M.Agent) -> str:
    return f'"{a.title}", root {a.root.name if a.root is not None else "?"}'
