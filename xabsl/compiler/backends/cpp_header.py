"""C++ header back end: Model -> the host bindings of a behavior (`xabsl compile --cpp-header F`).

A C++17 header for robot programs that embed the engine (docs/engine-host-api.md):

* one `enum class` per external enumeration (and per internal one a host symbol uses), with the values the engine's symbol table
  and trace driver give them (declaration order, from 0);
* `Inputs` and `Outputs`: one typed field per plain input symbol and per output symbol;
* `Functions`: one pure virtual function per input function (input symbol with parameters) and
  per basic behavior, taking the parameters in declaration order;
* `Binding` (the fields, the parameter storage the engine writes, the `Functions` in use) and
  `registerAll(engine, binding, functions)`, which registers everything the intermediate code
  expects, in symbol-table order.

A host that names a field or overrides a function of a symbol that has been renamed or removed
no longer compiles. Identifiers: IC names with every character that cannot be in a C++ name
turned into `_` (`ball.distance_to` -> `ball_distance_to`); enumeration types in CamelCase
(`game.phase` -> `GamePhase`); element names without the enumeration prefix; a trailing `_` on
C++ keywords; `_2`, `_3`, ... where two names would coincide. The namespace is the header file's
stem.
"""
from __future__ import annotations

import re

from .. import model as m
from .symtab import range_bounds

_KEYWORDS = frozenset("""
alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t char16_t char32_t
class compl concept const consteval constexpr constinit const_cast continue co_await co_return co_yield
decltype default delete do double dynamic_cast else enum explicit export extern false float for friend
goto if inline int long mutable namespace new noexcept not not_eq nullptr operator or or_eq private
protected public register reinterpret_cast requires return short signed sizeof static static_assert
static_cast struct switch template this thread_local throw true try typedef typeid typename union
unsigned using virtual void volatile wchar_t while xor xor_eq
""".split())
# Names the generated code itself uses in the scopes it declares.
_RESERVED = frozenset({"Inputs", "Outputs", "Functions", "Binding", "Parameters", "registerAll",
                       "inputs", "outputs", "parameters", "functions", "xabsl"})


def _identifier(name: str) -> str:
    ident = re.sub(r"[^0-9A-Za-z_]", "_", name)
    if not ident or ident[0].isdigit():
        ident = "_" + ident
    return ident + "_" if ident in _KEYWORDS or ident in _RESERVED else ident


def _camel(name: str) -> str:
    parts = [p for p in re.split(r"[^0-9A-Za-z]+", name) if p]
    ident = "".join(p[0].upper() + p[1:] for p in parts) or "Enumeration"
    return _identifier(ident if not ident[0].isdigit() else "E" + ident)


class _Scope:
    """Unique identifiers within one C++ scope, assigned in a fixed order."""

    def __init__(self) -> None:
        self._taken: set[str] = set()

    def name(self, wanted: str) -> str:
        ident, n = wanted, 1
        while ident in self._taken:
            n += 1
            ident = f"{wanted}_{n}"
        self._taken.add(ident)
        return ident


def _comment(text: str) -> str:
    return " ".join(text.split())


