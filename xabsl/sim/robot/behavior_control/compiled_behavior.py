"""A behavior compiled from source at start and checked against the profile's symbol binding.

`compile_behavior(agents_file, agent)` runs the project's compiler once per team and produces the
intermediate code and the binding plan every robot's engine is set up from. Any error — in the
behavior, or a symbol, basic behavior or enumeration element the profile does not provide — is
raised as `BehaviorError` with diagnostics that carry file:line:col, as `xabsl check` prints them.
"""
from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass, field
from pathlib import Path

from xabsl import diagnostics as D
from xabsl.compiler.model import TypeKind
from . import symbol_binding as B


class BehaviorError(Exception):
    """The behavior cannot run: diagnostics (with spans) and the sources to render them."""

    def __init__(self, diagnostics: list, sources: dict, message: str = "") -> None:
        super().__init__(message or f"{sum(d.is_error for d in diagnostics)} error(s) in the behavior")
        self.diagnostics = diagnostics
        self.sources = sources

    def render(self, relative_to: Path | None = None) -> str:
        diags = D.sorted_diagnostics(self.diagnostics)
        blocks = [D.render_text(d, self.sources.get, relative_to=relative_to) for d in diags]
        return "\n\n".join(blocks) + "\n\n" + D.summary_line(diags, len(self.sources))


_TYPE = {TypeKind.DECIMAL: "decimal", TypeKind.BOOLEAN: "boolean", TypeKind.ENUM: "enumerated"}


@dataclass
class CompiledBehavior:
    """Intermediate code plus what each engine registers, in registration order."""

    agents_file: Path
    agent: str
    ic: str
    digest: str                                   # SHA-256 of the intermediate code
    agents: list[str]
    enumerations: dict[str, list[tuple[str, int]]] = field(default_factory=dict)
    inputs: list[B.SymbolBinding] = field(default_factory=list)
    outputs: list[B.SymbolBinding] = field(default_factory=list)
    functions: list[B.FunctionBinding] = field(default_factory=list)
    behaviors: list[B.BehaviorBinding] = field(default_factory=list)
    model: object = None
    warnings: list = field(default_factory=list)
    cooperative: bool = False                     # has capacity or synchronized states

    def describe(self) -> dict:
        return {"agents_file": str(self.agents_file), "agent": self.agent, "ic_sha256": self.digest}


def _ic_names(ic: str) -> set[str]:
    return set(re.findall(r"[^\s]+", ic))


