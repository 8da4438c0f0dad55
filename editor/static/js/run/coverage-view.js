// @ts-check
// Coverage on the option graph: while it is on, each state node is filled by how often it was
// active in the run (white: never, deep red: the most), each transition edge drawn by how often
// it was taken (thick: often, dashed grey: never), and the states never visited are listed.
// The counts are the live run's, refreshed every second, or a coverage file's (`show`: the
// scenario runs of `xabsl test --coverage`, which do not change). Both are one entry of a
// coverage file (docs/scenarios.md). Styles only (a CSS variable and data attributes), so the
// graph is not laid out again.
import { h } from "../dom.js";
import { idsByName } from "./graph-nodes.js";

const REFRESH_MS = 1000;

/** @param {number} share 0..1 */
function heat(share) {
  const r = 255, g = Math.round(255 - 170 * share), b = Math.round(255 - 190 * share);
  return `rgb(${r}, ${g}, ${b})`;
}

export class CoverageView {
  /**
   * @param {HTMLElement} list where the never-visited states go
   * @param {HTMLElement} optionGraph
   * @param {{report: () => Promise<any>, shownOption: () => string|null, reveal: (option: string, state: string) => void,
   *          nodes: () => import("./graph-nodes.js").NodeMap}} handlers
   */
  constructor(list, optionGraph, handlers) {
    this.list = list;
    this.optionGraph = optionGraph;
    this.handlers = handlers;
    this.on = false;
    /** @type {any} */
    this.report = null;
    /** @type {any} a coverage file's entry that is shown instead of the live run's counts */
    this.loaded = null;
    /** @type {number|undefined} */
    this._timer = undefined;
    new MutationObserver(() => this._paint()).observe(optionGraph, { childList: true });
  }

  /** @param {boolean} on */
  async toggle(on) {
    this.on = on;
    this.loaded = null;
    clearInterval(this._timer);
    this.optionGraph.classList.toggle("run-coverage", on);
    if (!on) { this._clear(); this.list.replaceChildren(); return; }
    await this.refresh();
    this._timer = window.setInterval(() => this.refresh(), REFRESH_MS);
  }

  /** Show a coverage file's entry (the reply of `coverage_file`) until coverage is switched off. @param {any} report */
  show(report) {
    this.on = true;
    this.loaded = this.report = report;
    clearInterval(this._timer);
    this.optionGraph.classList.add("run-coverage");
    this._paint();
    this._renderNever();
  }

  async refresh() {
    if (!this.on || this.loaded) return;
    const report = await this.handlers.report();
    if (!report || !this.on || this.loaded) return;
    this.report = report;
    this._paint();
    this._renderNever();
  }

  _clear() {
    this.optionGraph.querySelectorAll("g.node[data-visits], g.edge[data-taken]").forEach((el) => {
      /** @type {HTMLElement} */ (el).style.removeProperty("--heat");
      el.removeAttribute("data-visits");
      el.removeAttribute("data-taken");
    });
  }

  _paint() {
    if (!this.on || !this.report) return;
    const option = this.handlers.shownOption();
    const data = option ? this.report.options[option] : null;
    if (!data) { this._clear(); return; }
    const counts = /** @type {Record<string, number>} */ (data.states);
    const most = Math.max(1, ...Object.values(counts));
    const states = idsByName(this.handlers.nodes(), "state");
    for (const [state, n] of Object.entries(counts)) {
      const id = states.get(state);
      const node = id === undefined ? null : /** @type {HTMLElement|null} */ (this.optionGraph.querySelector(`g.node[id="${CSS.escape(id)}"]`));
      if (!node) continue;
      node.dataset.visits = String(n);
      node.style.setProperty("--heat", n ? heat(Math.log1p(n) / Math.log1p(most)) : "#ffffff");
      node.querySelector("title")?.replaceChildren(`${state}: active in ${n} robot frames`);
    }
    // times each transition was taken, and each state entered by one (what an edge from "any state" shows)
    /** @type {Map<string, number>} */
    const pairs = new Map();
    /** @type {Map<string, number>} */
    const into = new Map();
    for (const [from, to, n] of /** @type {[string, string, number][]} */ (data.transitions)) {
      pairs.set(`${from}\u0000${to}`, n);
      into.set(to, (into.get(to) ?? 0) + n);
    }
    /** @type {Map<string, number>} edge id -> times taken */
    const taken = new Map();
    for (const [id, node] of Object.entries(this.handlers.nodes())) {
      if (node.kind !== "transition" || !node.target) continue;
      const n = node.name ? pairs.get(`${node.name}\u0000${node.target}`) : into.get(node.target);
      if (n !== undefined) taken.set(id, n);
    }
    const edges = this.optionGraph.querySelectorAll("g.edge");
    const top = Math.max(1, ...taken.values());
    for (const edge of edges) {
      const n = taken.get(edge.id) ?? 0;
      /** @type {HTMLElement} */ (edge).dataset.taken = String(n);
      /** @type {HTMLElement} */ (edge).style.setProperty("--taken-width", `${1 + 3 * Math.log1p(n) / Math.log1p(top)}px`);
    }
  }

  _renderNever() {
    const r = this.report;
    const never = /** @type {[string, string][]} */ (r.never);
    const where = this.loaded ? ` of ${r.runs} run${r.runs === 1 ? "" : "s"} in ${r.file} (team ${r.team})` : "";
    this.list.replaceChildren(h("div", { class: "coverage-summary" },
      `${never.length} state(s) never visited in ${r.frames} frames${where}`),
    ...never.map(([option, state]) => h("div", { class: "coverage-never", dataset: { option, state },
      onclick: () => this.handlers.reveal(option, state) }, `${option}: ${state}`)));
  }
}
