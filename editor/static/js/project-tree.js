// @ts-check
// The project tree: the agents file first, then its includes grouped by folder, then the other
// sources of the project (not part of the compilation, shown dimmed). Error counts per file.
import { h, replaceIfChanged } from "./dom.js";

/**
 * @param {HTMLElement} root @param {import("./state.js").AppState} state
 * @param {{open: (path: string) => void, rename: (path: string) => void, remove: (path: string) => void}} handlers
 */
export function renderTree(root, state, handlers) {
  /** @type {Map<string, {errors: number, warnings: number}>} */
  const counts = new Map();
  for (const d of state.diagnostics) {
    if (!d.path) continue;
    const c = counts.get(d.path) ?? { errors: 0, warnings: 0 };
    if (d.severity === "error") c.errors++; else c.warnings++;
    counts.set(d.path, c);
  }
  const dirty = new Set(state.tabs.filter((t) => t.dirty).map((t) => t.path));
  // What the analysis compiles (with unsaved buffers, so a new include counts at once), else the disk's includes.
  const compiled = new Set(state.compilation);
  /** @param {typeof state.files[number]} file */
  const isIncluded = (file) => compiled.size ? compiled.has(file.path) : file.included;
  /** @param {typeof state.files[number]} file */
  const item = (file) => {
    const name = file.path.split("/").pop() ?? file.path;
    const c = counts.get(file.path);
    return h("li", {
      class: ["file", file.agents ? "agents" : "", isIncluded(file) ? "" : "outside", state.active === file.path ? "active" : "",
        file.exists ? "" : "missing"].filter(Boolean).join(" "),
      title: isIncluded(file) ? file.path : `${file.path} (not included from the agents file)`,
      dataset: { path: file.path },
      onclick: () => file.exists && handlers.open(file.path),
    },
    h("span", { class: "name" }, name),
    dirty.has(file.path) ? h("span", { class: "dirty-dot", title: "unsaved changes" }, "\u25cf") : null,
    c && c.errors ? h("span", { class: "count errors" }, String(c.errors)) : null,
    c && c.warnings ? h("span", { class: "count warnings" }, String(c.warnings)) : null,
    file.exists ? h("span", { class: "file-actions" },
      h("button", { class: "file-rename", title: `rename ${file.path}`, onclick: (/** @type {Event} */ e) => { e.stopPropagation(); handlers.rename(file.path); } }, "\u270e"),
      file.agents ? null : h("button", { class: "file-delete", title: `delete ${file.path}`, onclick: (/** @type {Event} */ e) => { e.stopPropagation(); handlers.remove(file.path); } }, "\u2715")) : null);
  };
  /** @param {typeof state.files} files */
  const grouped = (files) => {
    /** @type {Map<string, typeof state.files>} */
    const folders = new Map();
    for (const f of files) {
      const folder = f.path.includes("/") ? f.path.slice(0, f.path.lastIndexOf("/")) : "";
      if (!folders.has(folder)) folders.set(folder, []);
      /** @type {any} */ (folders.get(folder)).push(f);
    }
    const out = [];
    for (const [folder, list] of [...folders.entries()].sort(([a], [b]) => a.localeCompare(b))) {
      const items = list.sort((a, b) => a.path.localeCompare(b.path)).map(item);
      out.push(folder ? h("li", { class: "folder" }, h("span", { class: "folder-name" }, `${folder}/`), h("ul", {}, ...items)) : items);
    }
    return out.flat();
  };
  const agents = state.files.filter((f) => f.agents);
  const included = state.files.filter((f) => isIncluded(f) && !f.agents);
  const others = state.files.filter((f) => !isIncluded(f) && !f.agents);
  const sections = [h("ul", { class: "tree" }, ...agents.map(item), ...grouped(included))];
  if (others.length) sections.push(h("div", { class: "tree-heading" }, "Not included"), h("ul", { class: "tree" }, ...grouped(others)));
  // Kept when nothing visible changed (it re-renders on every analysis result). The items'
  // listeners depend only on what is shown (path, whether the file exists), so kept ones are right.
  replaceIfChanged(root, ...sections);
}

// The outline and the breadcrumbs are rendered again on every analysis result, and kept when
// nothing they show changed (a click whose press and release fell on either side of a rebuild
// would be lost). Their listeners look the place up in the last rendered state at click time, so
// kept items jump to where an option or state is now, after edits that moved it.
/** @type {import("./state.js").AppState | null} */
let shown = null;
/** @param {string} name */
const optionSpan = (name) => shown?.options[name];
/** @param {string} name */
const stateSpan = (name) => shown?.graph.states.find((s) => s.name === name)?.span;
/** @param {{jump: (span: import("./state.js").SpanJson) => void}} handlers */
const jumper = (handlers) => (/** @type {import("./state.js").SpanJson | null | undefined} */ span) => span && handlers.jump(span);

/**
 * The outline: the states of the option in the shown file (from its last good graph).
 * @param {HTMLElement} root @param {import("./state.js").AppState} state
 * @param {{jump: (span: import("./state.js").SpanJson) => void}} handlers
 */
export function renderOutline(root, state, handlers) {
  shown = state;
  const graph = state.graph;
  if (!graph.option || graph.path !== state.active) {
    replaceIfChanged(root, h("div", { class: "empty" }, "No option in this file."));
    return;
  }
  const option = graph.option;
  const jump = jumper(handlers);
  replaceIfChanged(root, h("ul", { class: "outline" },
    h("li", { class: "option", onclick: () => jump(optionSpan(option)) }, `option ${option}`),
    ...graph.states.map((s) => h("li", {
      class: `state${s.id === state.cursorState ? " current" : ""}`, dataset: { state: s.name },
      onclick: () => jump(stateSpan(s.name)),
    }, s.name, s.initial || s.target ? h("span", { class: "kind" }, [s.initial ? "initial" : "", s.target ? "target" : ""].filter(Boolean).join(" ")) : null))));
}

/**
 * Breadcrumbs above the editor: file, option, state under the cursor; each jumps to its place.
 * @param {HTMLElement} root @param {import("./state.js").AppState} state
 * @param {{jump: (span: import("./state.js").SpanJson) => void}} handlers
 */
export function renderBreadcrumbs(root, state, handlers) {
  shown = state;
  if (!state.active) { root.replaceChildren(); return; }
  const jump = jumper(handlers);
  const parts = [h("span", { class: "file" }, state.active)];
  const graph = state.graph;
  if (graph.option && graph.path === state.active) {
    const option = graph.option;
    parts.push(h("span", { class: "sep" }, "\u203a"),
      h("span", { class: "crumb", onclick: () => jump(optionSpan(option)) }, `option ${option}`));
    const current = graph.states.find((s) => s.id === state.cursorState);
    if (current) {
      parts.push(h("span", { class: "sep" }, "\u203a"),
        h("span", { class: "crumb state", onclick: () => jump(stateSpan(current.name)) }, `state ${current.name}`));
    }
  }
  replaceIfChanged(root, ...parts);
}
