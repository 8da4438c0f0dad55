"""The canonical layout of XABSL sources: one function per construct of the grammar (xabsl.lark).

The style is the one of the reference behaviors: two spaces of indentation, the opening brace on
the line of what it opens, one declaration, state or statement per line, a doc comment on the line
above what it describes, a decision branch on the line after its `if (...)` or `else`, indented,
and `else if` chains at one level. Binary operators, `=` and `?` `:` have a space on each side;
arguments are separated by `, `. Lines are not wrapped. An enumeration or an input symbol's
parameter list stays on one line when it was written on one line without comments, else one item
per line. A trailing comma in an argument list is dropped (it means nothing).
"""
from __future__ import annotations

from ..parser import ast as A
from .writer import LayoutWriter

_TYPE_KEYWORDS = ("FLOAT", "BOOL")
_KIND_KEYWORDS = ("INPUT", "OUTPUT", "INTERNAL")
_BINARY_OPERATORS = ("OR", "AND", "LT", "GT", "LE", "GE", "EQ", "NEQ", "PLUS", "MINUS", "STAR", "SLASH", "PERCENT")
_PRIMARIES = ("NUMBER", "TRUE", "FALSE", "STATE_TIME", "OPTION_TIME", "ACTION_DONE", "CONFLICT", "IDENTIFIER")


