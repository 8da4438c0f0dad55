// @ts-check
// The bottom panel: problems (all diagnostics of the compilation), compiler output, references
// and project-search results. Every entry jumps to its source.
import { h } from "./dom.js";
import { quickFixes } from "./quick-fixes.js";

/** @typedef {{path: string|null, from?: number|null, line?: number, col?: number}} Location */

/**
 * @param {HTMLElement} root @param {import("./state.js").AppState} state
 * @param {{jump: (loc: Location) => void, fix: import("./lint.js").FixHandler}} handlers
 */
export function renderProblems(root, state, handlers) {
  const diags = [...state.diagnostics].sort((a, b) =>
    (a.path ?? "").localeCompare(b.path ?? "") || (a.span?.line ?? 0) - (b.span?.line ?? 0) || (a.span?.col ?? 0) - (b.span?.col ?? 0));
  if (!diags.length) {
    root.replaceChildren(h("div", { class: "empty" }, state.analysisAvailable ? "No problems." : "Analysis is not available."));
    return;
  }
  root.replaceChildren(h("ul", { class: "problems" }, ...diags.map((d) => h("li", {
    class: `problem ${d.severity}`, dataset: { path: d.path ?? "", line: String(d.span?.line ?? "") },
    onclick: () => d.path && handlers.jump({ path: d.path, from: d.span?.from, line: d.span?.line, col: d.span?.col }),
  },
  h("span", { class: "severity" }, d.severity === "error" ? "\u2716" : "\u26a0"),
  h("span", { class: "message" }, d.message),
  h("span", { class: "code" }, d.code),
  h("span", { class: "where" }, d.path ? `${d.path}${d.span ? `:${d.span.line}:${d.span.col}` : ""}` : ""),
  d.related?.length ? h("ul", { class: "related" }, ...d.related.map((r) => h("li", {
    class: "related-place", onclick: (/** @type {Event} */ e) => { e.stopPropagation(); handlers.jump({ path: r.path, from: r.from, line: r.line, col: r.col }); },
  }, `${r.message}: `, h("span", { class: "where" }, `${r.path}:${r.line}:${r.col}`)))) : null,
  d.hints?.length ? h("ul", { class: "hints" }, ...d.hints.map((hint) => h("li", { class: "hint" }, hint))) : null,
  ...quickFixes(d).map((fix) => h("button", { class: "quick-fix", onclick: (/** @type {Event} */ e) => { e.stopPropagation(); handlers.fix(d, fix); } }, fix.label))))));
}

/**
 * @param {HTMLElement} root @param {{path: string|null, from: number, line: number, col: number, text?: string}[]} spans
 * @param {string} empty
 * @param {{jump: (loc: Location) => void}} handlers
 */
export function renderLocations(root, spans, empty, handlers) {
  if (!spans.length) { root.replaceChildren(h("div", { class: "empty" }, empty)); return; }
  root.replaceChildren(h("ul", { class: "locations" }, ...spans.map((s) => h("li", {
    class: "location", onclick: () => handlers.jump({ path: s.path, from: s.from, line: s.line, col: s.col }),
  }, h("span", { class: "where" }, `${s.path}:${s.line}:${s.col}`),
  s.text != null ? h("span", { class: "text" }, s.text) : null))));
}

/**
 * @param {HTMLElement} root @param {import("./state.js").AppState["output"]} output
 */
export function renderOutput(root, output) {
  if (output.ok === null) { root.replaceChildren(h("div", { class: "empty" }, "Compile (Ctrl+B) writes the intermediate code and the symbol table.")); return; }
  root.replaceChildren(h("div", { class: `output ${output.ok ? "ok" : "failed"}` }, output.message),
    ...output.written.map((w) => h("div", { class: "written" }, w)));
}

/**
 * The difference between the disk and the editor (disk lines "-", editor lines "+").
 * @param {HTMLElement} root @param {import("./state.js").AppState["diff"]} diff
 */
export function renderDiff(root, diff) {
  if (!diff.path) { root.replaceChildren(h("div", { class: "empty" }, "No diff.")); return; }
  if (diff.lines === null) { root.replaceChildren(h("div", { class: "empty" }, `${diff.path}: too large to diff here.`)); return; }
  const changed = diff.lines.some((l) => l && l.op !== " ");
  root.replaceChildren(h("div", { class: "diff-title" }, `${diff.path}: disk (\u2212) against the editor (+)`),
    changed ? h("pre", { class: "diff" }, ...diff.lines.map((l) => l === null
      ? h("span", { class: "skip" }, "\u2026\n")
      : h("span", { class: l.op === "+" ? "add" : l.op === "-" ? "del" : "same" }, `${l.op} ${l.text}\n`)))
      : h("div", { class: "empty" }, "No differences."));
}
