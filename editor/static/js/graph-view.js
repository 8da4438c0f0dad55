// @ts-check
// The graph pane: DOT from the server laid out by @viz-js/viz (Graphviz compiled to WASM, vendored
// by the front-end build) in a worker (graph-worker.js), so typing never waits for a layout. It
// keeps the last good graph, dimmed with a banner, while the option has errors; skips an unchanged
// DOT and keeps the scroll position, so the picture stays put; highlights the node of the state
// under the cursor; and reports clicks on nodes.

/** Above this many states, edge labels become `xlabel`s (placed after layout, so they no longer
 * become rank nodes) and the network-simplex and crossing-minimisation passes are capped: a
 * 100-state option then lays out in ~40 ms instead of ~1.5 s. */
export const LARGE_GRAPH_STATES = 30;
const LARGE_GRAPH_ATTRIBUTES = { nslimit: 1, nslimit1: 1, mclimit: 0.3, forcelabels: true };
/** Above this many states edges are also drawn straight (spline routing is a quarter of the rest)
 * and the x coordinates are those of network simplex's first feasible tree (`nslimit` 0: a quarter
 * of the rest again, 33 -> 24 ms for 100 states, and with straight edges it looks the same). */
export const HUGE_GRAPH_STATES = 60;
const HUGE_GRAPH_ATTRIBUTES = { ...LARGE_GRAPH_ATTRIBUTES, splines: "line", nslimit: 0 };

/**
 * The DOT to lay out: edge labels dropped (`labels` false) or turned into xlabels (`large`).
 * Edge statements of the graph builder have the form `"a" -> "b" [id="...", label="..." ...];`.
 * @param {string} dot @param {{labels: boolean, large: boolean}} opts
 */
export function prepareDot(dot, opts) {
  if (opts.labels && !opts.large) return dot;
  return dot.split("\n").map((line) => {
    if (!line.includes(" -> ")) return line;
    if (!opts.labels) return line.replace(/(\[|, )label="(?:[^"\\]|\\.)*"(, )?/, (m, before, after) => (before === "[" ? "[" : after ? ", " : ""));
    return line.replace(/(\[|, )label=/, "$1xlabel=");
  }).join("\n");
}

const LABEL = /\b(x?label)="((?:[^"\\]|\\.)*)"/;
const LABELS = new RegExp(LABEL.source, "g");

/**
 * The labels that changed between two DOTs that differ in nothing else (same statements, same
 * ids, same attributes but a label), as [element id, label lines]; null when anything else
 * changed, for then only a new layout shows it right.
 * @param {string} before @param {string} after @returns {[string, string[]][]|null}
 */
export function labelChanges(before, after) {
  const a = before.split("\n"), b = after.split("\n");
  if (a.length !== b.length) return null;
  /** @type {[string, string[]][]} */
  const changes = [];
  for (let i = 0; i < a.length; i++) {
    if (a[i] === b[i]) continue;
    if (a[i].replace(LABELS, "$1") !== b[i].replace(LABELS, "$1")) return null;
    const id = /\bid="((?:[^"\\]|\\.)*)"/.exec(b[i])?.[1];
    const label = LABEL.exec(b[i])?.[2];
    if (!id || label === undefined || (b[i].match(LABELS) ?? []).length !== 1) return null;
    // DOT escapes: \n \l \r end a line; \" and \\ stand for themselves
    changes.push([id.replace(/\\(.)/g, "$1"), label.split(/\\[nlr]/).map((line) => line.replace(/\\(.)/g, "$1"))]);
  }
  return changes;
}

/** Layout workers. Two, so that the graph of the newest text starts at once even while the
 * previous one is still being laid out (whose result is then dropped); beyond that only the
 * newest request waits (older waiting ones resolve to null), so a burst of edits coalesces. */
const LANES = 2;

class Layout {
  constructor() {
    this._seq = 0;
    /** @typedef {{seq: number, resolve: (svg: string|null) => void, reject: (e: Error) => void}} Job */
    /** @type {{worker: Worker, running: Job|null}[]} */
    this._lanes = [];
    /** @type {{dot: string, attrs: object, resolve: (svg: string|null) => void, reject: (e: Error) => void}|null} */
    this._waiting = null;
    this.lastMs = 0;
    for (let i = 0; i < LANES; i++) {
      const lane = { worker: new Worker(new URL("./graph-worker.js", import.meta.url), { type: "module" }),
        /** @type {Job|null} */ running: null };
      lane.worker.onmessage = (event) => {
        const { seq, svg, error, ms } = event.data;
        const running = lane.running;
        if (!running || running.seq !== seq) return;
        lane.running = null;
        this.lastMs = ms ?? 0;
        if (error) running.reject(new Error(error)); else running.resolve(svg);
        this._next();
      };
      this._lanes.push(lane);
    }
  }

