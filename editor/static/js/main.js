// @ts-check
// Wires the IDE together: the store (state.js), the server (api.js), the editor (editor-pane.js),
// the graph pane (graph-view.js) and the views. Actions go through `store.dispatch`; views
// re-render from the state in `render`.
import { createStore, reduce, initialState } from "./state.js";
import { http, Channel } from "./api.js";
import { EditorPane } from "./editor-pane.js";
import { GraphView } from "./graph-view.js";
import { Drafts } from "./drafts.js";
import { renderTree, renderOutline, renderBreadcrumbs } from "./project-tree.js";
import { renderTabs } from "./tabs.js";
import { renderProblems, renderLocations, renderOutput, renderDiff } from "./problems.js";
import { lineDiff, hunks } from "./diff.js";
import { h } from "./dom.js";
import { installFormatCommand } from "./format-command.js";
import { GraphOptions } from "./graph-options.js";
import { InlineBox, Refactorings } from "./refactor-ui.js";
import { EditSender } from "./edit-sender.js";

/** @param {string} id */
const $ = (id) => /** @type {HTMLElement} */ (document.getElementById(id));

const store = createStore(reduce, initialState);
const drafts = new Drafts();
const sender = new EditSender(sendChange);

/** The document version of an open file (1 when opened, one more with every edit). @param {string} path */
function versionOf(path) {
  return store.getState().tabs.find((t) => t.path === path)?.version ?? 1;
}

/** Whether a graph of `path` at `version` is of the newest text sent to the server: every edit
 * has gone out by the time a message is handled (at the end of its task, or again on
 * reconnecting), so the tab's version is the newest sent. @param {string|null} path @param {number|null} version */
function ofNewestText(path, version) {
  return version == null || path == null || version >= versionOf(path);
}

const channel = new Channel({
  onStatus: (status) => store.dispatch({ type: "connection", status }),
  onOpen: () => {
    for (const tab of store.getState().tabs) {
      const text = pane.text(tab.path);
      if (text != null) channel.send({ type: "open", path: tab.path, text, version: tab.version });
    }
    sendFocus();
  },
  onMessage: (message) => {
    if (message.type === "analysis") {
      store.dispatch({ type: "analysis", diagnostics: message.diagnostics, versions: message.versions,
        options: message.options, files: message.files, available: message.available });
      pane.setDiagnostics(message.diagnostics, message.versions,
        Object.fromEntries(store.getState().tabs.map((t) => [t.path, t.version])));
      if (!store.getState().agents.length) {
        channel.request("agents").then((agents) => store.dispatch({ type: "agents", agents })).catch(() => {});
      }
    } else if (message.type === "graph") {
      // A graph of text older than the newest sent: the graph of the newest follows, so this one
      // only updates the labels shown and is not laid out (bursts of typing cost one layout).
      const superseded = !ofNewestText(message.path, message.version);
      if (message.path === store.getState().active) {
        store.dispatch({ ...message, type: "graph", superseded });
        // The spans moved with the edits the graph is of: the cursor may now be in another state.
        if (pane.path === message.path) showCursorState(message.path, pane.cursor);
      }
      graphOptions.showChanges(store.getState().graphSwitches, message);
    } else if (message.type === "disk") {
      onDiskChange(message);
    } else if (message.type === "error") {
      store.dispatch({ type: "notice", text: `${message.request ?? "request"}: ${message.error}` });
    }
  },
});

/** @type {import("./language-features.js").Services} */
const services = {
  path: () => pane.path,
  flush: () => { if (pane.path && sender.pending(pane.path)) sender.flush(pane.path); },
  request: (type, payload) => channel.request(type, payload),
  goTo: (span) => jump({ path: span.path, from: span.from, line: span.line, col: span.col }),
  showReferences: (spans) => store.dispatch({ type: "references", references: spans }),
  quickFix: (diag, fix) => applyQuickFix(diag, fix),
};

const pane = new EditorPane($("editor"), {
  services,
  onEdit: (path, text, dirty) => {
    store.dispatch({ type: "edited", path, dirty, version: versionOf(path) + 1 });
    const tab = store.getState().tabs.find((t) => t.path === path);
    if (dirty) drafts.save(path, { text, baseSha: tab?.baseSha ?? null, encoding: tab?.encoding ?? "utf-8" });
    else drafts.clear(path);
    sender.edited(path);
  },
  onCursor: (path, offset) => showCursorState(path, offset),
});

