// @ts-check
/** @file The bottom status bar: last action, last error, latency, snapshot, server. */
import { byId, assign } from './dom.js';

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
    assign(this.action, 'textContent', s.status.action);
    assign(this.error, 'hidden', !s.status.error);
    assign(this.error, 'textContent', s.status.error ?? '');
    assign(this.error, 'title', s.status.error ?? '');
    const ms = s.status.latencyMs;
    assign(this.latency, 'textContent', ms === null ? '— ms' : `${ms < 10 ? ms.toFixed(1) : Math.round(ms)} ms`);
    assign(this.snapshot, 'textContent', s.snapshot ? `snapshot ${s.snapshot.id}` : 'no snapshot');
    const session = s.hello.session ? ` · session ${s.hello.session.slice(0, 8)}` : '';
    assign(this.server, 'textContent', (s.hello.server ?? '') + session);
  }
}
