"""Pass 3 inside an option: decision trees, actions and expressions resolved and typed (spec 4, 5).

Name lookup follows spec 5.8 exactly (enumeration contexts first, then constants and symbols);
every mismatch is reported with the reference's code and an `InvalidExpr` stands in for the
broken expression, so one mistake gives one diagnostic.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from ... import diagnostics as D
from ...parser import ast as A
from ...parser.lexer import KEYWORDS
from ...source import Span
from .. import model as M
from .common import TYPE_NAMES, describe_decl, did_you_mean, doc_of, type_word

if TYPE_CHECKING:
    from .declarations import Analyzer

class OptionScope:
    """Resolution inside one option (and one of its states, or the common part when state is None)."""

    def __init__(self, analyzer: Analyzer, option: M.Option, state: M.State | None):
        self.a = analyzer
        self.option = option
        self.state = state

    # ---- decision trees
    def tree(self, t, common: bool, else_doc: A.Text | None = None) -> M.DecisionTree:
        if isinstance(t, A.Braced):
            return self.tree(t.inner, common, else_doc)
        if isinstance(t, A.Goto):
            name = t.target.text
            target = self.option.state(name)
            if target is None:
                self.a.error(D.UNKNOWN_NAME, f"option `{self.option.name}` has no state `{name}`", t.target.span,
                             did_you_mean(name, [s.name for s in self.option.states]))
            else:
                self.a.ref(t.target.span, target)
            return M.Transition(target, target is self.state and self.state is not None, t.span)
        if isinstance(t, A.Stay):
            if common:
                self.a.error(D.STAY_IN_COMMON, "`stay` is not allowed in the common decision tree", t.span,
                             "use `goto` with an explicit state; if no condition holds, the state's own decision applies")
                return M.Transition(None, True, t.span)
            return M.Transition(self.state, True, t.span)
        # IfElse: a doc comment before `else` describes the `if` that follows it (spec 2.7)
        description = doc_of(else_doc) if else_doc is not None and else_doc.value else doc_of(t.doc)
        condition = self.expect(self.expr(t.condition, None), M.BOOLEAN, "the condition of `if`")
        then = self.tree(t.then, common)
        orelse = None
        if t.orelse is not None:
            orelse = self.tree(t.orelse, common, t.else_doc)
        return M.IfNode(condition, description, then, orelse, t.span)

    # ---- actions
    def actions(self, block: A.ActionBlock) -> list[M.Action]:
        result = []
        for item in block.items:
            action = self.assignment(item) if isinstance(item, A.Assignment) else self.call(item)
            if action is not None:
                result.append(action)
        return result

    def assignment(self, item: A.Assignment):
        name = item.target.text
        candidates = self.a.outputs.get(name, [])
        if not candidates:
            hint = ""
            if self.a.inputs.get(name):
                msg = f"`{name}` is an input symbol and cannot be assigned"
            elif name in self.a.model.constants:
                msg = f"`{name}` is a constant and cannot be assigned"
            elif name.startswith("@"):
                msg = f"option parameter `{name}` cannot be assigned"
                hint = "option parameters are read-only inside their option"
            else:
                msg = f"unknown output symbol `{name}`"
                hint = did_you_mean(name, self.a.outputs)
            self.a.error(D.UNKNOWN_NAME, msg, item.target.span, hint)
            self.expr(item.value, None)
            return None
        if len(candidates) > 1:
            self.a.error(D.AMBIGUOUS_NAME, f"`{name}` names {len(candidates)} output symbols ("
                         + ", ".join(f"{c.type}" for c in candidates) + ")", item.target.span)
            return None
        symbol = candidates[0]
        self.a.ref(item.target.span, symbol)
        value = self.expr(item.value, symbol.type.enum)
        value = self.expect(value, symbol.type, f"output symbol `{name}`")
        return M.Assign(symbol, value, item.span)

    def call(self, item: A.Call):
        name = item.callee.text
        options = [self.a.model.options[name]] if name in self.a.model.options and item.keyword != "behavior" else []
        behaviors = ([self.a.model.basic_behaviors[name]]
                     if name in self.a.model.basic_behaviors and item.keyword != "option" else [])
        found = options + behaviors
        if not found:
            if item.keyword == "option":
                what, pool = "option", self.a.model.options
            elif item.keyword == "behavior":
                what, pool = "basic behavior", self.a.model.basic_behaviors
            else:
                what, pool = "option or basic behavior", list(self.a.model.options) + list(self.a.model.basic_behaviors)
            hint = did_you_mean(name, pool)
            if item.keyword == "option" and name in self.a.model.basic_behaviors:
                hint = f"`{name}` is a basic behavior: write `{name}(...)` or `{name} behavior(...)`"
            elif item.keyword == "behavior" and name in self.a.model.options:
                hint = f"`{name}` is an option: write `{name}(...)` or `{name} option(...)`"
            self.a.error(D.UNKNOWN_NAME, f"unknown {what} `{name}`", item.callee.span, hint)
            for arg in item.args:
                self.expr(arg.value, None)
            return None
        if len(found) > 1:
            self.a.error(D.AMBIGUOUS_NAME, f"`{name}` is both an option and a basic behavior", item.callee.span,
                         f"write `{name} option(...)` or `{name} behavior(...)`")
            return None
        callee = found[0].header if options else found[0]
        self.a.ref(item.callee.span, callee)
        args = self.arguments(callee.name, callee.params, item.args, "option" if options else "basic behavior")
        if options:
            return M.OptionCall(callee, args, item.span)
        return M.BehaviorCall(callee, args, item.span)

    def arguments(self, owner: str, params: list[M.Parameter], args, what: str) -> list[M.Argument]:
        result: list[M.Argument] = []
        set_names: dict[str, Span] = {}
        for arg in args:
            pname = arg.name.text
            if pname.startswith("@"):
                own = any(p.name == pname[1:] for p in self.option.params)
                code = D.WRONG_ENUMERATION if own else D.UNKNOWN_NAME
                self.a.error(code, f"`{pname}` names a parameter of `{self.option.name}`, not of `{owner}`",
                             arg.name.span, f"parameters are set without `@`: `{pname[1:]} = ...`")
                self.expr(arg.value, None)
                continue
            short = pname[len(owner) + 1:] if pname.startswith(owner + ".") else pname
            param = next((p for p in params if p.name == short), None)
            if param is None:
                hint = did_you_mean(short, [p.name for p in params])
                if not params:
                    hint = f"`{owner}` has no parameters"
                self.a.error(D.UNKNOWN_NAME, f"{what} `{owner}` has no parameter `{short}`", arg.name.span, hint)
                self.expr(arg.value, None)
                continue
            self.a.ref(arg.name.span, param)
            if param.name in set_names:
                self.a.error(D.DUPLICATE_ARGUMENT, f"parameter `{param.name}` is set twice", arg.name.span,
                             related=[D.Label(set_names[param.name], "first set here")])
                self.expr(arg.value, None)
                continue
            set_names[param.name] = arg.name.span
            value = self.expr(arg.value, param.type.enum)
            value = self.expect(value, param.type, f"parameter `{param.qualified}`")
            result.append(M.Argument(param, value, arg.span))
        return result

    # ---- expressions
    def expect(self, expr, expected: M.ValueType, where: str):
        """Check `expr` against a required type; report X5732/X5255 and return InvalidExpr on mismatch."""
        actual = expr.type
        if actual is None:
            return expr
        if actual.kind is expected.kind and (actual.kind is not M.TypeKind.ENUM or actual.enum_name == expected.enum_name):
            return expr
        if expected.kind is M.TypeKind.ENUM:
            if actual.kind is M.TypeKind.ENUM:
                self.a.error(D.WRONG_ENUMERATION, f"{where} expects a `{expected.enum_name}` value, "
                             f"found a `{actual.enum_name}` value", expr.span)
            else:
                self.a.error(D.WRONG_ENUMERATION, f"{where} expects a `{expected.enum_name}` value, found a {type_word(actual)}",
                             expr.span, self.element_hint(expected.enum))
                self.a.error(D.WRONG_TYPE, f"a {type_word(actual)} cannot be used as a `{expected.enum_name}` value", expr.span)
        else:
            hint = ""
            if expected.kind is M.TypeKind.BOOLEAN and actual.kind is M.TypeKind.DECIMAL:
                hint = "there are no implicit conversions; compare it, e.g. `... > 0`"
            self.a.error(D.WRONG_TYPE, f"{where} expects a {type_word(expected)}, found a {type_word(actual)}",
                         expr.span, hint)
        return M.InvalidExpr(expr.span)

    def element_hint(self, enum: M.Enumeration | None) -> str:
        if enum is None or not enum.elements:
            return ""
        return "its elements are " + ", ".join(f"`{e.name}`" for e in enum.elements[:6]) + (
            ", ..." if len(enum.elements) > 6 else "")

    def expr(self, e, ctx: M.Enumeration | None):
        if isinstance(e, A.Number):
            if len(e.text.replace(".", "").lstrip("0").rstrip("0") if "." in e.text else e.text.lstrip("0")) > 15:
                self.a.warn(D.LONG_LITERAL, f"`{e.text}` has more than 15 significant digits, more than the "
                            "intermediate code keeps", e.span,
                            "it is written rounded to 15 significant digits" if "." in e.text
                            else "it is written as the nearest double, which differs from it")
            return M.DecimalLiteral(e.text, float(e.text), e.span)
        if isinstance(e, A.Boolean):
            return M.BooleanLiteral(e.value, e.span)
        if isinstance(e, A.Builtin):
            return M.BuiltinRef(M.Builtin(e.kind.value), e.span)
        if isinstance(e, A.Paren):
            inner = self.expr(e.inner, ctx)
            return inner
        if isinstance(e, A.NameRef):
            return self.name(e.name, ctx)
        if isinstance(e, A.InputCall):
            return self.input_call(e)
        if isinstance(e, A.Unary):
            operand = self.expr(e.operand, ctx)
            if e.op == "!":
                return M.Not(self.expect(operand, M.BOOLEAN, "the operand of `!`"), e.span)
            return M.Negate(self.expect(operand, M.DECIMAL, "the operand of unary `-`"), e.span)
        if isinstance(e, A.Binary):
            return self.binary(e, ctx)
        if isinstance(e, A.Conditional):
            return self.conditional(e, ctx)
        raise AssertionError(f"unknown expression node {e!r}")  # pragma: no cover

    def name(self, name: A.Name, ctx: M.Enumeration | None):
        text = name.text
        if text.startswith("@"):
            param = next((p for p in self.option.params if p.name == text[1:]), None)
            if param is None:
                hint = did_you_mean(text, [f"@{p.name}" for p in self.option.params])
                if not self.option.params:
                    hint = f"declare it at the start of the option: `float {text};`"
                self.a.error(D.UNKNOWN_NAME, f"option `{self.option.name}` has no parameter `{text}`", name.span, hint)
                return M.InvalidExpr(name.span)
            self.a.ref(name.span, param)
            return M.ParameterRef(param, name.span)
        if ctx is not None:
            element = ctx.element(text)
            if element is not None:
                self.a.ref(name.span, element)
                if self.a.inputs.get(text) or self.a.outputs.get(text) or text in self.a.model.constants:
                    self.a.warn(D.ELEMENT_SHADOWS, f"`{text}` is read as element of `{ctx.name}`, not as the symbol "
                                "of the same name", name.span)
                return M.ElementRef(element, name.span)
        candidates: list = []
        if text in self.a.model.constants:
            candidates.append(self.a.model.constants[text])
        candidates += self.a.inputs.get(text, [])
        candidates += self.a.outputs.get(text, [])
        if not candidates:
            self.unknown_value(name, ctx)
            return M.InvalidExpr(name.span)
        if len(candidates) > 1:
            self.a.error(D.AMBIGUOUS_NAME, f"`{text}` is ambiguous: it names " + ", ".join(
                describe_decl(c) for c in candidates), name.span, "rename one of the declarations")
            return M.InvalidExpr(name.span)
        target = candidates[0]
        self.a.ref(name.span, target)
        if isinstance(target, M.Constant):
            return M.ConstantRef(target, name.span)
        if isinstance(target, M.InputSymbol):
            return M.InputRef(target, [], name.span)
        return M.OutputRef(target, name.span)

    def unknown_value(self, name: A.Name, ctx: M.Enumeration | None) -> None:
        text = name.text
        hints = []
        elements = self.a.elements_by_name.get(text, [])
        if text in KEYWORDS and self.a.text_of(name.span.file).startswith("-", name.span.end):
            msg = f"`{text}` directly followed by `-` is read as a name, not as the keyword"
            hints.append(f"put a space before the `-`: `{text} - ...`")
        elif elements:
            enums = ", ".join(f"`{e.enumeration.name}`" for e in elements)
            if ctx is not None:
                msg = f"`{text}` is not an element of `{ctx.name}` (it belongs to {enums})"
                hints.append(self.element_hint(ctx))
            else:
                msg = f"`{text}` is an enumeration element, usable only where {enums} values are expected"
                hints.append("put the enumerated symbol on the left of the comparison: `symbol == element`")
        elif text in self.a.model.options or text in self.a.model.basic_behaviors:
            msg = f"`{text}` is an option or basic behavior, not a value"
            hints.append("call it in an action block: `" + text + "();`")
        else:
            msg = f"unknown name `{text}`"
            pool = list(self.a.model.constants) + list(self.a.inputs) + list(self.a.outputs)
            if ctx is not None:
                pool += [e.name for e in ctx.elements]
            hints.append(did_you_mean(text, pool))
        self.a.error(D.UNKNOWN_NAME, msg, name.span, *hints)

    def input_call(self, e: A.InputCall):
        text = e.name.text
        candidates = self.a.inputs.get(text, [])
        if not candidates:
            if self.a.outputs.get(text) or text in self.a.model.constants:
                msg = f"`{text}` is not an input symbol; only input symbols take arguments"
                hint = f"write `{text}` without parentheses"
            else:
                msg = f"unknown input symbol `{text}`"
                hint = did_you_mean(text, self.a.inputs)
            self.a.error(D.UNKNOWN_NAME, msg, e.name.span, hint)
            for arg in e.args:
                self.expr(arg.value, None)
            return M.InvalidExpr(e.span)
        if len(candidates) > 1:
            self.a.error(D.AMBIGUOUS_NAME, f"`{text}` names {len(candidates)} input symbols", e.name.span)
            return M.InvalidExpr(e.span)
        symbol = candidates[0]
        self.a.ref(e.name.span, symbol)
        args = self.arguments(symbol.name, symbol.params, e.args, "input symbol")
        return M.InputRef(symbol, args, e.span)

    def binary(self, e: A.Binary, ctx: M.Enumeration | None):
        op = e.op
        if op in ("==", "!="):
            left = self.expr(e.left, ctx)
            lt = left.type
            if lt is not None and lt.kind is M.TypeKind.ENUM:
                right = self.expr(e.right, lt.enum)
                rt = right.type
                if rt is None:
                    return M.Comparison(op, left, right, e.span, enumerated=True)
                if rt.kind is not M.TypeKind.ENUM:
                    self.a.error(D.OPERAND_TYPES, f"`{op}` compares a `{lt.enum_name}` value with a {type_word(rt)}",
                                 e.op_span)
                    self.a.error(D.WRONG_TYPE, f"expected a `{lt.enum_name}` value, found a {type_word(rt)}", right.span,
                                 self.element_hint(lt.enum))
                    return M.InvalidExpr(e.span)
                if rt.enum_name != lt.enum_name:
                    self.a.error(D.WRONG_ENUMERATION, f"`{op}` compares values of different enumerations "
                                 f"(`{lt.enum_name}` and `{rt.enum_name}`)", e.op_span)
                    return M.InvalidExpr(e.span)
                return M.Comparison(op, left, right, e.span, enumerated=True)
            right = self.expr(e.right, None)
            if lt is None or right.type is None:
                return M.InvalidExpr(e.span)
            if lt.kind is M.TypeKind.DECIMAL and right.type.kind is M.TypeKind.DECIMAL:
                return M.Comparison(op, left, right, e.span)
            hint = ""
            if lt.kind is M.TypeKind.BOOLEAN:
                hint = "booleans cannot be compared with `==`/`!=`; use `a && b || !a && !b` or restructure"
            elif right.type.kind is M.TypeKind.ENUM:
                hint = "put the enumerated operand on the left"
            self.a.error(D.OPERAND_TYPES, f"`{op}` cannot compare a {type_word(lt)} with a {type_word(right.type)}",
                         e.op_span, hint)
            for operand in (left, right):
                if operand.type.kind is not M.TypeKind.DECIMAL:
                    self.a.error(D.WRONG_TYPE, f"`{op}` expects decimal operands, found a {type_word(operand.type)}",
                                 operand.span)
            return M.InvalidExpr(e.span)
        left = self.expr(e.left, ctx)
        right = self.expr(e.right, ctx)
        want = M.BOOLEAN if op in ("&&", "||") else M.DECIMAL
        bad = [x for x in (left, right) if x.type is not None and x.type.kind is not want.kind]
        if not bad and (left.type is None or right.type is None):
            return M.InvalidExpr(e.span)
        if bad:
            self.a.error(D.OPERAND_TYPES, f"`{op}` needs {TYPE_NAMES[want.kind]} operands", e.op_span,
                         "use `&&`/`||` to combine conditions" if want is M.DECIMAL and all(
                             x.type.kind is M.TypeKind.BOOLEAN for x in bad) else "")
            for x in bad:
                self.a.error(D.WRONG_TYPE, f"`{op}` expects a {TYPE_NAMES[want.kind]} operand, found a {type_word(x.type)}",
                             x.span)
            return M.InvalidExpr(e.span)
        if op in ("&&", "||"):
            return M.Logical(op, left, right, e.span)
        if op in ("<", "<=", ">", ">="):
            return M.Comparison(op, left, right, e.span)
        return M.Arithmetic(op, left, right, e.span)

    def conditional(self, e: A.Conditional, ctx: M.Enumeration | None):
        condition = self.expect(self.expr(e.condition, ctx), M.BOOLEAN, "the condition of `?:`")
        then = self.expr(e.then, ctx)
        orelse = self.expr(e.orelse, ctx)
        if then.type is None or orelse.type is None:
            return M.Conditional(condition, then, orelse, e.span, then.type or orelse.type)
        t1, t2 = then.type, orelse.type
        if t1.kind is M.TypeKind.ENUM and t2.kind is M.TypeKind.ENUM and t1.enum_name != t2.enum_name:
            self.a.error(D.WRONG_ENUMERATION, f"the branches of `?:` have different enumerations "
                         f"(`{t1.enum_name}` and `{t2.enum_name}`)", e.colon_span)
            return M.InvalidExpr(e.span)
        if t1.kind is not t2.kind:
            self.a.error(D.WRONG_TYPE, f"the second branch of `?:` is a {type_word(t2)}, but the first is a {type_word(t1)}",
                         orelse.span)
            return M.InvalidExpr(e.span)
        if t1.kind is M.TypeKind.BOOLEAN:
            self.a.warn(D.BOOLEAN_CONDITIONAL, "a boolean `?:` cannot be loaded by the reference engine (ours runs it)",
                        e.span, "for portability write `c && a || !c && b`")
        return M.Conditional(condition, then, orelse, e.span, t1)


