// @ts-check
/**
 * @file The facet view over the snapshot (paper 001, Fig. 8 bottom left; issue 5): each facet
 * in its own color (the server's facets.png), its center of gravity (circle) and principal,
 * secondary and tertiary axes (red, green, blue lines from cog_px to axes_px), the facet under
 * the pointer and the chosen one outlined, and the operator's support points. Reports input
 * only: hover, click (choose a facet), right-click or a ~500 ms touch (context menu at that
 * pixel), Shift-click or a click while marking (support point). Pointer events, so mouse, pen
 * and touch behave the same.
 */
import { containFit, pixelUnder } from '../state/camera.js';
import { LONG_PRESS_MS, LONG_PRESS_SLOP_PX, actionable, facetAtPixel, facetById, facetLine, isShown, labelsFromRgba, setFor } from '../state/facets.js';
import { byId, clearOverlay, clientSize, assign, setAttr } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../protocol/wire.js').FacetSet} FacetSet */
/** @typedef {import('../protocol/wire.js').Facet} Facet */

/**
 * @typedef {object} FacetViewCallbacks
 * @property {(facet: number | null) => void} onHover
 * @property {(facet: number | null) => void} onSelect
 * @property {(u: number, v: number, facet: number | null) => void} onMenu  Image pixel (centers at integers).
 * @property {(u: number, v: number) => void} onSupportPoint
 * @property {() => void} onToggle  The Facets button.
 * @property {() => void} onMarkSupport
 * @property {() => void} onClearSupport
 * @property {() => void} onShowAll  The "All" toggle: facets out of the work area too.
 * @property {(on: boolean) => void} onActNow  The "act now" setting (no preview, no Enter).
 * @property {(url: string) => Promise<Blob>} fetchBlob
 * @property {(facetsId: string) => string} facetsPngUrl
 */

const AXIS_COLORS = ['rgb(255 70 70)', 'rgb(70 225 90)', 'rgb(70 140 255)'];
const HALO = 'rgb(0 0 0 / 0.7)';
const HIGHLIGHT = { hover: [255, 255, 255, 70], selected: [255, 210, 63, 90] };
const OUTLINE = { hover: [255, 255, 255, 255], selected: [255, 210, 63, 255] };

export class FacetView {
  /** @param {FacetViewCallbacks} cb */
  constructor(cb) {
    this.cb = cb;
    this.area = byId('snapshot-area', HTMLElement);
    this.canvas = byId('facet-canvas', HTMLCanvasElement);
    this.button = byId('facets-btn', HTMLButtonElement);
    this.tools = byId('facet-tools', HTMLElement);
    this.selTools = byId('selection-tools', HTMLElement);
    this.info = byId('facet-info', HTMLElement);
    this.count = byId('facet-count', HTMLElement);
    this.supportBtn = byId('support-btn', HTMLButtonElement);
    this.supportOut = byId('support-out', HTMLElement);
    this.supportClear = byId('support-clear', HTMLButtonElement);
    this.allBtn = byId('facets-all-btn', HTMLButtonElement);
    this.actNow = byId('act-now', HTMLInputElement);
    /** @type {AppState | null} */
    this.state = null;
    /** facets.png of one set: the bitmap drawn and the facet id per pixel. */
    /**
     * `shown`: the same image without the facets out of the work area (drawn unless "All").
     * @type {{ id: string, bitmap: ImageBitmap | null, shown: ImageBitmap | null, labels: Uint16Array | null, failed: boolean }}
     */
    this.image = { id: '', bitmap: null, shown: null, labels: null, failed: false };
    /** Outlined facets, by "set:facet:kind". @type {Map<string, OffscreenCanvas>} */
    this.masks = new Map();
    /** A touch held down: opens the menu after LONG_PRESS_MS unless it moves or lifts. */
    /** @type {{ pointerId: number, x: number, y: number, timer: ReturnType<typeof setTimeout>, fired: boolean } | null} */
    this.press = null;
    /** @type {unknown[]} */
    this.drawnFrom = [];
    this.bindPointer();
    this.button.addEventListener('click', () => cb.onToggle());
    this.supportBtn.addEventListener('click', () => cb.onMarkSupport());
    this.supportClear.addEventListener('click', () => cb.onClearSupport());
    this.allBtn.addEventListener('click', () => cb.onShowAll());
    this.actNow.addEventListener('change', () => cb.onActNow(this.actNow.checked));
    new ResizeObserver(() => this.draw()).observe(this.canvas);
  }

