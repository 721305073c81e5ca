// @ts-check
/**
 * @file A cue at the bottom of a scrolling column (issue 9, item 3): while panels lie below
 * the visible part it says which ("▾ Head, Objects"); a click or tap scrolls to the first.
 * Hidden when everything is in view or the column does not scroll.
 */
import { byId } from './dom.js';

export class ScrollCue {
  /** @param {string} containerId */
  constructor(containerId) {
    this.box = byId(containerId, HTMLElement);
    this.cue = byId(`${containerId}-cue`, HTMLButtonElement);
    /** @type {HTMLElement | null} */
    this.first = null;
    this.cue.addEventListener('click', () => this.first?.scrollIntoView({ block: 'start', behavior: 'smooth' }));
    this.box.addEventListener('scroll', () => this.update(), { passive: true });
    window.addEventListener('resize', () => this.update());
    new ResizeObserver(() => this.update()).observe(this.box);
  }

  /** After every state change: panels may have appeared or grown. */
  render() {
    this.update();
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
    this.cue.hidden = below.length === 0;
    this.cue.dataset.below = below.map((el) => el.id).join(' ');
    const text = `▾ ${names}`;
    if (this.cue.textContent !== text) this.cue.textContent = text;
    this.cue.title = below.length ? `More below: ${names} (scroll, or click to go there)` : '';
  }
}