/** The state whose text holds the cursor, after a move or an edit and when a new graph arrives. @param {string} path @param {number} offset */
function showCursorState(path, offset) {
  const graph = store.getState().graph;
  if (graph.path !== path) return;
  const found = graph.states.find((s) => s.span && s.span.from <= offset && offset <= s.span.to);
  store.dispatch({ type: "cursor-state", name: found ? found.id : null });
}

const optionGraph = new GraphView($("option-graph"), $("graph-banner"), { onNode: (id, title) => onStateNode(id, title) });
const callGraph = new GraphView($("call-graph"), $("call-banner"), { onNode: (id, title) => onOptionNode(id, title) });
const decisionGraph = new GraphView($("decision-graph"), $("decision-banner"), { onNode: (id, title, node, event) => onDecisionNode(id, event) });
const graphOptions = new GraphOptions($("labels"), (name) => { store.dispatch({ type: "graph-switch", name }); sendFocus(); });
/** @type {number|undefined} */
let focusTimer;

/** Tell the server what the graph pane shows (file, view, agent filter, state for its decision tree). */
function sendFocus() {
  clearTimeout(focusTimer);
  const state = store.getState();
  if (!state.active) return;
  const cursor = state.graph.states.find((s) => s.id === state.cursorState)?.name ?? null;
  channel.send({ type: "focus", path: state.active, view: state.graphView, agent: state.graphAgent, state: cursor,
    ...GraphOptions.fields(state.graphSwitches) });
}

/** Send the buffer of `path` (EditSender decides when). @param {string} path */
function sendChange(path) {
  const text = pane.text(path);
  if (text != null) channel.send({ type: "change", path, text, version: versionOf(path) });
  // The graph pane's marks (labels written in, graph shown) are of the newest edit only, so
  // they do not pile up.
  performance.clearMarks();
}

// -- files ------------------------------------------------------------------------------------

/**
 * The editor works with LF line ends (CodeMirror normalises them); a CR LF file keeps its line
 * ends on disk because saving converts back (`toDisk`).
 * @param {string} text @returns {{text: string, eol: "\n"|"\r\n"}}
 */
function fromDisk(text) {
  return text.includes("\r\n") ? { text: text.replace(/\r\n/g, "\n"), eol: "\r\n" } : { text, eol: "\n" };
}

/** @param {string} text @param {string} eol */
function toDisk(text, eol) {
  return eol === "\r\n" ? text.replace(/\r?\n/g, "\r\n") : text;
}

/** Open `path` in a tab (restoring an unsaved draft) and show it (unless `show` is false). @param {string} path @param {boolean} [show] */
async function openFile(path, show = true) {
  if (pane.has(path)) { if (show) activate(path); return; }
  let content;
  try {
    content = await http.read(path);
  } catch (error) {
    store.dispatch({ type: "notice", text: `cannot open ${path}: ${/** @type {Error} */ (error).message}` });
    return;
  }
  if (pane.has(path)) { if (show) activate(path); return; }
  const disk = fromDisk(content.text);
  const draft = drafts.load(path);
  const restored = !!draft && draft.text !== disk.text;
  const text = restored ? /** @type {any} */ (draft).text : disk.text;
  if (draft && !restored) drafts.clear(path);
  pane.open(path, text, disk.text);
  store.dispatch({ type: "tab-opened", path, dirty: restored, sha: content.sha256, encoding: content.encoding,
    eol: disk.eol, version: 1 });
  if (restored && draft?.baseSha && draft.baseSha !== content.sha256) {
    store.dispatch({ type: "conflict", path, conflict: { kind: "changed", sha: content.sha256 } });
  }
  if (restored) store.dispatch({ type: "notice", text: `restored unsaved changes of ${path}` });
  channel.send({ type: "open", path, text, version: 1 });
  if (show) activate(path);
  else renderTabs($("tabs"), store.getState(), { activate, close: closeTab });
}

/** @param {string} path */
function activate(path) {
  pane.show(path);
  store.dispatch({ type: "tab-activated", path });
  sendFocus();
  saveLayout();
}

/** @param {string} path */
function closeTab(path) {
  const tab = store.getState().tabs.find((t) => t.path === path);
  if (tab?.dirty && !confirm(`${path} has unsaved changes. Close it anyway? (The draft is kept.)`)) return;
  pane.close(path);
  channel.send({ type: "close", path });
  store.dispatch({ type: "tab-closed", path });
  const active = store.getState().active;
  if (active) activate(active);
  saveLayout();
}

function saveLayout() {
  const state = store.getState();
  drafts.saveLayout({ tabs: state.tabs.map((t) => t.path), active: state.active, graphView: state.graphView,
    agent: state.graphAgent, bottom: state.bottom });
}

