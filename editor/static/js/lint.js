// @ts-check
// Server diagnostics as CodeMirror lint diagnostics. Offsets arrive already converted to UTF-16
// by the server (xabsl.lang.positions); this module only clamps them to the document and maps one
// shape onto the other (`toCmDiagnostic`).
import { setDiagnostics, lintGutter } from "../vendor/codemirror.js";
import { quickFixes } from "./quick-fixes.js";

/** @typedef {(diag: import("./state.js").DiagnosticJson, fix: import("./quick-fixes.js").QuickFix) => void} FixHandler */

/**
 * @param {import("./state.js").DiagnosticJson} diag @param {number} length  document length
 * @param {FixHandler} [onFix]  applies the fixes that are more than a text replacement
 * @returns {import("@codemirror/lint").Diagnostic}
 */
export function toCmDiagnostic(diag, length, onFix) {
  const span = diag.span;
  let from = span ? Math.min(span.from, length) : 0;
  let to = span ? Math.min(Math.max(span.to, from), length) : 0;
  if (to === from && from < length) to = from + 1;
  const related = (diag.related ?? []).map((r) => `${r.message}: ${r.path}:${r.line}:${r.col}`);
  const hints = [...related, ...(diag.hints ?? [])].map((line) => `\n${line}`).join("");
  // The squiggle's quick fixes; a replacement goes where the squiggle is now (mapped by CodeMirror).
  const actions = quickFixes(diag).map((fix) => ({
    name: fix.label,
    /** @param {import("@codemirror/view").EditorView} view @param {number} at @param {number} end */
    apply: (view, at, end) => fix.kind === "replace" ? view.dispatch({ changes: { from: at, to: end, insert: fix.text } }) : onFix?.(diag, fix),
  }));
  return { from, to, severity: diag.severity === "error" ? "error" : "warning",
    source: diag.code, message: `${diag.message}${hints}`, actions };
}

/**
 * The transaction spec that shows `diagnostics` (all of the project's) for the file `path`.
 * @param {import("@codemirror/state").EditorState} state @param {string} path
 * @param {import("./state.js").DiagnosticJson[]} diagnostics @param {FixHandler} [onFix]
 */
export function diagnosticsFor(state, path, diagnostics, onFix) {
  const length = state.doc.length;
  const own = diagnostics.filter((d) => d.path === path && d.span);
  return setDiagnostics(state, own.map((d) => toCmDiagnostic(d, length, onFix)));
}

/** The lint gutter (markers next to the line numbers). */
export function lintExtensions() {
  return [lintGutter()];
}
