"""Refactorings the IDE offers, computed from the analysis and sent to the browser as edit lists.

Nothing here writes a file: a plan lists text edits (protocol spans plus the new text, with the
line before and after for a preview) and, for an option kept in a file of its own name, the file
to rename. The browser applies the edits to its buffers (reviewable, undoable) and asks the file
API for the rename. The text stays the single source of truth: the graph follows from it.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from xabsl.compiler import model as M
from xabsl.lang.rename import RenameRefused, check_identifier, kind_of, plan_rename

from .project import ProjectError

class RefactorError(ProjectError):
    """A refactoring that cannot be done (a clash, a bad name), with the reason the user is shown."""

    status = 409


@dataclass(frozen=True)
class _Edit:
    path: Path
    start: int   # code-point offsets into the analysed text
    end: int
    text: str


def check_name(name: str) -> None:
    """RefactorError unless `name` can be declared (an identifier, not a keyword)."""
    try:
        check_identifier(name)
    except RenameRefused as e:
        raise RefactorError(str(e)) from None


class Plans:
    """Refactoring plans over one analysis session (editor.server.analysis.AnalysisSession)."""

    def __init__(self, session) -> None:
        self.session = session

    def _text(self, path: Path) -> str:
        return self.session._text(path).text

    def _edit_json(self, edits: list[_Edit]) -> list[dict]:
        """Protocol edits, each with the line it is on before and after every edit of that line."""
        by_line: dict[tuple[Path, int], list[_Edit]] = {}
        for edit in edits:
            text = self._text(edit.path)
            line_start = text.rfind("\n", 0, edit.start) + 1
            by_line.setdefault((edit.path, line_start), []).append(edit)
        result = []
        for (path, line_start), line_edits in by_line.items():
            text = self._text(path)
            line_end = text.find("\n", line_start)
            line_end = len(text) if line_end < 0 else line_end
            after = text[line_start:line_end]
            for edit in sorted(line_edits, key=lambda e: e.start, reverse=True):
                after = after[: edit.start - line_start] + edit.text + after[edit.end - line_start:]
            offsets = self.session._text(path)
            line = text.count("\n", 0, edit.start) + 1
            for edit in line_edits:
                start, end = offsets.to_utf16(edit.start), offsets.to_utf16(edit.end)
                # line, col (from 1) and length in UTF-16 units as well: a buffer opened from a
                # CR LF file holds LF line ends, so only lines and columns match it exactly
                result.append({"path": self.session.project.relative(path), "from": start, "to": end,
                               "text": edit.text, "line": line, "col": start - offsets.to_utf16(line_start) + 1,
                               "length": end - start, "before": text[line_start:line_end].strip(),
                               "after": after.strip()})
        return result

    def _rename_target(self, path: Path, utf16_offset: int):
        """(analysis, code-point offset, the declaration named there), or the refusal."""
        analysis = self.session.analysis
        if analysis is None:
            raise RefactorError("no analysis yet")
        offset = self.session.offset_in(path, utf16_offset)
        target = analysis.target_at(path, offset)
        if target is None:
            raise RefactorError("nothing to rename here")
        return analysis, offset, target

    def rename_target(self, path: Path, utf16_offset: int) -> dict:
        """What F2 at the position renames: the current name and the kind of the declaration
        named there (by itself or by a reference), for the rename box."""
        _, _, target = self._rename_target(path, utf16_offset)
        moves_file = isinstance(target, (M.Option, M.Namespace)) and target.file.stem == target.name
        return {"name": target.name, "kind": kind_of(target),
                "file": self.session.project.relative(target.file) if moves_file else None}

    def rename(self, path: Path, utf16_offset: int, new_name: str, rename_file: bool = True) -> dict:
        """The plan to rename what is named at the position (the query layer's rename planner):
        every edit and, with `rename_file`, the file rename of an option or namespace that lives
        in `<name>.xabsl` (with the includes that name that file)."""
        analysis, offset, target = self._rename_target(path, utf16_offset)
        kind = kind_of(target)
        if new_name == target.name:
            raise RefactorError(f"the {kind} is already called `{new_name}`")
        try:
            planned = plan_rename(analysis, path, offset, new_name, self._text, rename_file=rename_file)
        except RenameRefused as e:
            raise RefactorError(str(e)) from None
        edits = [_Edit(Path(e.path), e.start, e.end, e.new_text) for e in planned.edits]
        plan = {"kind": kind, "old": target.name, "new": new_name, "edits": [], "file": None}
        if planned.file_rename is not None:
            old_file, new_file = planned.file_rename
            plan["file"] = {"from": self.session.project.relative(old_file),
                            "to": self.session.project.relative(new_file)}
        plan["edits"] = self._edit_json(sorted(edits, key=lambda e: (str(e.path), e.start)))
        return plan

    # -- graph editing ----------------------------------------------------------------------------

    def _option(self, path: Path) -> M.Option:
        analysis = self.session.analysis
        name = analysis.option_at(path) if analysis is not None else None
        if name is None:
            raise RefactorError("no option is defined in this file")
        return analysis.model.options[name]

    def _indents(self, option: M.Option) -> tuple[str, str]:
        """(the indentation of a state line, one more level) as the file writes them."""
        text = self._text(option.file)
        if option.states:
            start = option.states[0].span.start
            line = text[text.rfind("\n", 0, start) + 1:start]
            indent = line[: len(line) - len(line.lstrip())]
            body = re.search(r"\n([ \t]+)\S", text[start:option.states[0].span.end])
            step = body.group(1)[len(indent):] if body and len(body.group(1)) > len(indent) else "  "
            return indent, step
        return "  ", "  "

    def add_state(self, path: Path, name: str) -> dict:
        """A new state (stay, empty action) at the end of the option in `path`."""
        option = self._option(path)
        check_name(name)
        if option.state(name) is not None:
            raise RefactorError(f"option `{option.name}` has a state `{name}` already")
        text = self._text(option.file)
        close = text.rfind("}", option.span.start, option.span.end)
        if close < 0:
            raise RefactorError(f"the end of option `{option.name}` is not found")
        indent, step = self._indents(option)
        inner = indent + step
        block = (f"\n{indent}state {name} {{\n{inner}decision {{\n{inner}{step}stay;\n{inner}}}\n"
                 f"{inner}action {{\n{inner}}}\n{indent}}}\n")
        line_start = text.rfind("\n", 0, close) + 1
        at = line_start if not text[line_start:close].strip() else close
        previous = text[:at].rstrip()  # the new state follows the last one after a blank line
        edit = _Edit(option.file, len(previous), at, "\n" + block)
        return {"edits": self._edit_json([edit])}

    def add_transition(self, path: Path, source: str, target: str) -> dict:
        """A transition from state `source` to state `target` whose condition is still to be
        written: `if (false) goto target; else` in front of the source's decision, so the
        behavior does not change until the condition is."""
        option = self._option(path)
        state, goal = option.state(source), option.state(target)
        if state is None or goal is None:
            raise RefactorError(f"option `{option.name}` has no state `{source if state is None else target}`")
        text = self._text(option.file)
        indent, step = self._indents(option)
        inner = indent + step
        comment = f"/** to {target}: the condition is still to be written */"
        if state.decision is None:
            brace = text.index("{", state.name_span.end)
            block = f"\n{inner}decision {{\n{inner}{step}{comment}\n{inner}{step}if (false)\n{inner}{step * 2}goto {target};\n" \
                    f"{inner}{step}else\n{inner}{step * 2}stay;\n{inner}}}"
            edit = _Edit(option.file, brace + 1, brace + 1, block)
        else:
            at = state.decision.span.start
            described = re.search(r"/\*\*(?:(?!\*/).)*\*/\s*\Z", text[max(0, at - 2000):at], re.S)
            if described:
                at -= len(described.group(0))
            line = text[text.rfind("\n", 0, at) + 1:at]
            lead = line if not line.strip() else inner + step
            edit = _Edit(option.file, at, at, f"{comment}\n{lead}if (false)\n{lead}{step}goto {target};\n{lead}else ")
        return {"edits": self._edit_json([edit])}

    # -- files ------------------------------------------------------------------------------------

    def _include_edits(self, path: Path, to: Path | None) -> list[_Edit]:
        """The includes naming `path`, pointed at `to` (relative to each including file), or
        removed with their line when `to` is None."""
        analysis = self.session.analysis
        edits = []
        for span in analysis.includes_of(path) if analysis is not None else []:
            including = Path(span.file)
            text = self._text(including)
            if to is None:
                start = text.rfind("\n", 0, span.start) + 1
                end = text.find("\n", span.end)
                edits.append(_Edit(including, start, len(text) if end < 0 else end + 1, ""))
            else:
                new = Path(os.path.relpath(to, including.parent)).as_posix()
                edits.append(_Edit(including, span.start, span.end, '"' + new + '"'))
        return edits

    def _new_path(self, rel: str) -> Path:
        path = self.session.project.resolve(rel, must_exist=False)
        if path.exists():
            raise RefactorError(f"{rel} exists already")
        return path

    def move_file(self, rel: str, to_rel: str) -> dict:
        """The include edits for moving a file (the browser writes the new file, deletes the old)."""
        path = self.session.project.resolve(rel)
        target = self._new_path(to_rel)
        if not target.parent.is_dir():
            raise RefactorError(f"the directory of {to_rel} does not exist")
        return {"from": rel, "to": to_rel, "edits": self._edit_json(self._include_edits(path, target))}

    def delete_file(self, rel: str) -> dict:
        """The include lines to remove when a file is deleted."""
        path = self.session.project.resolve(rel)
        if path == self.session.project.agents_file:
            raise RefactorError("the agents file cannot be deleted")
        return {"path": rel, "edits": self._edit_json(self._include_edits(path, None))}

    def new_option(self, name: str, directory: str) -> dict:
        """A new option file `DIRECTORY/NAME.xabsl` (one initial state) and its include, after
        the last include of the agents file."""
        check_name(name)
        model = self.session.analysis.model if self.session.analysis is not None else None
        if model is not None and (name in model.options or name in model.basic_behaviors):
            raise RefactorError(f"there is already an option or basic behavior called `{name}`")
        rel = f"{directory.strip('/')}/{name}.xabsl" if directory.strip("/") else f"{name}.xabsl"
        path = self._new_path(rel)
        if not path.parent.is_dir():
            raise RefactorError(f"the directory {directory} does not exist")
        text = (f"/** (what {name} does) */\noption {name} {{\n  initial state start {{\n    decision {{\n"
                f"      stay;\n    }}\n    action {{\n    }}\n  }}\n}}\n")
        agents = self.session.project.agents_file
        agents_text = self._text(agents)
        includes = [span for span, _ in (self.session.analysis.includes if self.session.analysis else [])
                    if Path(span.file) == agents]
        at = agents_text.find("\n", includes[-1].end) + 1 if includes else 0
        at = at or len(agents_text)
        include = f'include "{Path(os.path.relpath(path, agents.parent)).as_posix()}";\n'
        return {"path": rel, "text": text, "edits": self._edit_json([_Edit(agents, at, at, include)])}