/** Save one file; with `force`, overwrite a file that changed on disk. @param {string} path @param {boolean} [force] */
async function save(path, force = false) {
  const tab = store.getState().tabs.find((t) => t.path === path);
  const text = pane.text(path);
  if (!tab || text == null) return false;
  try {
    const result = await http.write(path, toDisk(text, tab.eol), { encoding: tab.encoding, baseSha: force ? null : tab.baseSha });
    pane.markSaved(path, text);
    const stillDirty = pane.text(path) !== text;
    store.dispatch({ type: "saved", path, sha: result.sha256, encoding: result.encoding, dirty: stillDirty });
    if (result.encoding !== tab.encoding) {
      store.dispatch({ type: "notice", text: `${path} saved as ${result.encoding}: ${tab.encoding} cannot hold all its characters` });
    }
    if (!stillDirty) drafts.clear(path);
    window.dispatchEvent(new CustomEvent("xabsl:saved", { detail: { path } }));   // the run view reloads
    if (store.getState().compileOnSave && !store.getState().compiling) {
      const others = store.getState().tabs.filter((t) => t.dirty && t.path !== path);
      if (others.length) store.dispatch({ type: "notice", text: `compile on save skipped: ${others.length} other file(s) unsaved` });
      else compile();
    }
    return true;
  } catch (error) {
    const err = /** @type {Error & {status?: number}} */ (error);
    if (err.status === 409) store.dispatch({ type: "conflict", path, conflict: { kind: "save", sha: null } });
    else store.dispatch({ type: "notice", text: `saving ${path} failed: ${err.message}` });
    return false;
  }
}

async function saveAll() {
  for (const tab of store.getState().tabs) if (tab.dirty) await save(tab.path);
}

/** A file changed on disk: reload a clean buffer, offer reload / keep mine for a dirty one. @param {{path: string, deleted: boolean, sha256: string|null}} event */
async function onDiskChange(event) {
  const tab = store.getState().tabs.find((t) => t.path === event.path);
  if (!tab) {
    store.dispatch({ type: "files", files: (await http.files()).files });
    return;
  }
  if (event.deleted) {
    store.dispatch({ type: "conflict", path: event.path, conflict: { kind: "deleted", sha: null } });
    return;
  }
  if (tab.baseSha === event.sha256) return;
  if (!tab.dirty) {
    await reloadFromDisk(event.path);
    store.dispatch({ type: "notice", text: `${event.path} changed on disk and was reloaded` });
  } else {
    store.dispatch({ type: "conflict", path: event.path, conflict: { kind: "changed", sha: event.sha256 } });
  }
}

/** Show what differs between the disk and the editor. @param {string} path */
async function showDiff(path) {
  const content = await http.read(path);
  const lines = lineDiff(fromDisk(content.text).text, pane.text(path) ?? "");
  store.dispatch({ type: "diff", path, lines: lines && hunks(lines) });
}

/** @param {string} path */
async function reloadFromDisk(path) {
  const content = await http.read(path);
  const disk = fromDisk(content.text);
  pane.replace(path, disk.text);
  drafts.clear(path);
  store.dispatch({ type: "saved", path, sha: content.sha256, encoding: content.encoding, eol: disk.eol, dirty: false });
  store.dispatch({ type: "notice", text: `reloaded ${path}` });
  sender.flush(path);
}

// -- navigation -------------------------------------------------------------------------------

/** @param {{path: string|null, from?: number|null, line?: number, col?: number}} loc @param {boolean} [remember] */
async function jump(loc, remember = true) {
  if (!loc.path) return;
  const here = pane.path ? { path: pane.path, offset: pane.cursor } : null;
  // Spans in an open file were computed from its buffer: their UTF-16 offsets are exact. For a
  // file opened just now they came from the disk text (maybe CR LF): line and column are safer.
  const wasOpen = pane.has(loc.path);
  if (store.getState().active !== loc.path) await openFile(loc.path);
  if (wasOpen && loc.from != null) pane.jump(loc.from);
  else pane.jump(loc.from ?? null, loc.line, loc.col);
  if (remember && here && (here.path !== loc.path || Math.abs(here.offset - pane.cursor) > 0)) {
    store.dispatch({ type: "nav-push", from: here });
  }
}

/** Alt+Left / Alt+Right: back to where a jump started, and forward again. @param {"back"|"forward"} direction */
async function navigate(direction) {
  const { nav } = store.getState();
  const target = direction === "back" ? nav.back[nav.back.length - 1] : nav.forward[0];
  if (!target || !pane.path) return;
  store.dispatch({ type: direction === "back" ? "nav-back" : "nav-forward", from: { path: pane.path, offset: pane.cursor } });
  await jump({ path: target.path, from: target.offset }, false);
}

