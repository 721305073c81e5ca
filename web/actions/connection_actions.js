// @ts-check
/**
 * @file The connection: the event stream's state in the store and the log, what every
 * (re)connect fetches (state, jobs, clearing task, snapshots, the activity log), the SSE
 * events into the store, and the live camera's MJPEG stream (restarted on every reconnect,
 * retried with the stream's backoff when it fails).
 */
import { ApiError } from '../transport/http.js';
import { backoffMs } from '../transport/connection.js';
import { messageOf } from './context.js';

/** @typedef {import('./context.js').Context} Context */
/** @typedef {import('../transport/connection.js').ConnectionState} ConnectionState */

/**
 * @typedef {object} ConnectionDeps
 * @property {() => void} retryNow  Reopens the event stream now (transport/events.js).
 * @property {() => void} openLive  Opens the live <img> on the stream again (views/live_view.js).
 * @property {() => Promise<void>} loadActivity  The server's activity log (actions/activity.js).
 * @property {(job: import('../protocol/wire.js').Job) => void} onJob  SSE "job" (actions/robot_actions.js).
 * @property {(answer: import('../protocol/wire.js').SelectionAnswer) => void} onPolished  SSE "selection_polished" (actions/selection_actions.js).
 * @property {(doc: import('../protocol/wire.js').ClearingDoc) => void} onClearing  SSE "clearing" (actions/clearing_actions.js).
 */

/** @param {Context} ctx @param {ConnectionDeps} deps */
export function createConnectionActions(ctx, deps) {
  const { store, dispatch, api, log, reportError } = ctx;
  /** Failed attempts of the live stream since its last frame. */
  let liveAttempt = 0;
  /** @type {ReturnType<typeof setTimeout> | null} */
  let liveRetry = null;

  /** (Re)opens the live stream now. */
  function restartLive() {
    if (liveRetry) clearTimeout(liveRetry);
    liveRetry = null;
    dispatch({ type: 'live', live: 'loading' });
    deps.openLive();
  }

  async function onConnected() {
    restartLive();
    try {
      const w = await api.state();
      dispatch({ type: 'workstation', workstation: w });
      void deps.loadActivity();
      if (w.robot_jobs) {
        const jobs = await api.listJobs();
        dispatch({ type: 'robot/jobs', jobs: jobs.jobs, estop: jobs.estop });
        // A server without the clearing task answers 404: the panel just stays idle.
        api.clearing().then((doc) => dispatch({ type: 'clearing/doc', doc }), () => {});
      }
      const list = await api.listSnapshots();
      dispatch({ type: 'snapshot/list', snapshots: list.snapshots });
      const last = list.snapshots.at(-1);
      if (last && !store.get().snapshot) dispatch({ type: 'snapshot/taken', snapshot: last });
      dispatch({ type: 'action', action: 'connected' });
      log(`connected · ${w.scene.name}, ${w.source} camera ${w.camera.width}×${w.camera.height}`, 'ok');
    } catch (e) {
      reportError(messageOf(e));
    }
  }

  return {
    /** The event stream's probe: the HTTP status of GET /version (0 when unreachable). @returns {Promise<number>} */
    probe: () => api.version().then(() => 200, (e) => (e instanceof ApiError ? e.status : 0)),
    /** The event stream's state changed. @param {ConnectionState} connection */
    onConnection(connection) {
      const was = store.get().connection.kind;
      dispatch({ type: 'connection', connection });
      if (connection.kind === was) return;
      if (connection.kind === 'connected') void onConnected();
      else if (connection.kind === 'reconnecting' && was === 'connected') log('connection lost · reconnecting', 'warn');
      else if (connection.kind === 'offline') log('workstation unreachable · still retrying', 'bad');
      else if (connection.kind === 'unauthorized') log('access token rejected', 'bad');
    },
    /** One SSE event. @param {string} name @param {any} data */
    onEvent(name, data) {
      if (name === 'hello') dispatch({ type: 'hello', server: data.server, session: data.session });
      if (name === 'state' && data.robot?.head) dispatch({ type: 'head/confirmed', head: data.robot.head });
      if (name === 'snapshot' && !store.get().snapshots.some((x) => x.id === data.id)) {
        // Our own snapshot's event may overtake the POST's answer; only others' are news here.
        const ours = store.get().snapshotBusy;
        dispatch({ type: 'snapshot/taken', snapshot: data });
        if (!ours) log(`snapshot ${data.id} (another session)`, 'ok');
      }
      if (name === 'selection_fit') dispatch({ type: 'selection/fit', event: data });
      if (name === 'selection_polished') deps.onPolished(data);
      if (name === 'job') deps.onJob(data);
      if (name === 'clearing') deps.onClearing(data);
      if (name === 'estop') {
        const was = store.get().robot.estop.engaged;
        dispatch({ type: 'robot/estop', estop: data });
        if (data.engaged && !was) log(`E-STOP engaged${data.reason ? `: ${data.reason}` : ''}`, 'bad');
        if (!data.engaged && was) log('e-stop released: jobs accepted again', 'warn');
      }
      // Missed events: the state may be stale, so refetch it.
      if (name === 'dropped') void onConnected();
    },
    /** R, the connection indicator: reconnect now. */
    reconnect: () => deps.retryNow(),
    /** The live stream shows a frame. */
    liveFrame() {
      liveAttempt = 0;
      dispatch({ type: 'live', live: 'live' });
    },
    /** The live stream failed: retry with a backoff. */
    liveLost() {
      dispatch({ type: 'live', live: 'lost' });
      liveAttempt += 1;
      if (liveRetry) clearTimeout(liveRetry);
      liveRetry = setTimeout(restartLive, backoffMs(liveAttempt));
    },
  };
}
