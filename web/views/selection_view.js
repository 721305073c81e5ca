// @ts-check
/**
 * @file The object selection over the snapshot (paper 000, Fig. 3): drag a rectangle (green),
 * paint object (red) and background (blue) strokes, see the mask as a translucent overlay with
 * its outline, and the fitted model with its grasp arrows. Draws on a canvas laid over the
 * snapshot at the screen's resolution; reports finished rectangles and strokes, nothing else.
 * Pointer events only, so mouse, pen and touch behave the same; the right mouse button paints
 * background whatever the tool.
 */
import { containFit, project, rigidFromPose } from '../state/camera.js';
import { BRUSH_LIMITS_PX, currentDoc, canRedo, canUndo, fitMarkers, percentile, shownMode } from '../state/selection.js';
import { byId, clearOverlay, clientSize, assign, setAttr } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../state/selection.js').SelectionState} SelectionState */
/** @typedef {import('../state/selection.js').SelectionTool} SelectionTool */
/** @typedef {import('../protocol/wire.js').SegmentationMode} SegmentationMode */
/** @typedef {import('../protocol/wire.js').Stroke} Stroke */
/** @typedef {import('../protocol/wire.js').PixelRect} PixelRect */
/** @typedef {import('../protocol/wire.js').SnapshotInfo} SnapshotInfo */
/** @typedef {import('../protocol/wire.js').SelectionAnswer} SelectionAnswer */

/**
 * @typedef {object} SelectionCallbacks
 * @property {(rect: PixelRect, releasedAt: number) => void} onRect
 * @property {(stroke: Stroke, releasedAt: number) => void} onStroke
 * @property {(tool: SelectionTool) => void} onTool
 * @property {(brushPx: number) => void} onBrush
 * @property {(op: 'undo' | 'redo' | 'clear') => void} onEdit
 * @property {(mode: SegmentationMode) => void} onMode
 * @property {(url: string) => Promise<Blob>} fetchBlob
 */

const COLORS = {
  rect: '#3ddc84',
  fg: 'rgb(255 69 58)',
  bg: 'rgb(40 140 255)',
  mask: 'rgb(255 200 40 / 0.34)',
  outline: '#ffd23f',
  halo: 'rgb(0 0 0 / 0.65)',
};
const MIN_RECT_PX = 4;
/** @type {Record<SegmentationMode, string>} */
const MODE_NAMES = { color: 'RGB', range: 'range', 'color+range': 'RGB+D' };

export class SelectionView {
  /** @param {SelectionCallbacks} cb */
  constructor(cb) {
    this.cb = cb;
    this.canvas = byId('selection-canvas', HTMLCanvasElement);
    this.hint = byId('selection-hint', HTMLElement);
    this.chip = byId('fit-chip', HTMLElement);
    this.info = byId('selection-info', HTMLElement);
    this.latency = byId('selection-latency', HTMLElement);
    this.brush = byId('brush-size', HTMLInputElement);
    this.brushOut = byId('brush-out', HTMLOutputElement);
    this.undo = byId('sel-undo', HTMLButtonElement);
    this.redo = byId('sel-redo', HTMLButtonElement);
    this.clear = byId('sel-clear', HTMLButtonElement);
    this.tools = byId('sel-tools', HTMLElement);
    this.modes = byId('sel-modes', HTMLElement);
    /** @type {AppState | null} */
    this.state = null;
    /** The drag in progress: a rectangle (edge coordinates) or a stroke (pixel centers). */
    /** @type {{ kind: 'rect', pointerId: number, from: [number, number], to: [number, number] } | { kind: 'stroke', pointerId: number, stroke: Stroke } | null} */
    this.drag = null;
    /** Pointer position in image pixels, for the brush cursor. @type {[number, number] | null} */
    this.hover = null;
    /** @type {{ key: string, bitmap: ImageBitmap | null }} */
    this.maskImage = { key: '', bitmap: null };
    this.frame = 0;
    /** @type {unknown[]} */
    this.drawnFrom = [];
    this.bindControls();
    this.bindPointer();
    new ResizeObserver(() => this.draw()).observe(this.canvas);
  }

