// @ts-check
// The option-graph webview: lays out the DOT it is sent with @viz-js/viz (Graphviz in WASM). While
// the option has errors it keeps the last good graph dimmed with a banner, or, when it has none
// yet, draws the graph the parser recovered; it marks the state under the cursor, asks the
// extension to show a state's declaration when its node is clicked, and to draw the common
// decision from every state when "expand" is ticked.

/** @typedef {{line: number, character: number}} Position */
/** @typedef {{name: string, id: string, uri: string, range: {start: Position, end: Position}}} StateJson */
/** @typedef {{ok: boolean, option?: string, dot?: string, error?: string, recovered?: boolean,
 *   current_state?: string|null, states?: StateJson[]}} Graph */

// @ts-ignore: provided by the webview host
const host = acquireVsCodeApi();
const graphElement = /** @type {HTMLElement} */ (document.getElementById("graph"));
const banner = /** @type {HTMLElement} */ (document.getElementById("banner"));
const expand = /** @type {HTMLInputElement} */ (document.getElementById("expand-common"));
const vizReady = import(document.body.dataset.viz ?? "").then((module) => module.instance());
/** The DOT on screen, and whether it is a good graph (not one recovered from a file with errors). */
let shown = { dot: "", good: false };

expand.addEventListener("change", () => host.postMessage({ type: "expandCommon", value: expand.checked }));

/** @param {string} dot */
async function draw(dot) {
  if (dot === shown.dot) return;
  const viz = await vizReady;
  graphElement.replaceChildren(viz.renderSVGElement(dot));
  shown.dot = dot;
}

/** @param {Graph} graph */
async function show(graph) {
  const drawable = graph.dot !== undefined && (graph.ok || (graph.recovered && !shown.good));
  if (drawable && graph.dot) {
    await draw(graph.dot);
    shown.good = graph.ok;
  }
  banner.textContent = graph.ok ? "" : (graph.error ?? "no graph") + (drawable ? " (the graph of what could be read)" : "");
  banner.hidden = graph.ok;
  graphElement.classList.toggle("stale", !graph.ok && !drawable && graphElement.querySelector("svg") !== null);
  if (!drawable) return;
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
