// @ts-check
// Server diagnostics as CodeMirror lint diagnostics. Offsets arrive already converted to UTF-16
// by the server (editor/server/positions.py); this module only clamps them to the document and
// maps one shape onto the other (`toCmDiagnostic`).
import { setDiagnostics, lintGutter } from "../vendor/codemirror.js";

/**
 * @param {import("./state.js").DiagnosticJson} diag @param {number} length  document length
 * @returns {import("@codemirror/lint").Diagnostic}
 */
export function toCmDiagnostic(diag, length) {
  const span = diag.span;
  let from = span ? Math.min(span.from, length) : 0;
  let to = span ? Math.min(Math.max(span.to, from), length) : 0;
  if (to === from && from < length) to = from + 1;
  const hints = diag.hints?.length ? `\n${diag.hints.join("\n")}` : "";
  return { from, to, severity: diag.severity === "error" ? "error" : "warning",
    source: diag.code, message: `${diag.message}${hints}` };
}

/**
 * The transaction spec that shows `diagnostics` (all of the project's) for the file `path`.
 * @param {import("@codemirror/state").EditorState} state @param {string} path
 * @param {import("./state.js").DiagnosticJson[]} diagnostics
 */
export function diagnosticsFor(state, path, diagnostics) {
  const length = state.doc.length;
  const own = diagnostics.filter((d) => d.path === path && d.span);
  return setDiagnostics(state, own.map((d) => toCmDiagnostic(d, length)));
}

/** The lint gutter (markers next to the line numbers). */
export function lintExtensions() {
  return [lintGutter()];
}