  _next() {
    const job = this._waiting;
    const lane = this._lanes.find((l) => !l.running);
    if (!job || !lane) return;
    this._waiting = null;
    const seq = ++this._seq;
    lane.running = { seq, resolve: job.resolve, reject: job.reject };
    lane.worker.postMessage({ seq, dot: job.dot, graphAttributes: job.attrs });
  }

  /** @param {string} dot @param {object} attrs @returns {Promise<string|null>} null: superseded */
  render(dot, attrs) {
    return new Promise((resolve, reject) => {
      this._waiting?.resolve(null);
      this._waiting = { dot, attrs, resolve, reject };
      this._next();
    });
  }
}

/** @type {Layout|null} */
let sharedLayout = null;

export class GraphView {
  /**
   * @param {HTMLElement} container  where the SVG goes
   * @param {HTMLElement} banner  the message line above it
   * @param {{onNode: (id: string, title: string, node: Element, event: MouseEvent) => void}} handlers
   */
  constructor(container, banner, handlers) {
    this.container = container;
    this.banner = banner;
    /** @type {string|null} the DOT shown (as prepared) */
    this._dot = null;
    /** @type {string|null} the DOT whose labels the shown SVG has (written in by `_patchLabels`); null: `_dot`'s */
    this._labels = null;
    /** @type {string|null} the newest DOT asked for */
    this._wanted = null;
    /** @type {string|null} */
    this._highlight = null;
    this.renders = 0;
    this.lastRenderMs = 0;
    /** @type {number|null} scale against the natural size; null fits the pane */
    this._zoom = null;
    /** the text of the last find, re-applied after every render */
    this._find = "";
    container.addEventListener("wheel", (event) => {
      if (!event.ctrlKey) return;
      event.preventDefault();
      this.zoom(event.deltaY < 0 ? 1.15 : 1 / 1.15);
    }, { passive: false });
    container.addEventListener("click", (event) => {
      const target = /** @type {Element} */ (event.target);
      const node = target.closest?.("g.node");
      if (!node) return;
      const title = node.querySelector("title")?.textContent ?? "";
      handlers.onNode(node.id, title, node, event);
    });
  }

  /**
   * Show `dot` (null: keep what is shown). `stale` dims it and shows `message` in the banner.
   * `superseded`: the graph of newer text follows, so `dot` is not laid out; only the labels it
   * changes are written into the shown graph. `current()`, asked once the layout is done: false
   * when newer text was typed meanwhile, whose graph follows; the layout is then not put in (the
   * main thread stays free for the typing, and the newest graph's layout is not kept waiting).
   * @param {string|null} dot
   * @param {{stale?: boolean, message?: string, states?: number, labels?: boolean, superseded?: boolean,
   *          current?: () => boolean}} [opts]
   */
  async show(dot, opts = {}) {
    this.container.classList.toggle("stale", !!opts.stale);
    this._setBanner(opts.message ?? "");
    if (!dot) {
      this.container.replaceChildren();
      this._dot = null;
      this._labels = null;
      this._wanted = null;
      return;
    }
    const large = (opts.states ?? 0) > LARGE_GRAPH_STATES;
    const prepared = prepareDot(dot, { labels: opts.labels ?? true, large });
    // Typing in a condition's description changes a label only: the shown graph gets the new
    // text at once, and the new layout (which may move things a little) replaces it when done.
    const labels = this._labels ?? this._dot;
    let labelled = prepared === labels;
    if (!labelled && this._dot && this._patchLabels(labelChanges(/** @type {string} */ (labels), prepared))) {
      labelled = true;
      this._labels = prepared === this._dot ? null : prepared;
      performance.mark("xabsl:labels-patched");
    }
    if (prepared === this._dot && labelled) {
      this._wanted = null; // what is shown is right: a layout still running is dropped
      return;
    }
    if (prepared === this._wanted || opts.superseded) return;
    this._wanted = prepared;
    sharedLayout ??= new Layout();
    let svgText;
    try {
      const states = opts.states ?? 0;
      svgText = await sharedLayout.render(prepared,
        states > HUGE_GRAPH_STATES ? HUGE_GRAPH_ATTRIBUTES : large ? LARGE_GRAPH_ATTRIBUTES : {});
    } catch (error) {
      if (this._wanted === prepared) {
        this._setBanner(`graph cannot be drawn: ${/** @type {Error} */ (error).message}`);
        this._wanted = null;
      }
      return;
    }
    if (svgText == null || this._wanted !== prepared) return; // a newer graph is on its way
    this._wanted = null;
    if (opts.current && !opts.current()) return;
    this.lastRenderMs = sharedLayout.lastMs;
    const scroll = { left: this.container.scrollLeft, top: this.container.scrollTop };
    // The HTML parser takes inline SVG directly (faster than DOMParser + importNode); the XML
    // prolog and doctype in front of <svg> are dropped first.
    this.container.innerHTML = svgText.slice(Math.max(0, svgText.indexOf("<svg")));
    this.container.querySelector("svg")?.classList.add("graph-svg");
    this._applyZoom();
    performance.mark("xabsl:graph-shown");
    this.container.scrollLeft = scroll.left;
    this.container.scrollTop = scroll.top;
    this._dot = prepared;
    this._labels = null;
    this.renders++;
    this.container.dataset.renders = String(this.renders);
    const highlight = this._highlight;
    this._highlight = null;
    this.highlight(highlight);
    if (this._find) this.find(this._find);
  }