  /** The facet set drawn: the newest of the snapshot shown. */
  set() {
    const s = this.state;
    return s ? setFor(s.facets, s.snapshot?.id) : null;
  }

  /**
   * The image pixel (centers at integers) under a pointer, or null off the image.
   * @param {PointerEvent | MouseEvent} e @returns {[number, number] | null}
   */
  toImage(e) {
    const snap = this.state?.snapshot;
    if (!snap) return null;
    return pixelUnder(this.canvas.getBoundingClientRect(), e.clientX, e.clientY, snap.width, snap.height);
  }

  /** @param {[number, number]} at */
  facetAt(at) {
    const set = this.set();
    if (!set) return null;
    return facetAtPixel(set, this.image.id === set.id ? this.image.labels : null, at[0], at[1], this.state?.facets.showAll ?? true);
  }

  bindPointer() {
    const c = this.canvas;
    // The browser's own menu never shows over the facets: ours does.
    c.addEventListener('contextmenu', (e) => e.preventDefault());
    c.addEventListener('pointerdown', (e) => {
      const s = this.state;
      const at = this.toImage(e);
      if (!s || !s.facets.on || !at) return;
      e.preventDefault();
      if (e.pointerType === 'mouse') {
        if (e.button === 2) this.cb.onMenu(at[0], at[1], this.facetAt(at));
        else if (e.button === 0) this.tap(at, e.shiftKey);
        return;
      }
      // Touch and pen: a tap chooses, a long press opens the menu.
      this.cancelPress();
      const press = {
        pointerId: e.pointerId, x: e.clientX, y: e.clientY, fired: false,
        timer: setTimeout(() => {
          press.fired = true;
          this.cb.onMenu(at[0], at[1], this.facetAt(at));
        }, LONG_PRESS_MS),
      };
      this.press = press;
    });
    c.addEventListener('pointermove', (e) => {
      const p = this.press;
      if (p && p.pointerId === e.pointerId && Math.hypot(e.clientX - p.x, e.clientY - p.y) > LONG_PRESS_SLOP_PX) this.cancelPress();
      if (e.pointerType !== 'mouse' || !this.state?.facets.on) return;
      const at = this.toImage(e);
      const id = at ? this.facetAt(at) : null;
      if (id !== this.state.facets.hover) this.cb.onHover(id);
    });
    c.addEventListener('pointerup', (e) => {
      const p = this.press;
      if (!p || p.pointerId !== e.pointerId) return;
      clearTimeout(p.timer);
      this.press = null;
      const at = this.toImage(e);
      if (!p.fired && at) this.tap(at, e.shiftKey);
    });
    c.addEventListener('pointercancel', () => this.cancelPress());
    c.addEventListener('pointerleave', (e) => {
      if (e.pointerType === 'mouse' && this.state?.facets.hover !== null) this.cb.onHover(null);
    });
  }

  cancelPress() {
    if (this.press) clearTimeout(this.press.timer);
    this.press = null;
  }

  /** A click or tap: a support point while marking (or with Shift), else choose the facet. @param {[number, number]} at @param {boolean} shift */
  tap(at, shift) {
    const s = this.state;
    if (!s) return;
    if (shift || s.facets.markingSupport) this.cb.onSupportPoint(at[0], at[1]);
    else this.cb.onSelect(this.facetAt(at));
  }

