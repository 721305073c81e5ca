// @ts-check
/** @file Thumbnails of this session's snapshots; clicking (or tapping) one shows it. */
import { byId, make, assign, setAttr } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */

export class HistoryView {
  /** @param {(id: string) => void} onSelect */
  constructor(onSelect) {
    this.root = byId('history', HTMLElement);
    this.count = byId('history-count', HTMLElement);
    /** @type {unknown} */
    this.shownList = null;
    this.root.addEventListener('click', (e) => {
      const thumb = e.target instanceof Element ? e.target.closest('button.thumb') : null;
      if (thumb instanceof HTMLElement && thumb.dataset.id) onSelect(thumb.dataset.id);
    });
  }

  /** @param {AppState} s */
  render(s) {
    if (this.shownList !== s.snapshots) {
      this.shownList = s.snapshots;
      assign(this.count, 'textContent', s.snapshots.length ? String(s.snapshots.length) : '');
      if (s.snapshots.length) {
        // Newest first: the one just taken is where the eye is.
        this.root.replaceChildren(...[...s.snapshots].reverse().map((snap) => {
          const b = make('button', 'thumb');
          b.type = 'button';
          assign(b.dataset, 'id', snap.id);
          assign(b, 'title', `Show ${snap.id}`);
          const img = make('img');
          img.loading = 'lazy';
          assign(img, 'alt', snap.id);
          assign(img, 'src', snap.urls.color);
          b.append(img, make('span', '', `${snap.id} · ${new Date(snap.time_unix_ms).toLocaleTimeString()}`));
          return b;
        }));
      }
    }
    for (const b of this.root.querySelectorAll('button.thumb')) {
      setAttr(b, 'aria-current', String(/** @type {HTMLElement} */ (b).dataset.id === s.snapshot?.id));
    }
  }
}