class _Header:
    def __init__(self, model: m.Model, namespace: str) -> None:
        self.model = model
        self.namespace = namespace
        self.inputs: list[m.InputSymbol] = []
        self.outputs: list[m.OutputSymbol] = []
        self.behaviors: list[m.BasicBehavior] = []
        declared: list[m.Enumeration] = []
        symbol_spaces = [ns for ns in model.namespaces if ns.kind is not m.NamespaceKind.BEHAVIORS]
        behavior_spaces = [ns for ns in model.namespaces if ns.kind is m.NamespaceKind.BEHAVIORS]
        for ns in symbol_spaces + behavior_spaces:   # symbol-table order
            for member in ns.members:
                if isinstance(member, m.Enumeration):
                    declared.append(member)
                elif isinstance(member, m.InputSymbol):
                    self.inputs.append(member)
                elif isinstance(member, m.OutputSymbol) and not member.internal:
                    self.outputs.append(member)
                elif isinstance(member, m.BasicBehavior):
                    self.behaviors.append(member)
        self.plain = [s for s in self.inputs if not s.params]
        self.functions = [s for s in self.inputs if s.params]
        self._name_everything(declared)

    # ---------------------------------------------------------------- names
    def _name_everything(self, declared: list[m.Enumeration]) -> None:
        # Every external enumeration (option parameters use them too), and internal ones that
        # a host symbol's type names.
        used: dict[str, m.Enumeration] = {e.name: e for e in declared if not e.internal}
        for t in ([s.type for s in self.inputs + self.outputs]
                  + [p.type for owner in self.functions + self.behaviors for p in owner.params]):
            if t.kind is m.TypeKind.ENUM and t.enum is not None:
                used.setdefault(t.enum.name, t.enum)
        types = _Scope()
        self.enum_type = {name: types.name(_camel(name)) for name in used}
        self.enumerations = list(used.values())
        self.element_name: dict[tuple[str, int], str] = {}
        for e in self.enumerations:
            scope = _Scope()
            for el in e.elements:
                self.element_name[(e.name, el.index)] = scope.name(_identifier(el.name))
        inputs, outputs, functions, params = _Scope(), _Scope(), _Scope(), _Scope()
        self.field = {id(s): inputs.name(_identifier(s.name)) for s in self.plain}
        self.field.update({id(s): outputs.name(_identifier(s.name)) for s in self.outputs})
        self.method = {id(s): functions.name(_identifier(s.name)) for s in self.functions + self.behaviors}
        self.slot = {id(p): params.name(_identifier(p.qualified))
                     for owner in self.functions + self.behaviors for p in owner.params}

    def cpp_type(self, t: m.ValueType) -> str:
        if t.kind is m.TypeKind.DECIMAL:
            return "double"
        if t.kind is m.TypeKind.BOOLEAN:
            return "bool"
        return self.enum_type[t.enum.name]

    def initial(self, t: m.ValueType) -> str:
        if t.kind is m.TypeKind.DECIMAL:
            return "0"
        if t.kind is m.TypeKind.BOOLEAN:
            return "false"
        e = t.enum
        first = self.element_name[(e.name, e.elements[0].index)] if e.elements else None
        return f"{self.enum_type[e.name]}::{first}" if first else f"{self.enum_type[e.name]}{{}}"

    @staticmethod
    def describe(symbol) -> str:
        words = [symbol.name, symbol.type.kind.value]
        if symbol.type.kind is m.TypeKind.ENUM:
            words[-1] = f"enumerated {symbol.type.enum_name}"
        bounds = range_bounds(getattr(symbol, "range", None))
        if bounds:
            words.append(f"[{bounds[0]}..{bounds[1]}]")
        if getattr(symbol, "measure", None):
            words.append(_comment(symbol.measure))
        text = " ".join(words)
        return f"{text}: {_comment(symbol.description)}" if symbol.description.strip() else text

    # ---------------------------------------------------------------- text
    def text(self) -> str:
        out: list[str] = []
        w = out.append
        title = self.model.title or self.model.root_file.name
        w(f"// The host bindings of {title}: generated by `xabsl compile --cpp-header`.")
        w("// Do not edit: generate it again when the behavior changes; what a host names that the")
        w("// behavior no longer has then fails to compile.")
        w("//")
        w(f"//   {self.namespace}::Binding binding;   // must outlive the engine; not copied or moved once registered")
        w(f"//   MyFunctions functions;               // implements {self.namespace}::Functions")
        w("//   xabsl::Engine engine;")
        w(f"//   if (!{self.namespace}::registerAll(engine, binding, functions)) ...;")
        w("//   xabsl::LoadResult loaded = engine.load(intermediateCode);")
        w("//   each frame: set binding.inputs, engine.execute(nowMs), read binding.outputs")
        w("#pragma once")
        w("")
        w("#include <xabsl/engine.h>")
        w("")
        w(f"namespace {self.namespace} {{")
        for e in self.enumerations:
            w("")
            w(f"/// Enumeration {e.name}" + (f": {_comment(e.description)}" if e.description.strip() else ""))
            w(f"enum class {self.enum_type[e.name]} : int {{")
            for el in e.elements:
                w(f"  {self.element_name[(e.name, el.index)]} = {el.index},  ///< {el.qualified}")
            w("};")
        w("")
        w("/// Plain input symbols: the host sets them before each execute(); the behavior reads them.")
        w("struct Inputs {")
        for s in self.plain:
            w(f"  /// {self.describe(s)}")
            w(f"  {self.cpp_type(s.type)} {self.field[id(s)]} = {self.initial(s.type)};")
        w("};")
        w("")
        w("/// Output symbols: the behavior sets them during execute(); the host reads them after it.")
        w("struct Outputs {")
        for s in self.outputs:
            w(f"  /// {self.describe(s)}")
            w(f"  {self.cpp_type(s.type)} {self.field[id(s)]} = {self.initial(s.type)};")
        w("};")
        w("")
        w("/// Input functions (input symbols with parameters) and basic behaviors, implemented by the")
        w("/// host. The engine calls an input function at each evaluation and a basic behavior each")
        w("/// time its action is reached, from execute() and on its thread.")
        w("class Functions {")
        w(" public:")
        w("  virtual ~Functions() = default;")
        for s in self.functions:
            w(f"  /// Input function {self.describe(s)}")
            w(f"  virtual {self.cpp_type(s.type)} {self.method[id(s)]}({self.arguments(s)}) = 0;")
        for b in self.behaviors:
            w(f"  /// Basic behavior {b.name}" + (f": {_comment(b.description)}" if b.description.strip() else ""))
            w(f"  virtual void {self.method[id(b)]}({self.arguments(b)}) = 0;")
        w("};")
        w("")
        w("/// What the engine is bound to. registerAll() stores addresses of its members, so it must")
        w("/// outlive the engine and stay where it is.")
        w("struct Binding {")
        w("  Inputs inputs;")
        w("  Outputs outputs;")
        w("  /// Parameter values, written by the engine before each input-function read or")
        w("  /// basic-behavior call (enumerated ones as their int values).")
        w("  struct Parameters {")
        for owner in self.functions + self.behaviors:
            for p in owner.params:
                storage = "int" if p.type.kind is m.TypeKind.ENUM else self.cpp_type(p.type)
                init = "0" if p.type.kind is not m.TypeKind.BOOLEAN else "false"
                w(f"    {storage} {self.slot[id(p)]} = {init};  ///< {p.qualified}")
        w("  } parameters;")
        w("  Functions* functions = nullptr;")
        w("};")
        w("")
        w("/// Registers every enumeration, input and output symbol, parameter and basic behavior the")
        w("/// behavior's intermediate code expects with `engine` (before load()). False if any")
        w("/// registration failed; the engine's ErrorHandler has the reasons.")
        w("inline bool registerAll(xabsl::Engine& engine, Binding& binding, Functions& functions) {")
        w("  binding.functions = &functions;")
        w("  bool ok = true;")
        for e in self.enumerations:
            if e.internal:
                continue   # created by the engine from the intermediate code
            for el in e.elements:
                w(f"  ok &= engine.registerEnumElement({_q(e.name)}, {_q(el.qualified)}, {el.index});")
        for s in self.inputs:
            self.register_input(s, w)
        for s in self.outputs:
            self.register_output(s, w)
        for b in self.behaviors:
            call = f"b.functions->{self.method[id(b)]}({self.call_arguments(b)})"
            w(f"  ok &= engine.registerBasicBehavior({_q(b.name)}, +[](void* c) {{")
            w("    Binding& b = *static_cast<Binding*>(c);")
            w(f"    {call};")
            w("  }, &binding);")
            self.register_parameters(b, "BasicBehavior", w)
        w("  return ok;")
        w("}")
        w("")
        w(f"}}  // namespace {self.namespace}")
        return "\n".join(out) + "\n"

    def arguments(self, owner) -> str:
        scope = _Scope()
        return ", ".join(f"{self.cpp_type(p.type)} {scope.name(_identifier(p.name))}" for p in owner.params)

    def call_arguments(self, owner) -> str:
        args = []
        for p in owner.params:
            slot = f"b.parameters.{self.slot[id(p)]}"
            args.append(f"static_cast<{self.enum_type[p.type.enum.name]}>({slot})"
                        if p.type.kind is m.TypeKind.ENUM else slot)
        return ", ".join(args)

    def register_input(self, s: m.InputSymbol, w) -> None:
        kind = s.type.kind
        word = {m.TypeKind.DECIMAL: "Decimal", m.TypeKind.BOOLEAN: "Boolean", m.TypeKind.ENUM: "Enumerated"}[kind]
        enum_arg = f", {_q(s.type.enum_name)}" if kind is m.TypeKind.ENUM else ""
        if not s.params and kind is not m.TypeKind.ENUM:
            w(f"  ok &= engine.register{word}InputSymbol({_q(s.name)}, &binding.inputs.{self.field[id(s)]});")
            return
        ret = {m.TypeKind.DECIMAL: "double", m.TypeKind.BOOLEAN: "bool", m.TypeKind.ENUM: "int"}[kind]
        if s.params:
            value = f"b.functions->{self.method[id(s)]}({self.call_arguments(s)})"
        else:
            value = f"b.inputs.{self.field[id(s)]}"
        if kind is m.TypeKind.ENUM:
            value = f"static_cast<int>({value})"
        w(f"  ok &= engine.register{word}InputSymbol({_q(s.name)}{enum_arg}, +[](void* c) -> {ret} {{")
        w("    Binding& b = *static_cast<Binding*>(c);")
        w(f"    return {value};")
        w("  }, &binding);")
        self.register_parameters(s, "InputSymbol", w)

    def register_parameters(self, owner, what: str, w) -> None:
        for p in owner.params:
            slot = f"&binding.parameters.{self.slot[id(p)]}"
            if p.type.kind is m.TypeKind.ENUM:
                w(f"  ok &= engine.register{what}EnumeratedParameter({_q(owner.name)}, {_q(p.qualified)}, "
                  f"{_q(p.type.enum_name)}, {slot});")
            else:
                word = "Decimal" if p.type.kind is m.TypeKind.DECIMAL else "Boolean"
                w(f"  ok &= engine.register{what}{word}Parameter({_q(owner.name)}, {_q(p.qualified)}, {slot});")

    def register_output(self, s: m.OutputSymbol, w) -> None:
        kind = s.type.kind
        field = self.field[id(s)]
        if kind is not m.TypeKind.ENUM:
            word = "Decimal" if kind is m.TypeKind.DECIMAL else "Boolean"
            w(f"  ok &= engine.register{word}OutputSymbol({_q(s.name)}, &binding.outputs.{field});")
            return
        t = self.enum_type[s.type.enum_name]
        w(f"  ok &= engine.registerEnumeratedOutputSymbol({_q(s.name)}, {_q(s.type.enum_name)},")
        w(f"      +[](void* c, int v) {{ static_cast<Binding*>(c)->outputs.{field} = static_cast<{t}>(v); }},")
        w(f"      +[](void* c) {{ return static_cast<int>(static_cast<Binding*>(c)->outputs.{field}); }}, &binding);")


def _q(text: str) -> str:
    """A C++ string literal (IC names are plain ASCII words; escape anyway)."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def namespace_for(header_name: str) -> str:
    """The namespace of a header written to `header_name`: its stem as a C++ identifier."""
    stem = header_name.rsplit("/", 1)[-1].split(".", 1)[0]
    return _identifier(stem)


def emit_cpp_header(model: m.Model, namespace: str) -> str:
    """The C++17 binding header of a Model without errors (LF line ends, final LF)."""
    return _Header(model, namespace).text()
