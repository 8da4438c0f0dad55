"""A lean LALR(1) driver over the parse tables Lark computes from `xabsl.lark`.

Lark's own driver looks up each reduction's callback and goto entry through its `Rule` objects,
whose hashing and comparison run Python code on every reduction; parsing is the largest part of
a check, so the tables are re-indexed once into plain integers and lists here. Semantics are
Lark's: the same tables, the same callbacks (the `AstBuilder` methods), the same expected-token
sets on errors.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import chain

from lark import Lark
from lark.parsers.lalr_analysis import Shift


@dataclass
class ParseError(Exception):
    """The parser met `token` (None: the end of the input) where only `expected` may stand."""
    token: object
    expected: frozenset[str]


class Tables:
    """Lark's LALR tables with reductions numbered: actions[state][symbol] is a shift target (>= 0)
    or ~rule_index (< 0); rules[i] is (number of children, callback, name of the reduced rule)."""

    def __init__(self, lark: Lark):
        parser = lark.parser.parser.parser
        table = parser.parse_table
        callbacks = parser.callbacks
        index: dict[int, int] = {}
        self.rules: list[tuple[int, object, str]] = []
        self.actions: list[dict[str, int]] = []
        for state in range(len(table.states)):
            row: dict[str, int] = {}
            for symbol, (action, arg) in table.states[state].items():
                if action is Shift:
                    row[symbol] = arg
                else:
                    i = index.get(id(arg))
                    if i is None:
                        i = index[id(arg)] = len(self.rules)
                        self.rules.append((len(arg.expansion), callbacks[arg], arg.origin.name))
                    row[symbol] = ~i
            self.actions.append(row)
        self.start_states = dict(table.start_states)
        self.end_states = dict(table.end_states)
        # Terminal callbacks would have to run on every shift; the builder defines none.
        assert not any(isinstance(k, str) for k in callbacks)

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
                if size:
                    children = values[-size:]
                    del states[-size:]
                    del values[-size:]
                else:
                    children = []
                push_value(callback(children))
                push_state(actions[states[-1]][origin])
                if tok is _END and states[-1] == end_state:
                    return values[-1]


class _EndOfInput:
    type = "$END"


_END = _EndOfInput()


def _expected(row: dict[str, int]) -> frozenset[str]:
    return frozenset(s for s in row if s.isupper())