  /** @param {AppState} s */
  render(s) {
    this.state = s;
    const f = s.facets;
    const set = this.set();
    assign(this.area.dataset, 'facets', f.on ? 'on' : 'off');
    this.canvas.classList.toggle('active', f.on);
    assign(this.canvas, 'hidden', !f.on);
    setAttr(this.button, 'aria-pressed', String(f.on));
    assign(this.button, 'disabled', !s.snapshot);
    assign(this.tools, 'hidden', !f.on);
    assign(this.selTools, 'hidden', f.on);
    this.renderTools(s, set);
    if (set && this.image.id !== set.id) void this.load(set);
    const from = [f.on, set, f.hover, f.selected, f.supportPoints, s.snapshot, this.image, f.showAll];
    if (from.some((v, i) => v !== this.drawnFrom[i])) {
      this.drawnFrom = from;
      this.draw();
    }
  }

  /** @param {AppState} s @param {FacetSet | null} set */
  renderTools(s, set) {
    const f = s.facets;
    const list = actionable(set, f.showAll);
    const hidden = actionable(set).length - actionable(set, false).length;
    assign(this.count, 'textContent', set ? `${list.length} facet${list.length === 1 ? '' : 's'}${hidden && !f.showAll ? ` (+${hidden} hidden)` : ''} · ${Math.round(set.timings_ms.total ?? 0)} ms · support ${set.support.source}` : '');
    setAttr(this.allBtn, 'aria-pressed', String(f.showAll));
    assign(this.allBtn, 'disabled', !set || hidden === 0);
    assign(this.allBtn, 'title', hidden ? `${f.showAll ? 'Hide' : 'Show'} the ${hidden} facet${hidden === 1 ? '' : 's'} off the support or out of reach (wall, floor, table edge) (Y)` : 'Every facet lies in the work area (Y)');
    assign(this.actNow, 'checked', s.actNow);
    assign(this.count, 'title', set ? `${set.id}: ${Object.entries(set.timings_ms).map(([k, v]) => `${k} ${v.toFixed(1)} ms`).join(', ')}` : '');
    const shown = facetById(set, f.hover ?? f.selected);
    const busy = f.computing !== null && f.computing === s.snapshot?.id;
    assign(this.info.dataset, 'tone', f.error ? 'bad' : '');
    assign(this.info, 'textContent', f.error ? f.error
      : busy ? 'computing facets…'
        : f.acting ? `${f.acting}…`
          : shown ? `${facetLine(shown)} · ${shown.actions.filter((a) => a.feasible).map((a) => a.kind).join(', ') || 'no action'}`
            : set ? (list.length ? 'right-click (long-press) a facet or any pixel for actions' : 'no facets found: right-click to act here')
              : s.snapshot ? '' : 'take a snapshot first');
    const n = f.supportSnapshotId === s.snapshot?.id ? f.supportPoints.length : 0;
    setAttr(this.supportBtn, 'aria-pressed', String(f.markingSupport));
    assign(this.supportBtn, 'disabled', !s.snapshot);
    assign(this.supportOut, 'textContent', f.markingSupport ? `click point ${n + 1} of 3` : n === 3 ? 'operator plane' : n ? `${n}/3` : set ? set.support.source : '');
    assign(this.supportClear, 'disabled', n === 0 && set?.support.source !== 'operator');
    assign(this.canvas.dataset, 'support', String(n));
  }

  /**
   * Fetches facets.png once per set: the bitmap to draw and, from its pixels, the facet id of
   * each pixel (nearest color_rgb).
   * @param {FacetSet} set
   */
  async load(set) {
    this.image = { id: set.id, bitmap: null, shown: null, labels: null, failed: false };
    try {
      const blob = await this.cb.fetchBlob(this.cb.facetsPngUrl(set.id));
      const [bitmap, raw] = await Promise.all([
        createImageBitmap(blob),
        createImageBitmap(blob, { premultiplyAlpha: 'none', colorSpaceConversion: 'none' }),
      ]);
      const off = new OffscreenCanvas(raw.width, raw.height);
      const ctx = off.getContext('2d', { willReadFrequently: true });
      if (!ctx) throw new Error('no 2D context');
      ctx.drawImage(raw, 0, 0);
      const sameSize = raw.width === set.width && raw.height === set.height;
      raw.close();
      const data = sameSize ? ctx.getImageData(0, 0, set.width, set.height) : null;
      const labels = data ? labelsFromRgba(data.data, set.width, set.height, set) : null;
      const shown = data && labels ? await withoutHidden(bitmap, data, labels, set) : null;
      if (this.image.id !== set.id) { bitmap.close(); shown?.close(); return; }
      this.image = { id: set.id, bitmap, shown, labels, failed: false };
    } catch {
      // Without the image the facets still show their COG and axes, hit-tested by bounding box.
      if (this.image.id === set.id) this.image = { id: set.id, bitmap: null, shown: null, labels: null, failed: true };
    }
    this.masks.clear();
    this.draw();
  }

