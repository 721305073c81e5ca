// @ts-check
/**
 * @file The page's state and the pure functions that change it. Views read AppState and
 * dispatch Actions; nothing here touches the DOM or the network.
 */
import { INITIAL_CONNECTION } from '../transport/connection.js';
import { INITIAL_SELECTION, reduceSelection } from './selection.js';
import { INITIAL_ROBOT, reduceRobot } from './robot.js';
import { INITIAL_FACETS, reduceFacets } from './facets.js';
import { INITIAL_CLEARING, reduceClearing } from './clearing.js';
import { INITIAL_FETCH, reduceFetch } from './fetch.js';
import { INITIAL_VOICE, reduceVoice } from './voice.js';

/** @typedef {import('../protocol/wire.js').WorkstationState} WorkstationState */
/** @typedef {import('../protocol/wire.js').HeadState} HeadState */
/** @typedef {import('../protocol/wire.js').SnapshotInfo} SnapshotInfo */
/** @typedef {import('../transport/connection.js').ConnectionState} ConnectionState */
/** @typedef {import('./selection.js').SelectionState} SelectionState */
/** @typedef {import('./selection.js').SelectionAction} SelectionAction */
/** @typedef {import('./robot.js').RobotState} RobotState */
/** @typedef {import('./robot.js').RobotAction} RobotAction */
/** @typedef {import('./facets.js').FacetsState} FacetsState */
/** @typedef {import('./facets.js').FacetsAction} FacetsAction */
/** @typedef {import('./clearing.js').ClearingState} ClearingState */
/** @typedef {import('./clearing.js').ClearingAction} ClearingAction */
/** @typedef {import('./fetch.js').FetchState} FetchState */
/** @typedef {import('./fetch.js').FetchAction} FetchAction */
/** @typedef {import('./voice.js').VoiceState} VoiceState */
/** @typedef {import('./voice.js').VoiceAction} VoiceAction */

/**
 * What the snapshot canvas shows: a channel of the snapshot, the normals image of its facet
 * set, or the live camera (paper 001's radio button: the current image or the snapshot the
 * facets were computed on).
 * @typedef {'color' | 'depth' | 'labels' | 'normals' | 'live'} SnapshotMode
 */
/** `target_m`: the point looked at (world, m); absent: the table's center. @typedef {{ azimuth_deg: number, elevation_deg: number, distance_m: number, target_m?: [number, number, number] }} Orbit */

/**
 * @typedef {object} AppState
 * @property {ConnectionState} connection
 * @property {{ server: string | null, session: string | null }} hello
 * @property {WorkstationState | null} workstation
 * @property {HeadState | null} head        As the server last confirmed it.
 * @property {{ pan_rad: number, tilt_rad: number } | null} headTarget  What the operator asked for.
 * @property {string | null} headError
 * @property {SnapshotInfo | null} snapshot     The one shown.
 * @property {SnapshotInfo[]} snapshots        This session's, oldest first.
 * @property {LogEntry[]} log                  Activity, newest last (at most LOG_LIMIT).
 * @property {SnapshotMode} snapshotMode
 * @property {boolean} snapshotBusy
 * @property {Orbit} orbit
 * @property {'loading' | 'live' | 'lost'} live
 * @property {{ action: string, latencyMs: number | null, error: string | null }} status
 * @property {boolean} helpOpen
 * @property {SelectionState} selection  The object selection on the shown snapshot.
 * @property {RobotState} robot  Jobs, e-stop and the next pick's choices.
 * @property {FacetsState} facets  The facet view on the snapshot (issue 5).
 * @property {ClearingState} clearing  The clearing task (issue 5).
 * @property {FetchState} fetch  Fetch from the back row: the segmented table and the operator's choice (issue 14).
 * @property {VoiceState} voice  Push-to-talk and the last phrase heard (issue 14).
 * @property {boolean} orbitEnlarged  The 3D view takes the snapshot's place (issue 9, item 7).
 * @property {OrbitLayers} orbitLayers  What the 3D view shows besides robot and scene.
 * @property {boolean} jogOpen  The joint jog dialog is open (issue 9, item 6).
 * @property {boolean} actNow  Facet actions run at once instead of waiting for Enter (off by default).
 */

