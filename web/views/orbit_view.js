// @ts-check
/**
 * @file The 3D view: a server-rendered image of robot and scene from an orbit camera. Drag
 * (mouse, pen or one finger) orbits, wheel or two-finger pinch zooms; images are requested
 * through requestView (actions/orbit_actions.js: at most one in flight, the newest pose
 * winning) and come back to show(). Issue 9, item 7: `D` enlarges it into the snapshot's
 * place; a previewed plan is framed (orbit target and distance) and its tool path stays drawn
 * while the job runs; the snapshot's point cloud and the robot's frames can be shown; with one
 * grasp chosen, only that gripper is drawn.
 */
import { DEFAULT_ORBIT, orbitDrag, orbitZoom } from '../state/update.js';
import { apply, orbitCamera, project as orbitProject, rigidFromPose } from '../state/camera.js';
import { fitMarkers } from '../state/selection.js';
import { focusJob, isTerminal, shownPlace } from '../state/robot.js';
import { setFor } from '../state/facets.js';
import { parsePcd } from '../state/pcd.js';
import { byId, clientSize, assign, setAttr } from './dom.js';
import { drawMarkers } from './selection_view.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../state/update.js').Orbit} Orbit */
/** @typedef {import('../protocol/wire.js').SelectionFit} SelectionFit */
/** @typedef {import('../protocol/wire.js').FacetRef} FacetRef */
/** @typedef {import('../state/camera.js').Vec3} Vec3 */

/**
 * @typedef {object} ViewRequest  One image of the 3D view.
 * @property {Orbit} orbit
 * @property {FacetRef | null} facet  The facet whose COG and axes the server draws in.
 * @property {boolean} frames  The robot's frames drawn in.
 */

/**
 * @typedef {object} ViewSink  Where a requested image goes (the view itself).
 * @property {() => { w: number, h: number }} requestSize  Pixel size to request, asked when the request goes out.
 * @property {(bitmap: ImageBitmap, req: ViewRequest) => void} show  Draws the answer.
 */

/**
 * @typedef {object} OrbitViewOptions
 * @property {(req: ViewRequest, sink: ViewSink) => void} requestView  One request in flight, the newest winning (actions/orbit_actions.js).
 * @property {(snapshotId: string) => Promise<ArrayBuffer>} loadCloud  The snapshot's cloud.pcd.
 * @property {() => Orbit} getOrbit
 * @property {(orbit: Orbit) => void} setOrbit
 * @property {(message: string) => void} onError
 * @property {() => void} onEnlarge  The Enlarge button.
 * @property {(layer: keyof import('../state/update.js').OrbitLayers) => void} onLayer  The Cloud / Frames buttons.
 */

/** Most cloud points drawn (every k-th valid pixel). */
const CLOUD_POINTS = 40000;

/**
 * The tool path to draw: the featured job's preview while it awaits confirmation or runs.
 * @param {AppState} s @returns {{ id: string, path: Vec3[], grasp: Vec3 | null } | null}
 */
export function shownPlan(s) {
  const j = focusJob(s.robot);
  if (!j || isTerminal(j.state) || !j.preview || j.preview.status !== 'planned') return null;
  if (j.state !== 'awaiting_confirmation' && j.state !== 'running') return null;
  if (j.preview.drive_first) return null;  // no arm path until the base has driven
  return { id: j.id, path: j.preview.tool_path_m, grasp: j.preview.grasp_xyz_m ?? null };
}

/**
 * The orbit that frames a plan from the same side: looks at the center of its tool path and
 * grasp (with 8 cm around the grasp for the gripper), from the distance at which their
 * projection spans `fill` of the view's width or height, whichever is tighter (the orbit
 * camera: horizontal field of view 55°, a width x height view). Perspective makes the span
 * not quite inversely proportional to the distance, so it is measured and corrected twice.
 * @param {Orbit} o @param {Vec3[]} pts @param {number} [fill] @param {number} [width] @param {number} [height]
 * @returns {Orbit}
 */
