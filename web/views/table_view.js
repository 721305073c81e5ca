// @ts-check
/**
 * @file The segmented table (issue 14; paper 002): table.png (the snapshot greyed, front-row
 * objects tinted blue, back-row ones orange) with each object's id, colour and kind, the
 * chosen row (the other one dimmed), the target (amber), the front object blocking it (red,
 * dashed) and the one named to look behind (pink, dashed). A click reports the object under
 * it, hit-tested on table_labels.png (one id per pixel; its bounding box while that image is
 * not in). Pointer events: mouse, pen and touch alike.
 */
import { containFit, pixelUnder } from '../state/camera.js';
import { blockerOf, labelAt, objectById, objectInBox } from '../state/fetch.js';
import { byId, clearOverlay, clientSize, assign } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../protocol/wire.js').TableDoc} TableDoc */
/** @typedef {import('../protocol/wire.js').TableObject} TableObject */

/**
 * @typedef {object} TableViewCallbacks
 * @property {(id: number) => void} onClick  The object under a click (0: none).
 * @property {(id: number | null) => void} onHover
 * @property {(url: string) => Promise<Blob>} fetchBlob
 */

const ROW_COLOR = { front: 'rgb(90 160 255)', back: 'rgb(255 160 60)' };
const TARGET = 'rgb(255 210 63)';
const BLOCKER = 'rgb(255 90 90)';
const BEHIND = 'rgb(255 95 210)';

export class TableView {
  /** @param {TableViewCallbacks} cb */
  constructor(cb) {
    this.cb = cb;
    this.area = byId('table-area', HTMLElement);
    this.canvas = byId('table-canvas', HTMLCanvasElement);
    this.msg = byId('table-msg', HTMLElement);
    this.readout = byId('table-readout', HTMLElement);
    /** @type {AppState | null} */
    this.state = null;
    /** The images of one table doc. */
    /** @type {{ table: TableDoc | null, overlay: ImageBitmap | null, labels: Uint8ClampedArray | null, failed: boolean }} */
    this.image = { table: null, overlay: null, labels: null, failed: false };
    /** @type {unknown[]} */
    this.drawnFrom = [];
    // A click, not pointer down: a finger that scrolls the page past the table chooses nothing.
    this.canvas.addEventListener('click', (e) => {
      if (e.button !== 0) return;
      const at = this.toImage(e);
      if (!at || !this.state?.fetch.table) return;
      this.cb.onClick(this.objectAt(at));
    });
    this.canvas.addEventListener('pointermove', (e) => {
      if (e.pointerType !== 'mouse') return;
      const at = this.toImage(e);
      const id = at ? this.objectAt(at) || null : null;
      if (id !== this.state?.fetch.hover) this.cb.onHover(id);
    });
    this.canvas.addEventListener('pointerleave', () => {
      if (this.state?.fetch.hover !== null) this.cb.onHover(null);
    });
    new ResizeObserver(() => this.draw()).observe(this.canvas);
  }

  /** The image pixel (centers at integers) under a pointer, or null off the image. @param {MouseEvent} e @returns {[number, number] | null} */
  toImage(e) {
    const t = this.state?.fetch.table;
    if (!t) return null;
    return pixelUnder(this.canvas.getBoundingClientRect(), e.clientX, e.clientY, t.width, t.height);
  }

  /** The object id at an image pixel (0: none). @param {[number, number]} at */
  objectAt(at) {
    const t = this.state?.fetch.table ?? null;
    if (!t) return 0;
    const labels = this.image.table === t ? this.image.labels : null;
    const id = labels ? labelAt(labels, t.width, t.height, at[0], at[1]) : objectInBox(t, at[0], at[1]);
    return objectById(t, id) ? id : 0;
  }