/**
 * @typedef {object} OrbitLayers
 * @property {boolean} cloud   The shown snapshot's point cloud.
 * @property {boolean} frames  The robot's frames (base, tool, camera) and the world's.
 */

/** @typedef {import('../protocol/wire.js').LogEntry} LogEntry */
export const LOG_LIMIT = 200;

/** @type {Orbit} */
export const DEFAULT_ORBIT = { azimuth_deg: 215, elevation_deg: 28, distance_m: 3.2 };
export const ORBIT_LIMITS = { elevation_deg: [-10, 85], distance_m: [0.25, 12] };

/** @type {AppState} */
export const INITIAL_STATE = {
  connection: INITIAL_CONNECTION,
  hello: { server: null, session: null },
  workstation: null,
  head: null,
  headTarget: null,
  headError: null,
  snapshot: null,
  snapshots: [],
  log: [],
  snapshotMode: 'color',
  snapshotBusy: false,
  orbit: DEFAULT_ORBIT,
  live: 'loading',
  status: { action: 'starting', latencyMs: null, error: null },
  helpOpen: false,
  selection: INITIAL_SELECTION,
  robot: INITIAL_ROBOT,
  facets: INITIAL_FACETS,
  clearing: INITIAL_CLEARING,
  fetch: INITIAL_FETCH,
  voice: INITIAL_VOICE,
  orbitEnlarged: false,
  orbitLayers: { cloud: false, frames: false },
  jogOpen: false,
  actNow: false,
};

/**
 * @typedef {{ type: 'connection', connection: ConnectionState }
 *   | { type: 'hello', server: string, session: string }
 *   | { type: 'workstation', workstation: WorkstationState }
 *   | { type: 'head/confirmed', head: HeadState }
 *   | { type: 'head/target', pan_rad: number, tilt_rad: number }
 *   | { type: 'head/failed', message: string }
 *   | { type: 'snapshot/requested' }
 *   | { type: 'snapshot/taken', snapshot: SnapshotInfo }
 *   | { type: 'snapshot/failed', message: string }
 *   | { type: 'snapshot/list', snapshots: SnapshotInfo[] }
 *   | { type: 'snapshot/select', id: string }
 *   | { type: 'log', entry: LogEntry }
 *   | { type: 'snapshot/mode', mode: SnapshotMode }
 *   | { type: 'orbit', orbit: Orbit }
 *   | { type: 'live', live: AppState['live'] }
 *   | { type: 'action', action: string }
 *   | { type: 'latency', latencyMs: number }
 *   | { type: 'error', message: string }
 *   | { type: 'snapshot/detail', snapshot: SnapshotInfo }
 *   | { type: 'help', open: boolean }
 *   | { type: 'log/loaded', entries: LogEntry[] }
 *   | { type: 'orbit/enlarge', on: boolean }
 *   | { type: 'orbit/layer', layer: keyof OrbitLayers, on: boolean }
 *   | { type: 'jog/open', open: boolean }
 *   | { type: 'act-now', on: boolean }
 *   | SelectionAction
 *   | RobotAction
 *   | FacetsAction
 *   | ClearingAction
 *   | FetchAction
 *   | VoiceAction} Action
 */

/** @param {number} v @param {number} lo @param {number} hi */
export const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));

/** Wraps degrees to [0, 360). @param {number} deg */
export const wrapDeg = (deg) => ((deg % 360) + 360) % 360;

/**
 * The orbit after a drag of (dx, dy) pixels: 0.4 degrees per pixel, elevation clamped.
 * @param {Orbit} o @param {number} dxPx @param {number} dyPx @returns {Orbit}
 */
export function orbitDrag(o, dxPx, dyPx) {
  const [lo, hi] = ORBIT_LIMITS.elevation_deg;
  return {
    ...o,
    azimuth_deg: wrapDeg(o.azimuth_deg - 0.4 * dxPx),
    elevation_deg: clamp(o.elevation_deg + 0.4 * dyPx, lo, hi),
  };
}

/**
 * The orbit zoomed by `factor` (>1 moves away), distance clamped.
 * @param {Orbit} o @param {number} factor @returns {Orbit}
 */