export function frameOrbit(o, pts, fill = 0.8, width = 480, height = 360) {
  if (pts.length === 0) return o;
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (const p of pts) for (let i = 0; i < 3; i++) { lo[i] = Math.min(lo[i], p[i]); hi[i] = Math.max(hi[i], p[i]); }
  const target = /** @type {Vec3} */ (lo.map((v, i) => (v + hi[i]) / 2));
  let distance = Math.max(0.6, 2.5 * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]));
  for (let k = 0; k < 3; k++) {
    const cam = orbitCamera(target, { ...o, distance_m: distance }, width, height);
    let u0 = Infinity, v0 = Infinity, u1 = -Infinity, v1 = -Infinity;
    for (const p of pts) {
      const uv = orbitProject(cam, p);
      if (!uv) continue;
      u0 = Math.min(u0, uv[0]); v0 = Math.min(v0, uv[1]); u1 = Math.max(u1, uv[0]); v1 = Math.max(v1, uv[1]);
    }
    if (!(u1 > u0 || v1 > v0)) break;
    const span = Math.max((u1 - u0) / width, (v1 - v0) / height);
    distance = Math.min(12, Math.max(0.25, distance * (span / fill)));
  }
  return { ...o, distance_m: distance, target_m: target };
}

/** An orbit as "az el distance" (data-orbit, data-wanted). @param {Orbit} o */
const orbitKey = (o) => `${o.azimuth_deg.toFixed(1)} ${o.elevation_deg.toFixed(1)} ${o.distance_m.toFixed(3)}`;

/**
 * The points that stand for a plan: its tool path and a box of ±8 cm around the grasp.
 * @param {{ path: Vec3[], grasp: Vec3 | null }} plan @returns {Vec3[]}
 */
export function planPoints(plan) {
  const pts = [...plan.path];
  const g = plan.grasp;
  if (g) for (const dx of [-0.08, 0.08]) for (const dy of [-0.08, 0.08]) for (const dz of [-0.08, 0.08]) pts.push([g[0] + dx, g[1] + dy, g[2] + dz]);
  return pts;
}

/**
 * The facet whose COG and axes the server draws into the 3D view: the chosen one, while the
 * facet view is on (issue 5).
 * @param {AppState} s @returns {FacetRef | null}
 */
export function shownFacet(s) {
  const set = setFor(s.facets, s.snapshot?.id);
  return s.facets.on && set && s.facets.selected !== null ? { facets_id: set.id, id: s.facets.selected } : null;
}

/** @implements {ViewSink} */
export class OrbitView {
  /** @param {OrbitViewOptions} opt */
  constructor(opt) {
    const { getOrbit, setOrbit } = opt;
    this.opt = opt;
    this.getOrbit = getOrbit;
    this.setOrbit = setOrbit;
    this.panel = byId('orbit-panel', HTMLElement);
    this.snapshotPanel = byId('snapshot-panel', HTMLElement);
    /** Where the panel sits in the sidebar, to go back to. */
    this.home = document.createComment('orbit-panel');
    this.panel.before(this.home);
    this.enlarged = false;
    this.enlargeBtn = byId('orbit-enlarge', HTMLButtonElement);
    this.cloudBtn = byId('orbit-cloud', HTMLButtonElement);
    this.framesBtn = byId('orbit-frames', HTMLButtonElement);
    this.enlargeBtn.addEventListener('click', () => opt.onEnlarge());
    this.cloudBtn.addEventListener('click', () => opt.onLayer('cloud'));
    this.framesBtn.addEventListener('click', () => opt.onLayer('frames'));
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
    /** The grasp chosen (only it is drawn), or null for all. @type {number | null} */
    this.grasp = null;
    this.painted_count = 0;
    /** @type {Map<number, { x: number, y: number }>} */
    this.pointers = new Map();
    this.pinchPx = 0;
    /** @type {Orbit | null} */
    this.shown = null;
    /** The facet drawn by the server (its key "facets-0003:2", "" for none). */
    this.facetKey = '';
    /** @type {FacetRef | null} */
    this.facet = null;
    this.frames = false;
    /** The plan drawn over the image (tool path of the featured job). @type {ReturnType<typeof shownPlan>} */
    this.plan = null;
    /** The job whose plan was framed last (framed once, when it appears). */
    this.framedJob = '';
    /** Whether the snapshot's cloud is drawn, and the cloud loaded (world points, colors). */
    this.cloudOn = false;
    /** @type {{ id: string, xyz: Float32Array, rgb: Uint8Array, n: number } | null} */
    this.cloud = null;
    this.cloudLoading = '';
    this.bindPointer();
    byId('orbit-reset', HTMLButtonElement).addEventListener('click', () => setOrbit(DEFAULT_ORBIT));
  }

