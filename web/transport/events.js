// @ts-check
/**
 * @file The server-sent event stream with our own reconnect: EventSource retries by itself
 * only while the server answers 200, so on any error we close it and reopen it with an
 * exponential backoff, probing /version first to tell "server down" from "token rejected".
 */
import { EVENTS } from '../protocol/wire.js';
import { backoffMs, INITIAL_CONNECTION, OFFLINE_AFTER_ATTEMPTS } from './connection.js';

/** @typedef {import('./connection.js').ConnectionState} ConnectionState */

/**
 * @typedef {object} EventStreamOptions
 * @property {string} url
 * @property {() => Promise<number>} probe  Resolves to the HTTP status of a cheap API call (0 if unreachable).
 * @property {(name: string, data: any) => void} onEvent
 * @property {(state: ConnectionState) => void} onConnection
 */

export class EventStream {
  /** @param {EventStreamOptions} options */
  constructor(options) {
    this.options = options;
    /** @type {EventSource | null} */
    this.source = null;
    /** @type {ConnectionState} */
    this.state = INITIAL_CONNECTION;
    /** @type {ReturnType<typeof setTimeout> | null} */
    this.timer = null;
  }

  start() {
    this.open();
  }

  stop() {
    this.source?.close();
    this.source = null;
    if (this.timer) clearTimeout(this.timer);
    this.timer = null;
  }

  /** Reconnects now (e.g. when the operator presses the connection indicator). */
  retryNow() {
    this.stop();
    this.open();
  }

  /** @param {ConnectionState} state */
  set(state) {
    this.state = state;
    this.options.onConnection(state);
  }

  open() {
    const source = new EventSource(this.options.url, { withCredentials: true });
    this.source = source;
    source.onopen = () => this.set({ kind: 'connected', attempt: 0, retryAtMs: null });
    for (const name of EVENTS) {
      source.addEventListener(name, (e) => {
        const message = /** @type {MessageEvent<string>} */ (e);
        this.options.onEvent(name, JSON.parse(message.data));
      });
    }
    source.onerror = () => {
      source.close();
      if (this.source === source) this.source = null;
      void this.scheduleRetry();
    };
  }

  async scheduleRetry() {
    const attempt = this.state.attempt + 1;
    const status = await this.options.probe();
    if (status === 401) {
      this.set({ kind: 'unauthorized', attempt, retryAtMs: null });
      return;
    }
    const delay = backoffMs(attempt);
    const kind = attempt >= OFFLINE_AFTER_ATTEMPTS ? 'offline' : 'reconnecting';
    this.set({ kind, attempt, retryAtMs: performance.now() + delay });
    this.timer = setTimeout(() => {
      this.timer = null;
      this.open();
    }, delay);
  }
}
