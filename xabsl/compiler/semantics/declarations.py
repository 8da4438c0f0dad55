"""The analyser of a compilation: declarations (passes 1 and 2), then each option's body (pass 3).

Three passes, as in the reference: (1) enumerations, (2) every other declaration, (3) references
(calls, assignments, expressions, transitions, agent roots), so declaration order never matters.
Each option's body is resolved into a part of its own, which an incremental run can replace.
"""
from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field
from pathlib import Path

from ... import diagnostics as D
from ...diagnostics import Diagnostic
from ...parser import ast as A
from ...source import Span
from .. import model as M
from ..project import ParsedFile
from .common import TYPE_NAMES, Reference, did_you_mean, doc_of, first_declared, text_of
from .resolution import OptionScope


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

    def text_of(self, path: Path) -> str:
        """The source text of one of the files analysed now (an incremental run replaces them)."""
        return next((f.source.text for f in self.files if f.path == path), "")

    # ---- diagnostics helpers
    def error(self, code, message, span, *hints, related=()):
        self.diags.append(D.error(code, message, span, *hints, related=related))

    def warn(self, code, message, span, *hints, related=()):
        self.diags.append(D.warning(code, message, span, *hints, related=related))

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
                               "the intermediate code sorts these names ignoring case",
                               related=[D.Label(other[1], f"`{other[0]}` is declared here")])
                seen.setdefault(name.lower(), (name, span))

    def option_body(self, option: M.Option, tree: A.Option) -> None:
        """Declare the states of a new `Option` and resolve its body, into the option's own part."""
        part = self.parts[option.name] = _OptionPart(tree)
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
            if not same_declarations(old.ast, new.ast):
                return None
            o_old, o_new = old.ast.option, new.ast.option
            option = self.model.options.get(o_new.name.text)
            if option is None or self.parts.get(option.name) is None or self.parts[option.name].tree is not o_old:
                return None
            changed.append((option, o_new))
        # Copy on write: a new Model and a new Option per edited option; everything else (and
        # every Model handed out before) is shared and stays as it was.
        options = dict(self.model.options)
        fresh = []
        for option, tree in changed:
            options[option.name] = M.Option(option.header, doc_of(tree.doc), [], None, [], tree.span)
            fresh.append((options[option.name], tree))
        self.model = dataclasses.replace(self.model, options=options)
        self.files = files
        for option, tree in fresh:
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
                           related=[first_declared(seen[name].name_span)])
                continue
            enum = M.Enumeration(name, kind is not None and kind.kind is A.SymbolKind.INTERNAL, doc_of(member.doc),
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
                       did_you_mean(t.enum.text, self.model.enumerations))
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
            params.append(M.Parameter(name, owner, type_ or M.DECIMAL, text_of(p.range), text_of(p.measure),
                                      doc_of(p.doc), p.span, p.name.span))
        return params

    def declare_namespace(self, f: ParsedFile, ns: A.Namespace) -> None:
        name = self.check_no_at(ns.name, "namespace")
        symbol_like = (A.ConstDecl, A.SymbolDecl, A.EnumDecl)
        first = ns.members[0] if ns.members else None
        kind = (M.NamespaceKind.EMPTY if first is None else
                M.NamespaceKind.BEHAVIORS if isinstance(first, A.BehaviorDecl) else M.NamespaceKind.SYMBOLS)
        namespace = M.Namespace(name, ns.title.value, doc_of(ns.doc), kind, f.path, ns.span, ns.name.span)
        if any(n.name == name for n in self.model.namespaces):
            other = next(n for n in self.model.namespaces if n.name == name)
            self.error(D.DUPLICATE, f"namespace `{name}` is declared twice", ns.name.span,
                       related=[first_declared(other.name_span)])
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
                       related=[first_declared(self.model.constants[name].name_span)])
            return
        self.warn_twin(name, c.name.span, "constant")
        const = M.Constant(name, c.value.value, float(c.value.value), text_of(c.measure), doc_of(c.doc),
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
            kind, other_span = others[0]
            self.warn(D.SYMBOL_TWIN, f"`{name}` is also declared as a {kind}; every use of it will be ambiguous",
                      span, related=[D.Label(other_span, "the other declaration")])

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
            sym = M.InputSymbol(name, type_, params, text_of(s.range), text_of(s.measure), doc_of(s.doc), s.span,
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
            sym = M.OutputSymbol(name, type_, internal, text_of(s.range), text_of(s.measure), doc_of(s.doc), s.span,
                                 s.name.span, ns)
            self.outputs.setdefault(name, []).append(sym)
            self.model.output_symbols.append(sym)
        ns.members.append(sym)

    def is_duplicate_symbol(self, table: dict, name: A.Name, type_: M.ValueType, kind: str) -> bool:
        """Symbols are unique per kind and type (spec 3.11): report a second one of both."""
        first = next((x for x in table.get(name.text.lstrip("@"), []) if x.type.kind is type_.kind), None)
        if first is None:
            return False
        self.error(D.DUPLICATE, f"{TYPE_NAMES[type_.kind]} {kind} symbol `{first.name}` is declared twice",
                   name.span, related=[first_declared(first.name_span)])
        return True

    def declare_behavior(self, ns: M.Namespace, b: A.BehaviorDecl) -> None:
        name = self.check_no_at(b.name, "basic behavior")
        if name in self.model.basic_behaviors:
            self.error(D.DUPLICATE, f"basic behavior `{name}` is declared twice", b.name.span,
                       related=[first_declared(self.model.basic_behaviors[name].name_span)])
            return
        params = self.make_params(name, b.params, "basic behavior", internal_enum_ok=False)
        bb = M.BasicBehavior(name, params, doc_of(b.doc), b.span, b.name.span, ns)
        self.model.basic_behaviors[name] = bb
        ns.members.append(bb)

    def declare_option(self, f: ParsedFile, o: A.Option) -> None:
        name = self.check_no_at(o.name, "option")
        if name in self.model.options:
            self.error(D.DUPLICATE, f"option `{name}` is declared twice", o.name.span,
                       related=[first_declared(self.model.options[name].name_span)])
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
        option = M.Option(M.OptionHeader(name, params, f.path, o.name.span), doc_of(o.doc), [], None, [], o.span)
        self.model.options[name] = option
        self._option_asts.append((option, o))

    def declare_states(self, option: M.Option, o: A.Option) -> None:
        initial_seen = False
        for s in o.states:
            name = self.check_no_at(s.name, "state")
            if option.state(name) is not None:
                self.error(D.DUPLICATE, f"state `{name}` is declared twice in option `{option.name}`", s.name.span,
                           related=[first_declared(option.state(name).name_span)])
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
                               related=[first_declared(existing.name_span)])
                    continue
                agent = M.Agent(name, a.title.value, None, doc_of(a.doc), a.span, a.name.span)
                self.model.agents.append(agent)
                self._agent_asts.append((agent, a))

    # ---- pass 3: references
    def resolve_agent(self, agent: M.Agent, a: A.Agent) -> None:
        option = self.model.options.get(a.root.text)
        if option is None:
            self.error(D.UNKNOWN_NAME, f"unknown option `{a.root.text}` as root of agent `{agent.name}`", a.root.span,
                       did_you_mean(a.root.text, self.model.options))
            return
        self.ref(a.root.span, option.header)
        agent.root = option.header

    def resolve_option(self, option: M.Option, o: A.Option) -> None:
        scope = OptionScope(self, option, None)
        if o.common_decision is not None:
            option.common_decision = scope.tree(o.common_decision, common=True)
        if o.common_action is not None:
            option.common_action = scope.actions(o.common_action)
        by_name = {s.name: s for s in option.states}
        for s in o.states:
            state = by_name.get(s.name.text.lstrip("@"))
            if state is None or state.span is not s.span:
                continue
            scope = OptionScope(self, option, state)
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




def same_declarations(old: A.File, new: A.File) -> bool:
    """Both are option files that declare the same option with the same parameters at the same
    places and include the same files: an edit between them changed option bodies only."""
    o_old, o_new = old.option, new.option
    return not (o_old is None or o_new is None or new.namespace is not None or new.agents
                or old.includes != new.includes or o_old.name != o_new.name or o_old.params != o_new.params)


def _member_name_span(member) -> Span:
    name = getattr(member, "name", None)
    return name.span if isinstance(name, A.Name) else member.span


def analyze(files: list[ParsedFile], root: Path) -> SemanticResult:
    """Build the Model of a compilation from its parsed files (include order, root first)."""
    return Analyzer(files, root).run()


class IncrementalAnalysis:
    """Keeps the last analysis so that an edit inside one option re-resolves only that option.

    Each run hands out a new Model; one that was handed out is never changed. An edit inside
    option bodies gives a Model that shares every unchanged object and has a new `Option` (with
    the old `OptionHeader`, so calls into it stay valid) per edited option. Any change to a declaration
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

