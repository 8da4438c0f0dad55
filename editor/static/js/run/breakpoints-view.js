// @ts-check
// Breakpoints of the run view: a list with a form to add one (on entering a state, on a
// transition from one state to another, or on a condition in XABSL syntax becoming true, which
// the server checks with the front end and answers with diagnostics by column) and a right-click
// on a state of the option graph, which
// toggles "on entering" for it. They are kept in localStorage, so they survive a reload of the
// page, and sent to the server with every new run, so they survive a reload of the behavior; the
// server's status of each (resolved or not, and why) is shown beside it.
import { h } from "../dom.js";

/** @typedef {{id: string, kind: "enter"|"transition"|"condition", option?: string, state?: string, source?: string|null, condition?: string}} Breakpoint */

const STORAGE_KEY = "xabsl-run:breakpoints";

export class BreakpointsView {
  /**
   * @param {HTMLElement} root @param {HTMLElement} optionGraph
   * @param {{onChange: (items: Breakpoint[]) => void, shownOption: () => string|null,
   *          nodes: () => import("./graph-nodes.js").NodeMap}} handlers
   */
  constructor(root, optionGraph, handlers) {
    this.root = root;
    this.handlers = handlers;
    /** @type {Breakpoint[]} */
    this.items = [];
    try { this.items = JSON.parse(localStorage.getItem(STORAGE_KEY) ?? "[]"); } catch { this.items = []; }
    /** @type {Record<string, {ok: boolean, message: string, problems?: {message: string, col: number}[]}>} */
    this.status = {};
    /** @type {{options: string[], states: string[][]}|null} */
    this.table = null;
    this.kind = /** @type {HTMLSelectElement} */ (h("select", { "aria-label": "breakpoint kind", "data-testid": "bp-kind" },
      h("option", { value: "enter" }, "entering"), h("option", { value: "transition" }, "transition"),
      h("option", { value: "condition" }, "condition")));
    this.condition = /** @type {HTMLInputElement} */ (h("input", { type: "text", class: "bp-condition", hidden: true,
      placeholder: "ball.distance < 300 && game.state == playing", "aria-label": "condition", "data-testid": "bp-condition" }));
    this.condition.addEventListener("keydown", (e) => { if (e.key === "Enter") this._addFromForm(); });
    this.option = /** @type {HTMLSelectElement} */ (h("select", { "aria-label": "option", "data-testid": "bp-option" }));
    this.source = /** @type {HTMLSelectElement} */ (h("select", { "aria-label": "from state", "data-testid": "bp-source", hidden: true }));
    this.state = /** @type {HTMLSelectElement} */ (h("select", { "aria-label": "state", "data-testid": "bp-state" }));
    this.kind.addEventListener("change", () => {
      const kind = this.kind.value;
      this.source.hidden = kind !== "transition";
      for (const el of [this.option, this.state, this.arrow]) el.hidden = kind === "condition";
      this.condition.hidden = kind !== "condition";
    });
    this.option.addEventListener("change", () => this._fillStates());
    this.list = h("div", { class: "bp-list", "data-testid": "bp-list" });
    this.arrow = h("span", {}, "\u2192");
    root.replaceChildren(h("div", { class: "bp-form" }, this.kind, this.option, this.source, this.arrow, this.state, this.condition,
      h("button", { "data-testid": "bp-add", onclick: () => this._addFromForm() }, "Add")), this.list);
    optionGraph.addEventListener("contextmenu", (event) => {
      const node = /** @type {Element} */ (event.target).closest?.("g.node");
      const state = node ? handlers.nodes()[node.id] : undefined;
      const option = handlers.shownOption();
      if (state?.kind !== "state" || !option) return;
      event.preventDefault();
      this.toggleEnter(option, state.name);
    });
    this._render();
  }

  /** The behavior of the selected team: its options and states fill the form. @param {{options: string[], states: string[][]}} table */
  setTable(table) {
    this.table = table;
    const chosen = this.option.value;
    this.option.replaceChildren(...table.options.map((o) => h("option", { value: o }, o)));
    if (table.options.includes(chosen)) this.option.value = chosen;
    this._fillStates();
  }

  _fillStates() {
    const o = this.table?.options.indexOf(this.option.value) ?? -1;
    const states = o >= 0 ? /** @type {any} */ (this.table).states[o] : [];
    for (const select of [this.source, this.state]) select.replaceChildren(...states.map((/** @type {string} */ s) => h("option", { value: s }, s)));
  }

  _addFromForm() {
    if (this.kind.value === "condition") {
      const text = this.condition.value.trim();
      if (text) this.add({ id: "", kind: "condition", condition: text });
      return;
    }
    if (!this.option.value || !this.state.value) return;
    const kind = /** @type {"enter"|"transition"} */ (this.kind.value);
    this.add({ id: "", kind, option: this.option.value, state: this.state.value,
      source: kind === "transition" ? this.source.value : null });
  }

  /** @param {Breakpoint} bp */
  add(bp) {
    const same = (/** @type {Breakpoint} */ b) => b.kind === bp.kind && b.option === bp.option && b.state === bp.state
      && (b.source ?? null) === (bp.source ?? null) && (b.condition ?? null) === (bp.condition ?? null);
    if (this.items.some(same)) return;
    this.items = [...this.items, { ...bp, id: bp.id || `bp${Date.now().toString(36)}${this.items.length}` }];
    this._changed();
  }

  /** @param {string} option @param {string} state */
  toggleEnter(option, state) {
    const found = this.items.find((b) => b.kind === "enter" && b.option === option && b.state === state);
    if (found) this.remove(found.id);
    else this.add({ id: "", kind: "enter", option, state });
  }

  /** @param {string} id */
  remove(id) {
    this.items = this.items.filter((b) => b.id !== id);
    this._changed();
  }

  /** The server's status of each breakpoint. @param {{id: string, ok: boolean, message: string, problems?: {message: string, col: number}[]}[]} statuses */
  setStatus(statuses) {
    this.status = Object.fromEntries(statuses.map((s) => [s.id, s]));
    this._render();
  }

  /** Mark the breakpoint that paused the game. @param {string|null} id */
  markHit(id) {
    this.list.querySelectorAll(".bp.hit").forEach((el) => el.classList.remove("hit"));
    if (id) this.list.querySelector(`.bp[data-id="${CSS.escape(id)}"]`)?.classList.add("hit");
  }

  _changed() {
    localStorage.setItem(STORAGE_KEY, JSON.stringify(this.items));
    this._render();
    this.handlers.onChange(this.items);
  }

  _render() {
    this.list.replaceChildren(...this.items.map((b) => {
      const status = this.status[b.id];
      const what = b.kind === "enter" ? `${b.option}: entering ${b.state}`
        : b.kind === "transition" ? `${b.option}: ${b.source} \u2192 ${b.state}` : `when ${b.condition}`;
      const problems = status?.problems?.length ? status.problems.map((p) => `col ${p.col}: ${p.message}`).join("; ") : status?.message;
      return h("div", { class: `bp${status && !status.ok ? " unresolved" : ""}`, dataset: { id: b.id },
        title: problems ?? "" },
      h("span", { class: "bp-dot" }, "\u25cf"), h("span", { class: "bp-what" }, what),
      status && !status.ok ? h("span", { class: "bp-problem" }, problems ?? "") : null,
      h("button", { class: "bp-remove", title: "remove", onclick: () => this.remove(b.id) }, "\u00d7"));
    }));
  }
}
