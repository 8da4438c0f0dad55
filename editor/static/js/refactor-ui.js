// @ts-check
// Refactorings in the browser: rename, new state and transition, new option file, move and
// delete a file. The server plans them (editor/server/refactor.py) as lists of text edits; an
// inline box shows what will change (and why not, for a clash) before anything is applied.
// Edits go into the buffers (unsaved, undoable, for review); the graph follows the text.
import { h } from "./dom.js";

/**
 * @typedef {{path: string, from: number, to: number, text: string, line: number, col: number,
 *            length: number, before: string, after: string}} PlanEdit
 * @typedef {{edits: PlanEdit[], file?: {from: string, to: string}|null, path?: string, text?: string}} Plan
 * @typedef {{
 *   request: (type: string, payload: object) => Promise<any>,
 *   flush: () => void,
 *   openFile: (path: string, show?: boolean) => Promise<void>,
 *   discardTab: (path: string) => void,
 *   applyEdits: (path: string, edits: PlanEdit[]) => number,
 *   text: (path: string) => string|null,
 *   writeFile: (path: string, text: string) => Promise<void>,
 *   deleteFile: (path: string) => Promise<void>,
 *   refreshFiles: () => Promise<void>,
 *   notice: (text: string) => void,
 * }} RefactorDeps
 * @typedef {{title: string, value?: string, placeholder?: string, anchor?: {left: number, top: number},
 *            option?: string, plan: (value: string, option: boolean) => Promise<Plan>,
 *            apply: (plan: Plan, value: string) => Promise<string>}} BoxOptions
 * `option`: the label of a checkbox (checked at first) whose state the plan depends on.
 */

const PLAN_DEBOUNCE_MS = 120;

/** The floating box: a title, a name field, the reason a plan is refused or the edits it makes. */
export class InlineBox {
  /** @param {HTMLElement} parent */
  constructor(parent) {
    this.parent = parent;
    /** @type {HTMLElement|null} */
    this.element = null;
    /** @type {(text: string) => void} where the outcome of an applied plan is told */
    this.notice = () => {};
  }

  /** @param {BoxOptions} options */
  open(options) {
    this.close();
    /** @type {Plan|null} */
    let plan = null;
    let asked = 0;
    const input = options.value === undefined ? null
      : /** @type {HTMLInputElement} */ (h("input", { class: "box-input", value: options.value, placeholder: options.placeholder ?? "", spellcheck: "false" }));
    const toggle = options.option === undefined ? null
      : /** @type {HTMLInputElement} */ (h("input", { type: "checkbox", class: "box-option", checked: true }));
    const message = h("div", { class: "box-message" });
    const list = h("ul", { class: "box-edits" });
    const apply = /** @type {HTMLButtonElement} */ (h("button", { class: "box-apply", disabled: true }, "Apply"));
    const cancel = h("button", { class: "box-cancel" }, "Cancel");
    const box = h("div", { class: "inline-box", role: "dialog", "aria-label": options.title },
      h("div", { class: "box-title" }, options.title), input,
      toggle ? h("label", { class: "box-option-label" }, toggle, ` ${options.option}`) : null,
      message, list, h("div", { class: "box-buttons" }, apply, cancel));
    if (options.anchor) Object.assign(box.style, { left: `${Math.max(8, options.anchor.left)}px`, top: `${Math.max(8, options.anchor.top)}px` });
    else box.classList.add("centered");
    const ask = async () => {
      const number = ++asked;
      plan = null;
      apply.disabled = true;
      const value = input ? input.value.trim() : "";
      if (input && !value) { message.textContent = ""; list.replaceChildren(); return; }
      try {
        const answer = await options.plan(value, toggle ? toggle.checked : false);
        if (number !== asked) return;
        plan = answer;
        message.textContent = describe(answer);
        message.className = "box-message";
        list.replaceChildren(...preview(answer));
        apply.disabled = false;
      } catch (error) {
        if (number !== asked) return;
        message.textContent = /** @type {Error} */ (error).message;
        message.className = "box-message refused";
        list.replaceChildren();
      }
    };
    /** @type {number|undefined} */
    let timer;
    const run = async () => {
      if (!plan) return;
      const chosen = plan;
      this.close();
      options.apply(chosen, input ? input.value.trim() : "").then((text) => this.notice(text),
        (error) => this.notice(/** @type {Error} */ (error).message));
    };
    input?.addEventListener("input", () => { clearTimeout(timer); timer = window.setTimeout(ask, PLAN_DEBOUNCE_MS); });
    toggle?.addEventListener("change", () => { clearTimeout(timer); if (!input || input.value.trim()) ask(); });
    box.addEventListener("keydown", (event) => {
      if (event.key === "Escape") { event.preventDefault(); this.close(); }
      else if (event.key === "Enter") { event.preventDefault(); clearTimeout(timer); if (plan) run(); else ask().then(() => plan && run()); }
      event.stopPropagation();
    });
    apply.addEventListener("click", run);
    cancel.addEventListener("click", () => this.close());
    this.parent.append(box);
    this.element = box;
    if (input) { input.focus(); input.select(); } else ask(); // a name field is asked about once typed in
  }

  close() {
    this.element?.remove();
    this.element = null;
  }
}

/** @param {Plan} plan */
function describe(plan) {
  const files = new Set(plan.edits.map((e) => e.path));
  const parts = [`${plan.edits.length} edit(s) in ${files.size} file(s)`];
  if (plan.file) parts.push(`the file moves to ${plan.file.to}`);
  if (plan.path && plan.text !== undefined) parts.push(`creates ${plan.path}`);
  return parts.join("; ");
}

