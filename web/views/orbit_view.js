// @ts-check
/**
 * @file The 3D view: a server-rendered image of robot and scene from an orbit camera. Drag
 * (mouse, pen or one finger) orbits, wheel or two-finger pinch zooms; images are requested
 * with at most one in flight, the newest pose winning.
 */
import { LatestWins } from '../transport/http.js';
import { DEFAULT_ORBIT, orbitDrag, orbitZoom } from '../state/update.js';
import { orbitCamera, project as orbitProject } from '../state/camera.js';
import { fitMarkers } from '../state/selection.js';
import { shownPlace } from '../state/robot.js';
import { setFor } from '../state/facets.js';
import { byId } from './dom.js';
import { drawMarkers } from './selection_view.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../state/update.js').Orbit} Orbit */
/** @typedef {import('../protocol/wire.js').SelectionFit} SelectionFit */
/** @typedef {import('../protocol/wire.js').FacetRef} FacetRef */

/**
 * The facet whose COG and axes the server draws into the 3D view: the chosen one, while the
 * facet view is on (issue 5).
 * @param {AppState} s @returns {FacetRef | null}
 */
export function shownFacet(s) {
  const set = setFor(s.facets, s.snapshot?.id);
  return s.facets.on && set && s.facets.selected !== null ? { facets_id: set.id, id: s.facets.selected } : null;
}

export class OrbitView {
  /**
   * @param {(orbit: Orbit, width: number, height: number, facet: FacetRef | null) => Promise<Blob>} fetchView
   * @param {() => Orbit} getOrbit
   * @param {(orbit: Orbit) => void} setOrbit
   * @param {(message: string) => void} onError
   */
  constructor(fetchView, getOrbit, setOrbit, onError) {
    this.getOrbit = getOrbit;
    this.setOrbit = setOrbit;
    this.area = byId('orbit-area', HTMLElement);
    this.canvas = byId('orbit-canvas', HTMLCanvasElement);
    this.msg = byId('orbit-msg', HTMLElement);
    this.readout = byId('orbit-readout', HTMLElement);
    this.overlay = byId('orbit-overlay', HTMLCanvasElement);
    /** The orbit of the image on screen (the overlay projects with its camera). @type {Orbit | null} */
    this.painted = null;
    /** World point the server's orbit looks at: the table's center. @type {[number, number, number] | null} */
    this.target = null;
    /** @type {SelectionFit | null} */
    this.fit = null;
    /** The robot's place target on the table, world x/y (drawn as a ring). @type {[number, number] | null} */
    this.place = null;
    this.frames = 0;
    /** @type {Map<number, { x: number, y: number }>} */
    this.pointers = new Map();
    this.pinchPx = 0;
    /** @type {Orbit | null} */
    this.shown = null;
    /** The facet drawn by the server (its key "facets-0003:2", "" for none). */
    this.facetKey = '';
    /** @type {FacetRef | null} */
    this.facet = null;
    this.loader = new LatestWins(async (/** @type {{ orbit: Orbit, facet: FacetRef | null }} */ req) => {
      const { w, h } = this.requestSize();
      const { orbit, facet } = req;
      try {
        const bitmap = await createImageBitmap(await fetchView(orbit, w, h, facet));
        this.paint(bitmap, orbit);
        this.canvas.dataset.facet = facet ? `${facet.facets_id}:${facet.id}` : '';
      } catch (e) {
        onError(`3D view: ${e instanceof Error ? e.message : e}`);
      }
    });
    this.bindPointer();
    byId('orbit-reset', HTMLButtonElement).addEventListener('click', () => setOrbit(DEFAULT_ORBIT));
  }

  /**
   * Fetches the view again for the same orbit: the scene changed (a plan to preview, the robot
   * moving). At most one request is in flight; refreshes meanwhile collapse into one.
   */
  refresh() {
    this.loader.push({ orbit: this.getOrbit(), facet: this.facet });
  }

  /** Pixel size to request: the canvas's CSS size times the device pixel ratio (max 2). */
  requestSize() {
    const r = this.area.getBoundingClientRect();
    const dpr = Math.min(2, window.devicePixelRatio || 1);
    const w = Math.max(160, Math.min(1280, Math.round(r.width * dpr)));
    return { w, h: Math.round((w * 3) / 4) };
  }

  /** @param {ImageBitmap} bitmap @param {Orbit} orbit */
  paint(bitmap, orbit) {
    this.canvas.width = bitmap.width;
    this.canvas.height = bitmap.height;
    this.canvas.getContext('2d')?.drawImage(bitmap, 0, 0);
    bitmap.close();
    this.painted = orbit;
    this.drawOverlay();
    this.frames += 1;
    this.canvas.dataset.frames = String(this.frames);
    this.canvas.dataset.orbit = `${orbit.azimuth_deg.toFixed(1)} ${orbit.elevation_deg.toFixed(1)} ${orbit.distance_m.toFixed(3)}`;
    this.msg.hidden = true;
  }

