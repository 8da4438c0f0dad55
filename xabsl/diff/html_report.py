"""`xabsl diff --html DIR`: one self-contained page with the merged option graph of every option
that changed, and the list of changes beside it.

Each option is drawn twice (Graphviz, as the documentation is): with the common decision as one
"any state" node and expanded into edges from every state; a checkbox at the top switches
between them, without scripts.
"""
from __future__ import annotations

from html import escape
from pathlib import Path

from ..atomic import write_atomic
from ..compiler import graphs as G
from ..compiler import model as M
from .graph_merge import COLOURS, merged_option_graph
from .model_diff import ChangeKind, ModelDiff
from .render import change_line, summary

_STYLE = """
body { font-family: Helvetica, Arial, sans-serif; margin: 1.5em; color: #222; }
h1 { font-size: 1.3em; } h2 { font-size: 1.1em; margin-top: 2em; }
.legend span { display: inline-block; padding: 0 .6em; margin-right: .5em; border-radius: 3px; color: #fff; }
.option { display: flex; gap: 2em; align-items: flex-start; flex-wrap: wrap; }
.option ul { font-family: monospace; font-size: .9em; list-style: none; padding: 0; max-width: 40em; }
li.added { color: %(added)s; } li.removed { color: %(removed)s; } li.changed { color: %(changed)s; }
#expand:checked ~ section .collapsed, #expand:not(:checked) ~ section .expanded { display: none; }
svg { max-width: 100%%; height: auto; }
""" % {k.value: v for k, v in COLOURS.items()}

_SIGN = {ChangeKind.ADDED: "+", ChangeKind.REMOVED: "-", ChangeKind.CHANGED: "~"}


def _changes_list(changes) -> str:
    return "<ul>" + "".join(f'<li class="{c.kind.value}">{_SIGN[c.kind]} {escape(change_line(c))}</li>'
                            for c in changes) + "</ul>"


def write_html_report(directory: Path, diff: ModelDiff, before: M.Model | None, after: M.Model | None,
                      title: str) -> Path:
    """Write `index.html` into `directory` (created if needed) and return its path.

    Raises `GraphvizMissing`/`GraphvizError` from rendering and OSError from writing."""
    options = diff.options()
    dots: list[str] = []
    for name in options:
        for expand in (False, True):
            dots.append(merged_option_graph(before, after, name, diff, expand_common=expand).dot())
    svgs = G.render_svgs(dots, inline=True)
    legend = "".join(f'<span style="background:{COLOURS[k]}">{k.value}</span>' for k in ChangeKind)
    parts = [f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{escape(title)}</title>",
             f"<style>{_STYLE}</style></head><body>",
             f"<h1>{escape(title)}</h1><p>{escape(summary(diff))}</p><p class=\"legend\">{legend}</p>",
             '<input type="checkbox" id="expand"><label for="expand"> draw the common decision from every state</label>']
    for i, (name, kind) in enumerate(options.items()):
        collapsed, expanded = svgs[2 * i], svgs[2 * i + 1]
        parts.append(f'<section id="option-{escape(name)}"><h2>option {escape(name)} ({kind.value})</h2>'
                     f'<div class="option"><div><div class="collapsed">{collapsed}</div>'
                     f'<div class="expanded">{expanded}</div></div>{_changes_list(diff.of_option(name))}</div></section>')
    declarations = diff.declarations()
    if declarations:
        parts.append(f"<section><h2>declarations</h2>{_changes_list(declarations)}</section>")
    parts.append("</body></html>\n")
    directory.mkdir(parents=True, exist_ok=True)
    target = directory / "index.html"
    write_atomic(target, "".join(parts))
    return target
