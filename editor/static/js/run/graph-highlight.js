// @ts-check
// The running game on the IDE's graphs: the class `sim-active` on the node of the active state in
// the option graph (when the shown option is on the selected robot's active path) and on every
// option of that path in the call graph. Only classes change, so a graph is never laid out again
// to highlight; a graph drawn anew (another option, an edit) is highlighted again by itself.
// With `follow` on, the pane scrolls the active node into view when it changes. Nodes are found
// by what they stand for in the IDE's node map (`nodes`).
import { idsByName } from "./graph-nodes.js";

export class GraphHighlight {
  /**
   * @param {HTMLElement} optionGraph @param {HTMLElement} callGraph
   * @param {() => import("./graph-nodes.js").NodeMap} nodes the node map of the graphs shown
   */
  constructor(optionGraph, callGraph, nodes) {
    this.optionGraph = optionGraph;
    this.callGraph = callGraph;
    this.nodes = nodes;
    /** @type {[string, string][]} [option, state] in pre-order */
    this.path = [];
    this.follow = false;
    this._key = "";
    const again = () => { this._key = ""; this._apply(); };
    for (const el of [optionGraph, callGraph]) new MutationObserver(again).observe(el, { childList: true });
  }

  /** @param {[string, string][]} path */
  set(path) {
    this.path = path;
    this._apply();
  }

  /** The option the option graph shows (Graphviz writes the graph's id on its top group). */
  shownOption() {
    const node = this.nodes()[this.optionGraph.querySelector("svg g.graph")?.id ?? ""];
    return node?.kind === "option_graph" ? node.name : null;
  }

  _apply() {
    const shown = this.shownOption();
    const state = this.path.find(([option]) => option === shown)?.[1] ?? null;
    const nodes = this.nodes();
    const stateId = state !== null ? idsByName(nodes, "state").get(state) : undefined;
    const options = idsByName(nodes, "option");
    const optionIds = this.path.map(([option]) => options.get(option)).filter((id) => id !== undefined);
    // the ids, not the names: a node map that learns the call graph's nodes lights them
    const key = `${shown}|${stateId}|${optionIds.join(",")}`;
    if (key === this._key) return;
    this._key = key;
    for (const el of [this.optionGraph, this.callGraph]) {
      el.querySelectorAll(".sim-active").forEach((n) => n.classList.remove("sim-active"));
    }
    if (stateId !== undefined) {
      const node = this.optionGraph.querySelector(`g.node[id="${CSS.escape(stateId)}"]`);
      node?.classList.add("sim-active");
      if (node && this.follow) node.scrollIntoView({ block: "nearest", inline: "nearest" });
    }
    for (const id of optionIds) this.callGraph.querySelector(`g.node[id="${CSS.escape(/** @type {string} */ (id))}"]`)?.classList.add("sim-active");
  }
}
