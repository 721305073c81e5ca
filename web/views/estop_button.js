// @ts-check
/**
 * @file The E-STOP in the top bar: always visible, red, bound to Pause and Esc; shows the
 * engaged state as the server reports it (SSE "estop") and offers Release while engaged.
 */
import { byId, assign } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */

export class EStopButton {
  /** @param {() => void} onEngage @param {() => void} onRelease */
  constructor(onEngage, onRelease) {
    this.button = byId('estop-btn', HTMLButtonElement);
    this.label = byId('estop-label', HTMLElement);
    this.release = byId('estop-release', HTMLButtonElement);
    // pointerdown, not click: the stop should not wait for the button to be let go.
    this.button.addEventListener('pointerdown', (e) => { if (e.button === 0) onEngage(); });
    this.button.addEventListener('keydown', (e) => { if (e.key === ' ') { e.preventDefault(); e.stopPropagation(); onEngage(); } });
    this.release.addEventListener('click', onRelease);
  }

  /** @param {AppState} s */
  render(s) {
    const r = s.robot;
    const engaged = r.estop.engaged;
    assign(this.button.dataset, 'engaged', String(engaged));
    assign(this.button, 'disabled', !r.available);
    assign(this.label, 'textContent', engaged ? 'E-STOPPED' : 'E-STOP');
    assign(this.button, 'title', !r.available ? 'This server runs no robot jobs'
      : engaged ? `Engaged${r.estop.reason ? `: ${r.estop.reason}` : ''}. New jobs are refused until you release it.`
        : 'Stop the robot now (Pause or Esc)');
    assign(this.release, 'hidden', !engaged);
  }
}
