// @ts-check
// The tab strip: one tab per open file, a dot for unsaved changes, a close button.
import { h } from "./dom.js";

/**
 * @param {HTMLElement} root @param {import("./state.js").AppState} state
 * @param {{activate: (path: string) => void, close: (path: string) => void}} handlers
 */
export function renderTabs(root, state, handlers) {
  root.replaceChildren(...state.tabs.map((tab) => h("div", {
    class: `tab${tab.path === state.active ? " active" : ""}${tab.dirty ? " dirty" : ""}`,
    title: tab.path, role: "tab", dataset: { path: tab.path },
    onclick: () => handlers.activate(tab.path),
    onauxclick: (/** @type {MouseEvent} */ e) => { if (e.button === 1) handlers.close(tab.path); },
  },
  h("span", { class: "tab-name" }, tab.path.split("/").pop() ?? tab.path),
  h("span", { class: "tab-dirty", title: "unsaved changes" }, tab.dirty ? "\u25cf" : ""),
  h("button", { class: "tab-close", title: "close", onclick: (/** @type {Event} */ e) => { e.stopPropagation(); handlers.close(tab.path); } }, "\u00d7"))));
}
