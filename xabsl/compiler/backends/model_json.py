"""JSON-model back end: the compiled behavior as one JSON document, schema `xabsl-model/1`.

For tools that want the resolved behavior without parsing XABSL or the intermediate code
(documentation, editors, analysis scripts). The document is described in `docs/model-json.md`
and by the JSON Schema `model.schema.json` next to this module.

Unlike the intermediate code the JSON model is source-faithful: expressions keep their written
shape (no folding, no flattening, constants referenced by name), and the common decision tree and
common action are stored once per option. For each state, `transitions` lists every state its
decision can select, marked with whether the transition comes from the common decision.

Paths are relative to the agents file's directory, with `/` separators.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

from .. import model as m
from .symtab import range_bounds

SCHEMA = "xabsl-model/1"


class _Writer:
    """Model -> plain JSON values. One method per Model concept."""

    def __init__(self, model: m.Model) -> None:
        root = model.agents_file or model.root_file
        self.base = Path(root).parent
        self._paths: dict[Path, str] = {}

    # -- leaves
    def path(self, p: Path | None) -> str | None:
        if p is None:
            return None
        cached = self._paths.get(p)
        if cached is None:
            try:
                cached = Path(os.path.relpath(p, self.base)).as_posix()
            except ValueError:   # another drive (Windows)
                cached = Path(p).as_posix()
            self._paths[p] = cached
        return cached

    def span(self, s) -> dict | None:
        if s is None:
            return None
        return {"file": self.path(s.file), "line": s.line, "column": s.col,
                "end_line": s.end_line, "end_column": s.end_col}

    @staticmethod
    def type_fields(t: m.ValueType | None, out: dict) -> dict:
        if t is None:
            out["type"] = None
        else:
            out["type"] = t.kind.value
            if t.kind is m.TypeKind.ENUM:
                out["enumeration"] = t.enum_name
        return out

    def range_fields(self, text: str | None, measure: str | None, out: dict) -> dict:
        out["range"] = text
        bounds = range_bounds(text)
        out["bounds"] = [float(bounds[0]), float(bounds[1])] if bounds else None
        out["measure"] = measure
        return out

    def parameter(self, p: m.Parameter) -> dict:
        out = {"name": p.name, "qualified": p.qualified}
        self.type_fields(p.type, out)
        self.range_fields(p.range, p.measure, out)
        out["description"] = p.description
        out["span"] = self.span(p.span)
        return out

    # -- declarations
    def enumeration(self, e: m.Enumeration) -> dict:
        return {
            "name": e.name, "internal": e.internal, "description": e.description,
            "namespace": e.namespace.name if e.namespace else None,
            "elements": [{"name": el.name, "qualified": el.qualified, "value": el.index,
                          "span": self.span(el.span)} for el in e.elements],
            "span": self.span(e.span),
        }

    def input_symbol(self, s: m.InputSymbol) -> dict:
        out = {"name": s.name, "kind": "input"}
        self.type_fields(s.type, out)
        self.range_fields(s.range, s.measure, out)
        out.update(description=s.description,
                   namespace=s.namespace.name if s.namespace else None,
                   parameters=[self.parameter(p) for p in s.params],
                   span=self.span(s.span))
        return out

    def output_symbol(self, s: m.OutputSymbol) -> dict:
        out = {"name": s.name, "kind": s.kind.value}
        self.type_fields(s.type, out)
        self.range_fields(s.range, s.measure, out)
        out.update(description=s.description,
                   namespace=s.namespace.name if s.namespace else None,
                   span=self.span(s.span))
        return out

    def constant(self, c: m.Constant) -> dict:
        return {"name": c.name, "text": c.text, "value": c.value, "measure": c.measure,
                "description": c.description,
                "namespace": c.namespace.name if c.namespace else None,
                "span": self.span(c.span)}

    def basic_behavior(self, b: m.BasicBehavior) -> dict:
        return {"name": b.name, "description": b.description,
                "namespace": b.namespace.name if b.namespace else None,
                "parameters": [self.parameter(p) for p in b.params],
                "span": self.span(b.span)}

    def namespace(self, ns: m.Namespace) -> dict:
        return {"name": ns.name, "title": ns.title, "description": ns.description,
                "kind": ns.kind.value, "file": self.path(ns.file), "span": self.span(ns.span)}

    # -- expressions (source-faithful)
    def expr(self, e: m.Expr) -> dict:
        span = self.span(e.span)
        if isinstance(e, m.DecimalLiteral):
            out = {"kind": "number", "text": e.text, "value": e.value}
        elif isinstance(e, m.BooleanLiteral):
            out = {"kind": "boolean", "value": e.value}
        elif isinstance(e, m.ConstantRef):
            out = {"kind": "constant", "constant": e.constant.name}
        elif isinstance(e, m.InputRef):
            out = {"kind": "input", "symbol": e.symbol.name, "arguments": self.args(e.args)}
        elif isinstance(e, m.OutputRef):
            out = {"kind": "output", "symbol": e.symbol.name}
        elif isinstance(e, m.ParameterRef):
            out = {"kind": "parameter", "parameter": e.param.qualified}
        elif isinstance(e, m.ElementRef):
            out = {"kind": "element", "element": e.element.qualified}
        elif isinstance(e, m.BuiltinRef):
            out = {"kind": "builtin", "builtin": e.builtin.value}
        elif isinstance(e, m.Not):
            out = {"kind": "not", "operand": self.expr(e.operand)}
        elif isinstance(e, m.Negate):
            out = {"kind": "negate", "operand": self.expr(e.operand)}
        elif isinstance(e, m.Arithmetic):
            out = {"kind": "arithmetic", "op": e.op, "left": self.expr(e.left), "right": self.expr(e.right)}
        elif isinstance(e, m.Comparison):
            out = {"kind": "comparison", "op": e.op, "enumerated": e.enumerated,
                   "left": self.expr(e.left), "right": self.expr(e.right)}
        elif isinstance(e, m.Logical):
            out = {"kind": "logical", "op": e.op, "left": self.expr(e.left), "right": self.expr(e.right)}
        elif isinstance(e, m.Conditional):
            out = {"kind": "conditional", "condition": self.expr(e.condition),
                   "then": self.expr(e.then), "else": self.expr(e.orelse)}
        else:
            raise ValueError(f"cannot write {type(e).__name__}: the Model has errors")
        self.type_fields(e.type, out)
        out["span"] = span
        return out

    def args(self, args: list[m.Argument]) -> list[dict]:
        return [{"parameter": a.param.qualified, "name": a.param.name, "value": self.expr(a.value),
                 "span": self.span(a.span)} for a in args]

    # -- options
    def action(self, a: m.Action) -> dict:
        if isinstance(a, m.Assign):
            return {"kind": "assign", "symbol": a.symbol.name, "value": self.expr(a.value),
                    "span": self.span(a.span)}
        if isinstance(a, m.OptionCall):
            return {"kind": "option", "callee": a.option.name, "arguments": self.args(a.args),
                    "span": self.span(a.span)}
        return {"kind": "behavior", "callee": a.behavior.name, "arguments": self.args(a.args),
                "span": self.span(a.span)}

    def tree(self, t: m.DecisionTree | None) -> dict | None:
        if t is None:
            return None
        if isinstance(t, m.Transition):
            return {"kind": "transition", "target": t.target.name if t.target else None,
                    "stay": t.stay, "span": self.span(t.span)}
        return {"kind": "if", "condition": self.expr(t.condition), "description": t.description,
                "then": self.tree(t.then), "else": self.tree(t.orelse), "span": self.span(t.span)}

    @staticmethod
    def transitions(option: m.Option, state: m.State) -> list[dict]:
        """Every target the state's (common + own) decision can select, in tree order, unique."""
        out: list[dict] = []
        seen: set[tuple[str, bool]] = set()

        def add(target: str, stay: bool, common: bool) -> None:
            if (target, common) not in seen:
                seen.add((target, common))
                out.append({"target": target, "stay": stay, "common": common})

        for t in m.transitions(option.common_decision):
            add(state.name if t.target is None else t.target.name, t.stay, True)
        if state.decision is None:
            add(state.name, True, False)
        for t in m.transitions(state.decision):
            add(t.target.name if t.target else state.name, t.stay, False)
        return out

    def state(self, option: m.Option, s: m.State) -> dict:
        if s.capacity is not None:
            cooperation = {"kind": "capacity", "number": int(float(s.capacity))}
        elif s.synchronized is not None:
            cooperation = {"kind": "synchronized", "number": int(float(s.synchronized or "0"))}
        else:
            cooperation = None
        return {"name": s.name, "initial": s.is_initial, "target": s.is_target,
                "cooperation": cooperation, "decision": self.tree(s.decision),
                "actions": [self.action(a) for a in s.actions],
                "transitions": self.transitions(option, s), "span": self.span(s.span)}

    def option(self, o: m.Option) -> dict:
        initial = o.initial_state
        calls: list[dict] = []
        seen: set[tuple[str, str]] = set()
        for c in o.calls():
            key = ("option", c.option.name) if isinstance(c, m.OptionCall) else ("behavior", c.behavior.name)
            if key not in seen:
                seen.add(key)
                calls.append({"kind": key[0], "callee": key[1]})
        return {"name": o.name, "description": o.description, "file": self.path(o.file),
                "parameters": [self.parameter(p) for p in o.params],
                "initial_state": initial.name if initial else None,
                "common_decision": self.tree(o.common_decision),
                "common_action": [self.action(a) for a in o.common_action],
                "states": [self.state(o, s) for s in o.states],
                "calls": calls, "span": self.span(o.span)}

    def agent(self, a: m.Agent) -> dict:
        return {"name": a.name, "title": a.title, "root": a.root.name if a.root else None,
                "description": a.description, "span": self.span(a.span)}

    def document(self, model: m.Model) -> dict:
        return {
            "schema": SCHEMA,
            "title": model.title,
            "platform": model.platform,
            "software_environment": model.software_environment,
            "agents_file": self.path(model.agents_file or model.root_file),
            "files": [self.path(f) for f in model.files],
            "agents": [self.agent(a) for a in model.agents],
            "namespaces": [self.namespace(ns) for ns in model.namespaces],
            "enumerations": [self.enumeration(e) for e in model.enumerations.values()],
            "input_symbols": [self.input_symbol(s) for s in model.input_symbols],
            "output_symbols": [self.output_symbol(s) for s in model.output_symbols],
            "constants": [self.constant(c) for c in model.constants.values()],
            "basic_behaviors": [self.basic_behavior(b) for b in model.basic_behaviors.values()],
            "options": [self.option(o) for o in model.options.values()],
        }


def model_document(model: m.Model) -> dict:
    """The JSON model as Python values (dicts, lists, str, numbers, bool, None)."""
    return _Writer(model).document(model)


def emit_model_json(model: m.Model, indent: int | None = None) -> str:
    """The JSON model of a Model without errors (schema `xabsl-model/1`), ending in LF.

    Compact by default: the indented form is about 2.5 times larger and, because Python's C
    encoder does not indent, about 6 times slower to write (0.4 s for a 10,000-line behavior).
    """
    document = model_document(model)
    if indent is None:
        return json.dumps(document, ensure_ascii=False, separators=(",", ":")) + "\n"
    return json.dumps(document, ensure_ascii=False, indent=indent) + "\n"