  /**
   * Fetches the view again for the same orbit: the scene changed (a plan to preview, the robot
   * moving). At most one request is in flight; refreshes meanwhile collapse into one.
   */
  refresh() {
    this.opt.requestView({ orbit: this.getOrbit(), facet: this.facet, frames: this.frames }, this);
  }

  /** Pixel size to request: the canvas's CSS size times the device pixel ratio (max 2). */
  requestSize() {
    const dpr = Math.min(2, window.devicePixelRatio || 1);
    const w = Math.max(160, Math.min(1280, Math.round(clientSize(this.area).width * dpr)));
    return { w, h: Math.round((w * 3) / 4) };
  }

  /** An image asked for with requestView. @param {ImageBitmap} bitmap @param {ViewRequest} req */
  show(bitmap, req) {
    const { facet, frames } = req;
    this.paint(bitmap, req.orbit);
    assign(this.canvas.dataset, 'facet', facet ? `${facet.facets_id}:${facet.id}` : '');
    assign(this.canvas.dataset, 'axes', String(frames));
  }

  /** @param {ImageBitmap} bitmap @param {Orbit} orbit */
  paint(bitmap, orbit) {
    this.canvas.width = bitmap.width;
    this.canvas.height = bitmap.height;
    this.canvas.getContext('2d')?.drawImage(bitmap, 0, 0);
    bitmap.close();
    this.painted = orbit;
    this.drawOverlay();
    this.painted_count += 1;
    assign(this.canvas.dataset, 'frames', String(this.painted_count));
    assign(this.canvas.dataset, 'orbit', orbitKey(orbit));
    assign(this.msg, 'hidden', true);
  }

  /** The fitted model and its grasps over the image, with the camera that rendered it. */
  drawOverlay() {
    const c = this.overlay;
    const w = this.canvas.width, h = this.canvas.height;
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    const ctx = c.getContext('2d');
    if (!ctx) return;
    ctx.clearRect(0, 0, w, h);
    const m = this.fit ? fitMarkers(this.fit, { only: this.grasp }) : null;
    assign(c.dataset, 'markers', String(m ? m.grasps.length + 1 : 0));
    assign(c.dataset, 'plan', '');
    assign(c.dataset, 'planCover', '0');
    assign(c.dataset, 'cloud', '0');
    if (!this.painted || !this.target) return;
    const cam = orbitCamera(this.painted.target_m ?? this.target, this.painted, w, h);
    const cssPx = w / Math.max(1, clientSize(this.canvas).width);
    /** @param {Vec3} p @returns {[number, number] | null} */
    const toCanvas = (p) => {
      const uv = orbitProject(cam, p);
      return uv ? [uv[0] + 0.5, uv[1] + 0.5] : null;
    };
    if (this.cloudOn && this.cloud) assign(c.dataset, 'cloud', String(drawCloud(ctx, this.cloud, toCanvas, w, h)));
    if (m) drawMarkers(ctx, m, toCanvas, cssPx);
    if (this.place) drawPlaceRing(ctx, this.place, this.target[2], toCanvas, cssPx);
    if (this.plan) {
      const cover = drawPlan(ctx, this.plan, toCanvas, cssPx, w, h);
      assign(c.dataset, 'plan', this.plan.id);
      assign(c.dataset, 'planCover', cover.toFixed(3));
    }
  }