  /** @param {AppState} s */
  render(s) {
    this.state = s;
    const f = s.fetch;
    const t = f.table;
    if (t && this.image.table !== t) void this.load(t);
    const busy = f.segmenting !== null;
    assign(this.msg, 'hidden', t !== null && t.table_found && !busy);
    assign(this.msg, 'textContent', busy ? `segmenting the table of ${f.segmenting}…`
      : t && !t.table_found ? `no table found${t.reason ? `: ${t.reason}` : ''}`
        : s.snapshot ? 'Segment table finds the table and the objects on it, in rows' : 'Take a snapshot, then Segment table');
    const hover = objectById(t, f.hover);
    assign(this.readout, 'hidden', !hover);
    assign(this.readout, 'textContent', hover ? `${hover.id} · ${hover.row} ${hover.color} ${hover.kind} · ${hover.points} points · ${(100 * hover.size_m.height).toFixed(0)} cm tall` : '');
    assign(this.canvas.dataset, 'hover', String(f.hover ?? ''));
    assign(this.canvas.dataset, 'target', String(f.target?.id ?? ''));
    assign(this.canvas.dataset, 'row', f.row ?? '');
    const from = [t, this.image, f.row, f.target, f.behind, f.hover];
    if (from.some((v, i) => v !== this.drawnFrom[i])) {
      this.drawnFrom = from;
      this.draw();
    }
  }

  /** Fetches table.png and table_labels.png of a table doc once. @param {TableDoc} t */
  async load(t) {
    this.image = { table: t, overlay: null, labels: null, failed: false };
    assign(this.canvas.dataset, 'labels', '');
    const labels = (async () => {
      const blob = await this.cb.fetchBlob(t.urls.labels);
      // The ids exactly as stored: no color management, no premultiplication.
      const raw = await createImageBitmap(blob, { premultiplyAlpha: 'none', colorSpaceConversion: 'none' });
      const off = new OffscreenCanvas(raw.width, raw.height);
      const ctx = off.getContext('2d', { willReadFrequently: true });
      if (!ctx || raw.width !== t.width || raw.height !== t.height) { raw.close(); throw new Error('label image of another size'); }
      ctx.drawImage(raw, 0, 0);
      raw.close();
      const rgba = ctx.getImageData(0, 0, t.width, t.height).data;
      const ids = new Uint8ClampedArray(t.width * t.height);
      for (let i = 0; i < ids.length; i++) ids[i] = rgba[4 * i];
      return ids;
    })();
    const [overlay, ids] = await Promise.allSettled([this.cb.fetchBlob(t.urls.overlay).then((b) => createImageBitmap(b)), labels]);
    if (this.image.table !== t) {
      if (overlay.status === 'fulfilled') overlay.value.close();
      return;
    }
    this.image = {
      table: t,
      overlay: overlay.status === 'fulfilled' ? overlay.value : null,
      labels: ids.status === 'fulfilled' ? ids.value : null,
      failed: overlay.status === 'rejected',
    };
    // Without the label image a click falls back on the bounding boxes.
    assign(this.canvas.dataset, 'labels', ids.status === 'fulfilled' ? 'ready' : 'failed');
    this.draw();
  }