/** @param {Plan} plan */
function preview(plan) {
  const items = plan.edits.map((e) => h("li", { class: "box-edit" },
    h("span", { class: "where" }, `${e.path}:${e.line}`),
    h("span", { class: "before" }, e.before), h("span", { class: "after" }, e.after || "(line removed)")));
  if (plan.file) items.push(h("li", { class: "box-edit file" }, h("span", { class: "where" }, "file"), `${plan.file.from} \u2192 ${plan.file.to}`));
  return items;
}

/** The refactoring commands, over the server's plans and the IDE's buffers. */
export class Refactorings {
  /** @param {RefactorDeps} deps @param {InlineBox} box */
  constructor(deps, box) {
    this.deps = deps;
    this.box = box;
    box.notice = deps.notice;
  }

  /** @param {string} type @param {object} payload @returns {Promise<Plan>} */
  async _plan(type, payload) {
    this.deps.flush();
    return this.deps.request(type, payload);
  }

  /** Applies a plan's edits to the buffers, opening the files they are in. @param {PlanEdit[]} edits */
  async applyEdits(edits) {
    /** @type {Map<string, PlanEdit[]>} */
    const byPath = new Map();
    for (const edit of edits) byPath.set(edit.path, [...(byPath.get(edit.path) ?? []), edit]);
    let applied = 0;
    for (const [path, list] of byPath) {
      await this.deps.openFile(path, false);
      applied += this.deps.applyEdits(path, list);
    }
    return applied;
  }

  /** Moves a file: its text (the buffer's, if open) to the new path, then the old one removed. @param {string} from @param {string} to */
  async _move(from, to) {
    await this.deps.openFile(from, false);
    const text = this.deps.text(from) ?? "";
    await this.deps.writeFile(to, text);
    await this.deps.deleteFile(from);
    this.deps.discardTab(from);
    await this.deps.refreshFiles();
    await this.deps.openFile(to);
  }

  /**
   * F2: rename what the cursor is on, everywhere. The server says what is named at `offset` (the
   * declaration's current name and kind) or that nothing can be renamed there.
   * @param {string} path @param {number} offset @param {{left: number, top: number}} [anchor]
   */
  async rename(path, offset, anchor) {
    /** @type {{name: string, kind: string, file: string|null}} */
    let target;
    try {
      this.deps.flush();
      target = await this.deps.request("rename_target", { path, offset });
    } catch (error) {
      this.deps.notice(/** @type {Error} */ (error).message);
      return;
    }
    const { name, kind, file } = target;
    this.box.open({
      title: `Rename ${kind} ${name}`, value: name, anchor,
      option: file ? `also rename ${file} and the includes that name it` : undefined,
      plan: (value, renameFile) => this._plan("rename", { path, offset, name: value, rename_file: renameFile }),
      apply: async (plan) => {
        const applied = await this.applyEdits(plan.edits);
        if (plan.file) await this._move(plan.file.from, plan.file.to);
        return `renamed ${name}: ${applied} place(s)${plan.file ? `, file moved to ${plan.file.to}` : ""}; not saved yet`;
      },
    });
  }

  /** A new state in the option of `path`. @param {string} path @param {string} [name] */
  addState(path, name) {
    if (name !== undefined) return this._applyNow("add_state", { path, name }, `added state ${name}`);
    this.box.open({
      title: "New state", value: "", placeholder: "state name",
      plan: (value) => this._plan("add_state", { path, name: value }),
      apply: async (plan, value) => { await this.applyEdits(plan.edits); return `added state ${value}; not saved yet`; },
    });
  }

  /** A transition from `source` to `target` (its condition still to be written). @param {string} path @param {string} source @param {string} target */
  addTransition(path, source, target) {
    return this._applyNow("add_transition", { path, source, target }, `added a transition ${source} \u2192 ${target}: write its condition`);
  }

  /** @param {string} type @param {object} payload @param {string} done */
  async _applyNow(type, payload, done) {
    try {
      await this.applyEdits((await this._plan(type, payload)).edits);
      this.deps.notice(`${done}; not saved yet`);
    } catch (error) {
      this.deps.notice(/** @type {Error} */ (error).message);
    }
  }

  /** A new option file with its include in the agents file. */
  newOption() {
    this.box.open({
      title: "New option file", value: "", placeholder: "option name (the file is Options/NAME.xabsl)",
      plan: (value) => this._plan("new_option", { name: value }),
      apply: async (plan) => {
        await this.deps.writeFile(/** @type {string} */ (plan.path), /** @type {string} */ (plan.text));
        await this.applyEdits(plan.edits);
        await this.deps.refreshFiles();
        await this.deps.openFile(/** @type {string} */ (plan.path));
        return `created ${plan.path}; its include is added to the agents file (not saved yet)`;
      },
    });
  }

  /** @param {string} path */
  moveFile(path) {
    this.box.open({
      title: `Rename ${path}`, value: path,
      plan: (value) => this._plan("move_file", { path, to: value }),
      apply: async (plan) => {
        const to = /** @type {{to: string}} */ (/** @type {any} */ (plan)).to;
        await this.applyEdits(plan.edits);
        await this._move(path, to);
        return `moved ${path} to ${to}; includes updated (not saved yet)`;
      },
    });
  }

  /** @param {string} path */
  deleteFile(path) {
    this.box.open({
      title: `Delete ${path}?`,
      plan: () => this._plan("delete_file", { path }),
      apply: async (plan) => {
        await this.deps.deleteFile(path);
        this.deps.discardTab(path);
        await this.applyEdits(plan.edits);
        await this.deps.refreshFiles();
        return `deleted ${path}${plan.edits.length ? "; its include is removed (not saved yet)" : ""}`;
      },
    });
  }
}