  /** The fitted model and its grasps over the image, with the camera that rendered it. */
  drawOverlay() {
    const c = this.overlay;
    const w = this.canvas.width, h = this.canvas.height;
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    const ctx = c.getContext('2d');
    if (!ctx) return;
    ctx.clearRect(0, 0, w, h);
    const m = this.fit ? fitMarkers(this.fit) : null;
    c.dataset.markers = String(m ? m.grasps.length + 1 : 0);
    if (!this.painted || !this.target) return;
    const cam = orbitCamera(this.target, this.painted, w, h);
    const cssPx = w / Math.max(1, this.canvas.clientWidth);
    /** @param {import('../state/camera.js').Vec3} p @returns {[number, number] | null} */
    const toCanvas = (p) => {
      const uv = orbitProject(cam, p);
      return uv ? [uv[0] + 0.5, uv[1] + 0.5] : null;
    };
    if (m) drawMarkers(ctx, m, toCanvas, cssPx);
    if (this.place) drawPlaceRing(ctx, this.place, this.target[2], toCanvas, cssPx);
  }

  bindPointer() {
    const a = this.area;
    a.addEventListener('pointerdown', (e) => {
      a.setPointerCapture(e.pointerId);
      this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
      this.pinchPx = this.spread();
      a.classList.add('dragging');
    });
    a.addEventListener('pointermove', (e) => this.onMove(e));
    const end = (/** @type {PointerEvent} */ e) => {
      this.pointers.delete(e.pointerId);
      this.pinchPx = this.spread();
      if (this.pointers.size === 0) a.classList.remove('dragging');
    };
    a.addEventListener('pointerup', end);
    a.addEventListener('pointercancel', end);
    a.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.setOrbit(orbitZoom(this.getOrbit(), Math.exp(e.deltaY * 0.0015)));
    }, { passive: false });
    a.addEventListener('dblclick', () => this.setOrbit(DEFAULT_ORBIT));
  }

  /** Distance between the first two pointers (0 with fewer). */
  spread() {
    const p = [...this.pointers.values()];
    return p.length < 2 ? 0 : Math.hypot(p[0].x - p[1].x, p[0].y - p[1].y);
  }

  /** @param {PointerEvent} e */
  onMove(e) {
    const last = this.pointers.get(e.pointerId);
    if (!last) return;
    const dx = e.clientX - last.x;
    const dy = e.clientY - last.y;
    this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    if (this.pointers.size === 1) {
      this.setOrbit(orbitDrag(this.getOrbit(), dx, dy));
    } else if (this.pointers.size === 2) {
      const now = this.spread();
      if (this.pinchPx > 0 && now > 0) this.setOrbit(orbitZoom(this.getOrbit(), this.pinchPx / now));
      this.pinchPx = now;
    }
  }

  /** @param {AppState} s */
  render(s) {
    const fit = s.selection.overlay ? s.selection.answer?.fit ?? null : null;
    const center = s.workstation?.scene.table.center_m ?? null;
    const place = shownPlace(s.robot);
    if (fit !== this.fit || center !== this.target || place !== this.place) {
      this.fit = fit;
      this.target = center;
      this.place = place;
      this.drawOverlay();
    }
    const o = s.orbit;
    this.readout.textContent =
      `az ${o.azimuth_deg.toFixed(0)}°  el ${o.elevation_deg.toFixed(0)}°  ${o.distance_m.toFixed(2)} m`;
    const facet = shownFacet(s);
    const key = facet ? `${facet.facets_id}:${facet.id}` : '';
    if (this.shown !== o || key !== this.facetKey) {
      this.shown = o;
      this.facetKey = key;
      this.facet = facet;
      this.loader.push({ orbit: o, facet });
    }
    if (facet) this.readout.textContent += `  · facet ${facet.id} axes`;
  }
}

/**
 * The place target: a 3 cm ring (the "placed" tolerance) on the table top at height `z`.
 * @param {CanvasRenderingContext2D} ctx @param {[number, number]} xy @param {number} z
 * @param {(p: import('../state/camera.js').Vec3) => [number, number] | null} toCanvas
 * @param {number} px  One CSS pixel in canvas coordinates.
 */
function drawPlaceRing(ctx, xy, z, toCanvas, px) {
  ctx.save();
  for (const [color, width] of /** @type {const} */ ([['rgb(0 0 0 / 0.65)', 4], ['#ff5fd2', 2]])) {
    ctx.strokeStyle = color;
    ctx.lineWidth = width * px;
    ctx.beginPath();
    for (let i = 0; i <= 32; i++) {
      const a = (i / 32) * 2 * Math.PI;
      const uv = toCanvas([xy[0] + 0.03 * Math.cos(a), xy[1] + 0.03 * Math.sin(a), z]);
      if (!uv) continue;
      if (i === 0) ctx.moveTo(uv[0], uv[1]); else ctx.lineTo(uv[0], uv[1]);
    }
    ctx.stroke();
  }
  ctx.restore();
}