  bindControls() {
    for (const b of this.tools.querySelectorAll('button[data-tool]')) {
      const tool = /** @type {SelectionTool} */ (/** @type {HTMLElement} */ (b).dataset.tool);
      b.addEventListener('click', () => this.cb.onTool(tool));
    }
    for (const b of this.modes.querySelectorAll('button[data-seg-mode]')) {
      const mode = /** @type {SegmentationMode} */ (/** @type {HTMLElement} */ (b).dataset.segMode);
      b.addEventListener('click', () => this.cb.onMode(mode));
    }
    assign(this.brush, 'min', String(BRUSH_LIMITS_PX[0]));
    assign(this.brush, 'max', String(BRUSH_LIMITS_PX[1]));
    this.brush.addEventListener('input', () => this.cb.onBrush(Number(this.brush.value)));
    this.undo.addEventListener('click', () => this.cb.onEdit('undo'));
    this.redo.addEventListener('click', () => this.cb.onEdit('redo'));
    this.clear.addEventListener('click', () => this.cb.onEdit('clear'));
  }

  /** The snapshot shown, when its image can be drawn on. */
  snapshot() {
    const s = this.state;
    return s && s.snapshot ? s.snapshot : null;
  }

  /** Image placement inside the canvas box, CSS pixels. */
  placement() {
    const snap = this.snapshot();
    const r = this.canvas.getBoundingClientRect();
    if (!snap) return null;
    return { box: r, ...containFit(r.width, r.height, snap.width, snap.height) };
  }

  /**
   * The pointer in image coordinates: pixel-edge (u from 0 to width) and pixel-center.
   * @param {PointerEvent} e
   */
  toImage(e) {
    const p = this.placement();
    const snap = this.snapshot();
    if (!p || !snap) return null;
    const ex = Math.min(snap.width, Math.max(0, (e.clientX - p.box.left - p.x) / p.scale));
    const ey = Math.min(snap.height, Math.max(0, (e.clientY - p.box.top - p.y) / p.scale));
    const round = (/** @type {number} */ v, /** @type {number} */ hi) => Math.round(Math.min(hi, Math.max(0, v)) * 10) / 10;
    return {
      edge: /** @type {[number, number]} */ ([ex, ey]),
      center: /** @type {[number, number]} */ ([round(ex - 0.5, snap.width - 1), round(ey - 0.5, snap.height - 1)]),
    };
  }

  bindPointer() {
    const c = this.canvas;
    c.addEventListener('contextmenu', (e) => e.preventDefault());
    c.addEventListener('pointerdown', (e) => {
      const s = this.state;
      const at = this.toImage(e);
      if (!s || !at || this.drag || !s.snapshot) return;
      if (e.pointerType === 'mouse' && e.button !== 0 && e.button !== 2) return;
      e.preventDefault();
      c.setPointerCapture(e.pointerId);
      const sel = s.selection;
      const tool = sel.rect === null ? 'rect' : e.button === 2 ? 'bg' : sel.tool;
      if (tool === 'rect') {
        this.drag = { kind: 'rect', pointerId: e.pointerId, from: at.edge, to: at.edge };
      } else {
        this.drag = { kind: 'stroke', pointerId: e.pointerId, stroke: { label: tool, radius_px: sel.brushPx, points: [at.center] } };
      }
      this.draw();
    });
    c.addEventListener('pointermove', (e) => {
      const at = this.toImage(e);
      this.hover = at ? at.center : null;
      const d = this.drag;
      if (d && d.pointerId === e.pointerId && at) {
        if (d.kind === 'rect') {
          d.to = at.edge;
        } else {
          // Coalesced events keep fast strokes smooth; thin them to one point per half pixel.
          const events = typeof e.getCoalescedEvents === 'function' ? e.getCoalescedEvents() : [e];
          for (const ce of events.length ? events : [e]) {
            const p = this.toImage(ce);
            const last = d.stroke.points[d.stroke.points.length - 1];
            if (p && Math.hypot(p.center[0] - last[0], p.center[1] - last[1]) >= 0.5) d.stroke.points.push(p.center);
          }
        }
      }
      this.scheduleDraw();
    });
    const finish = (/** @type {PointerEvent} */ e, /** @type {boolean} */ cancelled) => {
      const d = this.drag;
      if (!d || d.pointerId !== e.pointerId) return;
      this.drag = null;
      const releasedAt = performance.now();
      if (!cancelled && d.kind === 'rect') {
        const x0 = Math.floor(Math.min(d.from[0], d.to[0])), x1 = Math.ceil(Math.max(d.from[0], d.to[0]));
        const y0 = Math.floor(Math.min(d.from[1], d.to[1])), y1 = Math.ceil(Math.max(d.from[1], d.to[1]));
        if (x1 - x0 >= MIN_RECT_PX && y1 - y0 >= MIN_RECT_PX) this.cb.onRect({ x: x0, y: y0, width: x1 - x0, height: y1 - y0 }, releasedAt);
      } else if (!cancelled && d.kind === 'stroke') {
        this.cb.onStroke(d.stroke, releasedAt);
      }
      // The drag's preview goes in the next frame (a gesture's dispatch has drawn already).
      this.scheduleDraw();
    };
    c.addEventListener('pointerup', (e) => finish(e, false));
    c.addEventListener('pointercancel', (e) => finish(e, true));
    c.addEventListener('pointerleave', () => { this.hover = null; this.scheduleDraw(); });
  }

