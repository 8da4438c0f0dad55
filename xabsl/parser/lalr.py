"""A lean LALR(1) driver over the parse tables Lark computes from `xabsl.lark`.

Lark analyses the grammar (once; the result is cached on disk, so later processes do not even
import Lark) and this module runs the tables. Lark's own driver looks up each reduction's callback
and goto entry through `Rule` objects whose hashing runs Python code on every reduction; parsing
is the largest part of a check, so the tables are re-indexed into plain integers here. The
semantics are Lark's: the same tables, the same callback chain per rule (child filtering of
helper rules, `?rule` inlining, then the `AstBuilder` method), the same expected-token sets.
"""
from __future__ import annotations

import marshal
import os
from dataclasses import dataclass
from itertools import chain

FORMAT = 1  # bump when the cached layout changes


@dataclass
class ParseError(Exception):
    """The parser met `token` (None: the end of the input) where only `expected` may stand."""
    token: object
    expected: frozenset[str]


class _Tree:
    """What a rule without builder method produces (Lark's helper rules for `x*`); parents inline it."""
    __slots__ = ("data", "children")

    def __init__(self, data: str, children: list):
        self.data, self.children = data, children


# A rule's callback chain, outermost first: ("filter", ((index, expand), ...)) | ("single",),
# ending in ("method", name) or ("tree", name). Mirrors lark.parse_tree_builder for LALR without
# placeholders: ChildFilterLALR_NoPlaceholders, ExpandSingleChild, user callback or Tree.

def _make_callback(steps, builder):
    kind, arg = steps[0][0], steps[0][1] if len(steps[0]) > 1 else None
    if kind == "method":
        return getattr(builder, arg)
    if kind == "tree":
        return lambda children, _data=arg: _Tree(_data, children)
    inner = _make_callback(steps[1:], builder)
    if kind == "single":
        return lambda children: children[0] if len(children) == 1 else inner(children)
    to_include = arg

    def child_filter(children):
        filtered = []
        for i, expand in to_include:
            if expand:
                if filtered:
                    filtered += children[i].children
                else:
                    filtered = children[i].children
            else:
                filtered.append(children[i])
        return inner(filtered)
    return child_filter


def _describe_callback(cb, builder) -> list:
    from lark.parse_tree_builder import ChildFilterLALR_NoPlaceholders, ExpandSingleChild
    from functools import partial

    steps = []
    while True:
        if isinstance(cb, ChildFilterLALR_NoPlaceholders):
            steps.append(("filter", tuple((i, bool(x)) for i, x in cb.to_include)))
            cb = cb.node_builder
        elif isinstance(cb, ExpandSingleChild):
            steps.append(("single",))
            cb = cb.node_builder
        elif isinstance(cb, partial):
            steps.append(("tree", cb.args[0]))
            return steps
        elif getattr(cb, "__self__", None) is builder:
            steps.append(("method", cb.__name__))
            return steps
        else:
            raise TypeError(f"unsupported Lark callback {cb!r}")


