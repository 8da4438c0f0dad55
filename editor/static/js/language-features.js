// @ts-check
// Completion, hover, go to definition and find references: CodeMirror extensions that ask the
// server (which asks the analysis service) about a position in the current document.
import {
  autocompletion, snippetCompletion, hoverTooltip, keymap, EditorView, StateField, StateEffect, showTooltip, ViewPlugin,
} from "../vendor/codemirror.js";
import { inCommentOrString } from "./xabsl-language.js";

/**
 * @typedef {{
 *   path: () => string|null,
 *   flush: () => void,
 *   request: (type: string, payload: object) => Promise<any>,
 *   goTo: (span: import("./state.js").SpanJson) => void,
 *   showReferences: (spans: import("./state.js").SpanJson[]) => void,
 *   quickFix: import("./lint.js").FixHandler,
 * }} Services
 */

/**
 * What a completion proposal is, as the server sends it (the values of xabsl.lang.completion's
 * CompletionKind).
 * @typedef {"option"|"behavior"|"state"|"symbol"|"constant"|"element"|"parameter"|"builtin"|"keyword"} CompletionKind
 * @typedef {{label: string, kind: CompletionKind, detail: string|null, insert_text: string|null}} CompletionJson
 */

/** Each completion kind's CodeMirror completion type (its icon). @type {Record<CompletionKind, string>} */
export const COMPLETION_TYPES = {
  option: "class", behavior: "function", state: "enum", symbol: "variable", constant: "constant",
  element: "constant", parameter: "property", builtin: "keyword", keyword: "keyword",
};

