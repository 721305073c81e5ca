// @ts-check
/**
 * @file Every operator action and its keys: the one table that both the key handler and the
 * help overlay read, so the help never drifts from what the keys do.
 */

/**
 * @typedef {'snapshot' | 'mode-color' | 'mode-depth' | 'mode-labels' | 'pan-left' | 'pan-right'
 *   | 'tilt-up' | 'tilt-down' | 'head-center' | 'orbit-left' | 'orbit-right' | 'orbit-up'
 *   | 'orbit-down' | 'zoom-in' | 'zoom-out' | 'orbit-reset' | 'reconnect' | 'help' | 'close'
 *   | 'sel-rect' | 'sel-fg' | 'sel-bg' | 'brush-smaller' | 'brush-larger' | 'sel-undo' | 'sel-redo'
 *   | 'sel-clear' | 'sel-mode' | 'sel-overlay' | 'pick' | 'confirm' | 'cancel-job' | 'estop'
 *   | 'estop-release' | 'place-choose' | 'place-clear' | 'grasp-next' | 'grasp-prev' | 'mode-normals'
 *   | 'mode-live' | 'facets' | 'facet-next' | 'facet-prev' | 'facet-menu' | 'support-mark'
 *   | 'support-clear' | 'clear-table' | 'facets-all' | 'home-arm' | 'gripper-open' | 'gripper-close' | 'jog'
 *   | 'orbit-enlarge' | 'orbit-cloud' | 'orbit-frames' | 'talk'} ActionId
 */

/**
 * @typedef {object} Shortcut
 * @property {ActionId} id
 * @property {string[]} keys   KeyboardEvent.key values.
 * @property {string} label    Shown in the help.
 * @property {string} group
 * @property {string} [shown]  How the keys are written in the help, when not just the keys.
 * @property {boolean} [mod]   Needs Ctrl (or ⌘); `shift` then says whether Shift must be down.
 * @property {boolean} [shift]
 * @property {false} [help]    Not listed in the help (another row already shows its keys).
 * @property {true} [hold]     Held down: the action runs on key down and its release on key up.
 */

