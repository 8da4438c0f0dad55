// The CodeMirror 6 surface the xabsl IDE uses, bundled into one ES module
// (editor/static/vendor/codemirror.js) by build.mjs. Keep this list short:
// it is the vendored API of the front end.
export { basicSetup, EditorView } from "codemirror";
export {
  EditorState, StateField, StateEffect, Facet, Compartment, RangeSetBuilder, Transaction,
} from "@codemirror/state";
export { Decoration, ViewPlugin, keymap, hoverTooltip, showTooltip } from "@codemirror/view";
export {
  StreamLanguage, LanguageSupport, HighlightStyle, syntaxHighlighting, indentUnit,
} from "@codemirror/language";
export { tags } from "@lezer/highlight";
export {
  autocompletion, snippetCompletion, startCompletion, completionStatus, currentCompletions,
  acceptCompletion,
} from "@codemirror/autocomplete";
export { linter, setDiagnostics, forceLinting, lintGutter, diagnosticCount } from "@codemirror/lint";
export { toggleComment, indentWithTab } from "@codemirror/commands";
export { openSearchPanel } from "@codemirror/search";
