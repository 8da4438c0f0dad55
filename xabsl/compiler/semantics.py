"""Semantic analysis: syntax trees of a compilation -> `Model` + diagnostics (language spec 3-5, 7).

Three passes, as in the reference: (1) enumerations, (2) every other declaration, (3) references
(calls, assignments, expressions, transitions, agent roots). Declaration order therefore never
matters. Every resolved name is recorded in a `References` list, which the analysis service turns
into go-to-definition and find-references. After an error, an `InvalidExpr` stands in for the
broken expression so that no follow-up errors are reported for it.
"""
from __future__ import annotations

import difflib
import re
from dataclasses import dataclass, field
from pathlib import Path

from .. import diagnostics as D
from ..diagnostics import Diagnostic
from ..parser import ast as A
from ..parser.lexer import KEYWORDS
from ..source import Span
from . import model as M
from .project import ParsedFile

_TYPE_NAMES = {M.TypeKind.DECIMAL: "decimal", M.TypeKind.BOOLEAN: "boolean", M.TypeKind.ENUM: "enumerated"}


def _type_word(t: M.ValueType | None) -> str:
    if t is None:
        return "invalid"
    if t.kind is M.TypeKind.ENUM:
        return f"`{t.enum_name}` value"
    return f"{_TYPE_NAMES[t.kind]} value"


def _did_you_mean(name: str, candidates) -> str:
    matches = difflib.get_close_matches(name, sorted(set(candidates)), n=3, cutoff=0.6)
    if not matches:
        return ""
    return "did you mean " + " or ".join(f"`{m}`" for m in matches) + "?"


def _where(span: Span) -> str:
    return f"{span.file.name}:{span.line}:{span.col}"


def _doc(text: A.Text | None) -> str:
    return text.value if text is not None else ""


@dataclass
class Reference:
    """A use of a declared thing: where it is written and what it denotes."""
    span: Span
    target: object


@dataclass
class SemanticResult:
    model: M.Model
    diagnostics: list[Diagnostic]
    references: list[Reference] = field(default_factory=list)
    changed_options: set[str] | None = None   # options re-resolved by an incremental run (None: all)


@dataclass
class _OptionPart:
    """What resolving one option's body produced, so it can be replaced on its own."""
    tree: A.Option
    diags: list[Diagnostic] = field(default_factory=list)
    refs: list[Reference] = field(default_factory=list)


_HEADER_KEYS = {"title": "title", "platform": "platform", "software-environment": "software_environment"}


def _header_fields(header: str) -> dict[str, str]:
    found: dict[str, str] = {}
    for line in header.splitlines():
        m = re.match(r"\s*\**\s*([A-Za-z-]+)\s*:(.*)$", line)
        if m:
            key = m.group(1).lower()
            if key in _HEADER_KEYS and _HEADER_KEYS[key] not in found:
                found[_HEADER_KEYS[key]] = m.group(2).strip()
    return found


