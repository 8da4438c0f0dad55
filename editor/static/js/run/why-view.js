// @ts-check
// "Why" in the run view: the decision-tree path that fired for the selected robot and option,
// as a list (each condition with its value and the values it read) and on the decision-tree
// graph, when that shows the tree of the state the decision ran in: the conditions on the path
// get `sim-why-true` / `sim-why-false`, the leaf that fired `sim-why-leaf`, the edges taken
// `sim-why-path`. Classes only: the graph is not laid out again.
import { h } from "../dom.js";

export class WhyView {
  /** @param {HTMLElement} root @param {HTMLElement} decisionGraph */
  constructor(root, decisionGraph) {
    this.root = root;
    this.graph = decisionGraph;
    /** @type {any} */
    this.why = null;
    this._key = "";
    new MutationObserver(() => { this._key = ""; this._paint(); }).observe(decisionGraph, { childList: true });
  }

  /** @param {string|null} option the option asked about @param {any} why the server's path, or null */
  show(option, why) {
    this.why = why;
    const key = JSON.stringify([option, why]);
    if (key === this._key) return;
    this._key = key;
    if (!option) { this.root.replaceChildren(h("div", { class: "empty" }, "Click an option of the tree to see why it decided.")); }
    else if (!why) { this.root.replaceChildren(h("div", { class: "empty" }, `${option} did not run in this frame.`)); }
    else {
      this.root.replaceChildren(
        h("div", { class: "why-head" }, `${why.option}: in ${why.state}, the tree chose ${why.target}`
          + (why.chosen !== why.target ? ` (entered ${why.chosen})` : "")),
        ...why.steps.map((/** @type {any} */ step) => h("div", { class: `why-step ${step.value ? "yes" : "no"}`, dataset: { node: step.node } },
          h("span", { class: "why-value" }, step.value ? "\u2713" : "\u2717"),
          h("span", { class: "why-condition", title: step.description }, step.condition),
          h("span", { class: "why-reads" }, Object.entries(step.reads).map(([k, v]) => `${k} = ${v ?? "?"}`).join(", ")))),
        h("div", { class: "why-leaf" }, `\u2192 ${why.target}`));
    }
    this._paint();
  }

  _paint() {
    for (const cls of ["sim-why-true", "sim-why-false", "sim-why-leaf", "sim-why-path"]) {
      this.graph.querySelectorAll(`.${cls}`).forEach((el) => el.classList.remove(cls));
    }
    const why = this.why;
    const shown = this.graph.querySelector("svg g.graph")?.id;
    if (!why || shown !== why.graph) return;   // the graph shows another state's tree
    /** @param {string} id */
    const node = (id) => this.graph.querySelector(`g.node[id="${CSS.escape(id)}"]`);
    why.steps.forEach((/** @type {any} */ step) => node(step.node)?.classList.add(step.value ? "sim-why-true" : "sim-why-false"));
    node(why.leaf)?.classList.add("sim-why-leaf");
    for (const id of why.edges) this.graph.querySelector(`g.edge[id="${CSS.escape(id)}"]`)?.classList.add("sim-why-path");
  }
}
