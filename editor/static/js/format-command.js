// @ts-check
// The Format command (toolbar button, Shift+Alt+F): the server's formatter (xabsl.format, the one
// `xabsl fmt` runs) applied to the active document as one undoable edit. A document that does not
// parse is left as it is, and the first syntax error is shown as the notice.
import { h } from "./dom.js";

/**
 * The smallest single replacement that turns `before` into `after` (the common prefix and suffix
 * stay), so the cursor before and after the changed part keeps its place.
 * @param {string} before @param {string} after @returns {{from: number, to: number, insert: string}}
 */
export function minimalChange(before, after) {
  let start = 0;
  const limit = Math.min(before.length, after.length);
  while (start < limit && before.charCodeAt(start) === after.charCodeAt(start)) start++;
  let end = 0;
  while (end < limit - start && before.charCodeAt(before.length - 1 - end) === after.charCodeAt(after.length - 1 - end)) end++;
  return { from: start, to: before.length - end, insert: after.slice(start, after.length - end) };
}

/**
 * @typedef {object} FormatDeps
 * @property {import("./editor-pane.js").EditorPane} pane
 * @property {(type: string, payload: object) => Promise<any>} request
 * @property {(text: string) => void} notice
 */

/** Format the active document. @param {FormatDeps} deps @returns {Promise<void>} */
export async function formatDocument({ pane, request, notice }) {
  const path = pane.path;
  if (!path) return;
  const view = pane.view;
  const before = view.state.doc.toString();
  const result = await request("format", { path, text: before });
  if (result.text == null) {
    const first = result.diagnostics[0];
    notice(`not formatted: ${first ? `${first.span?.line ?? "?"}:${first.span?.col ?? "?"} ${first.message}` : "the file does not parse"}`);
    return;
  }
  if (view.state.doc.toString() !== before || pane.path !== path) return; // edited meanwhile: a stale answer
  if (result.text === before) { notice("already formatted"); return; }
  view.dispatch({ changes: minimalChange(before, result.text), userEvent: "input.format" });
  notice("formatted");
}

/**
 * Add the Format button after `anchor` and the Shift+Alt+F shortcut.
 * @param {HTMLElement} anchor @param {FormatDeps} deps
 */
export function installFormatCommand(anchor, deps) {
  const run = () => formatDocument(deps).catch((e) => deps.notice(`format: ${e.message ?? e}`));
  const button = h("button", { id: "format", title: "Format the file in the canonical layout (Shift+Alt+F)", onclick: run }, "Format");
  anchor.after(button);
  window.addEventListener("keydown", (event) => {
    if (event.shiftKey && event.altKey && event.code === "KeyF") { event.preventDefault(); run(); }
  });
}