  /**
   * One facet's pixels tinted and its boundary traced, from the label map (cached).
   * @param {FacetSet} set @param {number} id @param {'hover' | 'selected'} kind
   */
  mask(set, id, kind) {
    const labels = this.image.id === set.id ? this.image.labels : null;
    if (!labels) return null;
    const key = `${set.id}:${id}:${kind}`;
    let m = this.masks.get(key);
    if (m) return m;
    const w = set.width, h = set.height;
    m = new OffscreenCanvas(w, h);
    const ctx = m.getContext('2d');
    if (!ctx) return null;
    const img = ctx.createImageData(w, h);
    const fill = HIGHLIGHT[kind], edge = OUTLINE[kind];
    for (let v = 0; v < h; v++) {
      for (let u = 0; u < w; u++) {
        const i = v * w + u;
        if (labels[i] !== id) continue;
        const border = u === 0 || v === 0 || u === w - 1 || v === h - 1 ||
          labels[i - 1] !== id || labels[i + 1] !== id || labels[i - w] !== id || labels[i + w] !== id;
        img.data.set(border ? edge : fill, 4 * i);
      }
    }
    ctx.putImageData(img, 0, 0);
    if (this.masks.size > 16) this.masks.clear();
    this.masks.set(key, m);
    return m;
  }

  /** Paints the layer; synchronous. */
  draw() {
    const c = this.canvas;
    const layer = clearOverlay(c);
    if (!layer) return;
    const { ctx, dpr } = layer;
    const s = this.state;
    const set = this.set();
    assign(c.dataset, 'facetsId', set?.id ?? '');
    assign(c.dataset, 'drawn', '');
    if (!s || !s.facets.on || !s.snapshot) return;
    const f = containFit(clientSize(c).width, clientSize(c).height, s.snapshot.width, s.snapshot.height);
    const k = f.scale * dpr;
    ctx.setTransform(k, 0, 0, k, f.x * dpr, f.y * dpr);
    const px = 1 / f.scale;
    if (set) {
      ctx.imageSmoothingEnabled = false;
      const img = this.image.id === set.id ? (s.facets.showAll ? this.image.bitmap : this.image.shown ?? this.image.bitmap) : null;
      if (img) ctx.drawImage(img, 0, 0);
      const { hover, selected } = s.facets;
      if (selected !== null) this.drawHighlight(ctx, set, selected, 'selected', px);
      if (hover !== null && hover !== selected) this.drawHighlight(ctx, set, hover, 'hover', px);
      for (const facet of actionable(set, s.facets.showAll)) this.drawMarks(ctx, facet, px, facet.id === selected || facet.id === hover);
      assign(c.dataset, 'drawn', this.image.id === set.id && (this.image.bitmap || this.image.failed) ? set.id : '');
    }
    assign(c.dataset, 'hover', String(s.facets.hover ?? ''));
    assign(c.dataset, 'selected', String(s.facets.selected ?? ''));
    if (s.facets.supportSnapshotId === s.snapshot.id) this.drawSupport(ctx, s.facets.supportPoints, px);
  }