  /**
   * Write changed label texts into the shown SVG; false (nothing written) unless every changed
   * element is there with as many text lines as its new label has.
   * @param {[string, string[]][]|null} changes
   */
  _patchLabels(changes) {
    if (!changes?.length) return false;
    const targets = changes.map(([id, lines]) => {
      const texts = this.container.querySelectorAll(`g[id="${CSS.escape(id)}"] text`);
      return texts.length === lines.length ? { texts, lines } : null;
    });
    if (targets.some((t) => t === null)) return false;
    for (const target of targets) {
      const { texts, lines } = /** @type {{texts: NodeListOf<Element>, lines: string[]}} */ (target);
      texts.forEach((text, i) => { text.textContent = lines[i]; });
    }
    return true;
  }

  /** Zoom by `factor` (from the fitted size on the first zoom). @param {number} factor */
  zoom(factor) {
    const svg = this.container.querySelector("svg");
    if (!svg) return;
    if (this._zoom === null) this._zoom = svg.getBoundingClientRect().width / this._naturalWidth(svg);
    this._zoom = Math.min(8, Math.max(0.1, this._zoom * factor));
    this._applyZoom();
  }

  /** Fit the graph into the pane again. */
  fit() {
    this._zoom = null;
    this._applyZoom();
  }

  /** The width Graphviz asked for, in CSS pixels (its viewBox is in points). @param {SVGSVGElement} svg */
  _naturalWidth(svg) {
    const points = svg.viewBox?.baseVal?.width;
    return points ? points * (4 / 3) : svg.getBoundingClientRect().width || 1;
  }

  _applyZoom() {
    const svg = /** @type {SVGSVGElement|null} */ (this.container.querySelector("svg"));
    if (!svg) return;
    if (this._zoom === null) {
      svg.style.width = "";
      svg.style.maxWidth = "";
      return;
    }
    svg.style.maxWidth = "none";
    svg.style.width = `${this._naturalWidth(svg) * this._zoom}px`;
  }

  /** @param {string} text */
  _setBanner(text) {
    this.banner.textContent = text;
    this.banner.hidden = !text;
  }

  /** Light up the node with this id (null: none). @param {string|null} id */
  highlight(id) {
    if (id === this._highlight) return;
    this.container.querySelectorAll("g.node.current").forEach((n) => n.classList.remove("current"));
    this._highlight = id;
    if (!id) return;
    const node = this.container.querySelector(`g.node[id="${CSS.escape(id)}"]`);
    node?.classList.add("current");
  }

  get dot() { return this._dot; }

  /** Mark the nodes whose label contains `text` (case-insensitive) and scroll to the first; returns how many. @param {string} text */
  find(text) {
    this._find = text;
    const needle = text.trim().toLowerCase();
    let first = null, count = 0;
    for (const node of this.container.querySelectorAll("g.node")) {
      const label = [...node.querySelectorAll("text")].map((t) => t.textContent).join(" ").toLowerCase();
      const hit = !!needle && label.includes(needle);
      node.classList.toggle("found", hit);
      if (hit) { count++; first ??= node; }
    }
    first?.scrollIntoView({ block: "center", inline: "center" });
    return count;
  }

  /** The SVG shown, as a standalone document, with `metadata` (source path, version) embedded. @param {Record<string, string>} metadata */
  svgDocument(metadata) {
    const svg = this.container.querySelector("svg");
    if (!svg) return null;
    const copy = /** @type {SVGSVGElement} */ (svg.cloneNode(true));
    copy.removeAttribute("style");
    copy.querySelectorAll(".current").forEach((n) => n.classList.remove("current"));
    const meta = document.createElementNS("http://www.w3.org/2000/svg", "metadata");
    meta.textContent = JSON.stringify(metadata);
    copy.insertBefore(meta, copy.firstChild);
    return `<?xml version="1.0" encoding="UTF-8"?>\n${new XMLSerializer().serializeToString(copy)}\n`;
  }
}
