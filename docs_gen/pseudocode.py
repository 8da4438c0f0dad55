"""Pseudo code of decision trees and action lists as HTML, with every name linked to its
definition (editor plan 3: "decision-tree graph and pseudo code").

The text follows XABSL source syntax: the common decision tree comes first and the state's own
tree is its final `else` (spec 4.4); common action entries precede the state's own (spec 4.5).
A `Linker` decides what a name links to, so the same code serves the site and the editor preview.
"""
from __future__ import annotations

from typing import Callable

from markupsafe import Markup, escape

from xabsl.compiler import model as M
from xabsl.compiler.decision_paths import DecisionNode, state_decision
from xabsl.compiler.graphs import expression_text
from xabsl.lang.symbols import DeclarationKind
from xabsl.lang.symbols import kind_of as declaration_kind

Linker = Callable[[object, str], str]
"""`link(declaration, text) -> HTML` for a name; must escape `text`."""


_WORDS = {
    DeclarationKind.INPUT_SYMBOL: "input", DeclarationKind.OUTPUT_SYMBOL: "output",
    DeclarationKind.CONSTANT: "constant", DeclarationKind.PARAMETER: "parameter",
    DeclarationKind.ELEMENT: "element", DeclarationKind.ENUMERATION: "enum", DeclarationKind.OPTION: "option",
    DeclarationKind.STATE: "state", DeclarationKind.BASIC_BEHAVIOR: "behavior", DeclarationKind.AGENT: "agent",
    DeclarationKind.NAMESPACE: "namespace",
}


def kind_of(obj: object) -> str:
    """A short kind word for a declaration (used in CSS classes and `data-ref`): its
    `DeclarationKind` (a call's option header is an option), internal symbols and built-ins apart."""
    if isinstance(obj, M.OutputSymbol) and obj.internal:
        return "internal"
    if isinstance(obj, M.Builtin):
        return "builtin"
    return _WORDS.get(declaration_kind(obj), "name")


def expression_html(expr: M.Expr, link: Linker) -> Markup:
    """An expression as HTML with linked names."""
    return Markup(expression_text(expr, decorate=link, escape=lambda s: str(escape(s))))


def _doc(text: str) -> str:
    return f'<span class="doc-comment">/** {escape(text)} */</span>'


def _kw(word: str) -> str:
    return f'<span class="kw">{word}</span>'


class _Lines:
    def __init__(self) -> None:
        self.lines: list[tuple[int, str, bool]] = []

    def add(self, indent: int, html: str, common: bool) -> None:
        self.lines.append((indent, html, common))

    def html(self) -> Markup:
        out = []
        for indent, html, common in self.lines:
            cls = "pc-line common" if common else "pc-line"
            out.append(f'<span class="{cls}">{"  " * indent}{html}</span>')
        return Markup('<pre class="pseudocode">' + "\n".join(out) + "</pre>")


def transition_html(transition: M.Transition, link: Linker) -> str:
    """`goto S;` (S linked) or `stay;` as HTML."""
    if transition.stay:
        return f"{_kw('stay')};"
    target = transition.target
    name = link(target, target.name) if target is not None else "?"
    return f"{_kw('goto')} {name};"


def decision_html(option: M.Option, state: M.State, link: Linker) -> Markup:
    """The decision of a state (common tree first) as linked pseudo code."""
    lines = _Lines()
    decision = state_decision(option, state)

    def leaf(record: DecisionNode, indent: int) -> None:
        if record.implicit:
            why = "no decision block" if state.decision is None else "no else"
            lines.add(indent, f"{_kw('stay')}; <span class=\"comment\">// {why}</span>", record.common)
        else:
            lines.add(indent, transition_html(record.node, link), record.common)

    def emit_if(record: DecisionNode, indent: int, prefix: str) -> None:
        node, common = record.node, record.common
        if node.description:
            lines.add(indent, _doc(node.description), common)
        lines.add(indent, f"{prefix}{_kw('if')} ({expression_html(node.condition, link)})", common)
        then, orelse = decision.branches(record)
        branch(then, indent + 1)
        if orelse.is_leaf:
            lines.add(indent, _kw("else"), orelse.common)
            leaf(orelse, indent + 1)
        else:   # `else if`, also where the common chain ends in the state's own tree
            emit_if(orelse, indent, _kw("else") + " ")

    def branch(record: DecisionNode, indent: int) -> None:
        if record.is_leaf:
            leaf(record, indent)
        else:
            emit_if(record, indent, "")

    branch(decision.root, 0)
    return lines.html()


def call_html(action: M.OptionCall | M.BehaviorCall, link: Linker) -> str:
    """A call with its arguments as HTML: callee and parameters linked."""
    callee = action.option if isinstance(action, M.OptionCall) else action.behavior
    args = ", ".join(f"{link(a.param, a.param.name)} = {expression_html(a.value, link)}" for a in action.args)
    return f"{link(callee, callee.name)}({args});"


def action_html(action: M.Action, link: Linker) -> str:
    """One action entry (assignment or call) as HTML."""
    if isinstance(action, M.Assign):
        return f"{link(action.symbol, action.symbol.name)} = {expression_html(action.value, link)};"
    return call_html(action, link)


def actions_html(option: M.Option, state: M.State, link: Linker) -> Markup:
    """The action list a state executes (common action first) as linked pseudo code."""
    lines = _Lines()
    for action in option.common_action:
        lines.add(0, action_html(action, link), True)
    for action in state.actions:
        lines.add(0, action_html(action, link), False)
    if not lines.lines:
        lines.add(0, '<span class="comment">// no actions</span>', False)
    return lines.html()
