// @ts-check
/**
 * @file What each shortcut does (views/shortcuts.js lists them and their keys): one entry per
 * ActionId, so a shortcut without an action does not type-check. Also what Esc and Pause do
 * (keyboard.js decides which, escapeMeaning) and the help that lists the shortcuts.
 */

/** @typedef {import('./context.js').Context} Context */
/** @typedef {import('../views/shortcuts.js').ActionId} ActionId */
/** @typedef {ReturnType<typeof import('./keyboard.js').escapeMeaning>} EscapeMeaning */

/**
 * @typedef {object} ShortcutDeps  The action modules the shortcuts call.
 * @property {ReturnType<typeof import('./snapshot_actions.js').createSnapshotActions>} snapshot
 * @property {ReturnType<typeof import('./selection_actions.js').createSelectionActions>} selection
 * @property {ReturnType<typeof import('./robot_actions.js').createRobotActions>} robot
 * @property {ReturnType<typeof import('./facet_actions.js').createFacetActions>} facets
 * @property {ReturnType<typeof import('./clearing_actions.js').createClearingActions>} clearing
 * @property {ReturnType<typeof import('./head_actions.js').createHeadActions>} head
 * @property {ReturnType<typeof import('./orbit_actions.js').createOrbitActions>} orbit
 * @property {ReturnType<typeof import('./connection_actions.js').createConnectionActions>} connection
 * @property {ReturnType<typeof import('./voice_actions.js').createVoiceActions>} voice
 */

const DEG = Math.PI / 180;

/** @param {Context} ctx @param {ShortcutDeps} deps */
export function createShortcutActions(ctx, deps) {
  const { store, dispatch } = ctx;
  const { snapshot, selection, robot, facets, clearing, head, orbit, connection, voice } = deps;
  /** Head steps: 5°, 1° with Shift. @param {boolean} fine */
  const step = (fine) => (fine ? 1 : 5) * DEG;
  /** @param {boolean} open */
  const setHelp = (open) => dispatch({ type: 'help', open });

  /** @type {Record<ActionId, (fine: boolean) => unknown>} */
  const table = {
    'snapshot': () => snapshot.takeSnapshot(),
    'mode-color': () => snapshot.setMode('color'),
    'mode-depth': () => snapshot.setMode('depth'),
    'mode-labels': () => snapshot.setMode('labels'),
    'mode-normals': () => snapshot.showNormals(),
    'mode-live': () => snapshot.setMode('live'),
    'facets': () => facets.toggleFacets(),
    'facets-all': () => facets.toggleShowAll(),
    'facet-next': () => facets.cycleFacet(1),
    'facet-prev': () => facets.cycleFacet(-1),
    'facet-menu': () => facets.openMenuOnSelected(),
    'support-mark': () => facets.markSupport(),
    'support-clear': () => facets.clearSupport(),
    'clear-table': () => clearing.toggle(),
    'pan-left': (fine) => head.nudge(step(fine), 0),
    'pan-right': (fine) => head.nudge(-step(fine), 0),
    'tilt-up': (fine) => head.nudge(0, -step(fine)),
    'tilt-down': (fine) => head.nudge(0, step(fine)),
    'head-center': () => head.center(),
    'orbit-left': () => orbit.drag(25, 0),
    'orbit-right': () => orbit.drag(-25, 0),
    'orbit-up': () => orbit.drag(0, 12),
    'orbit-down': () => orbit.drag(0, -12),
    'zoom-in': () => orbit.zoom(1 / 1.15),
    'zoom-out': () => orbit.zoom(1.15),
    'orbit-reset': () => orbit.reset(),
    'orbit-enlarge': () => orbit.toggleEnlarge(),
    'orbit-cloud': () => orbit.toggleLayer('cloud'),
    'orbit-frames': () => orbit.toggleLayer('frames'),
    'reconnect': () => connection.reconnect(),
    'sel-rect': () => selection.useTool('rect'),
    'sel-fg': () => selection.useTool('fg'),
    'sel-bg': () => selection.useTool('bg'),
    'brush-smaller': (fine) => selection.stepBrush(fine ? -1 : -2),
    'brush-larger': (fine) => selection.stepBrush(fine ? 1 : 2),
    'sel-undo': () => selection.edit('undo'),
    'sel-redo': () => selection.edit('redo'),
    'sel-clear': () => selection.edit('clear'),
    'sel-mode': () => selection.cycleMode(),
    'sel-overlay': () => selection.toggleOverlay(),
    'help': () => setHelp(!store.get().helpOpen),
    'close': () => setHelp(false),
    'estop': () => robot.engageEStop(),
    'estop-release': () => robot.releaseEStop(),
    'pick': () => robot.pick(),
    'confirm': () => robot.confirmAwaiting(),
    'cancel-job': () => robot.cancelFocused(),
    'grasp-next': () => robot.stepGrasp(1),
    'grasp-prev': () => robot.stepGrasp(-1),
    'place-choose': () => robot.toggleChoosePlace(),
    'place-clear': () => robot.clearPlace(),
    'home-arm': () => robot.homeArm(),
    'gripper-open': () => robot.gripper(true),
    'gripper-close': () => robot.gripper(false),
    'jog': () => robot.toggleJog(),
    'talk': () => voice.startTalk(),
  };

  /** What a held shortcut's release does. @type {Partial<Record<ActionId, () => unknown>>} */
  const releases = {
    'talk': () => voice.stopTalk(),
  };

  /** @type {Record<EscapeMeaning, () => unknown>} */
  const escapes = {
    'estop': () => robot.engageEStop(),
    'close-menu': () => facets.closeMenu(),
    'close-help': () => setHelp(false),
    'close-jog': () => robot.closeJog(),
    'close-orbit': () => orbit.closeEnlarged(),
  };

  return {
    /** Runs a shortcut's action. @param {ActionId} id @param {boolean} fine  Shift held (smaller steps). */
    perform(id, fine) {
      void table[id](fine);
    },
    /** A held shortcut's key went up. @param {ActionId} id */
    release(id) {
      void releases[id]?.();
    },
    /** Esc or Pause. @param {EscapeMeaning} what */
    escape(what) {
      void escapes[what]();
    },
    /** The help overlay's buttons. */
    setHelp,
  };
}