class LayoutPrinter:
    """Writes one file's syntax tree through a `LayoutWriter`, in source order."""

    def __init__(self, writer: LayoutWriter):
        self.w = writer

    # ---- blocks ---------------------------------------------------------------------------------

    def _open(self) -> None:
        self.w.space()
        self.w.token("LBRACE")
        self.w.indent += 1
        self.w.newline(blank_ok=True)

    def _close(self, empty: bool = False) -> None:
        """The `}` of a block: comments before it stay inside; an empty block is written `{}`."""
        if empty and not self.w.has_comment_before_next():
            self.w.indent -= 1
            self.w.glue()
            self.w.token("RBRACE")
            return
        self.w.newline(blank_ok=True)
        self.w.comments_before_next()
        self.w.indent -= 1
        self.w.newline()
        self.w.token("RBRACE")

    def _item(self) -> None:
        self.w.newline(blank_ok=True)

    def _doc(self) -> None:
        """A doc comment on the line above what it describes."""
        if self.w.optional("DOC_COMMENT"):
            self.w.newline()

    # ---- files ------------------------------------------------------------------------------------

    def file(self, tree: A.File) -> None:
        w = self.w
        if w.optional("INITIAL_COMMENT"):
            self._item()
        for _ in tree.includes:
            w.token("INCLUDE")
            w.space()
            w.token("STRING")
            w.token("SEMI")
            self._item()
        if tree.option is not None:
            self.option(tree.option)
        elif tree.namespace is not None:
            self.namespace(tree.namespace)
        for _ in tree.agents:
            self.agent()
            self._item()

    def agent(self) -> None:
        w = self.w
        self._doc()
        w.token("AGENT")
        w.space()
        w.token("IDENTIFIER")
        w.token("LPAR")
        w.token("STRING")
        w.token("COMMA")
        w.space()
        w.token("IDENTIFIER")
        w.token("RPAR")
        w.token("SEMI")

    # ---- declarations -----------------------------------------------------------------------------

    def namespace(self, ns: A.Namespace) -> None:
        w = self.w
        self._doc()
        w.token("NAMESPACE")
        w.space()
        w.token("IDENTIFIER")
        w.token("LPAR")
        w.token("STRING")
        w.token("RPAR")
        self._open()
        for member in ns.members:
            self.member(member)
            self._item()
        self._close(empty=not ns.members)

    def member(self, member) -> None:
        if isinstance(member, A.ConstDecl):
            self.const_decl()
        elif isinstance(member, A.SymbolDecl):
            self.symbol_decl(member)
        elif isinstance(member, A.EnumDecl):
            self.enum_decl(member)
        else:
            self.behavior_decl(member)

    def const_decl(self) -> None:
        w = self.w
        self._doc()
        if w.optional("FLOAT"):
            w.space()
        w.token("CONST")
        w.space()
        w.token("IDENTIFIER")
        w.space()
        w.token("ASSIGN")
        w.space()
        w.optional("MINUS")
        w.token("NUMBER")
        self._measure()
        w.token("SEMI")

    def _type(self) -> None:
        """`float`, `bool` or `enum NAME`, if written."""
        w = self.w
        if w.peek() in _TYPE_KEYWORDS:
            w.token(*_TYPE_KEYWORDS)
        elif w.peek() == "ENUM" and w.peek(1) == "IDENTIFIER":
            w.token("ENUM")
            w.space()
            w.token("IDENTIFIER")
        else:
            return
        w.space()

    def _measure(self) -> None:
        """The optional range and measure after a declared name."""
        w = self.w
        for kind in ("RANGE", "STRING"):
            if w.peek() == kind:
                w.space()
                w.token(kind)

    def symbol_decl(self, decl: A.SymbolDecl) -> None:
        w = self.w
        self._doc()
        self._type()
        if w.peek() in _KIND_KEYWORDS:
            w.token(*_KIND_KEYWORDS)
            w.space()
        w.token("IDENTIFIER")
        self._measure()
        if decl.params is not None:
            w.space()
            multiline = w.list_breaks() or any(p.doc for p in decl.params)
            w.token("LPAR")
            if multiline:
                w.indent += 1
                for _ in decl.params:
                    w.newline(blank_ok=True)
                    self.param_decl()
                self._close_paren()
            else:
                for i, _ in enumerate(decl.params):
                    if i:
                        w.space()
                    self.param_decl()
                w.token("RPAR")
        w.token("SEMI")

    def _close_paren(self) -> None:
        self.w.newline(blank_ok=True)
        self.w.comments_before_next()
        self.w.indent -= 1
        self.w.newline()
        self.w.token("RPAR")

    def enum_decl(self, decl: A.EnumDecl) -> None:
        w = self.w
        self._doc()
        self._type()
        if w.peek() in _KIND_KEYWORDS:
            w.token(*_KIND_KEYWORDS)
            w.space()
        multiline = w.list_breaks()
        w.token("LBRACE")
        if multiline:
            w.indent += 1
            for i, _ in enumerate(decl.elements):
                if i:
                    w.token("COMMA")
                w.newline(blank_ok=True)
                w.token("IDENTIFIER")
            self._close()
        else:
            w.space()
            for i, _ in enumerate(decl.elements):
                if i:
                    w.token("COMMA")
                    w.space()
                w.token("IDENTIFIER")
            w.space()
            w.token("RBRACE")
        w.token("SEMI")

    def behavior_decl(self, decl: A.BehaviorDecl) -> None:
        w = self.w
        self._doc()
        w.token("BEHAVIOR")
        w.space()
        w.token("IDENTIFIER")
        self._open()
        for _ in decl.params:
            self.param_decl()
            self._item()
        self._close(empty=not decl.params)

    def param_decl(self) -> None:
        w = self.w
        self._doc()
        self._type()
        w.token("IDENTIFIER")
        self._measure()
        w.token("SEMI")

    # ---- options ------------------------------------------------------------------------------------

    def option(self, option: A.Option) -> None:
        w = self.w
        self._doc()
        w.token("OPTION")
        w.space()
        w.token("IDENTIFIER")
        self._open()
        for _ in option.params:
            self.param_decl()
            self._item()
        if option.common_decision is not None:
            w.token("COMMON")
            w.space()
            w.token("DECISION")
            self._open()
            self.tree(option.common_decision)
            self._close()
            self._item()
        if option.common_action is not None:
            w.token("COMMON")
            w.space()
            w.token("ACTION")
            self.action_block(option.common_action)
            self._item()
        for state in option.states:
            self.state(state)
            self._item()
        self._close(empty=not (option.params or option.states))

    def state(self, state: A.State) -> None:
        w = self.w
        for kind in ("INITIAL", "TARGET"):
            if w.optional(kind):
                w.space()
        w.token("STATE")
        w.space()
        w.token("IDENTIFIER")
        if state.cooperation is not None:
            w.space()
            w.token("CAPACITY", "SYNCHRONIZED")
            if w.peek() == "NUMBER":
                w.space()
                w.token("NUMBER")
        self._open()
        if state.decision is not None:
            w.token("DECISION")
            self._open()
            if state.decision.leading_else is not None:
                self._doc()
                w.token("ELSE")
                self._branch(state.decision.tree, chain=True)
            else:
                self.tree(state.decision.tree)
            self._close()
            self._item()
        w.token("ACTION")
        self.action_block(state.action)
        self._close()

    # ---- decision trees ---------------------------------------------------------------------------------

    def tree(self, tree: A.DecisionTree) -> None:
        w = self.w
        if isinstance(tree, A.Goto):
            w.token("GOTO")
            w.space()
            w.token("IDENTIFIER")
            w.token("SEMI")
        elif isinstance(tree, A.Stay):
            w.token("STAY")
            w.token("SEMI")
        elif isinstance(tree, A.Braced):
            w.token("LBRACE")
            w.indent += 1
            w.newline()
            self.tree(tree.inner)
            self._close()
        else:
            self._doc()
            w.token("IF")
            w.space()
            w.token("LPAR")
            self.expr(tree.condition)
            w.token("RPAR")
            self._branch(tree.then, chain=False)
            if tree.orelse is not None:
                w.newline()
                self._doc()
                w.token("ELSE")
                self._branch(tree.orelse, chain=True)

    def _branch(self, tree: A.DecisionTree, chain: bool) -> None:
        """What follows `if (...)` or `else`: a block or `else if` on the same line, the rest indented below."""
        w = self.w
        if isinstance(tree, A.Braced) or (chain and isinstance(tree, A.IfElse) and w.peek() == "IF"):
            w.space()
            self.tree(tree)
            return
        w.indent += 1
        w.newline()
        self.tree(tree)
        w.indent -= 1

    # ---- actions -------------------------------------------------------------------------------------------

    def action_block(self, block: A.ActionBlock) -> None:
        w = self.w
        self._open()
        for item in block.items:
            w.token("IDENTIFIER")
            if isinstance(item, A.Assignment):
                w.space()
                w.token("ASSIGN")
                w.space()
                self.expr(item.value)
            else:
                if item.keyword is not None:
                    w.space()
                    w.token("OPTION", "BEHAVIOR")
                self._args(item.args)
            w.token("SEMI")
            self._item()
        self._close(empty=not block.items)

    def _args(self, args) -> None:
        w = self.w
        w.token("LPAR")
        for i, arg in enumerate(args):
            if i:
                w.token("COMMA")
                w.space()
            w.token("IDENTIFIER")
            w.space()
            w.token("ASSIGN")
            w.space()
            self.expr(arg.value)
        if w.peek() == "COMMA":
            w.drop("COMMA")
        w.token("RPAR")

    # ---- expressions -----------------------------------------------------------------------------------------

    def expr(self, e: A.Expr) -> None:
        w = self.w
        if isinstance(e, A.Binary):
            self.expr(e.left)
            w.space()
            w.token(*_BINARY_OPERATORS)
            w.space()
            self.expr(e.right)
        elif isinstance(e, A.Unary):
            w.token("BANG", "MINUS")
            if isinstance(e.operand, A.Unary) and e.operand.op == e.op == "-":
                w.space()   # `- -x`, not `--x`
            self.expr(e.operand)
        elif isinstance(e, A.Conditional):
            self.expr(e.condition)
            w.space()
            w.token("QMARK")
            w.space()
            self.expr(e.then)
            w.space()
            w.token("COLON")
            w.space()
            self.expr(e.orelse)
        elif isinstance(e, A.Paren):
            w.token("LPAR")
            self.expr(e.inner)
            w.token("RPAR")
        elif isinstance(e, A.InputCall):
            w.token("IDENTIFIER")
            self._args(e.args)
        else:  # Number, Boolean, Builtin, NameRef: one token
            w.token(*_PRIMARIES)
