// @ts-check
/** @file The '?' overlay listing every shortcut (from views/shortcuts.js). */
import { byId, make, assign } from './dom.js';
import { SHORTCUTS } from './shortcuts.js';

/** @typedef {import('../state/update.js').AppState} AppState */

export class HelpOverlay {
  /** @param {(open: boolean) => void} onToggle */
  constructor(onToggle) {
    this.root = byId('help', HTMLElement);
    const body = byId('help-body', HTMLElement);
    /** @type {string | null} */
    let group = null;
    for (const s of SHORTCUTS) {
      if (s.help === false) continue;
      if (s.group !== group) {
        group = s.group;
        body.append(make('h3', '', group));
      }
      const row = make('div', 'help-row');
      const keys = make('span');
      for (const k of (s.shown ?? s.keys.join(' / ')).split(' / ')) keys.append(make('kbd', '', k));
      row.append(make('span', '', s.label), keys);
      body.append(row);
    }
    byId('help-btn', HTMLButtonElement).addEventListener('click', () => onToggle(this.root.hidden));
    byId('help-close', HTMLButtonElement).addEventListener('click', () => onToggle(false));
    this.root.addEventListener('pointerdown', (e) => { if (e.target === this.root) onToggle(false); });
  }

  /** @param {AppState} s */
  render(s) {
    assign(this.root, 'hidden', !s.helpOpen);
  }
}