/**
 * What the graph node `id` stands for: the server's node map of the graphs shown (kind, name, the
 * span a click shows, and for decision-tree nodes the decision record). @param {string} id
 */
function graphNode(id) {
  return store.getState().graph.nodeMap[id];
}

/**
 * A click on a node of the option graph: a state shows its declaration (while "+ Transition"
 * picks, it is the transition's source or target), "any state" the common decision, a called
 * option or basic behavior its definition. @param {string} id @param {string} title
 */
function onStateNode(id, title) {
  const { graph, picking } = store.getState();
  const node = graphNode(id);
  if (!graph.path || !node) return;
  if (node.kind === "option" || node.kind === "behavior") { onOptionNode(id, title); return; }
  if (picking && node.kind === "state") {
    store.dispatch({ type: "picking", picking: picking.source ? null : { source: node.name } });
    if (picking.source) refactorings.addTransition(graph.path, picking.source, node.name);
    return;
  }
  if (node.span) jump(node.span);
}

/**
 * A click on a node of the decision tree shows its source: a condition its expression, a leaf its
 * `goto` / `stay` (a state without decision block: the state). Shift+click on a leaf shows the
 * state it selects instead. @param {string} id @param {MouseEvent} [event]
 */
function onDecisionNode(id, event) {
  const node = graphNode(id);
  const target = node?.decision?.leaf && event?.shiftKey ? node.decision.target_node : null;
  const shown = target ? graphNode(target) : node;
  if (shown?.span) jump(shown.span);
}

/** A click on an option, basic behavior or agent of the call graph shows its definition. @param {string} id @param {string} title */
function onOptionNode(id, title) {
  const span = graphNode(id)?.span;
  if (span) jump(span);
}

// -- refactoring ----------------------------------------------------------------------------------

const refactorings = new Refactorings({
  request: (type, payload) => channel.request(type, payload),
  flush: () => sender.flushAll(),
  openFile,
  discardTab,
  applyEdits: (path, edits) => pane.applyPlanEdits(path, edits),
  text: (path) => pane.text(path),
  writeFile: async (path, text) => { await http.write(path, text); },
  deleteFile: async (path) => { await http.remove(path); },
  refreshFiles: async () => store.dispatch({ type: "files", files: (await http.files()).files }),
  notice: (text) => store.dispatch({ type: "notice", text }),
}, new InlineBox(document.body));

/** F2: rename the option, state, symbol, parameter ... under the cursor everywhere it is named. */
function rename() {
  const path = pane.path;
  if (!path) return;
  const offset = pane.cursor;
  const coords = pane.view.coordsAtPos(offset);
  refactorings.rename(path, offset, coords ? { left: coords.left, top: coords.bottom + 4 } : undefined);
}

/**
 * A quick fix from the Problems list or the squiggle: write the suggested name, or create the
 * missing state. @type {import("./lint.js").FixHandler}
 */
function applyQuickFix(diag, fix) {
  const span = diag.span;
  if (!span?.path) return;
  if (fix.kind === "create-state") { refactorings.addState(span.path, fix.name); return; }
  refactorings.applyEdits([{ path: span.path, line: span.line, col: span.col, length: span.to - span.from, text: fix.text,
    from: span.from, to: span.to, before: "", after: "" }]).then(() => jump(span));
}

/** Closes a tab without asking (its text went elsewhere, or its file is gone). @param {string} path */
function discardTab(path) {
  if (!pane.has(path)) return;
  drafts.clear(path);
  pane.close(path);
  channel.send({ type: "close", path });
  store.dispatch({ type: "tab-closed", path });
  const active = store.getState().active;
  if (active) activate(active);
  saveLayout();
}

/**
 * "+ Transition": the next two clicks on states of the option graph pick source and target; the
 * banner says which is next. @param {import("./state.js").AppState["picking"]} picking
 */
function renderPicking(picking) {
  const text = !picking ? null : picking.source ? `transition from ${picking.source}: now click its target state (Esc cancels)`
    : "new transition: click its source state, then its target (Esc cancels)";
  const banner = $("graph-banner");
  banner.hidden = !text;
  banner.textContent = text ?? "";
  $("add-transition").classList.toggle("active", !!text);
}

// -- compile, documentation, search ------------------------------------------------------------