class Analyzer:
    """Builds the Model of one compilation; use `analyze(files, root)`."""

    def __init__(self, files: list[ParsedFile], root: Path):
        self.files = files
        self.diags: list[Diagnostic] = []   # where diagnostics go now (global, or one option's part)
        self.refs: list[Reference] = []
        self._global_diags, self._global_refs = self.diags, self.refs
        self.parts: dict[str, _OptionPart] = {}
        self.model = M.Model(root_file=root, files=[f.path for f in files])
        self.inputs: dict[str, list[M.InputSymbol]] = {}
        self.outputs: dict[str, list[M.OutputSymbol]] = {}
        self.elements_by_name: dict[str, list[M.EnumElement]] = {}
        self._option_asts: list[tuple[M.Option, A.Option]] = []
        self._text_of = {f.path: f.source.text for f in files}

    # ---- diagnostics helpers
    def error(self, code, message, span, *hints):
        self.diags.append(D.error(code, message, span, *hints))

    def warn(self, code, message, span, *hints):
        self.diags.append(D.warning(code, message, span, *hints))

    def ref(self, span: Span, target) -> None:
        self.refs.append(Reference(span, target))

    def check_no_at(self, name: A.Name, what: str) -> str:
        if name.text.startswith("@"):
            self.error(D.MISPLACED_AT, f"{what} name `{name.text}` must not start with `@`", name.span,
                       "`@` marks option parameters only")
            return name.text[1:]
        return name.text

    # ---- pass 1 and 2: declarations
    def run(self) -> SemanticResult:
        for f in self.files:
            if f.ast.namespace is not None:
                self.declare_enumerations(f.ast.namespace)
        agent_files = []
        for f in self.files:
            tree = f.ast
            if tree.namespace is not None:
                self.declare_namespace(f, tree.namespace)
            if tree.option is not None:
                self.declare_option(f, tree.option)
            if tree.agents:
                agent_files.append(f)
            if tree.option is None and tree.namespace is None and not tree.agents and not tree.includes \
                    and not f.diagnostics:
                self.warn(D.EMPTY_FILE, "this file declares nothing", f.source.span(0, 0))
        self.declare_agents(agent_files)
        self.check_ic_names()
        for agent, tree in self._agent_asts:
            self.resolve_agent(agent, tree)
        # states and everything inside them, option by option (pass 3 for them)
        for option, tree in self._option_asts:
            self.option_body(option, tree)
        return self.result(None)

    def check_ic_names(self) -> None:
        """Names as the intermediate code writes them: at most 99 characters (reference engines
        read names into fixed buffers) and, in the lists it sorts case-insensitively, unique
        regardless of case (their order would be undefined)."""
        m = self.model
        named = [(o.name, o.name_span) for o in m.options.values()]
        named += [(s.name, s.name_span) for s in m.input_symbols + m.output_symbols]
        named += [(b.name, b.name_span) for b in m.basic_behaviors.values()]
        named += [(a.name, a.name_span) for a in m.agents]
        named += [(e.qualified, e.span) for en in m.enumerations.values() for e in en.elements]
        for owner in list(m.options.values()) + m.input_symbols + list(m.basic_behaviors.values()):
            named += [(p.qualified, p.name_span) for p in getattr(owner, "params", [])]
        for name, span in named:
            if len(name) > 99:
                self.warn(D.LONG_NAME, f"`{name[:40]}...` has {len(name)} characters; reference engines read at most 99",
                          span, "use a shorter name")
        groups = [("option", [(o.name, o.name_span) for o in m.options.values()]),
                  ("internal enumeration", [(e.name, e.name_span) for e in m.internal_enumerations]),
                  ("internal symbol", [(s.name, s.name_span) for s in m.internal_symbols])]
        for what, names in groups:
            seen: dict[str, tuple[str, Span]] = {}
            for name, span in names:
                other = seen.get(name.lower())
                if other is not None and other[0] != name:
                    self.error(D.CASE_COLLISION, f"{what} `{name}` differs from `{other[0]}` only in case", span,
                               f"`{other[0]}` is declared at {_where(other[1])}; the intermediate code sorts "
                               "these names ignoring case")
                seen.setdefault(name.lower(), (name, span))

    def option_body(self, option: M.Option, tree: A.Option) -> None:
        """Declare the states of an option and resolve its body, into the option's own part."""
        part = self.parts[option.name] = _OptionPart(tree)
        option.states, option.common_decision, option.common_action = [], None, []
        option.span, option.description = tree.span, _doc(tree.doc)
        self.diags, self.refs = part.diags, part.refs
        try:
            self.declare_states(option, tree)
            self.resolve_option(option, tree)
        finally:
            self.diags, self.refs = self._global_diags, self._global_refs

    def result(self, changed: set[str] | None) -> SemanticResult:
        diags = list(self._global_diags)
        refs = list(self._global_refs)
        for part in self.parts.values():
            diags.extend(part.diags)
            refs.extend(part.refs)
        return SemanticResult(self.model, diags, refs, changed)

    def update(self, files: list[ParsedFile]) -> SemanticResult | None:
        """Re-resolve only the option bodies that changed, when no declaration did; else None.

        Declarations are unchanged when every non-option file is the same parsed file as last time
        (the parse cache hands out the same object for the same text) and every option file declares
        the same option with the same parameters at the same places."""
        if [f.path for f in files] != self.model.files:
            return None
        changed: list[tuple[M.Option, A.Option]] = []
        for old, new in zip(self.files, files):
            if old.ast is new.ast:
                continue
            o_old, o_new = old.ast.option, new.ast.option
            if (o_old is None or o_new is None or new.ast.namespace is not None or new.ast.agents
                    or old.ast.includes != new.ast.includes or o_old.name != o_new.name
                    or o_old.params != o_new.params):
                return None
            option = self.model.options.get(o_new.name.text)
            if option is None or self.parts.get(option.name) is None or self.parts[option.name].tree is not o_old:
                return None
            changed.append((option, o_new))
        self.files = files
        for option, tree in changed:
            self.option_body(option, tree)
        return self.result({option.name for option, _ in changed})

    def declare_enumerations(self, ns: A.Namespace) -> None:
        seen: dict[str, M.Enumeration] = self.model.enumerations
        for member in ns.members:
            if not isinstance(member, A.EnumDecl):
                continue
            t, kind = member.type, member.kind
            if t is None or t.kind is not A.TypeKind.ENUM or t.enum is None:
                self.error(D.BAD_ENUM_DECL, "an enumeration must be declared as `enum NAME { ... };`", member.span,
                           "to declare a symbol, write its name: `enum NAME input symbol.name;`")
                continue
            if kind is not None and kind.kind is not A.SymbolKind.INTERNAL:
                self.error(D.BAD_ENUM_DECL, f"an enumeration cannot be `{kind.kind.value}`; only `internal` may follow its name",
                           kind.span, "host enumerations are written `enum NAME { ... };`")
            name = self.check_no_at(t.enum, "enumeration")
            if name in seen:
                self.error(D.DUPLICATE, f"enumeration `{name}` is declared twice", t.enum.span,
                           f"first declared at {_where(seen[name].name_span)}")
                continue
            enum = M.Enumeration(name, kind is not None and kind.kind is A.SymbolKind.INTERNAL, _doc(member.doc),
                                 member.span, t.enum.span, None)
            for element in member.elements:
                ename = self.check_no_at(element, "enumeration element")
                if enum.element(ename) is not None and enum.element(ename).name == ename:
                    self.error(D.DUPLICATE, f"element `{ename}` appears twice in enumeration `{name}`", element.span)
                    continue
                el = M.EnumElement(ename, enum, len(enum.elements), element.span)
                enum.elements.append(el)
                self.elements_by_name.setdefault(ename, []).append(el)
                self.elements_by_name.setdefault(el.qualified, []).append(el)
            seen[name] = enum

    def resolve_type(self, t: A.TypeRef | None) -> M.ValueType | None:
        if t is None or t.kind is A.TypeKind.DECIMAL:
            return M.DECIMAL
        if t.kind is A.TypeKind.BOOLEAN:
            return M.BOOLEAN
        enum = self.model.enumerations.get(t.enum.text)
        if enum is None:
            self.error(D.UNKNOWN_NAME, f"unknown enumeration `{t.enum.text}`", t.enum.span,
                       _did_you_mean(t.enum.text, self.model.enumerations))
            return None
        self.ref(t.enum.span, enum)
        return M.ValueType.of_enum(enum)

    def check_decimal_extras(self, decl, type_: M.ValueType | None, what: str) -> None:
        if type_ is None or type_.kind is M.TypeKind.DECIMAL:
            return
        for extra, word in ((decl.range, "range"), (decl.measure, "measure")):
            if extra is not None:
                self.error(D.RANGE_NOT_DECIMAL, f"a {word} is only allowed for decimal {what}s, not for a {type_} {what}",
                           extra.span, f"remove the {word}")

    def make_params(self, owner: str, decls, what: str, internal_enum_ok: bool) -> list[M.Parameter]:
        params: list[M.Parameter] = []
        for p in decls:
            name = self.check_no_at(p.name, f"{what} parameter")
            type_ = self.resolve_type(p.type)
            self.check_decimal_extras(p, type_, "parameter")
            if type_ is not None and type_.enum is not None and type_.enum.internal and not internal_enum_ok:
                self.warn(D.INTERNAL_ENUM_USE, f"internal enumeration `{type_.enum_name}` used by a {what} parameter",
                          p.type.span, "the host cannot pass values of an internal enumeration")
            if any(q.name == name for q in params):
                self.error(D.DUPLICATE, f"parameter `{name}` of `{owner}` is declared twice", p.name.span)
                continue
            params.append(M.Parameter(name, owner, type_ or M.DECIMAL, _text(p.range), _text(p.measure),
                                      _doc(p.doc), p.span, p.name.span))
        return params

    def declare_namespace(self, f: ParsedFile, ns: A.Namespace) -> None:
        name = self.check_no_at(ns.name, "namespace")
        symbol_like = (A.ConstDecl, A.SymbolDecl, A.EnumDecl)
        first = ns.members[0] if ns.members else None
        kind = (M.NamespaceKind.EMPTY if first is None else
                M.NamespaceKind.BEHAVIORS if isinstance(first, A.BehaviorDecl) else M.NamespaceKind.SYMBOLS)
        namespace = M.Namespace(name, ns.title.value, _doc(ns.doc), kind, f.path, ns.span, ns.name.span)
        if any(n.name == name for n in self.model.namespaces):
            other = next(n for n in self.model.namespaces if n.name == name)
            self.error(D.DUPLICATE, f"namespace `{name}` is declared twice", ns.name.span,
                       f"first declared at {_where(other.name_span)}")
        self.model.namespaces.append(namespace)
        if first is None:
            self.warn(D.EMPTY_NAMESPACE, f"namespace `{name}` declares nothing", ns.name.span)
        if f.path.stem != name:
            self.warn(D.FILE_NAME, f"namespace `{name}` is in a file named `{f.path.name}`", ns.name.span,
                      f"name the file `{name}{f.path.suffix}` (editors and generated files rely on it)")
        for member in ns.members:
            is_symbol = isinstance(member, symbol_like)
            if (kind is M.NamespaceKind.BEHAVIORS) == is_symbol:
                this, other = ("basic-behavior", "symbol") if is_symbol else ("symbol", "basic-behavior")
                self.error(D.NAMESPACE_MIX, f"a {this} namespace cannot contain {other} declarations",
                           _member_name_span(member), "its first declaration made it a " + this + " namespace; "
                           "put symbols and basic behaviors into separate namespaces")
                continue
            if isinstance(member, A.EnumDecl):
                enum = self.model.enumerations.get(member.type.enum.text) if member.type and member.type.enum else None
                if enum is not None and enum.span is member.span:
                    enum.namespace = namespace
                    namespace.members.append(enum)
            elif isinstance(member, A.ConstDecl):
                self.declare_constant(namespace, member)
            elif isinstance(member, A.SymbolDecl):
                self.declare_symbol(namespace, member)
            elif isinstance(member, A.BehaviorDecl):
                self.declare_behavior(namespace, member)

    def declare_constant(self, ns: M.Namespace, c: A.ConstDecl) -> None:
        name = self.check_no_at(c.name, "constant")
        if name in self.model.constants:
            self.error(D.DUPLICATE, f"constant `{name}` is declared twice", c.name.span,
                       f"first declared at {_where(self.model.constants[name].name_span)}")
            return
        self.warn_twin(name, c.name.span, "constant")
        const = M.Constant(name, c.value.value, float(c.value.value), _text(c.measure), _doc(c.doc),
                           c.span, c.name.span, ns)
        self.model.constants[name] = const
        ns.members.append(const)

    def warn_twin(self, name: str, span: Span, what: str) -> None:
        others = []
        if name in self.model.constants:
            others.append(("constant", self.model.constants[name].name_span))
        others += [(f"{s.type} input symbol", s.name_span) for s in self.inputs.get(name, [])]
        others += [(f"{s.type} {s.kind.value} symbol", s.name_span) for s in self.outputs.get(name, [])]
        if others:
            kind, where = others[0]
            self.warn(D.SYMBOL_TWIN, f"`{name}` is also declared as a {kind}; every use of it will be ambiguous",
                      span, f"the other declaration is at {_where(where)}")

    def declare_symbol(self, ns: M.Namespace, s: A.SymbolDecl) -> None:
        name = self.check_no_at(s.name, "symbol")
        kind = s.kind.kind if s.kind is not None else None
        if kind is None:
            self.warn(D.MISSING_KIND, f"`{name}` has no kind; it is read as an input symbol", s.name.span,
                      "write `input`, `output` or `internal` before the name (the reference compiler crashes here)")
            kind = A.SymbolKind.INPUT
        type_ = self.resolve_type(s.type)
        self.check_decimal_extras(s, type_, "symbol")
        if type_ is None:
            type_ = M.DECIMAL
        enum = type_.enum
        if kind is A.SymbolKind.INPUT:
            if enum is not None and enum.internal:
                self.warn(D.INTERNAL_ENUM_USE, f"internal enumeration `{enum.name}` used by input symbol `{name}`",
                          s.type.span, "the host cannot provide values of an internal enumeration")
            if self.is_duplicate_symbol(self.inputs, s.name, type_, "input"):
                return
            self.warn_twin(name, s.name.span, "input symbol")
            params = self.make_params(name, s.params or (), "input symbol", internal_enum_ok=False)
            sym = M.InputSymbol(name, type_, params, _text(s.range), _text(s.measure), _doc(s.doc), s.span,
                                s.name.span, ns, s.params is not None)
            self.inputs.setdefault(name, []).append(sym)
            self.model.input_symbols.append(sym)
        else:
            internal = kind is A.SymbolKind.INTERNAL
            if s.params is not None:
                self.error(D.PARAMS_ON_OUTPUT, f"{kind.value} symbol `{name}` cannot have parameters", s.name.span,
                           "only input symbols take parameters")
            if enum is not None and enum.internal and not internal:
                self.warn(D.INTERNAL_ENUM_USE, f"internal enumeration `{enum.name}` used by output symbol `{name}`",
                          s.type.span, "declare the symbol `internal`, or the enumeration without `internal`")
            if self.is_duplicate_symbol(self.outputs, s.name, type_, "output"):
                return
            self.warn_twin(name, s.name.span, "output symbol")
            sym = M.OutputSymbol(name, type_, internal, _text(s.range), _text(s.measure), _doc(s.doc), s.span,
                                 s.name.span, ns)
            self.outputs.setdefault(name, []).append(sym)
            self.model.output_symbols.append(sym)
        ns.members.append(sym)

    def is_duplicate_symbol(self, table: dict, name: A.Name, type_: M.ValueType, kind: str) -> bool:
        """Symbols are unique per kind and type (spec 3.11): report a second one of both."""
        first = next((x for x in table.get(name.text.lstrip("@"), []) if x.type.kind is type_.kind), None)
        if first is None:
            return False
        self.error(D.DUPLICATE, f"{_TYPE_NAMES[type_.kind]} {kind} symbol `{first.name}` is declared twice",
                   name.span, f"first declared at {_where(first.name_span)}")
        return True

    def declare_behavior(self, ns: M.Namespace, b: A.BehaviorDecl) -> None:
        name = self.check_no_at(b.name, "basic behavior")
        if name in self.model.basic_behaviors:
            self.error(D.DUPLICATE, f"basic behavior `{name}` is declared twice", b.name.span,
                       f"first declared at {_where(self.model.basic_behaviors[name].name_span)}")
            return
        params = self.make_params(name, b.params, "basic behavior", internal_enum_ok=False)
        bb = M.BasicBehavior(name, params, _doc(b.doc), b.span, b.name.span, ns)
        self.model.basic_behaviors[name] = bb
        ns.members.append(bb)

    def declare_option(self, f: ParsedFile, o: A.Option) -> None:
        name = self.check_no_at(o.name, "option")
        if name in self.model.options:
            self.error(D.DUPLICATE, f"option `{name}` is declared twice", o.name.span,
                       f"first declared at {_where(self.model.options[name].name_span)}")
            return
        if f.path.stem != name:
            self.warn(D.FILE_NAME, f"option `{name}` is in a file named `{f.path.name}`", o.name.span,
                      f"name the file `{name}{f.path.suffix}` (editors and generated files rely on it)")
        params = []
        for p in o.params:
            if not p.name.text.startswith("@"):
                self.error(D.PARAM_WITHOUT_AT, f"option parameter `{p.name.text}` must be declared as `@{p.name.text}`",
                           p.name.span, f"write `@{p.name.text}`; callers set it without `@`: `{name}({p.name.text} = ...)`")
        stripped = [A.ParamDecl(p.doc, p.type, A.Name(p.name.text.lstrip("@"), p.name.span), p.range, p.measure, p.span)
                    for p in o.params]
        params = self.make_params(name, stripped, "option", internal_enum_ok=True)
        option = M.Option(name, _doc(o.doc), params, [], None, [], f.path, o.span, o.name.span)
        self.model.options[name] = option
        self._option_asts.append((option, o))

    def declare_states(self, option: M.Option, o: A.Option) -> None:
        initial_seen = False
        for s in o.states:
            name = self.check_no_at(s.name, "state")
            if option.state(name) is not None:
                self.error(D.DUPLICATE, f"state `{name}` is declared twice in option `{option.name}`", s.name.span,
                           f"first declared at {_where(option.state(name).name_span)}")
                continue
            capacity = synchronized = None
            if s.cooperation is not None:
                number = s.cooperation.number
                if number is not None and not float(number.value).is_integer():
                    self.error(D.COOP_NOT_INTEGER, f"`{s.cooperation.kind}` needs a whole number, not `{number.value}`",
                               number.span)
                if s.cooperation.kind == "capacity":
                    capacity = number.value if number is not None else "0"
                else:
                    synchronized = number.value if number is not None else "0"
            state = M.State(name, s.initial is not None, s.target is not None, capacity, synchronized, None, [],
                            s.span, s.name.span)
            if s.initial is not None:
                if initial_seen:
                    self.error(D.MULTIPLE_INITIAL, f"option `{option.name}` has more than one initial state", s.initial,
                               f"`{option.initial_state.name}` is already the initial state")
                    state.is_initial = False
                initial_seen = True
            option.states.append(state)
        if not initial_seen and o.states:
            self.error(D.NO_INITIAL, f"option `{option.name}` has no initial state", option.name_span,
                       f"mark the first state: `initial state {option.states[0].name}`" if option.states else "")

    def declare_agents(self, agent_files: list[ParsedFile]) -> None:
        self._agent_asts = []
        if len(agent_files) > 1:
            for f in agent_files[1:]:
                self.error(D.NO_AGENTS, "a compilation must have exactly one agents file", f.ast.agents[0].span,
                           f"agents are already declared in {agent_files[0].path.name}")
        if agent_files:
            f = agent_files[0]
            self.model.agents_file = f.path
            if f.ast.header is not None:
                for key, value in _header_fields(f.ast.header.value).items():
                    setattr(self.model, key, value)
        for f in agent_files:
            for a in f.ast.agents:
                name = self.check_no_at(a.name, "agent")
                existing = self.model.agent(name)
                if existing is not None:
                    self.error(D.DUPLICATE, f"agent `{name}` is declared twice", a.name.span,
                               f"first declared at {_where(existing.name_span)}")
                    continue
                agent = M.Agent(name, a.title.value, None, _doc(a.doc), a.span, a.name.span)
                self.model.agents.append(agent)
                self._agent_asts.append((agent, a))

    # ---- pass 3: references
    def resolve_agent(self, agent: M.Agent, a: A.Agent) -> None:
        option = self.model.options.get(a.root.text)
        if option is None:
            self.error(D.UNKNOWN_NAME, f"unknown option `{a.root.text}` as root of agent `{agent.name}`", a.root.span,
                       _did_you_mean(a.root.text, self.model.options))
            return
        self.ref(a.root.span, option)
        agent.root = option

    def resolve_option(self, option: M.Option, o: A.Option) -> None:
        scope = _Scope(self, option, None)
        if o.common_decision is not None:
            option.common_decision = scope.tree(o.common_decision, common=True)
        if o.common_action is not None:
            option.common_action = scope.actions(o.common_action)
        by_name = {s.name: s for s in option.states}
        for s in o.states:
            state = by_name.get(s.name.text.lstrip("@"))
            if state is None or state.span is not s.span:
                continue
            scope = _Scope(self, option, state)
            d = s.decision
            if d is not None:
                state.leading_else = d.leading_else is not None
                if d.leading_else is not None and o.common_decision is None:
                    self.error(D.LEADING_ELSE, f"the decision of state `{state.name}` starts with `else`, "
                               f"but option `{option.name}` has no common decision", d.leading_else.span,
                               "remove this `else`; it is only written after a common decision")
                elif d.leading_else is None and o.common_decision is not None:
                    self.warn(D.LEADING_ELSE_EXPECTED, f"the decision of state `{state.name}` should start with `else` "
                              "after the option's common decision", d.span,
                              "write `decision { else ... }`: the state's tree is the final else of the common one")
                state.decision = scope.tree(d.tree, common=False, else_doc=d.leading_else)
            state.actions = scope.actions(s.action)
            self.check_calls_once(option, state)

    def check_calls_once(self, option: M.Option, state: M.State) -> None:
        seen: dict[str, Span] = {}
        for action in option.actions_of(state):
            if isinstance(action, M.OptionCall):
                name = action.option.name
                if name in seen:
                    self.warn(D.OPTION_TWICE, f"option `{name}` is called twice in state `{state.name}`", action.span,
                              "the engine cannot run the same option twice in one execution")
                seen[name] = action.span


