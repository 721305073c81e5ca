// @ts-check
/**
 * @file The robot's marks over the snapshot: the place target (a ring on the table) and the
 * previewed tool path of the job awaiting confirmation, projected with the snapshot's camera.
 * While the operator chooses a place target the layer takes the pointer: a click (or tap)
 * reports the image pixel under it.
 */
import { containFit, project, rigidFromPose } from '../state/camera.js';
import { awaitingJob, shownPlace } from '../state/robot.js';
import { byId, clearOverlay, clientSize, assign } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../state/camera.js').Vec3} Vec3 */

const COLORS = { place: '#ff5fd2', path: '#ffb020', halo: 'rgb(0 0 0 / 0.65)' };

export class PlaceView {
  /** @param {(u: number, v: number) => void} onPixel  Image pixel (pixel centers at integers). */
  constructor(onPixel) {
    this.canvas = byId('place-canvas', HTMLCanvasElement);
    /** @type {AppState | null} */
    this.state = null;
    /** @type {unknown[]} */
    this.drawnFrom = [];
    this.canvas.addEventListener('pointerdown', (e) => {
      const s = this.state;
      if (!s || !s.robot.choosingPlace || !s.snapshot) return;
      e.preventDefault();
      e.stopPropagation();
      const r = this.canvas.getBoundingClientRect();
      const f = containFit(r.width, r.height, s.snapshot.width, s.snapshot.height);
      const u = (e.clientX - r.left - f.x) / f.scale - 0.5, v = (e.clientY - r.top - f.y) / f.scale - 0.5;
      if (u < -0.5 || v < -0.5 || u > s.snapshot.width - 0.5 || v > s.snapshot.height - 0.5) return;
      onPixel(u, v);
    });
    new ResizeObserver(() => this.draw()).observe(this.canvas);
  }

  /** @param {AppState} s */
  render(s) {
    this.state = s;
    this.canvas.classList.toggle('choosing', s.robot.choosingPlace);
    const job = awaitingJob(s.robot);
    const from = [s.snapshot, shownPlace(s.robot), job?.preview, s.workstation];
    if (from.some((v, i) => v !== this.drawnFrom[i])) {
      this.drawnFrom = from;
      this.draw();
    }
  }

  draw() {
    const c = this.canvas;
    const layer = clearOverlay(c);
    if (!layer) return;
    const { ctx, dpr } = layer;
    const s = this.state;
    const snap = s?.snapshot;
    const table = s?.workstation?.scene.table;
    assign(c.dataset, 'marks', '0');
    if (!s || !snap || !snap.intrinsics || !snap.X_WC || !table?.center_m) return;
    const cam = { K: { width: snap.width, height: snap.height, ...snap.intrinsics }, X_WC: rigidFromPose(snap.X_WC) };
    const f = containFit(clientSize(c).width, clientSize(c).height, snap.width, snap.height);
    const k = f.scale * dpr;
    ctx.setTransform(k, 0, 0, k, f.x * dpr, f.y * dpr);
    const px = 1 / f.scale;
    /** @param {Vec3} p @returns {[number, number] | null} */
    const toImage = (p) => {
      const uv = project(cam, p);
      return uv ? [uv[0] + 0.5, uv[1] + 0.5] : null;
    };
    let marks = 0;
    const job = awaitingJob(s.robot);
    const path = job?.preview?.tool_path_m ?? [];
    if (path.length > 1) {
      ctx.save();
      ctx.lineJoin = ctx.lineCap = 'round';
      for (const [color, width] of /** @type {const} */ ([[COLORS.halo, 4], [COLORS.path, 2]])) {
        ctx.strokeStyle = color;
        ctx.lineWidth = width * px;
        ctx.setLineDash(color === COLORS.path ? [5 * px, 3 * px] : []);
        ctx.beginPath();
        let started = false;
        for (const p of path) {
          const uv = toImage(p);
          if (!uv) { started = false; continue; }
          if (started) ctx.lineTo(uv[0], uv[1]); else ctx.moveTo(uv[0], uv[1]);
          started = true;
        }
        ctx.stroke();
      }
      ctx.restore();
      marks++;
    }
    const place = shownPlace(s.robot);
    if (place) {
      const z = table.center_m[2];
      // A 3 cm ring on the table: the tolerance "placed" is judged with.
      ctx.save();
      for (const [color, width] of /** @type {const} */ ([[COLORS.halo, 4], [COLORS.place, 2]])) {
        ctx.strokeStyle = color;
        ctx.lineWidth = width * px;
        ctx.beginPath();
        for (let i = 0; i <= 32; i++) {
          const a = (i / 32) * 2 * Math.PI;
          const uv = toImage([place[0] + 0.03 * Math.cos(a), place[1] + 0.03 * Math.sin(a), z]);
          if (!uv) continue;
          if (i === 0) ctx.moveTo(uv[0], uv[1]); else ctx.lineTo(uv[0], uv[1]);
        }
        ctx.stroke();
        const o = toImage([place[0], place[1], z]);
        if (o) {
          ctx.beginPath();
          ctx.moveTo(o[0] - 5 * px, o[1]); ctx.lineTo(o[0] + 5 * px, o[1]);
          ctx.moveTo(o[0], o[1] - 5 * px); ctx.lineTo(o[0], o[1] + 5 * px);
          ctx.stroke();
        }
      }
      ctx.restore();
      marks++;
    }
    assign(c.dataset, 'marks', String(marks));
  }
}
