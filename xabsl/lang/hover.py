"""What a declaration is, in one line of source (`signature`) and as hover text (`describe`)."""
from __future__ import annotations

from ..compiler import model as M


def signature(decl) -> str:
    """A one-line declaration of a Model object, as it would be written in source."""
    def extras(d):
        out = ""
        if getattr(d, "range", None) is not None:
            out += f" [{d.range}]"
        if getattr(d, "measure", None) is not None:
            out += f' "{d.measure}"'
        return out

    if isinstance(decl, (M.Option, M.OptionHeader)):
        params = ", ".join(f"{p.type} @{p.name}" for p in decl.params)
        return f"option {decl.name}" + (f"({params})" if params else "")
    if isinstance(decl, M.BasicBehavior):
        return f"behavior {decl.name}(" + ", ".join(f"{p.type} {p.name}" for p in decl.params) + ")"
    if isinstance(decl, M.InputSymbol):
        params = "(" + ", ".join(f"{p.type} {p.name}" for p in decl.params) + ")" if decl.has_param_list else ""
        return f"{decl.type} input {decl.name}{extras(decl)}{params}"
    if isinstance(decl, M.OutputSymbol):
        return f"{decl.type} {decl.kind.value} {decl.name}{extras(decl)}"
    if isinstance(decl, M.Constant):
        return f"float const {decl.name} = {decl.text}" + (f' "{decl.measure}"' if decl.measure else "")
    if isinstance(decl, M.Parameter):
        return f"{decl.type} {decl.qualified}{extras(decl)}"
    if isinstance(decl, M.Enumeration):
        return f"enum {decl.name}{' internal' if decl.internal else ''} {{ " + ", ".join(
            e.name for e in decl.elements) + " }"
    if isinstance(decl, M.EnumElement):
        return f"{decl.qualified} (element {decl.index} of enum {decl.enumeration.name})"
    if isinstance(decl, M.State):
        kind = ("initial " if decl.is_initial else "") + ("target " if decl.is_target else "")
        coop = f" capacity {decl.capacity}" if decl.capacity else (
            f" synchronized {decl.synchronized}" if decl.synchronized else "")
        return f"{kind}state {decl.name}{coop}"
    if isinstance(decl, M.Agent):
        return f'agent {decl.name}("{decl.title}", {decl.root.name if decl.root else "?"})'
    if isinstance(decl, M.Namespace):
        return f'namespace {decl.name}("{decl.title}")'
    return str(decl)


def describe(decl) -> str:
    """Hover text: the signature, then the doc comment."""
    text = signature(decl)
    doc = getattr(decl, "description", "")
    if isinstance(decl, M.EnumElement):
        doc = decl.enumeration.description
    return text + ("\n\n" + doc if doc else "")
