// @ts-check
// Two option-graph switches the server applies (they go with every `focus` message):
//   Expand   the common decision drawn from every state instead of one "any state" node;
//   Changes  changes since HEAD: HEAD's graph and the current text's merged, additions green,
//            removals red, changes amber (the data of `xabsl diff`); the button lists them.
import { h } from "./dom.js";

/** @typedef {{expandCommon: boolean, changes: boolean}} GraphSwitches  (the store's `graphSwitches`) */

/** The two buttons: they ask for a switch to flip (`toggle`) and show the switches they are given. */
export class GraphOptions {
  /**
   * Buttons inserted into the graph toolbar before `before`.
   * @param {HTMLElement} before @param {(name: keyof GraphSwitches) => void} toggle
   */
  constructor(before, toggle) {
    this._expand = h("button", { id: "expand-common", title: "draw the common decision from every state instead of one \"any state\" node",
      onclick: () => toggle("expandCommon") }, "Expand");
    this._changes = h("button", { id: "changes", title: "changes since HEAD", onclick: () => toggle("changes") }, "Changes");
    before.before(this._expand, this._changes);
  }

  /** The fields of the `focus` message. @param {GraphSwitches} switches */
  static fields(switches) {
    return { expand_common: switches.expandCommon, changes: switches.changes };
  }

  /** @param {GraphSwitches} switches */
  render(switches) {
    this._expand.classList.toggle("active", switches.expandCommon);
    this._changes.classList.toggle("active", switches.changes);
    if (!switches.changes) {
      this._changes.textContent = "Changes";
      this._changes.title = "changes since HEAD";
      this._changes.classList.remove("error");
    }
  }

  /** What a graph message says about the changes since HEAD. @param {GraphSwitches} switches @param {any} message */
  showChanges(switches, message) {
    if (!switches.changes || !message.ok) return;
    const error = message.changes_error;
    const lines = /** @type {string[]} */ (message.changes ?? []);
    this._changes.classList.toggle("error", !!error);
    this._changes.textContent = error ? "Changes (?)" : `Changes (${lines.length})`;
    this._changes.title = error ? `changes since HEAD: ${error}` : lines.length ? `changes since HEAD:\n${lines.join("\n")}` : "no changes since HEAD";
  }
}
