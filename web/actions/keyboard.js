// @ts-check
/**
 * @file The keyboard (views/shortcuts.js is the table of keys). Esc and Pause are taken first,
 * in the capture phase on the window, so no focused element, slider, menu or dialog can keep
 * them from the e-stop (issue 9, item 1):
 * - Pause always engages the e-stop;
 * - Esc engages it whenever anything moves (a running job, the clearing task), and leaves any
 *   open overlay open: a second Esc, with the robot stopped, closes it;
 * - with nothing moving, Esc closes the topmost overlay (facet menu, then help, then the
 *   enlarged 3D view) and engages the e-stop when none is open.
 * Held shortcuts (push-to-talk, `) run on key down and are released on key up, or when the
 * window loses the focus with the key down.
 */
import { SHORTCUTS, actionForKey, isHeld } from '../views/shortcuts.js';
import { awaitingJob, focusJob, isTerminal, somethingMoves } from '../state/robot.js';
import { setFor } from '../state/facets.js';

/** @typedef {import('./context.js').Context} Context */
/** @typedef {import('../views/shortcuts.js').ActionId} ActionId */

/** Actions that a held key must not repeat. */
const NO_REPEAT = new Set(/** @type {ActionId[]} */ (['snapshot', 'sel-mode', 'sel-clear', 'pick', 'confirm',
  'place-choose', 'estop-release', 'facets', 'facet-menu', 'support-mark', 'clear-table', 'home-arm',
  'gripper-open', 'gripper-close', 'orbit-enlarge', 'act-now']));

/**
 * What Esc does now. `overlay` names the topmost open overlay (closed by it when nothing moves).
 * @param {import('../state/update.js').AppState} s
 * @returns {'estop' | 'close-menu' | 'close-help' | 'close-orbit' | 'close-jog'}
 */
export function escapeMeaning(s) {
  if (somethingMoves(s.robot, s.clearing)) return 'estop';
  if (s.facets.menu) return 'close-menu';
  if (s.helpOpen) return 'close-help';
  if (s.jogOpen) return 'close-jog';
  if (s.orbitEnlarged) return 'close-orbit';
  return 'estop';
}

/**
 * Keys whose meaning depends on the facet view: with it on, ← / → step through the facets
 * (↑ / ↓ still tilt the head), Enter opens the chosen facet's menu unless a job awaits
 * confirmation.
 * @param {import('../state/update.js').AppState} s @param {ActionId | null} id @returns {ActionId | null}
 */
function inFacetView(s, id) {
  if (!s.facets.on || !setFor(s.facets, s.snapshot?.id)) return id;
  if (id === 'pan-left') return 'facet-prev';
  if (id === 'pan-right') return 'facet-next';
  if (id === 'confirm' && !awaitingJob(s.robot)) return 'facet-menu';
  return id;
}

/**
 * Enter and Backspace mean something only while there is a job to confirm or cancel; else
 * they keep their usual meaning (a focused button's Enter). Tab steps through facets only
 * while the facet view is on.
 * @param {import('../state/update.js').AppState} s @param {ActionId} id
 */
function applies(s, id) {
  if (id === 'facet-next' || id === 'facet-prev' || id === 'facet-menu') return s.facets.on && !!setFor(s.facets, s.snapshot?.id);
  if (id === 'confirm') return awaitingJob(s.robot) !== null;
  if (id === 'cancel-job') {
    const j = focusJob(s.robot);
    return j !== null && !isTerminal(j.state);
  }
  return true;
}

/**
 * Installs the key handlers.
 * @param {Context} ctx
 * @param {(id: ActionId, fine: boolean) => void} perform  Runs a shortcut's action (shortcut_actions.js).
 * @param {(what: ReturnType<typeof escapeMeaning>) => void} onEscape  Esc and Pause (shortcut_actions.js).
 * @param {(id: ActionId) => void} release  A held shortcut's key went up, or the page lost the focus with it down.
 */
export function installKeyboard(ctx, perform, onEscape, release) {
  /** Held shortcuts whose key is down. @type {Set<ActionId>} */
  const held = new Set();
  // Capture phase on the window: before any element's own handler, whatever has focus.
  window.addEventListener('keydown', (e) => {
    if (e.key !== 'Escape' && e.key !== 'Pause') return;
    e.preventDefault();
    e.stopPropagation();
    if (e.repeat && e.key === 'Escape') return;
    onEscape(e.key === 'Pause' ? 'estop' : escapeMeaning(ctx.store.get()));
  }, { capture: true });

  document.addEventListener('keydown', (e) => {
    const s = ctx.store.get();
    // The jog dialog has keys of its own (its buttons); only Esc and Pause reach past it.
    if (s.jogOpen && e.target instanceof Element && e.target.closest('#jog')) return;
    const id = inFacetView(s, actionForKey(e));
    if (!id || !applies(s, id)) return;
    // Buttons would also "click" on Space; the shortcut is the one action.
    e.preventDefault();
    if (isHeld(id)) {
      // A held key repeats while down: it is one press.
      if (e.repeat || held.has(id)) return;
      held.add(id);
    } else if (e.repeat && NO_REPEAT.has(id)) {
      return;
    }
    perform(id, e.shiftKey);
  });
  document.addEventListener('keyup', (e) => {
    for (const id of held) {
      if (!SHORTCUTS.some((x) => x.id === id && x.keys.includes(e.key))) continue;
      held.delete(id);
      e.preventDefault();
      release(id);
    }
  });
  // The key's release never comes to a page without the focus.
  window.addEventListener('blur', () => {
    for (const id of held) release(id);
    held.clear();
  });
}