class Tables:
    """LALR tables with reductions numbered: actions[state][symbol] is a shift target (>= 0) or
    ~rule_index (< 0); rules[i] is (number of children, callback, name of the reduced rule)."""

    def __init__(self, data: dict, builder):
        self.actions: list[dict[str, int]] = data["actions"]
        self.start_states: dict[str, int] = data["start"]
        self.end_states: dict[str, int] = data["end"]
        # A `?rule` reduced from a single child just passes that child on (callback None): the
        # chain exp -> or_exp -> ... -> primary does so for every operand.
        self.rules = [(size, None if size == 1 and steps[0] == ("single",) else _make_callback(steps, builder), origin)
                      for size, origin, steps in data["rules"]]

    @staticmethod
    def analyse(grammar: str, starts: list[str], builder) -> dict:
        """Run Lark's LALR analysis and return the tables as plain data (what the cache stores)."""
        from lark import Lark
        from lark.parsers.lalr_analysis import Shift

        parser = Lark(grammar, parser="lalr", lexer="basic", start=starts, transformer=builder,
                      maybe_placeholders=False).parser.parser.parser
        table, callbacks = parser.parse_table, parser.callbacks
        # Terminal callbacks would run on every shift; the builder defines none.
        assert not any(isinstance(k, str) for k in callbacks)
        index: dict[int, int] = {}
        rules: list = []
        actions: list[dict[str, int]] = []
        for state in range(len(table.states)):
            row: dict[str, int] = {}
            for symbol, (action, arg) in table.states[state].items():
                if action is Shift:
                    row[symbol] = arg
                else:
                    i = index.get(id(arg))
                    if i is None:
                        i = index[id(arg)] = len(rules)
                        rules.append((len(arg.expansion), arg.origin.name, _describe_callback(callbacks[arg], builder)))
                    row[symbol] = ~i
            actions.append(row)
        return {"actions": actions, "rules": rules, "start": dict(table.start_states), "end": dict(table.end_states)}

    @classmethod
    def load(cls, grammar: str, starts: list[str], builder) -> "Tables":
        """The tables for `grammar`, from the cache when it holds them for exactly this grammar."""
        # The tables are a function of the grammar alone (Lark's version may number the states
        # differently, which does not matter): the cache holds the grammar it was made from.
        key = [FORMAT, grammar, list(starts)]
        path = _cache_path(f"tables-{FORMAT}.marshal")
        if path is not None:
            try:
                with open(path, "rb") as f:
                    data = marshal.load(f)
                if data["key"] == key:
                    return cls(data, builder)
            except (OSError, EOFError, ValueError, TypeError, KeyError):
                pass  # absent, unreadable or for another grammar: analyse afresh
        data = dict(cls.analyse(grammar, starts, builder), key=key)
        if path is not None:
            tmp = f"{path}.{os.getpid()}.tmp"
            try:
                with open(tmp, "wb") as f:
                    marshal.dump(_plain(data), f)
                os.replace(tmp, path)
            except (OSError, ValueError, TypeError):
                if os.path.exists(tmp):
                    os.unlink(tmp)
        return cls(data, builder)

    def parse(self, tokens, start: str, end_token):
        """Parse `tokens` from rule `start`; returns the callback result of the start rule.

        The end of the input is fed as one more token (`end_token`, reported on errors there)."""
        actions, rules = self.actions, self.rules
        end_state = self.end_states[start]
        states = [self.start_states[start]]
        values: list = []
        push_state, push_value = states.append, values.append
        for tok in chain(tokens, (_END,)):
            kind = tok.type
            while True:
                a = actions[states[-1]].get(kind)
                if a is None or a >= 0 and tok is _END:
                    raise ParseError(end_token if tok is _END else tok, _expected(actions[states[-1]]))
                if a >= 0:
                    push_state(a)
                    push_value(tok)
                    break
                size, callback, origin = rules[~a]
                if callback is None:
                    states.pop()
                elif size:
                    children = values[-size:]
                    del states[-size:]
                    del values[-size:]
                    push_value(callback(children))
                else:
                    push_value(callback([]))
                push_state(actions[states[-1]][origin])
                if tok is _END and states[-1] == end_state:
                    return values[-1]


class _EndOfInput:
    type = "$END"


_END = _EndOfInput()


def _expected(row: dict[str, int]) -> frozenset[str]:
    return frozenset(s for s in row if s.isupper())


def _plain(data):
    """The data with Lark's `str` subclasses (symbol names are tokens) turned into plain values,
    which is all marshal writes."""
    if isinstance(data, str):
        return "".join(data)
    if isinstance(data, bool):
        return bool(data)
    if isinstance(data, int):
        return int(data)
    if isinstance(data, dict):
        return {_plain(k): _plain(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return type(data)(_plain(x) for x in data) if type(data) in (list, tuple) else list(map(_plain, data))
    raise TypeError(f"cannot cache {type(data).__name__}")


def _cache_path(name: str) -> str | None:
    """A file in the user's cache directory (`XDG_CACHE_HOME`, else ~/.cache), or None if unusable."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    directory = os.path.join(base, "xabsl")
    try:
        os.makedirs(directory, exist_ok=True)
    except OSError:
        return None
    return os.path.join(directory, name) if os.access(directory, os.W_OK) else None
