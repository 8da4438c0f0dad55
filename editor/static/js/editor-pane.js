// @ts-check
// The editor area: one CodeMirror view whose EditorState is swapped per tab. Owns the documents
// (CodeMirror's immutable states), knows the last saved text of each, and reports edits and
// cursor moves through callbacks; the app state (state.js) only learns dirty flags and versions.
import { basicSetup, EditorView, EditorState, keymap, indentUnit, toggleComment, indentWithTab } from "../vendor/codemirror.js";
import { xabsl } from "./xabsl-language.js";
import { lintExtensions, diagnosticsFor } from "./lint.js";
import { languageFeatures } from "./language-features.js";

/**
 * @typedef {{
 *   onEdit: (path: string, text: string, dirty: boolean) => void,
 *   onCursor: (path: string, offset: number) => void,
 *   services: import("./language-features.js").Services,
 * }} PaneHandlers
 */

export class EditorPane {
  /** @param {HTMLElement} parent @param {PaneHandlers} handlers */
  constructor(parent, handlers) {
    this._handlers = handlers;
    /** @type {Map<string, EditorState>} */
    this._states = new Map();
    /** @type {Map<string, string>} the diagnostics shown per path (JSON), to skip repeats */
    this._shown = new Map();
    /** @type {Map<string, string>} last saved (disk) text per path */
    this._saved = new Map();
    /** @type {string|null} */
    this.path = null;
    const pane = this; // Mod-s (save) is bound on the window by main.js, not here
    this._extensions = [
      basicSetup,
      xabsl(),
      indentUnit.of("  "),
      EditorState.tabSize.of(2),
      ...lintExtensions(),
      languageFeatures(handlers.services),
      keymap.of([
        { key: "Mod-/", run: toggleComment },
        indentWithTab,
      ]),
      EditorView.updateListener.of((update) => {
        const path = pane.path;
        if (!path) return;
        if (update.docChanged) {
          const text = update.state.doc.toString();
          handlers.onEdit(path, text, text !== pane._saved.get(path));
        }
        if (update.docChanged || update.selectionSet) handlers.onCursor(path, update.state.selection.main.head);
      }),
    ];
    this.view = new EditorView({ parent, state: EditorState.create({ doc: "", extensions: [EditorView.editable.of(false)] }) });
  }

  /** @param {string} path */
  has(path) { return this._states.has(path); }

  /**
   * Open a document (or replace its content when `text` differs and `replace` is set).
   * @param {string} path @param {string} text  the editor text @param {string} saved  the disk text
   */
  open(path, text, saved) {
    this._saved.set(path, saved);
    if (!this._states.has(path)) {
      this._states.set(path, EditorState.create({ doc: text, extensions: this._extensions }));
    }
  }

  /** Show the document of `path`. @param {string} path */
  show(path) {
    if (this.path === path) return;
    if (this.path && this._states.has(this.path)) this._states.set(this.path, this.view.state);
    const state = this._states.get(path);
    if (!state) return;
    this.path = path;
    this.view.setState(state);
  }

  /** @param {string} path */
  close(path) {
    if (this.path === path) {
      this.path = null;
      this.view.setState(EditorState.create({ doc: "", extensions: [EditorView.editable.of(false)] }));
    }
    this._states.delete(path);
    this._saved.delete(path);
    this._shown.delete(path);
  }

  /** @param {string} path @returns {EditorState|undefined} */
  _state(path) {
    return path === this.path ? this.view.state : this._states.get(path);
  }

  /** @param {string} path */
  text(path) {
    return this._state(path)?.doc.toString() ?? null;
  }

  /** @param {string} path */
  savedText(path) { return this._saved.get(path) ?? null; }

  /** Record that `text` is now what the disk holds. @param {string} path @param {string} text */
  markSaved(path, text) { this._saved.set(path, text); }

  /** Replace the whole document (reload from disk), keeping the cursor where possible. @param {string} path @param {string} text */
  replace(path, text) {
    this._saved.set(path, text);
    const state = this._state(path);
    if (!state) return;
    const head = Math.min(state.selection.main.head, text.length);
    const spec = { changes: { from: 0, to: state.doc.length, insert: text }, selection: { anchor: head } };
    if (path === this.path) this.view.dispatch(spec);
    else this._states.set(path, state.update(spec).state);
  }

  /**
   * Text edits at line, column (from 1) and length, all UTF-16, as refactoring plans give them;
   * an edit may reach over line ends (a removed line). Returns how many were applied.
   * @param {string} path @param {{line: number, col: number, length: number, text: string}[]} edits
   */
  applyPlanEdits(path, edits) {
    const state = this._state(path);
    if (!state) return 0;
    const doc = state.doc;
    const changes = edits.filter((e) => e.line >= 1 && e.line <= doc.lines).map((e) => {
      const from = Math.min(doc.line(e.line).from + e.col - 1, doc.length);
      return { from, to: Math.min(from + e.length, doc.length), insert: e.text };
    });
    if (!changes.length) return 0;
    if (path === this.path) {
      this.view.dispatch({ changes });
    } else {
      const next = state.update({ changes }).state;
      this._states.set(path, next);
      const text = next.doc.toString();
      this._handlers.onEdit(path, text, text !== this._saved.get(path));
    }
    return changes.length;
  }

  /** Show the project's diagnostics in every open document. @param {import("./state.js").DiagnosticJson[]} diagnostics @param {Record<string, number>} versions @param {Record<string, number>} current */
  setDiagnostics(diagnostics, versions, current) {
    for (const path of this._states.keys()) {
      // Only apply results computed from the text the document has now; newer ones follow.
      if (versions[path] !== undefined && versions[path] !== current[path]) continue;
      const state = this._state(path);
      if (!state) continue;
      const own = JSON.stringify(diagnostics.filter((d) => d.path === path));
      if (this._shown.get(path) === own) continue; // unchanged: no transaction (keeps tooltips open)
      this._shown.set(path, own);
      const spec = diagnosticsFor(state, path, diagnostics, this._handlers.services.quickFix);
      if (path === this.path) this.view.dispatch(spec);
      else this._states.set(path, state.update(spec).state);
    }
  }

  /**
   * Put the cursor at line/col (1-based; preferred, since they survive CR LF normalisation) or at
   * `offset` of the shown document, and scroll there.
   * @param {number|null} offset @param {number} [line] @param {number} [col]
   */
  jump(offset, line, col) {
    const doc = this.view.state.doc;
    let pos = offset;
    if (line) {
      const l = doc.line(Math.min(line, doc.lines));
      pos = Math.min(l.from + Math.max(0, (col ?? 1) - 1), l.to);
    }
    pos = Math.max(0, Math.min(pos ?? 0, doc.length));
    this.view.dispatch({ selection: { anchor: pos }, effects: EditorView.scrollIntoView(pos, { y: "center" }) });
    this.view.focus();
  }

  get cursor() { return this.view.state.selection.main.head; }
}