export function orbitZoom(o, factor) {
  const [lo, hi] = ORBIT_LIMITS.distance_m;
  return { ...o, distance_m: clamp(o.distance_m * factor, lo, hi) };
}

/**
 * A head target moved by (dPan, dTilt) radians and clamped to the limits.
 * @param {HeadState} head @param {{ pan_rad: number, tilt_rad: number } | null} target
 * @param {number} dPan @param {number} dTilt
 */
export function nudgeHead(head, target, dPan, dTilt) {
  const from = target ?? head;
  return {
    pan_rad: clamp(from.pan_rad + dPan, head.pan_limits_rad[0], head.pan_limits_rad[1]),
    tilt_rad: clamp(from.tilt_rad + dTilt, head.tilt_limits_rad[0], head.tilt_limits_rad[1]),
  };
}

/**
 * @param {AppState} s @param {Action} a @returns {AppState}
 */
export function reduce(s, a) {
  switch (a.type) {
    case 'connection': return { ...s, connection: a.connection };
    case 'hello': return { ...s, hello: { server: a.server, session: a.session } };
    case 'workstation': {
      const w = a.workstation;
      const robot = reduceRobot(s.robot, { type: 'robot/available', available: w.robot_jobs === true, estop: w.estop ?? null });
      return { ...s, workstation: w, head: w.robot.head, robot };
    }
    case 'head/confirmed': {
      // Keep the operator's newer target if one is pending beyond this confirmation.
      const t = s.headTarget;
      const reached = t !== null && Math.abs(t.pan_rad - a.head.pan_rad) < 1e-6 &&
        Math.abs(t.tilt_rad - a.head.tilt_rad) < 1e-6;
      return { ...s, head: a.head, headTarget: reached ? null : t, headError: null };
    }
    case 'head/target': return { ...s, headTarget: { pan_rad: a.pan_rad, tilt_rad: a.tilt_rad } };
    case 'head/failed':
      return { ...s, headTarget: null, headError: a.message, status: { ...s.status, error: a.message } };
    case 'snapshot/requested':
      return { ...s, snapshotBusy: true, status: { ...s.status, action: 'taking snapshot…', error: null } };
    case 'snapshot/taken': {
      const known = s.snapshots.some((x) => x.id === a.snapshot.id);
      return {
        ...s, snapshot: a.snapshot, snapshotBusy: false, selection: selectionFor(s, a.snapshot.id),
        facets: facetsFor(s, a.snapshot.id),
        snapshots: known ? s.snapshots : [...s.snapshots, a.snapshot],
        status: { ...s.status, action: `snapshot ${a.snapshot.id}` },
      };
    }
    case 'snapshot/list': return { ...s, snapshots: a.snapshots };
    case 'snapshot/select': {
      const snap = s.snapshots.find((x) => x.id === a.id);
      return snap ? { ...s, snapshot: snap, selection: selectionFor(s, snap.id), facets: facetsFor(s, snap.id) } : s;
    }
    case 'snapshot/detail': {
      // The full answer (intrinsics, X_WC) replaces the list's summary.
      const d = a.snapshot;
      return {
        ...s,
        snapshot: s.snapshot?.id === d.id ? d : s.snapshot,
        snapshots: s.snapshots.map((x) => (x.id === d.id ? d : x)),
      };
    }
    case 'log': return { ...s, log: [...s.log, a.entry].slice(-LOG_LIMIT) };
    case 'snapshot/failed':
      return { ...s, snapshotBusy: false, status: { ...s.status, action: 'snapshot failed', error: a.message } };
    case 'snapshot/mode': return { ...s, snapshotMode: a.mode };
    case 'orbit': return { ...s, orbit: a.orbit };
    case 'live': return s.live === a.live ? s : { ...s, live: a.live };
    case 'action': return { ...s, status: { ...s.status, action: a.action, error: null } };
    case 'latency': return { ...s, status: { ...s.status, latencyMs: a.latencyMs } };
    case 'error': return { ...s, status: { ...s.status, error: a.message } };
    case 'help': return { ...s, helpOpen: a.open };
    case 'log/loaded': return { ...s, log: mergeLog(a.entries, s.log) };
    case 'orbit/enlarge': return { ...s, orbitEnlarged: a.on };
    case 'orbit/layer': return { ...s, orbitLayers: { ...s.orbitLayers, [a.layer]: a.on } };
    case 'jog/open': return { ...s, jogOpen: a.open };
    case 'act-now': return { ...s, actNow: a.on };
    case 'robot/available': case 'robot/jobs': case 'robot/job': case 'robot/estop': case 'robot/grasp':
    case 'robot/choose-place': case 'robot/place': case 'robot/submitting': case 'robot/submitted': case 'robot/accepted':
    case 'robot/refused': case 'robot/selection-changed': {
      const robot = reduceRobot(s.robot, a);
      if (robot === s.robot) return s;
      // Released: refusals that said "the e-stop is engaged" are no longer true.
      const released = a.type === 'robot/estop' && !a.estop.engaged && s.robot.estop.engaged;
      return released ? {
        ...s, robot, clearing: reduceClearing(s.clearing, { type: 'clearing/estop-released' }),
        fetch: s.fetch.error && /e-?stop/i.test(s.fetch.error) ? { ...s.fetch, error: null } : s.fetch, status: { ...s.status, error: null },
      } : { ...s, robot };
    }
    case 'facets/show': case 'facets/computing': case 'facets/computed': case 'facets/failed':
    case 'facets/hover': case 'facets/select': case 'facets/menu': case 'facets/marking-support':
    case 'facets/support-point': case 'facets/support-clear': case 'facets/acting': case 'facets/acted':
    case 'facets/snapshot-changed': case 'facets/show-all': {
      const facets = reduceFacets(s.facets, a);
      return facets === s.facets ? s : { ...s, facets };
    }
    case 'clearing/doc': case 'clearing/busy': case 'clearing/failed': case 'clearing/estop-released':
      return { ...s, clearing: reduceClearing(s.clearing, a) };
    case 'fetch/segmenting': case 'fetch/table': case 'fetch/failed': case 'fetch/row': case 'fetch/click':
    case 'fetch/target': case 'fetch/behind': case 'fetch/strategy': case 'fetch/hover': case 'fetch/submitting':
    case 'fetch/submitted': case 'fetch/refused': {
      const fetch = reduceFetch(s.fetch, a);
      return fetch === s.fetch ? s : { ...s, fetch };
    }
    case 'voice/opening': case 'voice/recording': case 'voice/level': case 'voice/sending': case 'voice/heard':
    case 'voice/failed': case 'voice/dismiss': {
      const voice = reduceVoice(s.voice, a);
      return voice === s.voice ? s : { ...s, voice };
    }
    default: {
      const selection = reduceSelection(s.selection, a);
      if (selection === s.selection) return s;
      // A grasp index means something only for the fit it was chosen from.
      const robot = selection.answer?.fit !== s.selection.answer?.fit ? reduceRobot(s.robot, { type: 'robot/selection-changed' }) : s.robot;
      return { ...s, selection, robot };
    }
  }
}

/**
 * The server's log lines (oldest first) followed by this page's that it does not have yet.
 * @param {LogEntry[]} server @param {LogEntry[]} local @returns {LogEntry[]}
 */
export function mergeLog(server, local) {
  const key = (/** @type {LogEntry} */ e) => `${e.time_ms}|${e.text}`;
  const known = new Set(server.map(key));
  return [...server, ...local.filter((e) => !known.has(key(e)))].slice(-LOG_LIMIT);
}

/**
 * The facet view once `snapshotId` is shown: hover, choice and menu reset on a new snapshot.
 * @param {AppState} s @param {string} snapshotId
 */
function facetsFor(s, snapshotId) {
  return s.snapshot?.id === snapshotId ? s.facets : reduceFacets(s.facets, { type: 'facets/snapshot-changed', snapshotId });
}

/**
 * The selection once `snapshotId` is shown: kept when it belongs to that snapshot, else reset.
 * @param {AppState} s @param {string} snapshotId
 */
function selectionFor(s, snapshotId) {
  const sel = s.selection;
  return sel.snapshotId === null || sel.snapshotId === snapshotId ? sel : reduceSelection(sel, { type: 'selection/reset' });
}
