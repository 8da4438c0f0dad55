// @ts-check
// The simulation channel (websocket /ws/run; editor/server/run_socket.py): requests with ids
// answered by replies, and pushed messages (`run`, `frame`, `paused`, `error`) for `onMessage`.
// It reconnects by itself; the server keeps no run for a closed connection, so `onOpen` starts
// a new one.

export class RunChannel {
  /** @param {{onMessage: (m: any) => void, onOpen: () => void, onClose: () => void}} handlers */
  constructor(handlers) {
    this._handlers = handlers;
    /** @type {WebSocket|null} */
    this._socket = null;
    this._nextId = 1;
    /** @type {Map<number, {resolve: (v: any) => void, reject: (e: Error) => void}>} */
    this._pending = new Map();
    this._retry = 250;
    /** bytes received, for the bandwidth benchmark */
    this.received = 0;
    this._connect();
  }

  _connect() {
    const scheme = location.protocol === "https:" ? "wss" : "ws";
    const socket = new WebSocket(`${scheme}://${location.host}/ws/run`);
    this._socket = socket;
    socket.onopen = () => { this._retry = 250; this._handlers.onOpen(); };
    socket.onmessage = (event) => {
      this.received += event.data.length;
      let message;
      try { message = JSON.parse(event.data); } catch { return; }
      if (message.type === "reply" && this._pending.has(message.id)) {
        const pending = /** @type {any} */ (this._pending.get(message.id));
        this._pending.delete(message.id);
        if (message.error) pending.reject(Object.assign(new Error(message.error), message));
        else pending.resolve(message.result);
        return;
      }
      this._handlers.onMessage(message);
    };
    socket.onclose = () => {
      for (const pending of this._pending.values()) pending.reject(new Error("connection closed"));
      this._pending.clear();
      this._handlers.onClose();
      setTimeout(() => this._connect(), this._retry);
      this._retry = Math.min(this._retry * 2, 5000);
    };
  }

  get isOpen() { return this._socket?.readyState === WebSocket.OPEN; }

  /**
   * A command of the run and its result (rejected with the server's error, status and diagnostics).
   * @param {string} type @param {object} [fields] @returns {Promise<any>}
   */
  request(type, fields = {}) {
    if (!this.isOpen) return Promise.reject(new Error("not connected"));
    const id = this._nextId++;
    return new Promise((resolve, reject) => {
      this._pending.set(id, { resolve, reject });
      /** @type {WebSocket} */ (this._socket).send(JSON.stringify({ ...fields, type, id }));
    });
  }
}
