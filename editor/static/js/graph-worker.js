// @ts-check
// Lays out DOT graphs off the main thread, so typing stays smooth while Graphviz (viz.js, WASM)
// works. Message in: {seq, dot, graphAttributes}; out: {seq, svg, ms} or {seq, error}.
import { instance } from "../vendor/viz.js";

const vizReady = instance();

self.onmessage = async (event) => {
  const { seq, dot, graphAttributes } = event.data;
  const viz = await vizReady;
  const started = performance.now();
  const result = viz.render(dot, { format: "svg", engine: "dot", graphAttributes });
  const ms = performance.now() - started;
  if (result.status === "success") self.postMessage({ seq, svg: result.output, ms });
  else self.postMessage({ seq, error: result.errors.map((e) => e.message).join("; ") || "Graphviz failed" });
};
