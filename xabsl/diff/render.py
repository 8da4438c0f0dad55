"""A `ModelDiff` as text for the terminal or as Markdown for a pull request.

Both list the options first (added, removed, or changed with one line per change inside), then
the other declarations, and end with a one-line summary. A change reads `+ what: after`,
`- what: before` or `~ what: after (was: before)`.
"""
from __future__ import annotations

from .model_diff import Change, ChangeKind, ModelDiff

_SIGN = {ChangeKind.ADDED: "+", ChangeKind.REMOVED: "-", ChangeKind.CHANGED: "~"}


def change_line(change: Change, code=lambda s: s) -> str:
    """`what: after`, `what: before` or `what: after (was: before)`; `code` marks up the values."""
    shown = change.before if change.kind is ChangeKind.REMOVED else change.after
    if shown is None:
        return change.what
    line = f"{change.what}: {code(shown)}"
    return line + (f" (was: {code(change.before)})" if change.kind is ChangeKind.CHANGED else "")


def summary(diff: ModelDiff) -> str:
    """`N options changed, N added, N removed; N other declarations changed` (or `no changes`)."""
    if not diff:
        return "no changes"
    kinds = list(diff.options().values())
    parts = []
    for kind in ChangeKind:
        n = kinds.count(kind)
        if n:
            parts.append(f"{n} {kind.value}")
    text = f"options: {', '.join(parts)}" if parts else "options: none changed"
    declarations = len(diff.declarations())
    if declarations:
        text += f"; {declarations} other declaration{'s' if declarations != 1 else ''} changed"
    return text


def render_text(diff: ModelDiff, title: str) -> str:
    """The terminal form: a title line, the options, the declarations, the summary."""
    out = [title]
    for name, kind in diff.options().items():
        out.append(f"{_SIGN[kind]} option {name}" + ("" if kind is ChangeKind.CHANGED else f" ({kind.value})"))
        if kind is ChangeKind.CHANGED:
            out.extend(f"    {_SIGN[c.kind]} {change_line(c)}" for c in diff.of_option(name))
    declarations = diff.declarations()
    if declarations:
        out.append("declarations")
        out.extend(f"    {_SIGN[c.kind]} {change_line(c)}" for c in declarations)
    out.append(summary(diff))
    return "\n".join(out) + "\n"


def _md(text: str | None) -> str:
    return "`" + (text or "").replace("`", "'") + "`"


def render_markdown(diff: ModelDiff, title: str) -> str:
    """The pull-request form: a heading, a section per changed option, a list of declarations."""
    out = [f"### {title}", ""]
    if not diff:
        return "\n".join(out + ["No changes to the behavior.", ""])
    out += [f"**{summary(diff)}**", ""]
    for name, kind in diff.options().items():
        if kind is not ChangeKind.CHANGED:
            out += [f"- option {_md(name)} **{kind.value}**"]
            continue
        out += [f"#### option {_md(name)}", "", "| | change |", "| --- | --- |"]
        for c in diff.of_option(name):
            out.append(f"| {c.kind.value} | {change_line(c, _md).replace('|', chr(92) + '|')} |")
        out.append("")
    declarations = diff.declarations()
    if declarations:
        out += ["#### declarations", "", "| | change |", "| --- | --- |"]
        out += [f"| {c.kind.value} | {change_line(c, _md).replace('|', chr(92) + '|')} |" for c in declarations]
        out.append("")
    return "\n".join(out)
