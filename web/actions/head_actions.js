// @ts-check
/**
 * @file The head: pan / tilt from the sliders and the arrow keys (a target shown at once, sent
 * through a latest-wins queue: one request in flight, the newest target winning), centering,
 * and looking at a scene object (the Objects list).
 */
import { LatestWins } from '../transport/http.js';
import { nudgeHead } from '../state/update.js';
import { formatDeg } from '../views/dom.js';
import { messageOf } from './context.js';

/** @typedef {import('./context.js').Context} Context */

const DEG = Math.PI / 180;

/** @param {Context} ctx */
export function createHeadActions(ctx) {
  const { store, dispatch, api, log } = ctx;
  const sender = new LatestWins(async (/** @type {{ pan_rad: number, tilt_rad: number }} */ t) => {
    try {
      const h = await api.setHead(t.pan_rad, t.tilt_rad);
      dispatch({ type: 'head/confirmed', head: h });
      if (!sender.pending) log(`head at pan ${formatDeg(h.pan_rad)}, tilt ${formatDeg(h.tilt_rad)}`);
    } catch (e) {
      dispatch({ type: 'head/failed', message: messageOf(e) });
      log(`head: ${messageOf(e)}`, 'bad');
    }
  });

  /** Aims the head (clamped to its limits). @param {number} pan @param {number} tilt  rad. */
  function setTarget(pan, tilt) {
    const h = store.get().head;
    if (!h) return;
    const t = nudgeHead(h, { pan_rad: pan, tilt_rad: tilt }, 0, 0);
    dispatch({ type: 'head/target', ...t });
    dispatch({ type: 'action', action: `head → pan ${(t.pan_rad / DEG).toFixed(1)}°, tilt ${(t.tilt_rad / DEG).toFixed(1)}°` });
    sender.push(t);
  }

  return {
    setTarget,
    /** Pan to 0, the tilt kept (C, the Center button). */
    center: () => setTarget(0, store.get().head?.tilt_rad ?? 0),
    /** An arrow key: a step from the target asked for last. @param {number} dPan @param {number} dTilt  rad. */
    nudge(dPan, dTilt) {
      const s = store.get();
      if (!s.head) return;
      const t = nudgeHead(s.head, s.headTarget, dPan, dTilt);
      setTarget(t.pan_rad, t.tilt_rad);
    },
    /** An object of the list: the head looks at it. @param {string} name @param {number[]} xyzM  World point. */
    async lookAt(name, xyzM) {
      try {
        const h = await api.lookAt(xyzM);
        dispatch({ type: 'head/confirmed', head: h });
        const off = h.aim?.status === 'aimed' ? '' : ` (as far as the head turns, ${formatDeg(h.aim?.error_rad ?? 0)} off)`;
        log(`head looks at the ${name.replaceAll('_', ' ')}${off}`);
      } catch (e) {
        log(`look at ${name}: ${messageOf(e)}`, 'bad');
      }
    },
  };
}
