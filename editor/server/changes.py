"""The IDE's "changes since HEAD" view: the option graph of HEAD and of the editor's text merged.

The same data as `xabsl diff` (xabsl.diff): HEAD's Model, read through git once per HEAD commit,
against the Model of the current analysis (unsaved buffers included); the option graph shows both
sides in one picture, additions green, removals red, changes amber.
"""
from __future__ import annotations

from pathlib import Path

from xabsl.compiler import model as M
from xabsl.diff import ChangeKind, diff_option
from xabsl.diff.graph_merge import merged_option_graph
from xabsl.diff.render import change_line
from xabsl.diff.revisions import Behavior, GitError


class HeadComparison:
    """HEAD's Model of one behavior, kept while HEAD stays the same commit."""

    def __init__(self, agents_file: Path):
        self.agents_file = agents_file
        self._commit: str | None = None
        self._model: M.Model | None = None

    def _head_model(self) -> M.Model:
        behavior = Behavior.of(self.agents_file)
        commit = behavior.commit("HEAD")
        if commit != self._commit:
            self._model = behavior.analyze_revision(commit).model
            self._commit = commit
        return self._model

    def option_changes(self, current: M.Model, option: str, expand_common: bool) -> dict:
        """`{dot, changes}` for the graph message: the merged graph of `option` and one line per
        change inside it; `{changes_error}` when HEAD cannot be read (no repository, no commit,
        the behavior not committed yet)."""
        try:
            head = self._head_model()
        except GitError as exc:
            return {"changes_error": str(exc)}
        diff = diff_option(head, current, option)
        kind = diff.options().get(option)
        lines = [f"option {option} {kind.value}"] if kind in (ChangeKind.ADDED, ChangeKind.REMOVED) else []
        lines += [f"{c.kind.value}: {change_line(c)}" for c in diff.of_option(option)]
        dot = merged_option_graph(head, current, option, diff, expand_common=expand_common).dot()
        return {"dot": dot, "changes": lines}
