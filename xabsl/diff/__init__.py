"""Model-level diff of a behavior: what changed between two revisions (`xabsl diff`, the IDE).

`diff_models(before, after)` compares two Models (`diff_option` one option of them); `Behavior.of(agents_file)` reads revisions of a
behavior through git; `render_text`/`render_markdown` and `write_html_report` present the result;
`merged_option_graph` draws both sides of an option as one coloured graph.
"""
from .model_diff import Change, ChangeKind, ModelDiff, action_text, diff_models, diff_option

__all__ = ["Change", "ChangeKind", "ModelDiff", "action_text", "diff_models", "diff_option"]
