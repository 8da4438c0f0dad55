"""The live option graph for editors (the `xabsl/optionGraph` request): the DOT of the IDE's
graph builder, plus where each state is declared so a click on a node can jump to it."""
from __future__ import annotations

from pathlib import Path
from typing import Callable

from lsprotocol import types as T

from ..compiler.graphs import option_graph_dot, state_node_id
from ..lang.queries import Queries
from ..source import Span


def option_graph(analysis: Queries, option_name: str | None, path: Path, offset: int,
                 range_of: Callable[[Span], T.Range], uri_of: Callable[[Path], str],
                 expand_common: bool = False) -> dict:
    """As the IDE answers: `ok` is false while the option's file has errors, and then the view
    keeps its last good graph; when the parser recovered the option despite them, its graph comes
    too, marked `recovered`, for a view that has no good graph yet."""
    answer: dict = {"ok": False, "option": option_name}
    option = analysis.model.options.get(option_name) if option_name else None
    if option is None:
        answer["error"] = "no option is defined here" if option_name is None else f"option {option_name} has errors"
        return answer
    answer["dot"] = option_graph_dot(analysis.model, option.name, expand_common=expand_common)
    answer["current_state"] = analysis.state_at(path, offset) if path == option.file else None
    answer["states"] = [{"name": s.name, "id": state_node_id(s.name), "uri": uri_of(s.name_span.file),
                         "range": _range_json(range_of(s.name_span))} for s in option.states]
    errors = [d for d in analysis.diagnostics if d.is_error and d.path == option.file]
    if errors:
        answer["error"] = f"{option.file.name} has {len(errors)} error(s)"
        answer["recovered"] = True
    else:
        answer["ok"] = True
    return answer


def _range_json(rng: T.Range) -> dict:
    return {"start": {"line": rng.start.line, "character": rng.start.character},
            "end": {"line": rng.end.line, "character": rng.end.character}}