def compile_behavior(agents_file: Path, agent: str | None = None) -> CompiledBehavior:
    """Compiles `agents_file` and plans its binding; raises BehaviorError or OSError."""
    from xabsl.check_command import resolve_root
    from xabsl.compiler import compile_project
    from xabsl.compiler.backends.ic import emit_ic

    root = resolve_root(Path(agents_file))
    if not root.is_file():
        raise FileNotFoundError(f"{agents_file}: no such behavior (an agents file or a directory with agents.xabsl)")
    result = compile_project(root)
    if result.has_errors:
        raise BehaviorError(list(result.diagnostics), result.sources)
    model = result.model
    diagnostics = list(result.diagnostics)
    ic = emit_ic(model, diagnostics)
    names = [a.name for a in model.agents]
    chosen = agent or (names[0] if names else "")
    problems: list = []
    if chosen not in names:
        span = model.agents[0].name_span if model.agents else None
        problems.append(D.error(D.SIM_UNKNOWN_AGENT, f"no agent `{chosen}` in {root.name}", span,
                                f"agents: {', '.join(names) or 'none'}", file=root))
    used = _ic_names(ic)
    plan = CompiledBehavior(root, chosen, ic, hashlib.sha256(ic.encode()).hexdigest(), names,
                            model=model, warnings=[d for d in diagnostics if not d.is_error])
    enums_needed: set[str] = set()

    def check_enum(enum, span) -> None:
        if enum is None or enum.internal:
            return
        known = B.ENUMERATIONS.get(enum.name)
        if known is None:
            problems.append(D.error(D.SIM_TYPE_MISMATCH, f"enumeration `{enum.name}` is not one of the profile's", span,
                                    f"profile enumerations: {', '.join(B.ENUMERATIONS)}"))
            return
        for el in enum.elements:
            if el.name not in known:
                problems.append(D.error(D.SIM_UNKNOWN_ELEMENT,
                                        f"`{enum.name}` has no element `{el.name}` in the simulation profile",
                                        el.span, f"elements: {', '.join(known)}"))
        enums_needed.add(enum.name)

    def check_type(sym, want: str, enum_name: str) -> bool:
        got = _TYPE[sym.type.kind]
        if got != want or (want == "enumerated" and sym.type.enum_name != enum_name):
            what = f"enumerated ({enum_name})" if want == "enumerated" else want
            problems.append(D.error(D.SIM_TYPE_MISMATCH, f"`{sym.name}` is {what} in the simulation profile",
                                    sym.name_span))
            return False
        return True

    need_pose = False
    for sym in model.input_symbols:
        if sym.name not in used:
            continue
        fn = B.FUNCTION_BY_NAME.get(sym.name)
        plain = B.INPUT_BY_NAME.get(sym.name)
        if fn is not None:
            declared = tuple(p.name for p in sym.params)
            if declared != fn.params or _TYPE[sym.type.kind] != "decimal":
                problems.append(D.error(D.SIM_TYPE_MISMATCH,
                                        f"`{sym.name}` has other parameters than the profile's function",
                                        sym.name_span, f"the profile's: decimal {sym.name}({', '.join(fn.params)})"))
                continue
            plan.functions.append(fn)
            need_pose |= fn.pose_args
        elif plain is not None and not sym.params:
            if check_type(sym, plain.type, plain.enumeration):
                check_enum(sym.type.enum, sym.name_span)
                plan.inputs.append(plain)
        else:
            problems.append(D.error(D.SIM_UNKNOWN_SYMBOL,
                                    f"input symbol `{sym.name}` is not provided by the simulation profile",
                                    sym.name_span, "see docs/sim-profile.md for the symbols it provides"))
    for sym in model.output_symbols:
        if sym.internal or sym.name not in used:
            continue
        plain = B.OUTPUT_BY_NAME.get(sym.name)
        if plain is None:
            problems.append(D.error(D.SIM_UNKNOWN_SYMBOL,
                                    f"output symbol `{sym.name}` is not provided by the simulation profile",
                                    sym.name_span, "see docs/sim-profile.md for the symbols it provides"))
        elif check_type(sym, plain.type, plain.enumeration):
            check_enum(sym.type.enum, sym.name_span)
            plan.outputs.append(plain)
    for bb in model.basic_behaviors.values():
        if bb.name not in used:
            continue
        binding = B.BEHAVIOR_BY_NAME.get(bb.name)
        if binding is None:
            problems.append(D.error(D.SIM_UNKNOWN_BEHAVIOR,
                                    f"basic behavior `{bb.name}` is not provided by the simulation profile",
                                    bb.name_span, f"the profile's: {', '.join(B.BEHAVIOR_BY_NAME)}"))
        elif tuple(p.name for p in bb.params) != tuple(p for p, _, _ in binding.params):
            problems.append(D.error(D.SIM_TYPE_MISMATCH, f"`{bb.name}` has other parameters than the profile's",
                                    bb.name_span, "the profile's: " + ", ".join(p for p, _, _ in binding.params)))
        else:
            plan.behaviors.append(binding)
    # Option parameters of a profile enumeration (e.g. `kick.kind`) need its elements too.
    for enum in model.enumerations.values():
        if enum.name in B.ENUMERATIONS and enum.name in used:
            check_enum(enum, enum.name_span)
    if need_pose:
        have = {b.symbol for b in plan.inputs}
        plan.inputs += [B.INPUT_BY_NAME[s] for s in B.POSE_INPUTS if s not in have]
    if problems:
        raise BehaviorError(problems + [d for d in diagnostics if not d.is_error], result.sources)
    plan.cooperative = any(st.capacity is not None or st.synchronized not in (None, "0")
                           for o in model.options.values() for st in o.states)
    for name in sorted(enums_needed):
        plan.enumerations[name] = [(f"{name}.{el}", i) for i, el in enumerate(B.ENUMERATIONS[name])]
    return plan
