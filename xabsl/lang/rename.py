"""Rename: every place that names a declaration, refused when the new name cannot work.

One planner for every tool that renames (the language server, the IDE); it only plans, and the
tool applies the edits and the file rename its own way.

The places come from the snapshot's reference index (`Queries.references_at`). A name is written
either as declared (`arrived`), with the option-parameter `@`, or qualified (`owner.name`); only the
declared part changes. Options and namespaces are named like their files (X7235), so renaming one
kept in a file of its name also renames the file and rewrites the include lines that name it.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..compiler import model as M
from ..parser.lexer import KEYWORDS
from .queries import Queries
from .symbols import kind_of as declaration_kind

IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*\Z")


class RenameRefused(Exception):
    """The rename cannot be done; the message says why, for the user."""


@dataclass
class TextEdit:
    path: Path
    start: int      # character offsets in the file's current text
    end: int
    new_text: str


@dataclass
class RenamePlan:
    edits: list[TextEdit] = field(default_factory=list)
    file_rename: tuple[Path, Path] | None = None   # (old, new), applied after the edits


def name_range(text: str, start: int, end: int, name: str) -> tuple[int, int]:
    """The part of a reference span that is the declared name (without `@` or a qualifier)."""
    written = text[start:end]
    if written.endswith(name):
        return end - len(name), end
    return start, end


def kind_of(decl) -> str:
    """What a declaration is, in words ("state", "basic behavior")."""
    kind = declaration_kind(decl)
    return kind.value if kind is not None else "declaration"


def _clash(analysis: Queries, target, new: str):
    """The declaration that already has the name `new` where `target` lives, if any."""
    model = analysis.model
    if isinstance(target, M.State):
        owner = next((o for o in model.options.values() if target in o.states), None)
        return owner.state(new) if owner else None
    if isinstance(target, (M.Option, M.BasicBehavior)):
        return model.options.get(new) or model.basic_behaviors.get(new)
    if isinstance(target, M.Parameter):
        owners = [*model.options.values(), *model.basic_behaviors.values(), *model.input_symbols]
        owner = next((o for o in owners if target in o.params), None)
        return next((p for p in owner.params if p.name == new), None) if owner else None
    if isinstance(target, (M.InputSymbol, M.OutputSymbol, M.Constant)):
        return next((s for s in [*model.input_symbols, *model.output_symbols, *model.constants.values()]
                     if s.name == new), None)
    if isinstance(target, M.Enumeration):
        return model.enumerations.get(new)
    if isinstance(target, M.EnumElement):
        return target.enumeration.element(new)
    if isinstance(target, M.Agent):
        return model.agent(new)
    if isinstance(target, M.Namespace):
        return next((n for n in model.namespaces if n.name == new), None)
    return None


def check_identifier(name: str) -> None:
    """RenameRefused unless `name` can be declared: an identifier that is not a keyword."""
    if not IDENTIFIER.match(name) or name.endswith("."):
        raise RenameRefused(f"`{name}` is not an identifier: a letter or `_`, then letters, digits, `_` or `.`")
    if name in KEYWORDS:
        raise RenameRefused(f"`{name}` is a keyword")


def check_new_name(analysis: Queries, target, new: str) -> str:
    """The new name as it will be declared, or RenameRefused."""
    if isinstance(target, M.Parameter) and new.startswith("@"):
        new = new[1:]
    check_identifier(new)
    other = _clash(analysis, target, new)
    if other is not None and other is not target:
        where = f" ({other.name_span.file.name}:{other.name_span.line}:{other.name_span.col})"
        raise RenameRefused(f"cannot rename {kind_of(target)} `{target.name}` to `{new}`: "
                            f"{kind_of(other)} `{new}` already exists{where}")
    return new


def _include_edits(analysis: Queries, text_of: Callable[[Path], str], old: Path, new: Path) -> list[TextEdit]:
    """Rewrite the include strings that name `old` so that they name `new`: only the file name
    at the end changes, the directory part stays as the author wrote it."""
    edits = []
    for span in analysis.includes_of(old):
        closing_quote = span.end - 1
        raw = text_of(span.file)[span.start + 1:closing_quote]
        if raw.endswith(old.name):
            edits.append(TextEdit(span.file, closing_quote - len(old.name), closing_quote, new.name))
    return edits


def plan_rename(analysis: Queries, path: Path, offset: int, new_name: str,
                text_of: Callable[[Path], str], *, rename_file: bool = True) -> RenamePlan:
    """What renaming the declaration at `offset` of `path` to `new_name` changes; with
    `rename_file`, an option or namespace in a file of its name takes its file along."""
    target = analysis.target_at(path, offset)
    if target is None:
        raise RenameRefused("nothing that can be renamed is named here")
    new = check_new_name(analysis, target, new_name.strip())
    plan = RenamePlan()
    if new == target.name:
        return plan
    seen = set()
    for span in analysis.references_at(path, offset):
        if (span.file, span.start) in seen:
            continue
        seen.add((span.file, span.start))
        start, end = name_range(text_of(span.file), span.start, span.end, target.name)
        plan.edits.append(TextEdit(span.file, start, end, new))
    if rename_file and isinstance(target, (M.Option, M.Namespace)) and target.file.stem == target.name:
        old_file = target.file
        new_file = old_file.with_name(new + old_file.suffix)
        if new_file.exists() and new_file != old_file:
            raise RenameRefused(f"cannot rename {kind_of(target)} `{target.name}` to `{new}`: "
                                f"the file {new_file.name} already exists")
        plan.edits += _include_edits(analysis, text_of, old_file, new_file)
        plan.file_rename = (old_file, new_file)
    return plan
