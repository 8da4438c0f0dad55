// @ts-check
// The graph pane: DOT from the server rendered to SVG in the browser by @viz-js/viz (Graphviz
// compiled to WASM, vendored by the front-end build). It keeps the last good graph, dimmed with a
// banner, while the option has errors; skips re-rendering an unchanged DOT so the layout stays
// put; highlights the node of the state under the cursor; and reports clicks on nodes.

/** @type {Promise<any>|null} */
let vizPromise = null;

/** The shared Viz instance (loaded on first use). */
export function viz() {
  if (!vizPromise) vizPromise = import("../vendor/viz.js").then((m) => m.instance());
  return vizPromise;
}

export class GraphView {
  /**
   * @param {HTMLElement} container  where the SVG goes
   * @param {HTMLElement} banner  the message line above it
   * @param {{onNode: (id: string, title: string) => void}} handlers
   */
  constructor(container, banner, handlers) {
    this.container = container;
    this.banner = banner;
    /** @type {string|null} */
    this._dot = null;
    /** @type {string|null} */
    this._highlight = null;
    /** @type {Set<string>} */
    this._marked = new Set();
    this.renders = 0;
    container.addEventListener("click", (event) => {
      const target = /** @type {Element} */ (event.target);
      const node = target.closest?.("g.node");
      if (!node) return;
      const title = node.querySelector("title")?.textContent ?? "";
      handlers.onNode(node.id, title);
    });
  }

  /**
   * Show `dot` (null: keep what is shown). `stale` dims it and shows `message` in the banner.
   * @param {string|null} dot @param {{stale?: boolean, message?: string}} [opts]
   */
  async show(dot, opts = {}) {
    if (dot && dot !== this._dot) {
      const instance = await viz();
      let svg;
      try {
        svg = instance.renderSVGElement(dot, { engine: "dot" });
      } catch (error) {
        this._setBanner(`graph cannot be drawn: ${error}`);
        this.container.classList.add("stale");
        return;
      }
      const scroll = { left: this.container.scrollLeft, top: this.container.scrollTop };
      svg.classList.add("graph-svg");
      this.container.replaceChildren(svg);
      this.container.scrollLeft = scroll.left;
      this.container.scrollTop = scroll.top;
      this._dot = dot;
      this.renders++;
      this.container.dataset.renders = String(this.renders);
      const highlight = this._highlight;
      this._highlight = null;
      this.highlight(highlight);
      this.mark(this._marked);
    } else if (!dot && !this._dot) {
      this.container.replaceChildren();
    }
    this.container.classList.toggle("stale", !!opts.stale);
    this._setBanner(opts.message ?? "");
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

  /** Colour nodes by role: a map from node title to a class name. @param {Set<string>|Map<string, string>} marks */
  mark(marks) {
    this._marked = /** @type {any} */ (marks);
    if (!(marks instanceof Map)) return;
    this.container.querySelectorAll("g.node").forEach((node) => {
      node.classList.remove("focus", "caller", "callee");
      const title = node.querySelector("title")?.textContent ?? "";
      const role = marks.get(title) ?? marks.get(node.id);
      if (role) node.classList.add(role);
    });
  }

  get dot() { return this._dot; }
}
