// @ts-check
// The robot inspector of the run view: the selected robot's activation tree (options with
// parameters, active state, option and state time; basic behaviors with parameters), the active
// paths of all robots of its team side by side, and watches of input and output symbols with a
// sparkline each and a field to force the value (an override, shown as such and removable).
import { h } from "../dom.js";

const HISTORY = 240;   // values kept per watch (about 8 s at 1x)

/** @param {number} ms */
export function clock(ms) {
  const s = Math.floor(ms / 1000);
  return `${Math.floor(s / 60)}:${String(s % 60).padStart(2, "0")}`;
}

/** @param {any} v */
function show(v) {
  return typeof v === "number" ? String(Math.round(v * 1000) / 1000) : String(v);
}

/**
 * The activation tree of one robot (frame.detail[robot].tree: [kind, name, depth, time, params,
 * state?, state time?, transitioned?] in pre-order), with the time each node took in that frame
 * when the engine profiles (frame.detail[robot].tree_us, µs, children included) and its share of
 * the robot's behavior time (the root actions' sum).
 * @param {HTMLElement} root @param {any[]|undefined} tree
 * @param {{onOption: (name: string, state: string|null) => void}} handlers
 * @param {number[]} [times]
 */
export function renderTree(root, tree, handlers, times) {
  if (!tree) { root.replaceChildren(h("div", { class: "empty" }, "Click a robot on the field.")); return; }
  const total = times ? tree.reduce((sum, node, i) => sum + (node[2] === 0 ? times[i] ?? 0 : 0), 0) : 0;
  root.replaceChildren(...tree.map((node, i) => {
    const [kind, name, depth, time, params, state, stateTime, transitioned] = node;
    const args = Object.entries(params).map(([k, v]) => `${k}=${show(v)}`).join(", ");
    const row = h("div", {
      class: `tree-node ${kind === "o" ? "option" : "behavior"}${transitioned ? " transitioned" : ""}`,
      style: `padding-left: ${depth * 14 + 4}px`, dataset: { name, state: state ?? "" },
      onclick: () => handlers.onOption(name, kind === "o" ? state : null),
    },
    h("span", { class: "tree-name" }, name),
    args ? h("span", { class: "tree-params" }, `(${args})`) : null,
    kind === "o" ? h("span", { class: "tree-state" }, state) : null,
    h("span", { class: "tree-time", title: kind === "o" ? "option time / state time" : "behavior time" },
      kind === "o" ? `${(time / 1000).toFixed(1)} s / ${(stateTime / 1000).toFixed(1)} s` : `${(time / 1000).toFixed(1)} s`),
    times ? h("span", { class: "tree-time tree-us", title: "time this frame, children included (share of the robot's behavior time)" },
      `${times[i].toFixed(1)} \u00b5s ${total > 0 ? Math.round((100 * times[i]) / total) : 0}%`) : null);
    return row;
  }));
}

/**
 * The active paths of the robots of one team, one column each, at the shown frame.
 * @param {HTMLElement} root @param {any} table @param {any} frame @param {number} robot  the selected one
 * @param {(robot: number) => void} onSelect
 */
export function renderTeam(root, table, frame, robot, onSelect) {
  const team = table.robots[robot].team;
  const teamTable = table.teams.find((/** @type {any} */ t) => t.team === team);
  const columns = [];
  for (let r = 0; r < table.robots.length; r++) {
    if (table.robots[r].team !== team) continue;
    const path = frame.active[r] ?? [];
    const lines = [];
    for (let i = 0; i + 1 < path.length; i += 2) {
      lines.push(h("div", { class: "path-step" }, `${teamTable.options[path[i]]}: ${teamTable.states[path[i]][path[i + 1]]}`));
    }
    columns.push(h("div", { class: `team-robot${r === robot ? " selected" : ""}`, dataset: { robot: String(r) },
      onclick: () => onSelect(r) },
    h("div", { class: "team-robot-title" }, `${team} ${table.robots[r].number}`), ...lines));
  }
  root.replaceChildren(...columns);
}

/** A sparkline of `values` on a small canvas. @param {HTMLCanvasElement} canvas @param {number[]} values */
function sparkline(canvas, values) {
  const ctx = /** @type {CanvasRenderingContext2D} */ (canvas.getContext("2d"));
  const w = canvas.width, hgt = canvas.height;
  ctx.clearRect(0, 0, w, hgt);
  if (values.length < 2) return;
  let lo = Math.min(...values), hi = Math.max(...values);
  if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
  ctx.strokeStyle = "#0b5cad";
  ctx.lineWidth = 1.25;
  ctx.beginPath();
  values.forEach((v, i) => {
    const x = (i / (HISTORY - 1)) * w, y = hgt - 2 - ((v - lo) / (hi - lo)) * (hgt - 4);
    if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
  });
  ctx.stroke();
}

