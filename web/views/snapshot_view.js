// @ts-check
/**
 * @file The snapshot canvas: draws the chosen channel (color / depth / labels) of the current
 * snapshot, or the normals image of its facet set, fetched as a blob and decoded off the main
 * thread with createImageBitmap; or, in "live" mode, the head camera's current frame copied
 * from the live <img> a few times a second (paper 001's radio button: the current image or
 * the snapshot the facets were computed on).
 */
import { containFit } from '../state/camera.js';
import { setFor } from '../state/facets.js';
import { byId, assign, setAttr } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../state/update.js').SnapshotMode} SnapshotMode */
/** @typedef {import('../protocol/wire.js').SnapshotInfo} SnapshotInfo */

const MODE_URL = /** @type {const} */ ({ color: 'color', depth: 'depth', labels: 'labels' });
/** Live frames are copied this often, ms. */
const LIVE_COPY_MS = 100;

export class SnapshotView {
  /**
   * @param {(url: string) => Promise<Blob>} fetchBlob
   * @param {(mode: SnapshotMode) => void} onMode
   * @param {(message: string) => void} onError
   * @param {(facetsId: string) => string} normalsUrl  The normals image of a facet set.
   */
  constructor(fetchBlob, onMode, onError, normalsUrl) {
    this.fetchBlob = fetchBlob;
    this.onError = onError;
    this.normalsUrl = normalsUrl;
    this.live = byId('live-img', HTMLImageElement);
    /** @type {ReturnType<typeof setInterval> | null} */
    this.liveTimer = null;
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
    assign(this.button, 'disabled', s.snapshotBusy);
    const set = setFor(s.facets, s.snapshot?.id);
    for (const b of this.modes.querySelectorAll('button[data-mode]')) {
      const el = /** @type {HTMLButtonElement} */ (b);
      setAttr(el, 'aria-checked', String(el.dataset.mode === s.snapshotMode));
      if (el.dataset.mode === 'normals') {
        assign(el, 'disabled', !set);
        assign(el, 'title', set ? `Surface normals of ${set.id} (4)` : 'Surface normals: compute the facets first (Shift F)');
      }
    }
    const snap = s.snapshot;
    const liveMode = s.snapshotMode === 'live';
    this.watchLive(liveMode && snap !== null);
    if (!snap) return;
    const t = new Date(snap.time_unix_ms);
    assign(this.meta, 'textContent', liveMode
      ? `LIVE image · facets and marks of ${snap.id} (${t.toLocaleTimeString()}) · 1 shows the snapshot`
      : `${snap.id} · ${snap.width}×${snap.height} · ${snap.source} · ${t.toLocaleTimeString()}`);
    assign(this.meta.dataset, 'live', String(liveMode));
    // Normals without a facet set show the color image until the set arrives.
    const mode = s.snapshotMode === 'normals' && !set ? 'color' : s.snapshotMode;
    const key = `${snap.id}:${mode}${mode === 'normals' && set ? `:${set.id}` : ''}`;
    if (key !== this.wanted && mode !== 'live') void this.draw(snap, mode, key, set?.id ?? null);
    if (mode === 'live' && this.wanted !== key) {
      this.wanted = key;
      this.copyLive(key);
    }
  }

  /** Starts or stops copying live frames. @param {boolean} on */
  watchLive(on) {
    if (on && !this.liveTimer) this.liveTimer = setInterval(() => this.copyLive(this.wanted), LIVE_COPY_MS);
    if (!on && this.liveTimer) {
      clearInterval(this.liveTimer);
      this.liveTimer = null;
    }
  }

  /** Draws the live <img>'s current frame. @param {string} key */
  copyLive(key) {
    const img = this.live;
    if (!img.naturalWidth || !key.endsWith(':live')) return;
    if (this.canvas.width !== img.naturalWidth || this.canvas.height !== img.naturalHeight) {
      this.canvas.width = img.naturalWidth;
      this.canvas.height = img.naturalHeight;
    }
    try {
      this.canvas.getContext('2d')?.drawImage(img, 0, 0);
    } catch {
      return; // between two frames of the stream; the next tick draws
    }
    if (this.drawn !== key) {
      this.drawn = key;
      assign(this.canvas.dataset, 'drawn', key);
      assign(this.msg, 'hidden', true);
    }
  }

  /**
   * @param {SnapshotInfo} snap @param {Exclude<SnapshotMode, 'live'>} mode @param {string} key
   * @param {string | null} facetsId  For the normals.
   */
  async draw(snap, mode, key, facetsId) {
    this.wanted = key;
    const url = mode === 'normals' ? this.normalsUrl(facetsId ?? '') : snap.urls[MODE_URL[mode]];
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
      assign(this.canvas.dataset, 'drawn', key);
      assign(this.msg, 'hidden', true);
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
    assign(this.readout, 'hidden', false);
    assign(this.readout, 'textContent', `u ${u}  v ${v}`);
  }
}