def _text(t: A.Text | None) -> str | None:
    return t.value if t is not None else None


def _member_name_span(member) -> Span:
    name = getattr(member, "name", None)
    return name.span if isinstance(name, A.Name) else member.span


class _Scope:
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
                             _did_you_mean(name, [s.name for s in self.option.states]))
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
        description = _doc(else_doc) if else_doc is not None and else_doc.value else _doc(t.doc)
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
                hint = _did_you_mean(name, self.a.outputs)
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
            hint = _did_you_mean(name, pool)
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
        callee = found[0]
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
                hint = _did_you_mean(short, [p.name for p in params])
                if not params:
                    hint = f"`{owner}` has no parameters"
                self.a.error(D.UNKNOWN_NAME, f"{what} `{owner}` has no parameter `{short}`", arg.name.span, hint)
                self.expr(arg.value, None)
                continue
            self.a.ref(arg.name.span, param)
            if param.name in set_names:
                self.a.error(D.DUPLICATE_ARGUMENT, f"parameter `{param.name}` is set twice", arg.name.span,
                             f"first set at {_where(set_names[param.name])}")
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
                self.a.error(D.WRONG_ENUMERATION, f"{where} expects a `{expected.enum_name}` value, found a {_type_word(actual)}",
                             expr.span, self.element_hint(expected.enum))
                self.a.error(D.WRONG_TYPE, f"a {_type_word(actual)} cannot be used as a `{expected.enum_name}` value", expr.span)
        else:
            hint = ""
            if expected.kind is M.TypeKind.BOOLEAN and actual.kind is M.TypeKind.DECIMAL:
                hint = "there are no implicit conversions; compare it, e.g. `... > 0`"
            self.a.error(D.WRONG_TYPE, f"{where} expects a {_type_word(expected)}, found a {_type_word(actual)}",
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
                hint = _did_you_mean(text, [f"@{p.name}" for p in self.option.params])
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
                _describe_decl(c) for c in candidates), name.span, "rename one of the declarations")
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
        if text in KEYWORDS and self.a._text_of.get(name.span.file, "").startswith("-", name.span.end):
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
            hints.append(_did_you_mean(text, pool))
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
                hint = _did_you_mean(text, self.a.inputs)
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
                    self.a.error(D.OPERAND_TYPES, f"`{op}` compares a `{lt.enum_name}` value with a {_type_word(rt)}",
                                 e.op_span)
                    self.a.error(D.WRONG_TYPE, f"expected a `{lt.enum_name}` value, found a {_type_word(rt)}", right.span,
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
            self.a.error(D.OPERAND_TYPES, f"`{op}` cannot compare a {_type_word(lt)} with a {_type_word(right.type)}",
                         e.op_span, hint)
            for operand in (left, right):
                if operand.type.kind is not M.TypeKind.DECIMAL:
                    self.a.error(D.WRONG_TYPE, f"`{op}` expects decimal operands, found a {_type_word(operand.type)}",
                                 operand.span)
            return M.InvalidExpr(e.span)
        left = self.expr(e.left, ctx)
        right = self.expr(e.right, ctx)
        want = M.BOOLEAN if op in ("&&", "||") else M.DECIMAL
        bad = [x for x in (left, right) if x.type is not None and x.type.kind is not want.kind]
        if not bad and (left.type is None or right.type is None):
            return M.InvalidExpr(e.span)
        if bad:
            self.a.error(D.OPERAND_TYPES, f"`{op}` needs {_TYPE_NAMES[want.kind]} operands", e.op_span,
                         "use `&&`/`||` to combine conditions" if want is M.DECIMAL and all(
                             x.type.kind is M.TypeKind.BOOLEAN for x in bad) else "")
            for x in bad:
                self.a.error(D.WRONG_TYPE, f"`{op}` expects a {_TYPE_NAMES[want.kind]} operand, found a {_type_word(x.type)}",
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
            self.a.error(D.WRONG_TYPE, f"the second branch of `?:` is a {_type_word(t2)}, but the first is a {_type_word(t1)}",
                         orelse.span)
            return M.InvalidExpr(e.span)
        if t1.kind is M.TypeKind.BOOLEAN:
            self.a.warn(D.BOOLEAN_CONDITIONAL, "a boolean `?:` cannot be loaded by the reference engine (ours runs it)",
                        e.span, "for portability write `c && a || !c && b`")
        return M.Conditional(condition, then, orelse, e.span, t1)


def _describe_decl(d) -> str:
    if isinstance(d, M.Constant):
        return "a constant"
    if isinstance(d, M.InputSymbol):
        return f"a {d.type} input symbol"
    return f"a {d.type} {d.kind.value} symbol"


def analyze(files: list[ParsedFile], root: Path) -> SemanticResult:
    """Build the Model of a compilation from its parsed files (include order, root first)."""
    return Analyzer(files, root).run()


class IncrementalAnalysis:
    """Keeps the last analysis so that an edit inside one option re-resolves only that option.

    The Model objects of unchanged declarations are kept (so references into them stay valid);
    an edited option keeps its `Option` object and gets new states. Any change to a declaration
    (a symbol file, the agents file, an option's name or parameters) rebuilds everything."""

    def __init__(self) -> None:
        self._analyzer: Analyzer | None = None

    def analyze(self, files: list[ParsedFile], root: Path) -> SemanticResult:
        if self._analyzer is not None and self._analyzer.model.root_file == root:
            result = self._analyzer.update(files)
            if result is not None:
                return result
        self._analyzer = Analyzer(files, root)
        return self._analyzer.run()