  /**
   * Moves the panel into the snapshot's place (enlarged) or back into the sidebar.
   * @param {boolean} on
   */
  setEnlarged(on) {
    if (on === this.enlarged) return;
    this.enlarged = on;
    if (on) this.snapshotPanel.after(this.panel);
    else this.home.after(this.panel);
    assign(this.snapshotPanel, 'hidden', on);
    this.panel.classList.toggle('enlarged', on);
    assign(this.panel.dataset, 'enlarged', String(on));
    setAttr(this.enlargeBtn, 'aria-pressed', String(on));
    this.enlargeBtn.firstChild && (this.enlargeBtn.firstChild.textContent = on ? 'Back ' : 'Enlarge ');
    // A new size: fetch an image that fits it.
    this.refresh();
  }

  /** Loads the snapshot's cloud once (world frame). @param {import('../protocol/wire.js').SnapshotInfo} snap */
  async loadCloud(snap) {
    if (this.cloudLoading === snap.id || this.cloud?.id === snap.id || !snap.X_WC) return;
    this.cloudLoading = snap.id;
    try {
      const pcd = parsePcd(await this.opt.loadCloud(snap.id), CLOUD_POINTS);
      const X_WC = rigidFromPose(snap.X_WC);
      const xyz = new Float32Array(3 * pcd.n);
      for (let i = 0; i < pcd.n; i++) {
        const p = apply(X_WC, [pcd.xyz[3 * i], pcd.xyz[3 * i + 1], pcd.xyz[3 * i + 2]]);
        xyz[3 * i] = p[0]; xyz[3 * i + 1] = p[1]; xyz[3 * i + 2] = p[2];
      }
      if (this.cloudLoading === snap.id) this.cloud = { id: snap.id, xyz, rgb: pcd.rgb, n: pcd.n };
      this.drawOverlay();
    } catch (e) {
      this.opt.onError(`3D view cloud: ${e instanceof Error ? e.message : e}`);
    } finally {
      if (this.cloudLoading === snap.id) this.cloudLoading = '';
    }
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
    this.setEnlarged(s.orbitEnlarged);
    const fit = s.selection.overlay ? s.selection.answer?.fit ?? null : null;
    const center = s.workstation?.scene.table.center_m ?? null;
    const place = shownPlace(s.robot);
    const plan = shownPlan(s);
    const planChanged = (plan?.id ?? '') !== (this.plan?.id ?? '') || plan?.path !== this.plan?.path;
    const cloudOn = s.orbitLayers.cloud && !!s.snapshot;
    if (cloudOn && s.snapshot && this.cloud?.id !== s.snapshot.id) void this.loadCloud(s.snapshot);
    if (fit !== this.fit || center !== this.target || place !== this.place || planChanged || cloudOn !== this.cloudOn ||
      s.robot.grasp !== this.grasp) {
      this.fit = fit;
      this.target = center;
      this.place = place;
      this.plan = plan;
      this.cloudOn = cloudOn;
      this.grasp = s.robot.grasp;
      this.drawOverlay();
    }
    // A plan that appears for confirmation is framed once (the operator may orbit away after).
    if (plan && plan.id !== this.framedJob && focusJob(s.robot)?.state === 'awaiting_confirmation') {
      this.framedJob = plan.id;
      this.setOrbit(frameOrbit(s.orbit, planPoints(plan), 0.8, this.canvas.width || 480, this.canvas.height || 360));
      return;
    }
    setAttr(this.cloudBtn, 'aria-pressed', String(s.orbitLayers.cloud));
    setAttr(this.framesBtn, 'aria-pressed', String(s.orbitLayers.frames));
    const o = s.orbit;
    assign(this.readout, 'textContent',
      `az ${o.azimuth_deg.toFixed(0)}°  el ${o.elevation_deg.toFixed(0)}°  ${o.distance_m.toFixed(2)} m${o.target_m ? ' · framed' : ''}`);
    const facet = shownFacet(s);
    const key = facet ? `${facet.facets_id}:${facet.id}` : '';
    if (this.shown !== o || key !== this.facetKey || s.orbitLayers.frames !== this.frames) {
      this.shown = o;
      this.facetKey = key;
      this.facet = facet;
      this.frames = s.orbitLayers.frames;
      this.opt.requestView({ orbit: o, facet, frames: this.frames }, this);
      // The newest orbit asked for, written like data-orbit: equal once the view has caught up.
      assign(this.canvas.dataset, 'wanted', orbitKey(o));
    }
    if (facet) this.readout.textContent += `  · facet ${facet.id} axes`;
  }
}