async function compile() {
  store.dispatch({ type: "compiling", on: true });
  try {
    await saveAll();
  } finally {
    store.dispatch({ type: "compiling", on: false });
  }
  store.dispatch({ type: "output", output: { ok: null, message: "compiling\u2026", written: [] } });
  try {
    const result = await channel.request("compile", {}, 60000);
    store.dispatch({ type: "output", output: { ok: result.ok, message: result.message, written: result.written ?? [] } });
  } catch (error) {
    store.dispatch({ type: "output", output: { ok: false, message: String(/** @type {Error} */ (error).message), written: [] } });
  }
}

async function refreshDoc() {
  const { graph, doc } = store.getState();
  const option = graph.option;
  if (!option) { store.dispatch({ type: "doc", doc: { option: null, html: null, message: "No option in this file." } }); return; }
  try {
    const result = await channel.request("doc", { option });
    store.dispatch({ type: "doc", doc: { option, html: result.available ? result.html : null,
      message: result.available ? "" : result.message } });
  } catch (error) {
    store.dispatch({ type: "doc", doc: { ...doc, message: String(/** @type {Error} */ (error).message) } });
  }
}

/** @param {string} query @param {boolean} regex @param {boolean} caseSensitive */
async function search(query, regex, caseSensitive) {
  sender.flushAll();
  store.dispatch({ type: "search", search: { query, regex, case: caseSensitive, note: "searching\u2026", matches: [] } });
  try {
    const result = await channel.request("search", { query, regex, case: caseSensitive });
    const note = result.error ?? `${result.matches.length}${result.truncated ? "+" : ""} match(es)`;
    store.dispatch({ type: "search", search: { matches: result.matches, note } });
  } catch (error) {
    store.dispatch({ type: "search", search: { note: String(/** @type {Error} */ (error).message) } });
  }
}

// -- rendering --------------------------------------------------------------------------------

/** @param {import("./state.js").AppState} state @param {import("./state.js").AppState} prev */
function render(state, prev) {
  // Tabs change with every keystroke (their version); the views only care about these fields.
  const tabsChanged = tabsKey(state.tabs) !== tabsKey(prev.tabs);
  if (state.files !== prev.files || state.diagnostics !== prev.diagnostics || state.active !== prev.active || tabsChanged
    || state.compilation !== prev.compilation) {
    renderTree($("tree"), state, { open: openFile, rename: (path) => refactorings.moveFile(path),
      remove: (path) => refactorings.deleteFile(path) });
  }
  if (state.picking !== prev.picking) renderPicking(state.picking);
  if (tabsChanged || state.active !== prev.active) {
    renderTabs($("tabs"), state, { activate, close: closeTab });
    renderConflict(state);
    document.title = `${state.tabs.some((t) => t.dirty) ? "\u25cf " : ""}${state.project?.name ?? "xabsl"} \u2014 xabsl`;
  }
  if (state.diagnostics !== prev.diagnostics || state.analysisAvailable !== prev.analysisAvailable) {
    renderProblems($("panel-problems"), state, { jump, fix: applyQuickFix });
    const errors = state.diagnostics.filter((d) => d.severity === "error").length;
    $("problem-count").textContent = `${errors} \u2716 ${state.diagnostics.length - errors} \u26a0`;
  }
  if (state.references !== prev.references) renderLocations($("panel-references"), state.references, "No references.", { jump });
  if (state.search !== prev.search) {
    renderLocations($("panel-search"), state.search.matches, state.search.note || "Search the project (Ctrl+Shift+F).", { jump });
    $("search-note").textContent = state.search.note;
  }
  if (state.output !== prev.output) renderOutput($("panel-output"), state.output);
  if (state.diff !== prev.diff) renderDiff($("panel-diff"), state.diff);
  if (state.bottom !== prev.bottom) {
    for (const el of document.querySelectorAll("[data-panel]")) {
      const panel = /** @type {HTMLElement} */ (el);
      const name = panel.dataset.panel;
      panel.classList.toggle("active", name === state.bottom);
      $(`panel-${name}`).hidden = name !== state.bottom;
    }
  }
  if (state.graph !== prev.graph || state.graphView !== prev.graphView || state.graphLabels !== prev.graphLabels) renderGraphs(state, prev);
  if (state.cursorState !== prev.cursorState || state.graph !== prev.graph) optionGraph.highlight(state.cursorState);
  if (state.graph !== prev.graph || state.cursorState !== prev.cursorState || state.active !== prev.active || state.options !== prev.options) {
    renderOutline($("outline"), state, { jump });
    renderBreadcrumbs($("breadcrumbs"), state, { jump });
  }
  if (state.cursorState !== prev.cursorState && state.graphView === "decision") {
    clearTimeout(focusTimer);
    focusTimer = window.setTimeout(sendFocus, 80);
  }
  if (state.agents !== prev.agents || state.graphAgent !== prev.graphAgent) renderAgentFilter(state);
  if (state.doc !== prev.doc) renderDoc(state);
  if (state.graphSwitches !== prev.graphSwitches) graphOptions.render(state.graphSwitches);
  if (state.compileOnSave !== prev.compileOnSave) /** @type {HTMLInputElement} */ ($("compile-on-save")).checked = state.compileOnSave;
  if (state.connection !== prev.connection || state.notice !== prev.notice || state.analysisAvailable !== prev.analysisAvailable) {
    $("connection").textContent = state.connection === "open" ? "" : state.connection === "connecting" ? "connecting\u2026"
      : "offline: reconnecting\u2026 (edits are kept here)";
    $("connection").className = `connection ${state.connection}`;
    document.body.classList.toggle("offline", state.connection === "offline");
    $("notice").textContent = state.analysisAvailable ? state.notice : "the analysis service is not available: editing only";
  }
}

