// @ts-check
/** @file The activity log: what happened, newest at the bottom, kept scrolled to the end. */
import { byId, make, assign } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */

export class ActivityLog {
  constructor() {
    this.root = byId('activity', HTMLOListElement);
    /** @type {unknown} */
    this.shown = null;
  }

  /** @param {AppState} s */
  render(s) {
    if (this.shown === s.log) return;
    this.shown = s.log;
    const stick = this.root.scrollTop + this.root.clientHeight >= this.root.scrollHeight - 4;
    this.root.replaceChildren(...s.log.map((e) => {
      const li = make('li');
      assign(li.dataset, 'tone', e.tone);
      li.append(make('time', '', new Date(e.time_ms).toLocaleTimeString([], { hour12: false })), make('span', '', e.text));
      return li;
    }));
    if (stick) this.root.scrollTop = this.root.scrollHeight;
  }
}