  scheduleDraw() {
    if (this.frame) return;
    this.frame = requestAnimationFrame(() => { this.frame = 0; this.draw(); });
  }

  /** @param {AppState} s */
  render(s) {
    this.state = s;
    const sel = s.selection;
    for (const b of this.tools.querySelectorAll('button[data-tool]')) {
      const tool = /** @type {HTMLElement} */ (b).dataset.tool;
      setAttr(b, 'aria-checked', String(sel.rect === null ? tool === 'rect' : tool === sel.tool));
    }
    const mode = shownMode(sel);
    for (const b of this.modes.querySelectorAll('button[data-seg-mode]')) {
      setAttr(b, 'aria-checked', String(/** @type {HTMLElement} */ (b).dataset.segMode === mode));
    }
    if (this.brush.value !== String(sel.brushPx)) assign(this.brush, 'value', String(sel.brushPx));
    assign(this.brushOut, 'textContent', `${sel.brushPx} px`);
    assign(this.undo, 'disabled', !canUndo(sel));
    assign(this.redo, 'disabled', !canRedo(sel));
    assign(this.clear, 'disabled', !(currentDoc(sel)?.strokes.length));
    assign(this.hint, 'hidden', !s.snapshot || sel.rect !== null);
    this.renderInfo(sel);
    // Redraw only when something drawn changed: the answer, the strokes, the tools, the image
    // (not on bookkeeping such as requests in flight, latencies or a polish kept for later).
    const from = [sel.answer, sel.overlay, sel.rect, sel.history, sel.cursor, sel.brushPx, sel.tool, s.snapshot, s.robot.grasp];
    if (from.some((v, i) => v !== this.drawnFrom[i])) {
      this.drawnFrom = from;
      this.draw();
    }
  }

  /** @param {SelectionState} sel */
  renderInfo(sel) {
    const a = sel.answer;
    const busy = sel.inFlight > 0;
    assign(this.canvas.dataset, 'busy', String(busy));
    if (!a) {
      assign(this.info, 'textContent', sel.rect ? 'segmenting…' : '');
    } else {
      const px = a.area_px.toLocaleString('en-US');
      const status = a.status === 'ok' ? '' : ` · ${a.status.replace('_', ' ')}`;
      const strokes = `${a.stroke_count} stroke${a.stroke_count === 1 ? '' : 's'}`;
      assign(this.info, 'textContent', `${MODE_NAMES[a.mode]} · ${px} px · ${strokes}${status}${busy ? ' · segmenting…' : ''}`);
      assign(this.info, 'title', `${a.id} revision ${a.revision}: ${a.operation}${a.from_history ? ' (from the history)' : ''}`);
    }
    const last = sel.last;
    if (last) {
      const p95 = percentile(sel.latencies, 95);
      const n = sel.latencies.length;
      assign(this.latency, 'textContent', `latency ${Math.round(last.pageMs)} ms · server ${Math.round(last.serverMs)} ms` +
        (n >= 5 ? ` · p95 ${Math.round(p95)} ms` : ''));
      assign(this.latency.dataset, 'ms', last.pageMs.toFixed(1));
      assign(this.latency.dataset, 'serverMs', last.serverMs.toFixed(1));
      assign(this.latency.dataset, 'waitMs', last.waitMs.toFixed(1));
      assign(this.latency.dataset, 'requestMs', last.requestMs.toFixed(1));
      assign(this.latency, 'title', `Release of the last stroke to its overlay drawn: ${last.pageMs.toFixed(1)} ms ` +
        `(waiting to send ${last.waitMs.toFixed(1)} ms, request ${last.requestMs.toFixed(1)} ms, ` +
        `drawing ${(last.pageMs - last.waitMs - last.requestMs).toFixed(1)} ms); ` +
        `the server's own time ${last.serverMs.toFixed(1)} ms (max-flow ${last.flowMs.toFixed(1)} ms)` +
        (n ? `; 95th percentile of the last ${n}: ${p95.toFixed(1)} ms` : ''));
    } else {
      assign(this.latency, 'textContent', '');
    }
    this.renderChip(a);
    if (sel.error) assign(this.info, 'textContent', sel.error);
    assign(this.info.dataset, 'tone', sel.error ? 'bad' : '');
  }

