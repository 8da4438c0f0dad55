// @ts-check
// Two option-graph switches the server applies (they go with every `focus` message):
//   Expand   the common decision drawn from every state instead of one "any state" node;
//   Changes  changes since HEAD: HEAD's graph and the current text's merged, additions green,
//            removals red, changes amber (the data of `xabsl diff`); the button lists them.
import { h } from "./dom.js";

export class GraphOptions {
  /**
   * Buttons inserted into the graph toolbar before `before`; `onChange` is called after a switch.
   * @param {HTMLElement} before @param {() => void} onChange
   */
  constructor(before, onChange) {
    this.expandCommon = false;
    this.changes = false;
    this._expand = h("button", { id: "expand-common", title: "draw the common decision from every state instead of one \"any state\" node",
      onclick: () => { this.expandCommon = !this.expandCommon; this._sync(); onChange(); } }, "Expand");
    this._changes = h("button", { id: "changes", title: "changes since HEAD",
      onclick: () => { this.changes = !this.changes; this._sync(); onChange(); } }, "Changes");
    before.before(this._expand, this._changes);
  }

  /** The fields of the `focus` message. */
  fields() {
    return { expand_common: this.expandCommon, changes: this.changes };
  }

  _sync() {
    this._expand.classList.toggle("active", this.expandCommon);
    this._changes.classList.toggle("active", this.changes);
    if (!this.changes) {
      this._changes.textContent = "Changes";
      this._changes.title = "changes since HEAD";
      this._changes.classList.remove("error");
    }
  }

  /** What a graph message says about the changes since HEAD. @param {any} message */
  showChanges(message) {
    if (!this.changes || !message.ok) return;
    const error = message.changes_error;
    const lines = /** @type {string[]} */ (message.changes ?? []);
    this._changes.classList.toggle("error", !!error);
    this._changes.textContent = error ? "Changes (?)" : `Changes (${lines.length})`;
    this._changes.title = error ? `changes since HEAD: ${error}` : lines.length ? `changes since HEAD:\n${lines.join("\n")}` : "no changes since HEAD";
  }
}
