// @ts-check
// Talking to the IDE server: the file API over HTTP and the editor protocol over one websocket.
// See editor/server/app.py for the message types.

/** @param {string} url @param {RequestInit} [init] */
async function fetchJson(url, init) {
  const response = await fetch(url, init);
  let body = null;
  try { body = await response.json(); } catch { body = null; }
  if (!response.ok) {
    const error = /** @type {Error & {status?: number}} */ (new Error(body?.error ?? `HTTP ${response.status}`));
    error.status = response.status;
    throw error;
  }
  return body;
}

export const http = {
  project: () => fetchJson("/api/project"),
  files: () => fetchJson("/api/files"),
  /** @param {string} path */
  read: (path) => fetchJson(`/api/file?path=${encodeURIComponent(path)}`),
  /** @param {string} path @param {string} text @param {{encoding?: string, baseSha?: string|null}} [opts] */
  write: (path, text, opts = {}) => fetchJson(`/api/file?path=${encodeURIComponent(path)}`, {
    method: "PUT",
    headers: { "content-type": "application/json" },
    body: JSON.stringify({ text, encoding: opts.encoding, base_sha256: opts.baseSha ?? undefined }),
  }),
  /** @param {string} path */
  remove: (path) => fetchJson(`/api/file?path=${encodeURIComponent(path)}`, { method: "DELETE" }),
};

/**
 * The websocket connection: push messages (`analysis`, `graph`, `disk`) go to `onMessage`,
 * replies resolve the promise returned by `request`. It reconnects by itself; `onOpen` runs
 * after every (re)connection so the caller can send its buffers again.
 */
export class Channel {
  /** @param {{onMessage: (m: any) => void, onOpen: () => void, onStatus: (s: "connecting"|"open"|"offline") => void}} handlers */
  constructor(handlers) {
    this._handlers = handlers;
    /** @type {WebSocket|null} */
    this._socket = null;
    this._nextId = 1;
    /** @type {Map<number, {resolve: (v: any) => void, reject: (e: Error) => void, timer: number}>} */
    this._pending = new Map();
    this._retry = 250;
    this._wasOpen = false; // once connected, every later moment without a connection is "offline"
    this._connect();
  }

  _connect() {
    this._handlers.onStatus(this._wasOpen ? "offline" : "connecting");
    const scheme = location.protocol === "https:" ? "wss" : "ws";
    const socket = new WebSocket(`${scheme}://${location.host}/ws`);
    this._socket = socket;
    socket.onopen = () => {
      this._retry = 250;
      this._wasOpen = true;
      this._handlers.onStatus("open");
      this._handlers.onOpen();
    };
    socket.onmessage = (event) => {
      let message;
      try { message = JSON.parse(event.data); } catch { return; }
      if (message.type === "reply" && this._pending.has(message.id)) {
        const pending = /** @type {any} */ (this._pending.get(message.id));
        this._pending.delete(message.id);
        clearTimeout(pending.timer);
        if (message.error) pending.reject(Object.assign(new Error(message.error), { status: message.status }));
        else pending.resolve(message.result);
        return;
      }
      this._handlers.onMessage(message);
    };
    socket.onclose = () => {
      this._handlers.onStatus("offline");
      for (const pending of this._pending.values()) pending.reject(new Error("connection closed"));
      this._pending.clear();
      setTimeout(() => this._connect(), this._retry);
      this._retry = Math.min(this._retry * 2, 5000);
    };
  }

  get isOpen() { return this._socket?.readyState === WebSocket.OPEN; }

  /** Send a message without waiting for an answer (dropped while disconnected; onOpen resends state). @param {object} message */
  send(message) {
    if (this.isOpen) /** @type {WebSocket} */ (this._socket).send(JSON.stringify(message));
  }

  /**
   * Send a request and wait for its reply.
   * @param {string} type @param {object} [payload] @param {number} [timeoutMs]
   * @returns {Promise<any>}
   */
  request(type, payload = {}, timeoutMs = 15000) {
    if (!this.isOpen) return Promise.reject(new Error("not connected"));
    const id = this._nextId++;
    return new Promise((resolve, reject) => {
      const timer = window.setTimeout(() => {
        this._pending.delete(id);
        reject(new Error(`${type}: no answer`));
      }, timeoutMs);
      this._pending.set(id, { resolve, reject, timer });
      this.send({ ...payload, type, id });
    });
  }
}