  /** @param {SelectionAnswer | null} a */
  renderChip(a) {
    const fit = a?.fit;
    if (!fit) {
      assign(this.chip, 'hidden', true);
      return;
    }
    assign(this.chip, 'hidden', false);
    assign(this.chip.dataset, 'status', fit.status);
    if (fit.status === 'pending') {
      assign(this.chip, 'textContent', 'fitting…');
    } else if (fit.status === 'ok') {
      assign(this.chip, 'textContent', `${fit.model.replaceAll('_', ' ')} · fit ${fit.fitness.toFixed(2)} · ${fit.grasps.length} grasp${fit.grasps.length === 1 ? '' : 's'}`);
    } else {
      assign(this.chip, 'textContent', fit.status === 'no_fit' ? 'no model fits' : `fit failed${fit.message ? `: ${fit.message}` : ''}`);
    }
  }

  /** Paints everything; synchronous, so "overlay drawn" is when this returns. */
  draw() {
    const c = this.canvas;
    const layer = clearOverlay(c);
    if (!layer) return;
    const { ctx, dpr } = layer;
    const s = this.state;
    if (!s || !s.snapshot) return;
    const box = clientSize(c);
    const p = containFit(box.width, box.height, s.snapshot.width, s.snapshot.height);
    const k = p.scale * dpr;
    // Image pixel-edge coordinates from here on; `px` is one CSS pixel in them.
    ctx.setTransform(k, 0, 0, k, p.x * dpr, p.y * dpr);
    const px = 1 / p.scale;
    const sel = s.selection;
    const a = sel.answer;
    if (a && sel.overlay) this.drawMask(ctx, a, px);
    const rect = sel.rect;
    if (rect) this.drawRect(ctx, rect, px, a === null);
    const doc = currentDoc(sel);
    if (doc) {
      doc.strokes.forEach((st, i) => this.drawStroke(ctx, st, px, a !== null && i >= a.stroke_count ? 0.45 : 0.85));
    }
    const d = this.drag;
    if (d && d.kind === 'rect') {
      const x = Math.min(d.from[0], d.to[0]), y = Math.min(d.from[1], d.to[1]);
      this.drawRect(ctx, { x, y, width: Math.abs(d.to[0] - d.from[0]), height: Math.abs(d.to[1] - d.from[1]) }, px, true);
    } else if (d) {
      this.drawStroke(ctx, d.stroke, px, 0.9);
    }
    if (a?.fit && sel.overlay) this.drawFit(ctx, s.snapshot, a, px, s.robot.grasp);
    if (this.hover && sel.rect && !d) this.drawCursor(ctx, this.hover, sel.brushPx, sel.tool === 'bg' ? 'bg' : 'fg', px);
    assign(c.dataset, 'revision', a ? String(a.revision) : '');
    assign(c.dataset, 'selection', a ? a.id : '');
    assign(c.dataset, 'area', a ? String(a.area_px) : '');
    assign(c.dataset, 'polishing', a?.polishing ? 'true' : 'false');
    assign(c.dataset, 'strokes', doc ? String(doc.strokes.length) : '');
  }