/** @type {Shortcut[]} */
export const SHORTCUTS = [
  { id: 'snapshot', keys: [' ', 's', 'S'], label: 'Take a snapshot', group: 'Snapshot', shown: 'Space / S' },
  { id: 'mode-color', keys: ['1'], label: 'Show color', group: 'Snapshot' },
  { id: 'mode-depth', keys: ['2'], label: 'Show depth', group: 'Snapshot' },
  { id: 'mode-labels', keys: ['3'], label: 'Show labels', group: 'Snapshot' },
  { id: 'mode-normals', keys: ['4'], label: 'Show surface normals (of the facets)', group: 'Snapshot' },
  { id: 'mode-live', keys: ['5'], label: 'Show the live image instead of the snapshot', group: 'Snapshot' },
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
  { id: 'orbit-enlarge', keys: ['d', 'D'], label: "Enlarge the 3D view (in the snapshot's place) / back", group: '3D view', shown: 'D' },
  { id: 'orbit-cloud', keys: ['w', 'W'], label: "Show the snapshot's point cloud in the 3D view", group: '3D view', shown: 'W' },
  { id: 'orbit-frames', keys: ['a', 'A'], label: "Show the robot's frames (base, tool, camera)", group: '3D view', shown: 'A' },
  { id: 'sel-rect', keys: ['n', 'N'], label: 'New rectangle around an object', group: 'Selection', shown: 'N' },
  { id: 'sel-fg', keys: ['f'], label: 'Paint the object (red)', group: 'Selection', shown: 'F' },
  { id: 'sel-bg', keys: ['b', 'B'], label: 'Paint background (blue); or right-drag', group: 'Selection', shown: 'B' },
  { id: 'brush-smaller', keys: ['['], label: 'Smaller brush', group: 'Selection' },
  { id: 'brush-larger', keys: [']'], label: 'Larger brush', group: 'Selection' },
  { id: 'sel-undo', keys: ['z', 'Z'], mod: true, shift: false, label: 'Undo', group: 'Selection', shown: 'Ctrl Z' },
  { id: 'sel-redo', keys: ['z', 'Z'], mod: true, shift: true, label: 'Redo', group: 'Selection', shown: 'Ctrl Shift Z / Ctrl Y' },
  { id: 'sel-redo', keys: ['y', 'Y'], mod: true, label: 'Redo', group: 'Selection', help: false },
  { id: 'sel-clear', keys: ['x', 'X', 'Delete'], label: 'Clear the strokes (undoable)', group: 'Selection', shown: 'X / Del' },
  { id: 'sel-mode', keys: ['m', 'M'], label: 'Cycle cues: RGB, range, RGB+D', group: 'Selection', shown: 'M' },
  { id: 'sel-overlay', keys: ['v', 'V'], label: 'Show / hide the mask overlay', group: 'Selection', shown: 'V' },
  { id: 'estop', keys: ['Pause', 'Escape'], label: 'E-STOP: stop the robot now (Esc always while it moves; when still, Esc first closes what is open)', group: 'Robot', shown: 'Pause / Esc' },
  { id: 'estop-release', keys: ['e', 'E'], mod: true, shift: true, label: 'Release the e-stop', group: 'Robot', shown: 'Ctrl Shift E' },
  { id: 'pick', keys: ['p', 'P'], label: 'Pick the selected object (plan, then confirm)', group: 'Robot', shown: 'P' },
  { id: 'confirm', keys: ['Enter'], label: 'Confirm the previewed plan: the robot moves', group: 'Robot', shown: 'Enter' },
  { id: 'cancel-job', keys: ['Backspace'], label: 'Cancel the previewed or running job', group: 'Robot', shown: 'Backspace' },
  { id: 'grasp-next', keys: ['g'], label: 'Next grasp (auto, 1, 2, …; Shift: previous)', group: 'Robot', shown: 'G' },
  { id: 'grasp-prev', keys: ['G'], label: 'Previous grasp', group: 'Robot', help: false },
  { id: 'place-choose', keys: ['t', 'T'], label: 'Place at: click a point on the table in the snapshot', group: 'Robot', shown: 'T' },
  { id: 'place-clear', keys: ['u', 'U'], label: 'Put it back where it was (no place target)', group: 'Robot', shown: 'U' },
  { id: 'home-arm', keys: ['h', 'H'], label: 'Home the arm (planned, collision-checked)', group: 'Recovery', shown: 'H' },
  { id: 'gripper-open', keys: [','], label: 'Open the gripper', group: 'Recovery', shown: ',' },
  { id: 'gripper-close', keys: ['.'], label: 'Close the gripper', group: 'Recovery', shown: '.' },
  { id: 'jog', keys: ['e'], label: 'Jog joints: one joint at a time, slowly, within its limits', group: 'Recovery', shown: 'E' },
  { id: 'facets', keys: ['F'], label: 'Facets on / off (computes them for the snapshot)', group: 'Facets', shown: 'Shift F' },
  { id: 'facet-next', keys: ['Tab'], shift: false, label: 'Next facet (facets on; → too)', group: 'Facets', shown: 'Tab / →' },
  { id: 'facet-prev', keys: ['Tab'], shift: true, label: 'Previous facet (facets on; ← too)', group: 'Facets', shown: 'Shift Tab / ←' },
  { id: 'facet-menu', keys: ['ContextMenu'], label: 'Actions for the chosen facet (right-click, long-press)', group: 'Facets', shown: 'Enter / Menu' },
  { id: 'support-mark', keys: ['o'], label: 'Mark the support: click 3 points (or Shift-click)', group: 'Facets', shown: 'O' },
  { id: 'support-clear', keys: ['O'], label: 'Forget the marked support', group: 'Facets', shown: 'Shift O' },
  { id: 'facets-all', keys: ['y', 'Y'], label: 'Show all facets (also off the support and out of reach)', group: 'Facets', shown: 'Y' },
  { id: 'clear-table', keys: ['q', 'Q'], label: 'Clear the table (auto) / stop clearing now', group: 'Facets', shown: 'Q' },
  { id: 'talk', keys: ['`'], hold: true, label: 'Hold to talk: keep it down while you say a fetch command ("pick the back row yellow bottle")', group: 'Fetch', shown: '`' },
  { id: 'reconnect', keys: ['r', 'R'], label: 'Reconnect now', group: 'Page', shown: 'R' },
  { id: 'help', keys: ['?'], label: 'Show / hide this help', group: 'Page' },
  { id: 'close', keys: ['Escape'], label: 'Close the help, a menu or a dialog (the robot standing still)', group: 'Page', shown: 'Esc' },
];

/**
 * The action for a key press, or null. Presses with Alt, and with Ctrl/⌘ other than the `mod`
 * shortcuts, are left to the browser; so are keys typed into text fields.
 * @param {KeyboardEvent} e @returns {ActionId | null}
 */
export function actionForKey(e) {
  if (e.altKey) return null;
  const t = e.target;
  if (t instanceof HTMLInputElement && t.type !== 'range' && t.type !== 'checkbox') return null;
  const mod = e.ctrlKey || e.metaKey;
  const hit = SHORTCUTS.find((s) => s.keys.includes(e.key) && (s.mod === true) === mod &&
    (s.shift === undefined || s.shift === e.shiftKey));
  return hit ? hit.id : null;
}

/** Whether an action is held (runs on key down, its release on key up). @param {ActionId} id */
export const isHeld = (id) => SHORTCUTS.some((s) => s.id === id && s.hold === true);