/** @param {CompletionJson} item */
function toCompletion(item) {
  const base = { label: item.label, detail: item.detail ?? undefined, type: COMPLETION_TYPES[item.kind] ?? "variable",
    boost: item.kind === "state" ? 2 : 0 };
  const insert = item.insert_text;
  if (insert && /\$\{|#\{/.test(insert)) return snippetCompletion(insert, base);
  if (insert && insert !== item.label) return { ...base, apply: insert };
  return base;
}

/** @param {Services} services */
function completionSource(services) {
  /** @param {import("@codemirror/autocomplete").CompletionContext} context */
  return async (context) => {
    const path = services.path();
    if (!path) return null;
    // Nothing to complete inside comments, strings and ranges.
    if (!context.explicit && inCommentOrString(context.state.doc.toString(), context.pos)) return null;
    const word = context.matchBefore(/@?[A-Za-z_][A-Za-z0-9_.]*|@/);
    const afterGoto = context.matchBefore(/\bgoto\s+$/);
    if (!word && !afterGoto && !context.explicit && !context.matchBefore(/[(,=]\s*$/)) return null;
    services.flush();
    let items;
    try {
      items = await services.request("complete", { path, offset: context.pos });
    } catch {
      return null;
    }
    if (context.aborted || !Array.isArray(items)) return null;
    return { from: word ? word.from : context.pos, options: items.map(toCompletion), validFor: /^@?[\w.]*$/ };
  };
}

/** @param {Services} services */
function hover(services) {
  return hoverTooltip(async (view, pos) => {
    const path = services.path();
    if (!path) return null;
    const line = view.state.doc.lineAt(pos);
    const text = line.text;
    let start = pos - line.from, end = start;
    while (start > 0 && /[@\w.]/.test(text[start - 1])) start--;
    while (end < text.length && /[\w.]/.test(text[end])) end++;
    if (start === end) return null;
    services.flush();
    let doc;
    try {
      doc = await services.request("hover", { path, offset: pos });
    } catch {
      return null;
    }
    if (!doc) return null;
    return {
      pos: line.from + start, end: line.from + end, above: true,
      create() {
        const dom = document.createElement("div");
        dom.className = "xabsl-hover";
        dom.textContent = doc;
        return { dom };
      },
    };
  }, { hoverTime: 350 });
}

/** @param {Services} services @param {EditorView} view */
export async function goToDefinition(services, view) {
  const path = services.path();
  if (!path) return false;
  services.flush();
  const span = await services.request("definition", { path, offset: view.state.selection.main.head }).catch(() => null);
  if (span) services.goTo(span);
  return true;
}

/** @param {Services} services @param {EditorView} view */
export async function findReferences(services, view) {
  const path = services.path();
  if (!path) return false;
  services.flush();
  const spans = await services.request("references", { path, offset: view.state.selection.main.head }).catch(() => []);
  services.showReferences(spans ?? []);
  return true;
}

/**
 * The call whose argument list holds `pos`: the offset of the callee's name and of its "(".
 * Scans back at most 2000 characters; strings and comments are not special (XABSL arguments
 * contain neither).
 * @param {string} text @param {number} pos @returns {{name: number, open: number}|null}
 */
export function enclosingCall(text, pos) {
  let depth = 0;
  for (let i = pos - 1; i >= Math.max(0, pos - 2000); i--) {
    const ch = text[i];
    if (ch === ")") depth++;
    else if (ch === "(") {
      if (depth > 0) { depth--; continue; }
      const before = text.slice(Math.max(0, i - 200), i);
      const match = /([A-Za-z_][\w.]*)(\s+(?:option|behavior))?\s*$/.exec(before);
      if (!match || /^(if|decision|state|option|behavior)$/.test(match[1])) return null;
      return { name: i - before.length + match.index, open: i };
    } else if (ch === ";" || ch === "{" || ch === "}") return null;
  }
  return null;
}

/** @typedef {{pos: number, text: string}} Signature */
/** @type {import("@codemirror/state").StateEffectType<Signature|null>} */
const setSignature = StateEffect.define();

/** Signature help: while the cursor is inside a call's parentheses, the callee's declaration. @param {Services} services */
function signatureHelp(services) {
  /** @typedef {import("@codemirror/view").Tooltip | null} Shown */
  /** @type {import("@codemirror/state").StateField<Shown>} */
  const field = StateField.define({
    /** @returns {Shown} */
    create: () => null,
    /** @param {Shown} tooltip @param {import("@codemirror/state").Transaction} tr @returns {Shown} */
    update(tooltip, tr) {
      for (const effect of tr.effects) {
        if (effect.is(setSignature)) {
          const sig = effect.value;
          return sig ? { pos: sig.pos, above: true, strictSide: false, create: () => {
            const dom = document.createElement("div");
            dom.className = "xabsl-signature";
            dom.textContent = sig.text;
            return { dom };
          } } : null;
        }
      }
      if (tooltip && tr.docChanged) return { ...tooltip, pos: tr.changes.mapPos(tooltip.pos) };
      return tooltip;
    },
    provide: (f) => showTooltip.from(f),
  });
  const plugin = ViewPlugin.fromClass(class {
    /** @param {EditorView} view */
    constructor(view) {
      this.view = view;
      /** @type {number|undefined} */
      this.timer = undefined;
      this.asked = -1;
    }
    /** @param {import("@codemirror/view").ViewUpdate} update */
    update(update) {
      if (!update.docChanged && !update.selectionSet) return;
      clearTimeout(this.timer);
      this.timer = window.setTimeout(() => this.check(), 150);
    }
    async check() {
      const view = this.view;
      const path = services.path();
      const state = view.state;
      const call = path ? enclosingCall(state.doc.toString(), state.selection.main.head) : null;
      if (!call) {
        this.asked = -1;
        if (state.field(field)) view.dispatch({ effects: setSignature.of(null) });
        return;
      }
      if (call.name === this.asked && state.field(field)) return;
      this.asked = call.name;
      services.flush();
      const doc = await services.request("hover", { path, offset: call.name + 1 }).catch(() => null);
      if (this.asked !== call.name) return;
      const signature = typeof doc === "string" ? doc.split("\n")[0] : null;
      view.dispatch({ effects: setSignature.of(signature ? { pos: call.open, text: signature } : null) });
    }
    destroy() { clearTimeout(this.timer); }
  });
  return [field, plugin];
}

/**
 * All language features as one extension array.
 * @param {Services} services
 */
export function languageFeatures(services) {
  return [
    autocompletion({ override: [completionSource(services)], activateOnTyping: true, icons: true,
      activateOnTypingDelay: 50 }),
    hover(services),
    signatureHelp(services),
    keymap.of([
      { key: "F12", run: (view) => { goToDefinition(services, view); return true; } },
      { key: "Shift-F12", run: (view) => { findReferences(services, view); return true; } },
    ]),
    EditorView.domEventHandlers({
      mousedown(event, view) {
        if (!(event.ctrlKey || event.metaKey) || event.button !== 0) return false;
        const pos = view.posAtCoords({ x: event.clientX, y: event.clientY });
        if (pos == null) return false;
        view.dispatch({ selection: { anchor: pos } });
        goToDefinition(services, view);
        event.preventDefault();
        return true;
      },
    }),
  ];
}
