"""Turns grammar rules into `ast` nodes: one method per rule or alias of `xabsl.lark`, no semantics.

Runs inline during the LALR parse. Tokens arrive as `SpanToken`s (strings with a `type` and a `span`).
"""
from __future__ import annotations


from ..source import Span, cover
from . import ast as A
from .lexer import SpanToken


class ParamList(tuple):
    """Marker for the parameter list of an input symbol."""


class ArgList(tuple):
    """Marker for an argument list."""


class CommonPart(tuple):
    """(common decision tree or None, common action block or None)."""


def _span(x) -> Span:
    return x.span


def _whole(children) -> Span:
    return cover(_span(children[0]), _span(children[-1]))


def _text(tok: SpanToken) -> A.Text:
    return A.Text(str(tok), tok.span)


def _name(tok: SpanToken) -> A.Name:
    return A.Name(str(tok), tok.span)


def _tok(x, kind: str) -> bool:
    return isinstance(x, SpanToken) and x.type == kind


class AstBuilder:
    """Bottom-up construction of the syntax tree; see the grammar for the child layouts."""

    # ---- files
    def start(self, ch):
        return ch

    def agents(self, ch):
        return tuple(ch)

    def include(self, ch):
        return A.Include(_text(ch[1]), _whole(ch))

    def agent(self, ch):
        doc = _text(ch[0]) if _tok(ch[0], "DOC_COMMENT") else None
        rest = ch[1:] if doc else ch
        return A.Agent(doc, _name(rest[1]), _text(rest[3]), _name(rest[5]), _whole(ch))

    def namespace(self, ch):
        doc = _text(ch[0]) if _tok(ch[0], "DOC_COMMENT") else None
        rest = ch[1:] if doc else ch
        return A.Namespace(doc, _name(rest[1]), _text(rest[3]), tuple(rest[6:-1]), _whole(ch))

    # ---- declarations
    def const_decl(self, ch):
        i = 0
        doc = None
        if _tok(ch[0], "DOC_COMMENT"):
            doc, i = _text(ch[0]), 1
        if _tok(ch[i], "FLOAT"):
            i += 1
        name = _name(ch[i + 1])
        i += 3
        if _tok(ch[i], "MINUS"):
            value = A.Text("-" + str(ch[i + 1]), cover(ch[i].span, ch[i + 1].span))
            i += 2
        else:
            value = _text(ch[i])
            i += 1
        measure = _text(ch[i]) if _tok(ch[i], "STRING") else None
        return A.ConstDecl(doc, name, value, measure, _whole(ch))

    def _decl_parts(self, ch):
        doc = type_ = kind = name = range_ = measure = None
        params = None
        for x in ch:
            if isinstance(x, A.TypeRef):
                type_ = x
            elif isinstance(x, A.KindRef):
                kind = x
            elif isinstance(x, ParamList):
                params = tuple(x)
            elif isinstance(x, SpanToken):
                t = x.type
                if t == "DOC_COMMENT":
                    doc = _text(x)
                elif t == "IDENTIFIER":
                    name = _name(x)
                elif t == "RANGE":
                    range_ = _text(x)
                elif t == "STRING":
                    measure = _text(x)
        return doc, type_, kind, name, range_, measure, params

    def symbol_decl(self, ch):
        doc, type_, kind, name, range_, measure, params = self._decl_parts(ch)
        return A.SymbolDecl(doc, type_, kind, name, range_, measure, params, _whole(ch))

    def param_decl(self, ch):
        doc, type_, _kind, name, range_, measure, _ = self._decl_parts(ch)
        return A.ParamDecl(doc, type_, name, range_, measure, _whole(ch))

    def param_list(self, ch):
        return ParamList(ch[1:-1])

    def enum_decl(self, ch):
        doc = _text(ch[0]) if _tok(ch[0], "DOC_COMMENT") else None
        type_ = next((x for x in ch if isinstance(x, A.TypeRef)), None)
        kind = next((x for x in ch if isinstance(x, A.KindRef)), None)
        elements = tuple(_name(x) for x in ch if _tok(x, "IDENTIFIER"))
        return A.EnumDecl(doc, type_, kind, elements, _whole(ch))

    def behavior_decl(self, ch):
        doc = _text(ch[0]) if _tok(ch[0], "DOC_COMMENT") else None
        rest = ch[1:] if doc else ch
        return A.BehaviorDecl(doc, _name(rest[1]), tuple(rest[3:-1]), _whole(ch))

    def type(self, ch):
        kw = ch[0]
        if kw.type == "ENUM":
            return A.TypeRef(A.TypeKind.ENUM, _name(ch[1]), _whole(ch))
        return A.TypeRef(A.TypeKind.BOOLEAN if kw.type == "BOOL" else A.TypeKind.DECIMAL, None, kw.span)

    def kind(self, ch):
        return A.KindRef(A.SymbolKind(str(ch[0])), ch[0].span)

    # ---- options
    def option(self, ch):
        doc = _text(ch[0]) if _tok(ch[0], "DOC_COMMENT") else None
        rest = ch[1:] if doc else ch
        params = tuple(x for x in rest if isinstance(x, A.ParamDecl))
        states = tuple(x for x in rest if isinstance(x, A.State))
        common = next((x for x in rest if isinstance(x, CommonPart)), CommonPart((None, None)))
        return A.Option(doc, _name(rest[1]), params, common[0], common[1], states, _whole(ch))

    def common(self, ch):
        if ch[1].type == "DECISION":
            action = ch[7] if len(ch) > 5 else None
            return CommonPart((ch[3], action))
        return CommonPart((None, ch[2]))

    def state(self, ch):
        initial = target = coop = decision = None
        name = None
        for x in ch:
            if isinstance(x, A.Cooperation):
                coop = x
            elif isinstance(x, A.Decision):
                decision = x
            elif isinstance(x, SpanToken):
                if x.type == "INITIAL":
                    initial = x.span
                elif x.type == "TARGET":
                    target = x.span
                elif x.type == "IDENTIFIER" and name is None:
                    name = _name(x)
        action = next(x for x in ch if isinstance(x, A.ActionBlock))
        return A.State(name, initial, target, coop, decision, action, _whole(ch))

    def coop(self, ch):
        number = _text(ch[1]) if len(ch) > 1 else None
        return A.Cooperation(str(ch[0]), number, _whole(ch))

    def decision(self, ch):
        return A.Decision(None, ch[2], _whole(ch))

    def decision_else(self, ch):
        if _tok(ch[2], "DOC_COMMENT"):
            else_ = A.Text(str(ch[2]), cover(ch[2].span, ch[3].span))
            tree = ch[4]
        else:
            else_ = A.Text("", ch[2].span)
            tree = ch[3]
        return A.Decision(else_, tree, _whole(ch))

    def braced(self, ch):
        return A.Braced(ch[1], _whole(ch))

    def goto(self, ch):
        return A.Goto(_name(ch[1]), _whole(ch))

    def stay(self, ch):
        return A.Stay(_whole(ch))

    def if_else(self, ch):
        i = 0
        doc = None
        if _tok(ch[0], "DOC_COMMENT"):
            doc, i = _text(ch[0]), 1
        condition, then = ch[i + 2], ch[i + 4]
        rest = ch[i + 5:]
        else_doc = orelse = None
        if rest:
            if _tok(rest[0], "DOC_COMMENT"):
                else_doc = _text(rest[0])
                rest = rest[1:]
            orelse = rest[1]
        return A.IfElse(doc, condition, then, else_doc, orelse, _whole(ch))

    def action_body(self, ch):
        return A.ActionBlock(tuple(ch[1:-1]), _whole(ch))

    def assignment(self, ch):
        return A.Assignment(_name(ch[0]), ch[2], _whole(ch))

    def call(self, ch):
        keyword = str(ch[1]) if ch[1].type in ("OPTION", "BEHAVIOR") else None
        args = next((x for x in ch if isinstance(x, ArgList)), ())
        return A.Call(_name(ch[0]), keyword, tuple(args), _whole(ch))

    def arg_list(self, ch):
        return ArgList(x for x in ch if isinstance(x, A.Arg))

    def arg(self, ch):
        return A.Arg(_name(ch[0]), ch[2], _whole(ch))

    # ---- expressions
    def conditional(self, ch):
        return A.Conditional(ch[0], ch[2], ch[4], ch[3].span, _whole(ch))

    def binary(self, ch):
        return A.Binary(str(ch[1]), ch[0], ch[2], ch[1].span, _whole(ch))

    def unary(self, ch):
        return A.Unary(str(ch[0]), ch[1], _whole(ch))

    def paren(self, ch):
        return A.Paren(ch[1], _whole(ch))

    def number(self, ch):
        return A.Number(str(ch[0]), ch[0].span)

    def boolean(self, ch):
        return A.Boolean(ch[0].type == "TRUE", ch[0].span)

    def builtin(self, ch):
        return A.Builtin(A.BuiltinKind(str(ch[0])), ch[0].span)

    def name_ref(self, ch):
        return A.NameRef(_name(ch[0]), ch[0].span)

    def input_call(self, ch):
        args = ch[2] if isinstance(ch[2], ArgList) else ()
        return A.InputCall(_name(ch[0]), tuple(args), _whole(ch))
