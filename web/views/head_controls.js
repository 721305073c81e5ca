// @ts-check
/**
 * @file Pan/tilt sliders. A slider move sets the operator's target at once (the readout
 * follows the finger); the command goes to the server through a latest-wins queue and the
 * confirmed state comes back in its answer and on the event stream.
 */
import { byId, formatDeg, assign } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */

export class HeadControls {
  /**
   * @param {(pan: number, tilt: number) => void} onTarget
   * @param {() => void} onCenter
   */
  constructor(onTarget, onCenter) {
    this.pan = byId('pan', HTMLInputElement);
    this.tilt = byId('tilt', HTMLInputElement);
    this.panOut = byId('pan-out', HTMLOutputElement);
    this.tiltOut = byId('tilt-out', HTMLOutputElement);
    this.error = byId('head-error', HTMLElement);
    const send = () => onTarget(Number(this.pan.value), Number(this.tilt.value));
    this.pan.addEventListener('input', send);
    this.tilt.addEventListener('input', send);
    // Arrow keys are the page's head shortcuts; keep the focused slider from moving twice.
    for (const s of [this.pan, this.tilt]) {
      s.addEventListener('keydown', (e) => { if (e.key.startsWith('Arrow')) e.preventDefault(); });
    }
    byId('head-center', HTMLButtonElement).addEventListener('click', onCenter);
  }

  /** @param {AppState} s */
  render(s) {
    const h = s.head;
    const disabled = h === null;
    assign(this.pan, 'disabled', disabled);
    assign(this.tilt, 'disabled', disabled);
    assign(this.error, 'hidden', !s.headError);
    assign(this.error, 'textContent', s.headError ?? '');
    if (!h) return;
    const t = s.headTarget ?? h;
    this.sync(this.pan, h.pan_limits_rad, t.pan_rad);
    this.sync(this.tilt, h.tilt_limits_rad, t.tilt_rad);
    const pending = s.headTarget ? ' …' : '';
    assign(this.panOut, 'value', formatDeg(t.pan_rad) + pending);
    assign(this.tiltOut, 'value', formatDeg(t.tilt_rad) + pending);
  }

  /** @param {HTMLInputElement} slider @param {[number, number]} limits @param {number} value */
  sync(slider, limits, value) {
    assign(slider, 'min', String(limits[0]));
    assign(slider, 'max', String(limits[1]));
    if (Math.abs(Number(slider.value) - value) > 1e-4) assign(slider, 'value', String(value));
  }
}