  /**
   * The mask: the outline polygon filled (even-odd, so holes stay clear) and traced with a
   * dark halo so it reads on any background. A truncated outline falls back to mask.png.
   * @param {CanvasRenderingContext2D} ctx @param {SelectionAnswer} a @param {number} px
   */
  drawMask(ctx, a, px) {
    if (a.outline_truncated) {
      this.drawMaskImage(ctx, a);
      return;
    }
    const path = new Path2D();
    for (const ring of a.outline) {
      ring.points.forEach(([x, y], i) => (i === 0 ? path.moveTo(x, y) : path.lineTo(x, y)));
      path.closePath();
    }
    ctx.fillStyle = COLORS.mask;
    ctx.fill(path, 'evenodd');
    ctx.lineJoin = 'round';
    ctx.strokeStyle = COLORS.halo;
    ctx.lineWidth = 3.5 * px;
    ctx.stroke(path);
    ctx.strokeStyle = COLORS.outline;
    ctx.lineWidth = 1.6 * px;
    ctx.stroke(path);
  }

  /** @param {CanvasRenderingContext2D} ctx @param {SelectionAnswer} a */
  drawMaskImage(ctx, a) {
    const key = `${a.id}:${a.revision}`;
    if (this.maskImage.key === key) {
      if (this.maskImage.bitmap) ctx.drawImage(this.maskImage.bitmap, 0, 0);
      return;
    }
    this.maskImage = { key, bitmap: null };
    void this.cb.fetchBlob(a.mask_url).then(async (blob) => {
      const gray = await createImageBitmap(blob);
      const off = new OffscreenCanvas(gray.width, gray.height);
      const octx = off.getContext('2d');
      if (!octx) return;
      octx.drawImage(gray, 0, 0);
      const img = octx.getImageData(0, 0, gray.width, gray.height);
      for (let i = 0; i < img.data.length; i += 4) {
        const on = img.data[i] > 127;
        img.data[i] = 255; img.data[i + 1] = 200; img.data[i + 2] = 40; img.data[i + 3] = on ? 90 : 0;
      }
      octx.putImageData(img, 0, 0);
      if (this.maskImage.key !== key) return;
      this.maskImage.bitmap = await createImageBitmap(off);
      this.draw();
    }).catch(() => { /* a newer answer replaces it */ });
  }

  /**
   * @param {CanvasRenderingContext2D} ctx @param {PixelRect} r @param {number} px
   * @param {boolean} pending  Dashed until the first answer.
   */
  drawRect(ctx, r, px, pending) {
    ctx.save();
    ctx.lineWidth = 3.5 * px;
    ctx.strokeStyle = COLORS.halo;
    ctx.strokeRect(r.x, r.y, r.width, r.height);
    ctx.setLineDash(pending ? [6 * px, 4 * px] : []);
    ctx.lineWidth = 1.6 * px;
    ctx.strokeStyle = COLORS.rect;
    ctx.strokeRect(r.x, r.y, r.width, r.height);
    ctx.restore();
  }

  /** @param {CanvasRenderingContext2D} ctx @param {Stroke} st @param {number} px @param {number} alpha */
  drawStroke(ctx, st, px, alpha) {
    ctx.save();
    ctx.globalAlpha = alpha;
    ctx.strokeStyle = ctx.fillStyle = COLORS[st.label];
    ctx.lineCap = ctx.lineJoin = 'round';
    // Pixel centers sit at +0.5 in edge coordinates; a radius-0 stroke still shows.
    const width = Math.max(2 * st.radius_px + 1, 2 * px);
    ctx.lineWidth = width;
    ctx.beginPath();
    st.points.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(x + 0.5, y + 0.5) : ctx.lineTo(x + 0.5, y + 0.5)));
    if (st.points.length === 1) {
      ctx.arc(st.points[0][0] + 0.5, st.points[0][1] + 0.5, width / 2, 0, 2 * Math.PI);
      ctx.fill();
    } else {
      ctx.stroke();
    }
    ctx.restore();
  }

  /**
   * @param {CanvasRenderingContext2D} ctx @param {[number, number]} at @param {number} radius
   * @param {'fg' | 'bg'} label @param {number} px
   */
  drawCursor(ctx, at, radius, label, px) {
    ctx.save();
    ctx.beginPath();
    ctx.arc(at[0] + 0.5, at[1] + 0.5, radius + 0.5, 0, 2 * Math.PI);
    ctx.lineWidth = 2.5 * px;
    ctx.strokeStyle = COLORS.halo;
    ctx.stroke();
    ctx.lineWidth = 1.2 * px;
    ctx.strokeStyle = COLORS[label];
    ctx.stroke();
    ctx.restore();
  }

  /**
   * The fitted model's axes and its grasps, projected with the snapshot's camera (needs the
   * snapshot's full JSON: intrinsics and X_WC).
   * @param {CanvasRenderingContext2D} ctx @param {SnapshotInfo} snap @param {SelectionAnswer} a
   * @param {number} px @param {number | null} only  The one grasp to show (the operator's choice), or all.
   */
  drawFit(ctx, snap, a, px, only) {
    const m = a.fit ? fitMarkers(a.fit, { only }) : null;
    if (!m || !snap.intrinsics || !snap.X_WC) return;
    const cam = { K: { width: snap.width, height: snap.height, ...snap.intrinsics }, X_WC: rigidFromPose(snap.X_WC) };
    drawMarkers(ctx, m, (p) => {
      const uv = project(cam, p);
      return uv ? [uv[0] + 0.5, uv[1] + 0.5] : null;
    }, px);
  }
}

