// @ts-check
/** @file The top bar: scene name and the connection indicator. */
import { byId, assign } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */

/**
 * The dot color and words for the connection indicator.
 * @param {AppState['connection']} c @param {number} nowMs  performance.now().
 * @returns {{ tone: 'ok' | 'warn' | 'bad', text: string }}
 */
export function describeConnection(c, nowMs) {
  switch (c.kind) {
    case 'connected': return { tone: 'ok', text: 'connected' };
    case 'connecting': return { tone: 'warn', text: 'connecting…' };
    case 'unauthorized': return { tone: 'bad', text: 'no access: open the URL printed by tandem serve' };
    case 'reconnecting':
    case 'offline': {
      const s = c.retryAtMs === null ? 0 : Math.max(0, Math.ceil((c.retryAtMs - nowMs) / 1000));
      const prefix = c.kind === 'offline' ? 'offline' : 'reconnecting';
      return { tone: c.kind === 'offline' ? 'bad' : 'warn', text: s > 0 ? `${prefix} · retry in ${s}s` : `${prefix}…` };
    }
  }
}

export class TopBar {
  /** @param {() => void} onReconnect */
  constructor(onReconnect) {
    this.sceneName = byId('scene-name', HTMLElement);
    this.sceneMeta = byId('scene-meta', HTMLElement);
    this.conn = byId('conn', HTMLButtonElement);
    this.connText = byId('conn-text', HTMLElement);
    this.conn.addEventListener('click', onReconnect);
  }

  /** @param {AppState} s @param {number} [nowMs]  For the reconnect countdown. */
  render(s, nowMs = performance.now()) {
    const w = s.workstation;
    assign(this.sceneName, 'textContent', w ? w.scene.name : '—');
    assign(this.sceneMeta, 'textContent', w
      ? `${w.robot.name} · ${w.source}`
      : '');
    const c = describeConnection(s.connection, nowMs);
    assign(this.conn.dataset, 'tone', c.tone);
    if (this.connText.textContent !== c.text) assign(this.connText, 'textContent', c.text);
  }
}