  /**
   * @param {CanvasRenderingContext2D} ctx @param {FacetSet} set @param {number} id
   * @param {'hover' | 'selected'} kind @param {number} px
   */
  drawHighlight(ctx, set, id, kind, px) {
    const m = this.mask(set, id, kind);
    if (m) {
      ctx.drawImage(m, 0, 0);
      return;
    }
    // No label map: the bounding box stands in.
    const facet = facetById(set, id);
    if (!facet) return;
    const [u0, v0, u1, v1] = facet.bbox_px;
    ctx.save();
    ctx.lineWidth = 2 * px;
    ctx.strokeStyle = kind === 'selected' ? 'rgb(255 210 63)' : '#fff';
    ctx.strokeRect(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
    ctx.restore();
  }

  /**
   * COG circle and the three axes (pixel centers at +0.5 in edge coordinates).
   * @param {CanvasRenderingContext2D} ctx @param {Facet} facet @param {number} px @param {boolean} strong
   */
  drawMarks(ctx, facet, px, strong) {
    if (!facet.cog_px) return;
    const o = /** @type {[number, number]} */ ([facet.cog_px[0] + 0.5, facet.cog_px[1] + 0.5]);
    const width = (strong ? 3 : 1.6) * px;
    ctx.save();
    ctx.lineCap = 'round';
    // Many facets: the chosen and hovered ones stand out.
    ctx.globalAlpha = strong ? 1 : 0.8;
    // Tertiary first, so the principal axis lies on top.
    for (let i = 2; i >= 0; i--) {
      const e = facet.axes_px[i];
      if (!e) continue;
      const b = /** @type {[number, number]} */ ([e[0] + 0.5, e[1] + 0.5]);
      ctx.strokeStyle = HALO;
      ctx.lineWidth = width + 2 * px;
      ctx.beginPath(); ctx.moveTo(o[0], o[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
      ctx.strokeStyle = AXIS_COLORS[i];
      ctx.lineWidth = width;
      ctx.beginPath(); ctx.moveTo(o[0], o[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
    }
    ctx.beginPath();
    ctx.arc(o[0], o[1], (strong ? 5 : 4) * px, 0, 2 * Math.PI);
    ctx.fillStyle = '#fff';
    ctx.fill();
    ctx.lineWidth = 1.5 * px;
    ctx.strokeStyle = HALO;
    ctx.stroke();
    ctx.font = `600 ${11 * px}px system-ui, sans-serif`;
    ctx.lineWidth = 3 * px;
    ctx.strokeText(String(facet.id), o[0] + 6 * px, o[1] - 6 * px);
    ctx.fillText(String(facet.id), o[0] + 6 * px, o[1] - 6 * px);
    ctx.restore();
  }

  /** @param {CanvasRenderingContext2D} ctx @param {[number, number][]} pts @param {number} px */
  drawSupport(ctx, pts, px) {
    if (pts.length === 0) return;
    ctx.save();
    const c = pts.map(([u, v]) => /** @type {[number, number]} */ ([u + 0.5, v + 0.5]));
    if (c.length > 1) {
      ctx.setLineDash([5 * px, 3 * px]);
      ctx.strokeStyle = '#ff5fd2';
      ctx.lineWidth = 1.6 * px;
      ctx.beginPath();
      c.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(x, y) : ctx.lineTo(x, y)));
      if (c.length === 3) ctx.closePath();
      ctx.stroke();
      ctx.setLineDash([]);
    }
    for (const [x, y] of c) {
      ctx.beginPath();
      ctx.arc(x, y, 5 * px, 0, 2 * Math.PI);
      ctx.fillStyle = '#ff5fd2';
      ctx.fill();
      ctx.lineWidth = 1.5 * px;
      ctx.strokeStyle = HALO;
      ctx.stroke();
    }
    ctx.restore();
  }
}

/**
 * facets.png without the facets out of the work area (their pixels made transparent), or the
 * same bitmap when every facet is in it.
 * @param {ImageBitmap} bitmap @param {ImageData} data  The image's straight-alpha pixels.
 * @param {Uint16Array} labels @param {FacetSet} set @returns {Promise<ImageBitmap>}
 */
async function withoutHidden(bitmap, data, labels, set) {
  const hidden = new Set(set.facets.filter((f) => !isShown(f, false)).map((f) => f.id));
  if (hidden.size === 0) return bitmap;
  const out = new ImageData(new Uint8ClampedArray(data.data), data.width, data.height);
  for (let i = 0; i < labels.length; i++) if (hidden.has(labels[i])) out.data[4 * i + 3] = 0;
  return createImageBitmap(out, { premultiplyAlpha: 'default' });
}
