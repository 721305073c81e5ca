// @ts-check
/** @file The top bar: scene name and the connection indicator. */
import { describeConnection } from '../transport/connection.js';
import { byId } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */

export class TopBar {
  /** @param {() => void} onReconnect */
  constructor(onReconnect) {
    this.sceneName = byId('scene-name', HTMLElement);
    this.sceneMeta = byId('scene-meta', HTMLElement);
    this.conn = byId('conn', HTMLButtonElement);
    this.connText = byId('conn-text', HTMLElement);
    this.conn.addEventListener('click', onReconnect);
  }

  /** @param {AppState} s @param {number} nowMs */
  render(s, nowMs) {
    const w = s.workstation;
    this.sceneName.textContent = w ? w.scene.name : '—';
    this.sceneMeta.textContent = w
      ? `${w.robot.name} · ${w.scene.objects.length} objects · table ${w.scene.table.height_m.toFixed(2)} m · ${w.source}`
      : '';
    const c = describeConnection(s.connection, nowMs);
    this.conn.dataset.tone = c.tone;
    if (this.connText.textContent !== c.text) this.connText.textContent = c.text;
  }
}
