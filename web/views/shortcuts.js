// @ts-check
/**
 * @file Every operator action and its keys: the one table that both the key handler and the
 * help overlay read, so the help never drifts from what the keys do.
 */

/**
 * @typedef {'snapshot' | 'mode-color' | 'mode-depth' | 'mode-labels' | 'pan-left' | 'pan-right'
 *   | 'tilt-up' | 'tilt-down' | 'head-center' | 'orbit-left' | 'orbit-right' | 'orbit-up'
 *   | 'orbit-down' | 'zoom-in' | 'zoom-out' | 'orbit-reset' | 'reconnect' | 'help' | 'close'} ActionId
 */

/**
 * @typedef {object} Shortcut
 * @property {ActionId} id
 * @property {string[]} keys   KeyboardEvent.key values.
 * @property {string} label    Shown in the help.
 * @property {string} group
 * @property {string} [shown]  How the keys are written in the help, when not just the keys.
 */

/** @type {Shortcut[]} */
export const SHORTCUTS = [
  { id: 'snapshot', keys: [' ', 's', 'S'], label: 'Take a snapshot', group: 'Snapshot', shown: 'Space / S' },
  { id: 'mode-color', keys: ['1'], label: 'Show color', group: 'Snapshot' },
  { id: 'mode-depth', keys: ['2'], label: 'Show depth', group: 'Snapshot' },
  { id: 'mode-labels', keys: ['3'], label: 'Show labels', group: 'Snapshot' },
  { id: 'pan-left', keys: ['ArrowLeft'], label: 'Pan left 5° (Shift: 1°)', group: 'Head', shown: '←' },
  { id: 'pan-right', keys: ['ArrowRight'], label: 'Pan right 5° (Shift: 1°)', group: 'Head', shown: '→' },
  { id: 'tilt-up', keys: ['ArrowUp'], label: 'Tilt up 5° (Shift: 1°)', group: 'Head', shown: '↑' },
  { id: 'tilt-down', keys: ['ArrowDown'], label: 'Tilt down 5° (Shift: 1°)', group: 'Head', shown: '↓' },
  { id: 'head-center', keys: ['c', 'C'], label: 'Center the head', group: 'Head', shown: 'C' },
  { id: 'orbit-left', keys: ['j', 'J'], label: 'Orbit left', group: '3D view', shown: 'J' },
  { id: 'orbit-right', keys: ['l', 'L'], label: 'Orbit right', group: '3D view', shown: 'L' },
  { id: 'orbit-up', keys: ['i', 'I'], label: 'Orbit up', group: '3D view', shown: 'I' },
  { id: 'orbit-down', keys: ['k', 'K'], label: 'Orbit down', group: '3D view', shown: 'K' },
  { id: 'zoom-in', keys: ['+', '='], label: 'Zoom in', group: '3D view', shown: '+' },
  { id: 'zoom-out', keys: ['-', '_'], label: 'Zoom out', group: '3D view', shown: '−' },
  { id: 'orbit-reset', keys: ['0'], label: 'Reset the view', group: '3D view' },
  { id: 'reconnect', keys: ['r', 'R'], label: 'Reconnect now', group: 'Page', shown: 'R' },
  { id: 'help', keys: ['?'], label: 'Show / hide this help', group: 'Page' },
  { id: 'close', keys: ['Escape'], label: 'Close the help', group: 'Page', shown: 'Esc' },
];

/**
 * The action for a key press, or null. Ignores presses with Ctrl/Alt/Meta (browser keys) and
 * those typed into text fields.
 * @param {KeyboardEvent} e @returns {ActionId | null}
 */
export function actionForKey(e) {
  if (e.ctrlKey || e.altKey || e.metaKey) return null;
  const t = e.target;
  if (t instanceof HTMLInputElement && t.type !== 'range') return null;
  const hit = SHORTCUTS.find((s) => s.keys.includes(e.key));
  return hit ? hit.id : null;
}
