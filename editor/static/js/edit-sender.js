// @ts-check
// When edited buffers go to the analysis: the first keystroke after a pause of IDLE_MS at once,
// later ones of a burst in the next task (edits of one task go together). No fixed wait: the server
// analyses only the newest text when edits arrive faster than it works (and does not send results
// that newer input overtook), and the graph worker lays out only the newest graph, so bursts of
// typing coalesce by themselves; a wait would only delay the last key of a burst.

const EDIT_DEBOUNCE_MS = 0;
const IDLE_MS = 250;

/** The debouncing of buffer sends, per path, with its timers. */
export class EditSender {
  /** @param {(path: string) => void} send  sends the buffer of `path` to the server now */
  constructor(send) {
    this._send = send;
    /** @type {Map<string, ReturnType<typeof setTimeout>>} pending debounced sends */
    this._timers = new Map();
    /** @type {Map<string, number>} when the buffer of a path was last sent (performance.now) */
    this._lastSent = new Map();
  }

  /** The buffer of `path` changed: send it now or in the next task. @param {string} path */
  edited(path) {
    clearTimeout(this._timers.get(path));
    if (!this._timers.has(path) && performance.now() - (this._lastSent.get(path) ?? -Infinity) > IDLE_MS) this.flush(path);
    else this._timers.set(path, setTimeout(() => this.flush(path), EDIT_DEBOUNCE_MS));
  }

  /** Whether a send of `path` is waiting. @param {string} path */
  pending(path) {
    return this._timers.has(path);
  }

  /** Send the buffer of `path` now (cancelling its debounce). @param {string} path */
  flush(path) {
    clearTimeout(this._timers.get(path));
    this._timers.delete(path);
    this._send(path);
    this._lastSent.set(path, performance.now());
  }

  /** Send every waiting buffer now. */
  flushAll() {
    for (const path of [...this._timers.keys()]) this.flush(path);
  }
}
