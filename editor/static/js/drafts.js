// @ts-check
// Unsaved buffers and the session layout survive a page reload: both live in localStorage, keyed
// by the project (a hash of its root) and the file path. A draft is removed when the file is saved.

const PREFIX = "xabsl-ide";

/** @typedef {{text: string, baseSha: string|null, encoding: string, savedAt: number}} Draft */
/** @typedef {{tabs: string[], active: string|null, graphView?: string, agent?: string|null, bottom?: string}} Layout */

export class Drafts {
  constructor() {
    /** the project's key, set by `useProject` before the first draft */
    this.key = "";
    /** @type {Map<string, number>} */
    this._timers = new Map();
    /** @type {Map<string, Draft>} */
    this._pending = new Map();
    window.addEventListener("pagehide", () => this.flush());
    window.addEventListener("beforeunload", () => this.flush());
  }

  /** The drafts and layout of the project with this key (from /api/project). @param {string} projectKey */
  useProject(projectKey) {
    this.key = projectKey;
  }

  /** @param {string} path */
  _draftKey(path) { return `${PREFIX}:${this.key}:draft:${path}`; }

  /** @param {string} path @returns {Draft|null} */
  load(path) {
    try {
      const raw = localStorage.getItem(this._draftKey(path));
      return raw ? JSON.parse(raw) : null;
    } catch {
      return null;
    }
  }

  /** Remember `text` as the unsaved content of `path` (written within 150 ms, or at page hide). @param {string} path @param {Omit<Draft, "savedAt">} draft */
  save(path, draft) {
    this._pending.set(path, { ...draft, savedAt: Date.now() });
    if (this._timers.has(path)) return;
    this._timers.set(path, window.setTimeout(() => this._write(path), 150));
  }

  /** @param {string} path */
  _write(path) {
    clearTimeout(this._timers.get(path));
    this._timers.delete(path);
    const draft = this._pending.get(path);
    this._pending.delete(path);
    if (!draft) return;
    try {
      localStorage.setItem(this._draftKey(path), JSON.stringify(draft));
    } catch {
      // storage full or disabled: the buffer is still in memory
    }
  }

  flush() {
    for (const path of [...this._pending.keys()]) this._write(path);
  }

  /** @param {string} path */
  clear(path) {
    clearTimeout(this._timers.get(path));
    this._timers.delete(path);
    this._pending.delete(path);
    localStorage.removeItem(this._draftKey(path));
  }

  /** The open tabs and the active one, as left. @returns {Layout} */
  loadLayout() {
    try {
      const raw = localStorage.getItem(`${PREFIX}:${this.key}:layout`);
      return raw ? JSON.parse(raw) : { tabs: [], active: null };
    } catch {
      return { tabs: [], active: null };
    }
  }

  /** @param {Layout} layout */
  saveLayout(layout) {
    try {
      localStorage.setItem(`${PREFIX}:${this.key}:layout`, JSON.stringify(layout));
    } catch {
      // ignore
    }
  }
}