/** Watched symbols of the selected robot: values over the frames seen, and overrides. */
export class Watches {
  /**
   * @param {HTMLElement} root
   * @param {{onChange: () => void, onOverride: (kind: "input"|"output", symbol: string, value: number|null) => void}} handlers
   */
  constructor(root, handlers) {
    this.root = root;
    this.handlers = handlers;
    /** @type {{kind: "input"|"output", symbol: string}[]} */
    this.list = [];
    /** @type {Map<string, [number, number][]>} key -> [frame, value] */
    this.history = new Map();
    /** @type {Map<string, {row: HTMLElement, value: HTMLElement, canvas: HTMLCanvasElement, force: HTMLInputElement, badge: HTMLElement}>} */
    this._rows = new Map();
  }

  /** @param {"input"|"output"} kind @param {string} symbol */
  add(kind, symbol) {
    if (this.list.some((w) => w.kind === kind && w.symbol === symbol)) return;
    this.list.push({ kind, symbol });
    this._layout();
    this.handlers.onChange();
  }

  /** @param {string} key */
  remove(key) {
    this.list = this.list.filter((w) => keyOf(w) !== key);
    this.history.delete(key);
    this._layout();
    this.handlers.onChange();
  }

  inputs() { return this.list.filter((w) => w.kind === "input").map((w) => w.symbol); }
  outputs() { return this.list.filter((w) => w.kind === "output").map((w) => w.symbol); }

  clear() { this.history.clear(); }

  _layout() {
    this._rows.clear();
    this.root.replaceChildren(...this.list.map((w) => {
      const key = keyOf(w);
      const value = h("span", { class: "watch-value" }, "");
      const canvas = /** @type {HTMLCanvasElement} */ (h("canvas", { class: "sparkline", width: "120", height: "22" }));
      const force = /** @type {HTMLInputElement} */ (h("input", { class: "watch-force", type: "text", placeholder: "force",
        title: "force the value (Enter); empty removes the override", "aria-label": `force ${w.symbol}` }));
      force.addEventListener("keydown", (event) => {
        if (event.key !== "Enter") return;
        const text = force.value.trim();
        const number = text === "" ? null : Number(text === "true" ? 1 : text === "false" ? 0 : text);
        if (number !== null && !Number.isFinite(number)) { force.classList.add("invalid"); return; }
        force.classList.remove("invalid");
        this.handlers.onOverride(w.kind, w.symbol, number);
      });
      const badge = h("button", { class: "override-badge", title: "remove the override", hidden: true,
        onclick: () => this.handlers.onOverride(w.kind, w.symbol, null) }, "forced \u00d7");
      const row = h("div", { class: "watch", dataset: { key } },
        h("span", { class: "watch-name", title: w.kind }, `${w.kind === "input" ? "\u2192" : "\u2190"} ${w.symbol}`),
        value, canvas, force, badge,
        h("button", { class: "watch-remove", title: "stop watching", onclick: () => this.remove(key) }, "\u2212"));
      this._rows.set(key, { row, value, canvas, force, badge });
      return row;
    }));
  }

  /**
   * Keep the values of a frame (detail.watch, keys "in:NAME"/"out:NAME"); after a seek back, the
   * history is the run up to the shown frame.
   * @param {number} frame @param {Record<string, number>|undefined} values
   */
  record(frame, values) {
    for (const w of this.list) {
      const key = keyOf(w);
      let series = this.history.get(key) ?? [];
      if (series.length && series[series.length - 1][0] >= frame) series = series.filter(([f]) => f < frame);
      const v = values?.[key];
      if (v !== undefined) series.push([frame, v]);
      if (series.length > HISTORY) series = series.slice(series.length - HISTORY);
      this.history.set(key, series);
    }
  }

  /**
   * Show the newest values, sparklines and overrides.
   * @param {Record<string, number>|undefined} values @param {any} overrides
   */
  update(values, overrides) {
    for (const w of this.list) {
      const key = keyOf(w);
      const rows = this._rows.get(key);
      if (!rows) continue;
      const v = values?.[key];
      rows.value.textContent = v === undefined ? "\u2014" : show(v);
      sparkline(rows.canvas, (this.history.get(key) ?? []).map(([, x]) => x));
      const forced = (w.kind === "input" ? overrides?.inputs : overrides?.outputs)?.[w.symbol];
      rows.badge.hidden = forced === undefined;
      rows.row.classList.toggle("overridden", forced !== undefined);
    }
  }
}

/** @param {{kind: string, symbol: string}} w */
function keyOf(w) { return `${w.kind === "input" ? "in" : "out"}:${w.symbol}`; }