/** @param {import("./state.js").Tab[]} tabs */
function tabsKey(tabs) {
  return tabs.map((t) => `${t.path}\u0000${t.dirty}\u0000${t.conflict?.kind ?? ""}`).join("\u0001");
}

/** @param {import("./state.js").AppState} state @param {import("./state.js").AppState} prev */
function renderGraphs(state, prev) {
  const view = state.graphView;
  for (const el of document.querySelectorAll("[data-view]")) {
    const button = /** @type {HTMLElement} */ (el);
    button.classList.toggle("active", button.dataset.view === view);
  }
  $("option-view").hidden = view !== "option";
  $("agents-view").hidden = view !== "agents";
  $("decision-view").hidden = view !== "decision";
  $("doc-view").hidden = view !== "doc";
  $("agent-filter").hidden = view !== "agents";
  const g = state.graph;
  // asked once a layout is done: typing may have gone on meanwhile
  const current = () => ofNewestText(g.path, g.version);
  $("graph-title").textContent = g.option ? `option ${g.option}` : "";
  if (view === "option") {
    const message = g.ok || !g.dot ? (g.ok ? "" : g.error ?? "")
      : g.recovered ? `${g.error ?? "errors"}: drawn from what the parser recovered`
        : `${g.error ?? "errors"}: showing the last good graph`;
    optionGraph.show(g.dot, { stale: !g.ok && !!g.dot && !g.recovered, message: g.dot || !g.error ? message : g.error,
      states: g.states.length, labels: state.graphLabels, superseded: g.superseded, current });
    $("labels").classList.toggle("active", state.graphLabels);
  } else if (view === "agents") {
    callGraph.show(g.callDot, { message: g.callDot ? "" : "no call graph yet", superseded: g.superseded, current });
  } else if (view === "decision") {
    const message = g.decisionDot ? (g.ok ? "" : g.recovered ? `${g.error ?? "errors"}: drawn from what the parser recovered`
      : `${g.error ?? "errors"}: showing the last good tree`)
      : g.ok || g.recovered ? "Put the cursor into a state to see its decision tree." : g.error ?? "";
    decisionGraph.show(g.decisionDot, { stale: !g.ok && !!g.decisionDot && !g.recovered, message, labels: true,
      superseded: g.superseded, current });
    $("graph-title").textContent = g.decisionState ? `option ${g.option}, state ${g.decisionState}` : $("graph-title").textContent;
  } else if (view === "doc" && (prev.graphView !== "doc" || g.option !== prev.graph.option || (g.ok && g.version !== prev.graph.version))) {
    refreshDoc();
  }
}

/** @param {import("./state.js").AppState} state */
function renderAgentFilter(state) {
  const select = /** @type {HTMLSelectElement} */ ($("agent-filter"));
  select.replaceChildren(h("option", { value: "" }, "all agents"),
    ...state.agents.map((a) => h("option", { value: a.name, selected: a.name === state.graphAgent }, a.title || a.name)));
}

