// @ts-check
/** @file The scene's objects, with their color, label id and position. */
import { byId, make } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */

export class ObjectsList {
  /** @param {(name: string, xyzM: number[]) => void} [onLook] called when an object is clicked */
  constructor(onLook) {
    this.onLook = onLook;
    this.list = byId('objects', HTMLUListElement);
    this.count = byId('objects-count', HTMLElement);
    /** @type {unknown} */
    this.shown = null;
  }

  /** @param {AppState} s */
  render(s) {
    const w = s.workstation;
    if (!w || this.shown === w.scene) return;
    this.shown = w.scene;
    this.count.textContent = String(w.scene.objects.length);
    this.list.replaceChildren(...w.scene.objects.map((o) => {
      const li = make('li');
      const swatch = make('span', 'swatch');
      const [r, g, b] = o.rgba.map((c) => Math.round(c * 255));
      swatch.style.background = `rgb(${r} ${g} ${b})`;
      const name = make('span', '', o.name.replaceAll('_', ' '));
      const pos = make('span', 'pos mono', `#${o.label}  ${o.xyz_m.map((v) => v.toFixed(2)).join(', ')} m`);
      li.append(swatch, name, pos);
      if (this.onLook) {
        li.tabIndex = 0;
        li.title = `Point the head at the ${o.name.replaceAll('_', ' ')} (click or Enter)`;
        li.classList.add('clickable');
        const look = () => this.onLook?.(o.name, o.xyz_m);
        li.addEventListener('click', look);
        li.addEventListener('keydown', (e) => {
          if (e.key === 'Enter') {
            e.preventDefault();
            e.stopPropagation();
            look();
          }
        });
      }
      return li;
    }));
  }
}