/**
 * The cloud as small dots, farthest first (a painter's order, so near points stay on top).
 * Returns how many were drawn.
 * @param {CanvasRenderingContext2D} ctx @param {{ xyz: Float32Array, rgb: Uint8Array, n: number }} cloud
 * @param {(p: Vec3) => [number, number] | null} toCanvas @param {number} w @param {number} h
 */
function drawCloud(ctx, cloud, toCanvas, w, h) {
  const size = Math.max(1.5, w / 400);
  let drawn = 0;
  ctx.save();
  ctx.globalAlpha = 0.9;
  for (let i = 0; i < cloud.n; i++) {
    const uv = toCanvas([cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]]);
    if (!uv || uv[0] < 0 || uv[1] < 0 || uv[0] >= w || uv[1] >= h) continue;
    ctx.fillStyle = `rgb(${cloud.rgb[3 * i]} ${cloud.rgb[3 * i + 1]} ${cloud.rgb[3 * i + 2]})`;
    ctx.fillRect(uv[0] - size / 2, uv[1] - size / 2, size, size);
    drawn++;
  }
  ctx.restore();
  return drawn;
}

/**
 * The plan's tool path as amber beads joined by a line, the grasp point ringed. Returns the
 * share of the view that the plan's box (planPoints) covers once projected.
 * @param {CanvasRenderingContext2D} ctx @param {{ path: Vec3[], grasp: Vec3 | null }} plan
 * @param {(p: Vec3) => [number, number] | null} toCanvas @param {number} px @param {number} w @param {number} h
 */
function drawPlan(ctx, plan, toCanvas, px, w, h) {
  const uv = plan.path.map(toCanvas).filter((p) => p !== null);
  ctx.save();
  ctx.lineJoin = 'round';
  for (const [color, width] of /** @type {const} */ ([['rgb(0 0 0 / 0.6)', 4], ['rgb(255 184 26)', 2]])) {
    ctx.strokeStyle = color;
    ctx.lineWidth = width * px;
    ctx.beginPath();
    uv.forEach((p, i) => (i === 0 ? ctx.moveTo(p[0], p[1]) : ctx.lineTo(p[0], p[1])));
    ctx.stroke();
  }
  const g = plan.grasp ? toCanvas(plan.grasp) : null;
  if (g) {
    ctx.beginPath();
    ctx.arc(g[0], g[1], 7 * px, 0, 2 * Math.PI);
    ctx.strokeStyle = 'rgb(255 184 26)';
    ctx.lineWidth = 2.5 * px;
    ctx.stroke();
  }
  ctx.restore();
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (const p of planPoints(plan)) {
    const q = toCanvas(p);
    if (!q) continue;
    x0 = Math.min(x0, q[0]); y0 = Math.min(y0, q[1]); x1 = Math.max(x1, q[0]); y1 = Math.max(y1, q[1]);
  }
  if (!(x1 > x0 && y1 > y0)) return 0;
  const cw = Math.min(w, x1) - Math.max(0, x0), ch = Math.min(h, y1) - Math.max(0, y0);
  return cw > 0 && ch > 0 ? (cw * ch) / (w * h) : 0;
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
