// @ts-check
// The root-option override of the run view: pick an option of the selected robot's behavior,
// fill its parameters by type (a number, a check box, an element), and run it as the robot's
// root instead of its agent's (or on its whole team); while it runs, a badge names it and
// removes it.
import { h } from "../dom.js";

/** @typedef {[string, "decimal"|"boolean"|"enumerated", string[]|null]} ParameterInfo  name, type, elements */

export class RootOptionView {
  /**
   * @param {HTMLElement} root
   * @param {{onRun: (option: string, parameters: Record<string, number|boolean|string>, team: boolean) => void,
   *   onRemove: (team: boolean) => void}} handlers
   */
  constructor(root, handlers) {
    this.root = root;
    this.handlers = handlers;
    /** @type {Record<string, ParameterInfo[]>} */
    this.parameters = {};
    this.choice = /** @type {HTMLSelectElement} */ (h("select", { "aria-label": "option to run as the root",
      "data-testid": "sim-root-option" }));
    this.choice.addEventListener("change", () => this._layoutFields());
    this.fields = h("span", { class: "root-option-fields" });
    this.run = h("button", { "data-testid": "sim-root-run", title: "run this option as the robot's root, with these parameters",
      onclick: () => this._run() }, "Run as root");
    this.team = /** @type {HTMLInputElement} */ (h("input", { type: "checkbox", "data-testid": "sim-root-team" }));
    this.badge = h("button", { class: "override-badge", "data-testid": "sim-root-badge", hidden: true,
      title: "remove the override: back to the agent's root option (with 'whole team': on every robot of the team)",
      onclick: () => this.handlers.onRemove(this.team.checked) }, "");
    root.replaceChildren(h("div", { class: "watch-bar" }, this.choice, this.run,
      h("label", { title: "run it on every robot of the selected robot's team" }, this.team, " whole team")),
    this.fields, this.badge);
    /** @type {string} what the badge shows, to redraw only on change */
    this._shown = "";
  }

  /** The options of the robot's team and their parameters (the run table's team entry). @param {any} team */
  setTeam(team) {
    const parameters = team?.option_parameters ?? {};
    if (JSON.stringify(Object.keys(parameters)) === JSON.stringify(Object.keys(this.parameters))) {
      this.parameters = parameters;
      return;
    }
    this.parameters = parameters;
    const chosen = this.choice.value;
    this.choice.replaceChildren(...Object.keys(parameters).sort().map((o) => h("option", { value: o }, o)));
    if (chosen in parameters) this.choice.value = chosen;
    this._layoutFields();
  }

  _layoutFields() {
    const option = this.choice.value;
    this.fields.replaceChildren(...(this.parameters[option] ?? []).map(([name, type, elements]) => {
      /** @type {HTMLElement} */
      let input;
      if (type === "boolean") input = h("input", { type: "checkbox" });
      else if (type === "enumerated") input = h("select", {}, ...(elements ?? []).map((e) => h("option", { value: e }, e.split(".").pop() ?? e)));
      else input = h("input", { type: "number", value: "0", step: "any", class: "watch-force" });
      input.dataset.parameter = name;
      input.dataset.type = type;
      input.setAttribute("aria-label", `${option} ${name}`);
      return h("label", { class: "root-option-field", title: type }, ` ${name} `, input);
    }));
  }

  _run() {
    const option = this.choice.value;
    if (!option) return;
    /** @type {Record<string, number|boolean|string>} */
    const parameters = {};
    for (const input of /** @type {NodeListOf<HTMLInputElement>} */ (this.fields.querySelectorAll("[data-parameter]"))) {
      const name = /** @type {string} */ (input.dataset.parameter);
      if (input.dataset.type === "boolean") parameters[name] = input.checked;
      else if (input.dataset.type === "enumerated") parameters[name] = input.value;
      else {
        const value = Number(input.value);
        input.classList.toggle("invalid", input.value.trim() === "" || !Number.isFinite(value));
        if (input.classList.contains("invalid")) return;
        parameters[name] = value;
      }
    }
    this.handlers.onRun(option, parameters, this.team.checked);
  }

  /** The robot's root override of the frame (detail.overrides.root), or none. @param {{option: string, parameters: Record<string, any>}|null|undefined} override */
  update(override) {
    const text = override ? `root: ${override.option}(${Object.entries(override.parameters)
      .map(([k, v]) => `${k}=${typeof v === "string" ? v.split(".").pop() : v}`).join(", ")}) \u00d7` : "";
    if (text === this._shown) return;
    this._shown = text;
    this.badge.textContent = text;
    this.badge.hidden = !override;
  }
}