/**
 * Draws fit markers through `toCanvas` (world point -> canvas coordinates or null): the
 * model's axes (x red, y green, z blue) and the grasps, best first and brightest.
 * @param {CanvasRenderingContext2D} ctx @param {import('../state/selection.js').FitMarkers} m
 * @param {(p: import('../state/camera.js').Vec3) => [number, number] | null} toCanvas
 * @param {number} px  One CSS pixel in canvas coordinates.
 */
export function drawMarkers(ctx, m, toCanvas, px) {
  ctx.save();
  ctx.lineCap = 'round';
  for (const g of [...m.grasps].reverse()) {
    const from = toCanvas(g.from), to = toCanvas(g.to);
    const j0 = toCanvas(g.jaw[0]), j1 = toCanvas(g.jaw[1]);
    if (!from || !to) continue;
    const color = g.best ? '#3ddc84' : 'rgb(120 230 255 / 0.75)';
    arrow(ctx, from, to, g.best ? 2.6 * px : 1.6 * px, color, px);
    if (j0 && j1) line(ctx, j0, j1, g.best ? 2.6 * px : 1.6 * px, color);
  }
  const o = toCanvas(m.origin);
  if (o) {
    ['rgb(255 80 80)', 'rgb(90 220 90)', 'rgb(80 150 255)'].forEach((color, i) => {
      const e = toCanvas(m.axes[i]);
      if (e) line(ctx, o, e, 2.4 * px, color);
    });
    ctx.fillStyle = '#fff';
    ctx.beginPath();
    ctx.arc(o[0], o[1], 2.5 * px, 0, 2 * Math.PI);
    ctx.fill();
  }
  ctx.restore();
}

/**
 * @param {CanvasRenderingContext2D} ctx @param {[number, number]} a @param {[number, number]} b
 * @param {number} width @param {string} color
 */
function line(ctx, a, b, width, color) {
  ctx.strokeStyle = 'rgb(0 0 0 / 0.6)';
  ctx.lineWidth = width + 2 * (width / 2.6);
  ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
  ctx.strokeStyle = color;
  ctx.lineWidth = width;
  ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
}

/**
 * @param {CanvasRenderingContext2D} ctx @param {[number, number]} a @param {[number, number]} b
 * @param {number} width @param {string} color @param {number} px
 */
function arrow(ctx, a, b, width, color, px) {
  line(ctx, a, b, width, color);
  const len = Math.hypot(b[0] - a[0], b[1] - a[1]);
  if (len < 3 * px) return;
  const ux = (b[0] - a[0]) / len, uy = (b[1] - a[1]) / len;
  const head = Math.min(9 * px, len * 0.45);
  ctx.fillStyle = color;
  ctx.beginPath();
  ctx.moveTo(b[0], b[1]);
  ctx.lineTo(b[0] - ux * head - uy * head * 0.5, b[1] - uy * head + ux * head * 0.5);
  ctx.lineTo(b[0] - ux * head + uy * head * 0.5, b[1] - uy * head - ux * head * 0.5);
  ctx.closePath();
  ctx.fill();
}
