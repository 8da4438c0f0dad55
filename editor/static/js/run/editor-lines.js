// @ts-check
// The running game in the editor: the line of each active state of the selected robot (the
// `state NAME {` line, as the running behavior was compiled) carries the class `cm-sim-active`
// in the file that is open, and with a "why" asked for, each condition on the decision path that
// fired carries `cm-sim-why-true` / `cm-sim-why-false` and, in `data-why`, its value and the
// values it read (shown at the end of the line by run.css). The decorations live in a
// StateField added to each tab's editor state the first time it is shown; they change only when
// the marks do.
import { Decoration, EditorView, RangeSetBuilder, StateEffect, StateField } from "../../vendor/codemirror.js";

/** @typedef {{line: number, cls: string, why?: string}} Mark */
/** @type {import("@codemirror/state").StateEffectType<Mark[]>} */
const setLines = StateEffect.define();

const simLines = StateField.define({
  create: () => Decoration.none,
  update(value, tr) {
    for (const effect of tr.effects) {
      if (!effect.is(setLines)) continue;
      /** @type {RangeSetBuilder<import("@codemirror/view").Decoration>} */
      const builder = new RangeSetBuilder();
      for (const mark of [...effect.value].sort((a, b) => a.line - b.line)) {
        if (mark.line < 1 || mark.line > tr.state.doc.lines) continue;
        const from = tr.state.doc.line(mark.line).from;
        builder.add(from, from, Decoration.line({ class: mark.cls, attributes: mark.why ? { "data-why": mark.why } : {} }));
      }
      return builder.finish();
    }
    return value.map(tr.changes);
  },
  provide: (field) => EditorView.decorations.from(field),
});

export class EditorLines {
  /** @param {HTMLElement} editor the element the IDE's editor pane lives in */
  constructor(editor) {
    this.editor = editor;
    this._key = "";
    /** @type {[string, string][]} */
    this._path = [];
    /** @type {Record<string, {path: string, states: Record<string, number>}>} */
    this._sources = {};
    // another tab shown: light its lines (the editor then shows another state, without them)
    const tabs = document.getElementById("tabs");
    /** @type {any} */
    this._why = null;
    if (tabs) new MutationObserver(() => this.set(this._path, this._sources, this._why)).observe(tabs, { childList: true, subtree: true, attributes: true });
  }

  /** The path of the file the editor shows (the active tab). */
  shownPath() {
    return /** @type {HTMLElement|null} */ (document.querySelector("#tabs .tab.active"))?.dataset.path ?? null;
  }

  /**
   * Light the lines of these [option, state] pairs that are in the shown file, and the
   * conditions of `why` (the server's decision path) when its option is written there.
   * @param {[string, string][]} path @param {Record<string, {path: string, states: Record<string, number>}>} sources
   * @param {any} [why]
   */
  set(path, sources, why = null) {
    this._path = path;
    this._sources = sources;
    this._why = why;
    const dom = this.editor.querySelector(".cm-editor");
    const view = dom ? EditorView.findFromDOM(/** @type {HTMLElement} */ (dom)) : null;
    if (!view) return;
    const shown = this.shownPath();
    /** @type {Mark[]} */
    const marks = path.filter(([option]) => sources[option]?.path === shown)
      .map(([option, state]) => sources[option].states[state]).filter((l) => l !== undefined)
      .map((line) => ({ line, cls: "cm-sim-active" }));
    if (why && sources[why.option]?.path === shown) {
      for (const step of why.steps) {
        const reads = Object.entries(step.reads).map(([k, v]) => `${k} = ${v ?? "?"}`).join(", ");
        marks.push({ line: step.line, cls: step.value ? "cm-sim-why-true" : "cm-sim-why-false",
          why: `${step.value ? "true" : "false"}${reads ? `  (${reads})` : ""}` });
      }
      marks.push({ line: why.leaf_line, cls: "cm-sim-why-leaf", why: `fired: ${why.state} \u2192 ${why.target}` });
    }
    const missing = view.state.field(simLines, false) === undefined;
    const key = `${shown}|${JSON.stringify(marks)}`;
    if (key === this._key && !missing) return;
    this._key = key;
    view.dispatch({ effects: missing ? [StateEffect.appendConfig.of(simLines), setLines.of(marks)] : setLines.of(marks) });
  }
}
