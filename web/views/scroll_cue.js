// @ts-check
/**
 * @file A cue at the bottom of a scrolling column (issue 9, item 3): while panels lie below
 * the visible part it says which ("▾ Head, Objects"); a click or tap scrolls to the first.
 * Hidden when everything is in view or the column does not scroll. Drives itself (scroll and
 * resize observers), so it is not one of the views rendered per state change.
 */
import { byId, assign } from './dom.js';

export class ScrollCue {
  /** @param {string} containerId */
  constructor(containerId) {
    this.box = byId(containerId, HTMLElement);
    this.cue = byId(`${containerId}-cue`, HTMLButtonElement);
    /** @type {HTMLElement | null} */
    this.first = null;
    this.cue.addEventListener('click', () => this.first?.scrollIntoView({ block: 'start', behavior: 'smooth' }));
    this.box.addEventListener('scroll', () => this.update(), { passive: true });
    // Panels appear, hide and grow with the state: each such change resizes a panel or the
    // column, and a ResizeObserver reports it after layout, where reading boxes is free.
    // (Measuring on every render instead forced a layout per state change: ~1-2 ms, several
    // times per stroke.)
    const observer = new ResizeObserver(() => this.update());
    observer.observe(this.box);
    for (const el of this.box.querySelectorAll(':scope > section.panel')) observer.observe(el);
  }

  /** Recomputes what lies below the fold (cheap: a few bounding boxes). */
  update() {
    const box = this.box.getBoundingClientRect();
    const scrolls = this.box.scrollHeight > this.box.clientHeight + 2;
    /** @type {HTMLElement[]} */
    const below = [];
    if (scrolls) {
      for (const el of this.box.querySelectorAll(':scope > section.panel')) {
        if (!(el instanceof HTMLElement) || el.hidden) continue;
        // Below the fold: less than 40 px of it visible.
        if (el.getBoundingClientRect().top > box.bottom - 40) below.push(el);
      }
    }
    this.first = below[0] ?? null;
    const names = below.map((el) => el.getAttribute('aria-label') ?? el.id).join(', ');
    assign(this.cue, 'hidden', below.length === 0);
    assign(this.cue.dataset, 'below', below.map((el) => el.id).join(' '));
    const text = `▾ ${names}`;
    if (this.cue.textContent !== text) assign(this.cue, 'textContent', text);
    assign(this.cue, 'title', below.length ? `More below: ${names} (scroll, or click to go there)` : '');
  }
}