/** Save the shown graph as SVG (with its source path and version in <metadata>) or as DOT. @param {"svg"|"dot"} format */
function exportGraph(format) {
  const state = store.getState();
  const view = state.graphView === "agents" ? callGraph : state.graphView === "decision" ? decisionGraph : optionGraph;
  const tab = state.tabs.find((t) => t.path === state.active);
  const name = state.graphView === "agents" ? "call_graph" : state.graphView === "decision"
    ? `${state.graph.option}_${state.graph.decisionState}` : state.graph.option ?? "graph";
  const text = format === "dot" ? view.dot
    : view.svgDocument({ source: state.active ?? "", version: String(tab?.version ?? ""), project: state.project?.name ?? "",
      saved: tab?.dirty ? "no (unsaved changes)" : "yes" });
  if (!text) return;
  const url = URL.createObjectURL(new Blob([text], { type: format === "dot" ? "text/vnd.graphviz" : "image/svg+xml" }));
  const link = h("a", { href: url, download: `${name}.${format}` });
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** @param {import("./state.js").AppState} state */
function renderDoc(state) {
  const frame = /** @type {HTMLIFrameElement} */ ($("doc-frame"));
  if (state.doc.html) {
    frame.hidden = false;
    if (frame.srcdoc !== state.doc.html) frame.srcdoc = state.doc.html;
    $("doc-message").textContent = "";
  } else {
    frame.hidden = true;
    $("doc-message").textContent = state.doc.message || "Documentation preview not available.";
  }
}

/** @param {import("./state.js").AppState} state */
function renderConflict(state) {
  const bar = $("conflict-bar");
  const tab = state.tabs.find((t) => t.path === state.active);
  const conflict = tab?.conflict;
  if (!tab || !conflict) { bar.hidden = true; bar.replaceChildren(); return; }
  const path = tab.path;
  const text = conflict.kind === "deleted" ? `${path} was deleted on disk.`
    : conflict.kind === "save" ? `${path} changed on disk since you opened it; saving would overwrite it.`
    : `${path} changed on disk.`;
  bar.hidden = false;
  bar.replaceChildren(...[h("span", {}, text),
    conflict.kind !== "deleted" ? h("button", { class: "reload", onclick: () => reloadFromDisk(path) }, "Reload") : null,
    h("button", { class: "keep", onclick: () => store.dispatch({ type: "keep-mine", path }) }, "Keep mine"),
    conflict.kind !== "deleted" ? h("button", { class: "diff", onclick: () => showDiff(path) }, "Diff") : null,
    conflict.kind === "deleted" ? h("button", { class: "close", onclick: () => { drafts.clear(path); store.dispatch({ type: "edited", path, dirty: false, version: tab.version }); closeTab(path); } }, "Close") : null,
    conflict.kind === "save" ? h("button", { class: "overwrite", onclick: () => save(path, true) }, "Overwrite") : null,
  ].filter((el) => el !== null));
}

// -- start ------------------------------------------------------------------------------------

/** Links of the documentation preview: `data-ref="option:NAME"` opens that option's source. */
function bindDocLinks() {
  const frame = /** @type {HTMLIFrameElement} */ ($("doc-frame"));
  frame.addEventListener("load", () => {
    frame.contentDocument?.addEventListener("click", (event) => {
      const link = /** @type {Element} */ (event.target).closest?.("a[data-ref]");
      if (!link) return;
      event.preventDefault();
      const [kind, name] = (link.getAttribute("data-ref") ?? "").split(":");
      const span = kind === "option" ? store.getState().options[name] : null;
      if (span) jump(span);
      else store.dispatch({ type: "notice", text: `${kind} ${name}` });
    });
  });
}

function bindChrome() {
  bindDocLinks();
  // The run view (js/run/) reveals source places (a breakpoint hit) and asks to save all (Apply).
  window.addEventListener("xabsl:reveal", (event) => jump(/** @type {CustomEvent} */ (event).detail));
  window.addEventListener("xabsl:save-all", () => saveAll());
  $("save").addEventListener("click", () => { const a = store.getState().active; if (a) save(a); });
  $("compile").addEventListener("click", () => compile());
  const onSave = /** @type {HTMLInputElement} */ ($("compile-on-save"));
  store.dispatch({ type: "compile-on-save", on: localStorage.getItem("xabsl-ide:compile-on-save") === "1" });
  onSave.addEventListener("change", () => {
    store.dispatch({ type: "compile-on-save", on: onSave.checked });
    localStorage.setItem("xabsl-ide:compile-on-save", onSave.checked ? "1" : "0");
  });
  const shownGraph = () => {
    const view = store.getState().graphView;
    return view === "agents" ? callGraph : view === "decision" ? decisionGraph : optionGraph;
  };
  $("graph-find").addEventListener("input", (event) => {
    const text = /** @type {HTMLInputElement} */ (event.target).value;
    const count = shownGraph().find(text);
    store.dispatch({ type: "notice", text: text ? `${count} node(s) match "${text}"` : "" });
  });
  installFormatCommand($("compile"), { pane, request: (type, payload) => channel.request(type, payload),
    notice: (text) => store.dispatch({ type: "notice", text }) });
  $("add-state").addEventListener("click", () => { const a = store.getState().active; if (a) refactorings.addState(a); });
  $("add-transition").addEventListener("click", () => {
    store.dispatch({ type: "picking", picking: store.getState().picking ? null : { source: null } });
  });
  $("new-option").addEventListener("click", () => refactorings.newOption());
  $("export-svg").addEventListener("click", () => exportGraph("svg"));
  $("export-dot").addEventListener("click", () => exportGraph("dot"));
  $("agent-filter").addEventListener("change", (event) => {
    store.dispatch({ type: "graph-agent", agent: /** @type {HTMLSelectElement} */ (event.target).value || null });
    sendFocus();
    saveLayout();
  });
  $("zoom-in").addEventListener("click", () => shownGraph().zoom(1.25));
  $("zoom-out").addEventListener("click", () => shownGraph().zoom(1 / 1.25));
  $("zoom-fit").addEventListener("click", () => shownGraph().fit());
  $("labels").addEventListener("click", () => store.dispatch({ type: "graph-labels", on: !store.getState().graphLabels }));
  for (const el of document.querySelectorAll("[data-view]")) {
    el.addEventListener("click", () => {
      const view = /** @type {HTMLElement} */ (el).dataset.view;
      store.dispatch({ type: "graph-view", view });
      sendFocus();
      saveLayout();
    });
  }
  for (const el of document.querySelectorAll("[data-panel]")) {
    el.addEventListener("click", () => {
      store.dispatch({ type: "bottom", panel: /** @type {HTMLElement} */ (el).dataset.panel });
      saveLayout();
    });
  }
  const form = /** @type {HTMLFormElement} */ ($("search-form"));
  form.addEventListener("submit", (event) => {
    event.preventDefault();
    const query = /** @type {HTMLInputElement} */ ($("search-query")).value;
    search(query, /** @type {HTMLInputElement} */ ($("search-regex")).checked, /** @type {HTMLInputElement} */ ($("search-case")).checked);
  });
  window.addEventListener("keydown", (event) => {
    const mod = event.ctrlKey || event.metaKey;
    if (mod && event.key.toLowerCase() === "s") { event.preventDefault(); const a = store.getState().active; if (a) save(a); }
    else if (mod && event.key.toLowerCase() === "b") { event.preventDefault(); compile(); }
    else if (mod && event.shiftKey && event.key.toLowerCase() === "f") { event.preventDefault(); $("search-query").focus(); }
    else if (event.key === "F2" && pane.view.hasFocus) { event.preventDefault(); rename(); }
    else if (event.key === "Escape" && store.getState().picking) store.dispatch({ type: "picking", picking: null });
    else if (event.altKey && event.key === "ArrowLeft" && store.getState().nav.back.length) {
      event.preventDefault(); event.stopPropagation(); navigate("back");
    } else if (event.altKey && event.key === "ArrowRight" && store.getState().nav.forward.length) {
      event.preventDefault(); event.stopPropagation(); navigate("forward");
    }
  }, true); // capture: before CodeMirror's own Alt+arrow bindings
  window.addEventListener("beforeunload", (event) => {
    drafts.flush();
    sender.flushAll();
  });
}

async function start() {
  store.subscribe(render);
  bindChrome();
  render(store.getState(), { ...initialState, files: [], tabs: [], diagnostics: [], bottom: "output", graph: { ...initialState.graph }, doc: { ...initialState.doc }, connection: "offline" });
  const project = await http.project();
  store.dispatch({ type: "project", project });
  $("project-name").textContent = project.name;
  drafts.useProject(project.key);
  store.dispatch({ type: "files", files: (await http.files()).files });
  const layout = drafts.loadLayout();
  if (layout.graphView) store.dispatch({ type: "graph-view", view: layout.graphView });
  if (layout.agent) store.dispatch({ type: "graph-agent", agent: layout.agent });
  if (layout.bottom) store.dispatch({ type: "bottom", panel: layout.bottom });
  const known = new Set(store.getState().files.map((f) => f.path));
  const tabs = layout.tabs.filter((p) => known.has(p));
  if (!tabs.length) tabs.push(project.agents);
  for (const path of tabs) await openFile(path);
  const active = layout.active && tabs.includes(layout.active) ? layout.active : tabs[tabs.length - 1];
  if (active) activate(active);
  document.body.dataset.ready = "true";
}

start();
// For tests and the latency bench: read-only access to the store and the editor view.
Object.defineProperty(window, "xabslIde", { value: Object.freeze({ store, pane, optionGraph, callGraph, decisionGraph }) });
