// @ts-check
/**
 * @file The joint jog dialog (issue 9, item 6): one row per joint the server lets the jog
 * move (GET /state "jog"), with its position, its limits as a bar, and − / + buttons that
 * send one slow step each (the server checks limits and collisions, and runs it as a job).
 * A floating panel below the top bar: it never covers the E-STOP.
 */
import { byId, make, assign } from './dom.js';
import { robotMoving } from '../state/robot.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../protocol/wire.js').Joint} Joint */

/** One step of a revolute joint, rad (Shift: a fifth of it). */
export const JOG_STEP_RAD = (5 * Math.PI) / 180;

export class JogDialog {
  /** @param {{ onJog: (joint: string, deltaRad: number) => void, onClose: () => void }} cb */
  constructor(cb) {
    this.cb = cb;
    this.root = byId('jog', HTMLElement);
    this.rows = byId('jog-rows', HTMLElement);
    this.note = byId('jog-note', HTMLElement);
    byId('jog-close', HTMLButtonElement).addEventListener('click', () => cb.onClose());
    /** @type {unknown} */
    this.drawnJoints = null;
    /** @type {Map<string, { out: HTMLElement, fill: HTMLElement, buttons: HTMLButtonElement[] }>} */
    this.cells = new Map();
  }

  /** @param {AppState} s */
  render(s) {
    assign(this.root, 'hidden', !s.jogOpen);
    if (!s.jogOpen) return;
    const joints = (s.workstation?.robot.joints ?? []).filter((j) => j.jog);
    if (joints.length !== this.cells.size || this.drawnJoints !== s.workstation) this.build(joints);
    this.drawnJoints = s.workstation;
    const r = s.robot;
    const off = !r.available ? 'this server runs no robot jobs'
      : r.estop.engaged ? 'the e-stop is engaged: release it first (Ctrl Shift E)'
        : robotMoving(r) ? 'a job moves the robot: each step waits its turn' : '';
    assign(this.note, 'textContent', off || 'Each click moves one joint 5° (Shift: 1°), slowly; the server checks limits and collisions.');
    assign(this.note.dataset, 'tone', off ? 'warn' : 'info');
    for (const j of joints) {
      const c = this.cells.get(j.name);
      if (!c) continue;
      const deg = (j.position * 180) / Math.PI;
      assign(c.out, 'textContent', `${deg >= 0 ? '+' : '−'}${Math.abs(deg).toFixed(1)}°`);
      const f = j.upper > j.lower ? (j.position - j.lower) / (j.upper - j.lower) : 0.5;
      assign(c.fill.style, 'left', `${(100 * Math.min(1, Math.max(0, f))).toFixed(1)}%`);
      for (const b of c.buttons) b.disabled = !r.available || r.estop.engaged;
    }
  }

  /** @param {Joint[]} joints */
  build(joints) {
    this.cells.clear();
    if (joints.length === 0) {
      this.rows.replaceChildren(make('div', 'muted', 'This robot has no joints to jog.'));
      return;
    }
    this.rows.replaceChildren(...joints.map((j) => {
      const row = make('div', 'jog-row');
      assign(row.dataset, 'joint', j.name);
      const name = make('span', 'jog-name mono', j.name.replace(/_joint$/, '').replaceAll('_', ' '));
      assign(name, 'title', `${j.name}: ${fmt(j.lower)} … ${fmt(j.upper)}`);
      const minus = make('button', 'ghost jog-btn', '−');
      const plus = make('button', 'ghost jog-btn', '+');
      for (const [b, sign] of /** @type {const} */ ([[minus, -1], [plus, 1]])) {
        b.type = 'button';
        assign(b.dataset, 'sign', String(sign));
        assign(b, 'title', `${j.name} ${sign > 0 ? '+' : '−'}5° (Shift: 1°)`);
        b.addEventListener('click', (e) => this.cb.onJog(j.name, sign * JOG_STEP_RAD * (e.shiftKey ? 0.2 : 1)));
      }
      const range = make('span', 'jog-range');
      const fill = make('span', 'jog-pos');
      range.append(fill);
      const out = make('output', 'jog-out mono');
      row.append(name, minus, range, plus, out);
      this.cells.set(j.name, { out, fill, buttons: [minus, plus] });
      return row;
    }));
  }
}

/** @param {number} rad */
const fmt = (rad) => `${((rad * 180) / Math.PI).toFixed(0)}°`;
