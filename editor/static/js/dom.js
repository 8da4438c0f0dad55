// @ts-check
// A tiny element builder for the views (no framework): h("li", {class: "x", onclick}, ...children).

/**
 * @param {string} tag @param {Record<string, any>} [props] @param {...(Node|string|null|undefined|false)} children
 * @returns {HTMLElement}
 */
export function h(tag, props = {}, ...children) {
  const element = document.createElement(tag);
  for (const [key, value] of Object.entries(props)) {
    if (value == null || value === false) continue;
    if (key.startsWith("on") && typeof value === "function") element.addEventListener(key.slice(2), value);
    else if (key === "class") element.className = value;
    else if (key === "dataset") Object.assign(element.dataset, value);
    else element.setAttribute(key, value === true ? "" : String(value));
  }
  for (const child of children) {
    if (child == null || child === false) continue;
    element.append(typeof child === "string" ? document.createTextNode(child) : child);
  }
  return element;
}

/**
 * Replaces the children of `root` with `nodes` unless the page already shows exactly that. A view
 * re-rendered on every analysis result thus keeps its elements while nothing visible changes, and
 * a click in progress is not lost: a click needs the button pressed and released on the same
 * element, and a replaced element gets no click. Listeners are not compared, so only a view whose
 * listeners depend on nothing but what it shows may use this.
 * @param {Element} root @param {...Element} nodes
 */
export function replaceIfChanged(root, ...nodes) {
  if (root.innerHTML === nodes.map((n) => n.outerHTML).join("")) return;
  root.replaceChildren(...nodes);
}
