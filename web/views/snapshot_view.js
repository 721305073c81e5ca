// @ts-check
/**
 * @file The snapshot canvas: draws the chosen channel (color / depth / labels) of the current
 * snapshot, fetched as a blob and decoded off the main thread with createImageBitmap.
 */
import { containFit } from '../state/camera.js';
import { byId } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../state/update.js').SnapshotMode} SnapshotMode */
/** @typedef {import('../protocol/wire.js').SnapshotInfo} SnapshotInfo */

const MODE_URL = /** @type {const} */ ({ color: 'color', depth: 'depth', labels: 'labels' });

export class SnapshotView {
  /**
   * @param {(url: string) => Promise<Blob>} fetchBlob
   * @param {(mode: SnapshotMode) => void} onMode
   * @param {(message: string) => void} onError
   */
  constructor(fetchBlob, onMode, onError) {
    this.fetchBlob = fetchBlob;
    this.onError = onError;
    this.canvas = byId('snapshot-canvas', HTMLCanvasElement);
    this.msg = byId('snapshot-msg', HTMLElement);
    this.meta = byId('snapshot-meta', HTMLElement);
    this.readout = byId('snapshot-readout', HTMLElement);
    this.button = byId('snapshot-btn', HTMLButtonElement);
    this.modes = byId('snapshot-modes', HTMLElement);
    /** @type {Map<string, ImageBitmap>} */
    this.cache = new Map();
    /** What is drawn now, "id:mode". */
    this.drawn = '';
    /** What was last asked for, so a slow older fetch never overwrites a newer one. */
    this.wanted = '';
    for (const b of this.modes.querySelectorAll('button[data-mode]')) {
      const mode = /** @type {SnapshotMode} */ (/** @type {HTMLElement} */ (b).dataset.mode);
      b.addEventListener('click', () => onMode(mode));
    }
    // The selection layer lies on top; its pointer events bubble to the viewport.
    const area = byId('snapshot-area', HTMLElement);
    area.addEventListener('pointermove', (e) => this.showReadout(e));
    area.addEventListener('pointerleave', () => { this.readout.hidden = true; });
  }

  /** @param {() => void} onSnapshot */
  onSnapshot(onSnapshot) {
    this.button.addEventListener('click', onSnapshot);
  }

  /** @param {AppState} s */
  render(s) {
    this.button.disabled = s.snapshotBusy;
    for (const b of this.modes.querySelectorAll('button[data-mode]')) {
      const on = /** @type {HTMLElement} */ (b).dataset.mode === s.snapshotMode;
      b.setAttribute('aria-checked', String(on));
    }
    const snap = s.snapshot;
    if (!snap) return;
    const t = new Date(snap.time_unix_ms);
    this.meta.textContent = `${snap.id} · ${snap.width}×${snap.height} · ${snap.source} · ${t.toLocaleTimeString()}`;
    const key = `${snap.id}:${s.snapshotMode}`;
    if (key !== this.wanted) void this.draw(snap, s.snapshotMode, key);
  }

  /** @param {SnapshotInfo} snap @param {SnapshotMode} mode @param {string} key */
  async draw(snap, mode, key) {
    this.wanted = key;
    const url = snap.urls[MODE_URL[mode]];
    try {
      let bitmap = this.cache.get(url);
      if (!bitmap) {
        bitmap = await createImageBitmap(await this.fetchBlob(url));
        this.cache.set(url, bitmap);
        if (this.cache.size > 9) {
          const oldest = this.cache.keys().next().value;
          if (oldest !== undefined) { this.cache.get(oldest)?.close(); this.cache.delete(oldest); }
        }
      }
      if (this.wanted !== key) return;
      this.canvas.width = bitmap.width;
      this.canvas.height = bitmap.height;
      const ctx = this.canvas.getContext('2d');
      if (!ctx) return;
      ctx.drawImage(bitmap, 0, 0);
      this.drawn = key;
      this.canvas.dataset.drawn = key;
      this.msg.hidden = true;
    } catch (e) {
      this.onError(`could not load the ${mode} image of ${snap.id}: ${e instanceof Error ? e.message : e}`);
    }
  }

  /** @param {PointerEvent} e */
  showReadout(e) {
    if (!this.drawn) return;
    const r = this.canvas.getBoundingClientRect();
    const f = containFit(r.width, r.height, this.canvas.width, this.canvas.height);
    const u = Math.floor((e.clientX - r.left - f.x) / f.scale);
    const v = Math.floor((e.clientY - r.top - f.y) / f.scale);
    if (u < 0 || v < 0 || u >= this.canvas.width || v >= this.canvas.height) { this.readout.hidden = true; return; }
    this.readout.hidden = false;
    this.readout.textContent = `u ${u}  v ${v}`;
  }
}
