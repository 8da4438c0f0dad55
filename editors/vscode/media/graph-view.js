// @ts-check
// The option-graph webview: lays out the DOT it is sent with @viz-js/viz (Graphviz in WASM), keeps
// the last good graph dimmed with a banner while the option has errors, marks the state under the
// cursor, and asks the extension to show a state's declaration when its node is clicked.

/** @typedef {{line: number, character: number}} Position */
/** @typedef {{name: string, id: string, uri: string, range: {start: Position, end: Position}}} StateJson */
/** @typedef {{ok: boolean, option?: string, dot?: string, error?: string, current_state?: string|null,
 *   states?: StateJson[]}} Graph */

// @ts-ignore: provided by the webview host
const host = acquireVsCodeApi();
const graphElement = /** @type {HTMLElement} */ (document.getElementById("graph"));
const banner = /** @type {HTMLElement} */ (document.getElementById("banner"));
const vizReady = import(document.body.dataset.viz ?? "").then((module) => module.instance());
let lastDot = "";

/** @param {Graph} graph */
async function show(graph) {
  if (!graph.ok || !graph.dot) {
    banner.textContent = graph.error ?? "no graph";
    banner.hidden = false;
    graphElement.classList.toggle("stale", graphElement.querySelector("svg") !== null);
    return;
  }
  banner.hidden = true;
  graphElement.classList.remove("stale");
  if (graph.dot !== lastDot) {
    const viz = await vizReady;
    const svg = viz.renderSVGElement(graph.dot);
    graphElement.replaceChildren(svg);
    lastDot = graph.dot;
  }
  const states = new Map((graph.states ?? []).map((s) => [s.id, s]));
  for (const node of graphElement.querySelectorAll("g.node")) {
    const id = node.querySelector("title")?.textContent ?? "";
    const state = states.get(id);
    node.classList.toggle("state", state !== undefined);
    node.classList.toggle("current", state !== undefined && state.name === graph.current_state);
    if (state) /** @type {HTMLElement} */ (node).onclick = () => host.postMessage({ type: "reveal", uri: state.uri, range: state.range });
  }
  document.body.dataset.option = graph.option ?? "";
}

window.addEventListener("message", (event) => {
  if (event.data?.type === "graph") show(event.data.graph).catch((error) => {
    banner.textContent = `the graph could not be drawn: ${error}`;
    banner.hidden = false;
  });
});
