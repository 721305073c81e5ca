// @ts-check
/** @file The bottom status bar: last action, last error, latency, snapshot, server. */
import { byId } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */

export class StatusBar {
  constructor() {
    this.action = byId('st-action', HTMLElement);
    this.error = byId('st-error', HTMLElement);
    this.latency = byId('st-latency', HTMLElement);
    this.snapshot = byId('st-snapshot', HTMLElement);
    this.server = byId('st-server', HTMLElement);
  }

  /** @param {AppState} s */
  render(s) {
    this.action.textContent = s.status.action;
    this.error.hidden = !s.status.error;
    this.error.textContent = s.status.error ?? '';
    this.error.title = s.status.error ?? '';
    const ms = s.status.latencyMs;
    this.latency.textContent = ms === null ? '— ms' : `${ms < 10 ? ms.toFixed(1) : Math.round(ms)} ms`;
    this.snapshot.textContent = s.snapshot ? `snapshot ${s.snapshot.id}` : 'no snapshot';
    const session = s.hello.session ? ` · session ${s.hello.session.slice(0, 8)}` : '';
    this.server.textContent = (s.hello.server ?? '') + session;
  }
}