  /** Paints the table and its marks; synchronous. */
  draw() {
    const c = this.canvas;
    const layer = clearOverlay(c);
    if (!layer) return;
    const { ctx, dpr } = layer;
    const s = this.state;
    const t = s?.fetch.table ?? null;
    assign(c.dataset, 'drawn', '');
    if (!s || !t || !t.table_found) return;
    const box = clientSize(c);
    const f = containFit(box.width, box.height, t.width, t.height);
    const k = f.scale * dpr;
    ctx.setTransform(k, 0, 0, k, f.x * dpr, f.y * dpr);
    const px = 1 / f.scale;
    const img = this.image.table === t ? this.image.overlay : null;
    if (img) ctx.drawImage(img, 0, 0, t.width, t.height);
    const fs = s.fetch;
    const blocker = blockerOf(fs);
    for (const o of t.objects) {
      // The other row, once a row is chosen, steps back.
      if (fs.row && o.row !== fs.row) {
        ctx.fillStyle = 'rgb(7 9 12 / .45)';
        ctx.fillRect(o.bbox[0], o.bbox[1], o.bbox[2], o.bbox[3]);
      }
    }
    const mark = (/** @type {TableObject | null} */ o, /** @type {string} */ color, /** @type {boolean} */ dashed, /** @type {number} */ width) => {
      if (!o) return;
      ctx.save();
      ctx.strokeStyle = color;
      ctx.lineWidth = width * px;
      if (dashed) ctx.setLineDash([6 * px, 4 * px]);
      ctx.strokeRect(o.bbox[0] - 2 * px, o.bbox[1] - 2 * px, o.bbox[2] + 4 * px, o.bbox[3] + 4 * px);
      ctx.restore();
    };
    if (fs.hover !== null && fs.hover !== fs.target?.id) mark(objectById(t, fs.hover), '#fff', false, 1.5);
    mark(blocker, BLOCKER, true, 2);
    if (fs.behind?.id !== blocker?.id) mark(objectById(t, fs.behind?.id), BEHIND, true, 2);
    mark(objectById(t, fs.target?.id), TARGET, false, 3);
    /** Labels placed so far, to keep the next one off them. @type {[number, number, number, number][]} */
    const placed = [];
    // Left to right: the chosen one first, so that it keeps its words when room is short.
    const order = [...t.objects].sort((a, b) => Number(b.id === fs.target?.id) - Number(a.id === fs.target?.id) || a.bbox[0] - b.bbox[0]);
    for (const o of order) this.drawLabel(ctx, o, px, o.id === fs.target?.id, placed);
    assign(c.dataset, 'drawn', img || (this.image.table === t && this.image.failed) ? t.snapshot : '');
  }

  /**
   * "4 yellow bottle" above the object's box, in its row's color; just "4" where the words
   * would cover a label already drawn (a small view), and lower down when even that would.
   * @param {CanvasRenderingContext2D} ctx @param {TableObject} o @param {number} px @param {boolean} chosen
   * @param {[number, number, number, number][]} placed  x, y, w, h of the labels drawn; this one is added.
   */
  drawLabel(ctx, o, px, chosen, placed) {
    ctx.save();
    ctx.font = `600 ${11 * px}px system-ui, sans-serif`;
    const h = 15 * px;
    const imageW = this.state?.fetch.table?.width ?? 0;
    const hits = (/** @type {number} */ x, /** @type {number} */ y, /** @type {number} */ w) => placed.some((r) => x < r[0] + r[2] && r[0] < x + w && y < r[1] + r[3] && r[1] < y + h);
    /** @param {string} text @param {number} y */
    const at = (text, y) => {
      const w = ctx.measureText(text).width + 8 * px;
      return { text, w, x: Math.max(0, Math.min(o.bbox[0] + o.bbox[2] / 2 - w / 2, imageW - w)), y };
    };
    const top = Math.max(0, o.bbox[1] - h - 3 * px);
    let l = at(`${o.id} ${o.color} ${o.kind}`, top);
    if (hits(l.x, l.y, l.w)) l = at(String(o.id), top);
    while (hits(l.x, l.y, l.w) && l.y < o.bbox[1] + o.bbox[3]) l.y += h + px;
    const { text, w, x, y } = l;
    placed.push([x, y, w, h]);
    ctx.fillStyle = 'rgb(7 9 12 / .8)';
    ctx.fillRect(x, y, w, h);
    ctx.fillStyle = chosen ? TARGET : ROW_COLOR[o.row];
    ctx.fillRect(x, y + h - 2 * px, w, 2 * px);
    ctx.fillStyle = '#eef3fa';
    ctx.textBaseline = 'middle';
    ctx.fillText(text, x + 4 * px, y + h / 2 - px / 2);
    ctx.restore();
  }
}
