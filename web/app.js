// @ts-check
/**
 * @file Wires the page: transport -> store -> views, and operator input -> API calls.
 * Behaviour lives in state/ (pure) and transport/; views only draw and report input.
 */
import { TandemApi } from './protocol/api.js';
import { ApiError, HttpClient, LatestWins } from './transport/http.js';
import { EventStream } from './transport/events.js';
import { createStore } from './state/store.js';
import { DEFAULT_ORBIT, INITIAL_STATE, nudgeHead, orbitDrag, orbitZoom, reduce } from './state/update.js';
import { TopBar } from './views/top_bar.js';
import { LiveView } from './views/live_view.js';
import { SnapshotView } from './views/snapshot_view.js';
import { OrbitView } from './views/orbit_view.js';
import { HeadControls } from './views/head_controls.js';
import { StatusBar } from './views/status_bar.js';
import { HelpOverlay } from './views/help_overlay.js';
import { ObjectsList } from './views/objects_list.js';
import { HistoryView } from './views/history_view.js';
import { ActivityLog } from './views/activity_log.js';
import { formatDeg } from './views/dom.js';
import { actionForKey } from './views/shortcuts.js';
import { SelectionView } from './views/selection_view.js';
import { MODES, currentDoc, fitPending, needsResync, shownMode } from './state/selection.js';
import { awaitingJob, focusJob, isTerminal, jobTitle, outcomeLine, robotMoving, tablePointAtPixel } from './state/robot.js';
import { RobotPanel, pickableFit } from './views/robot_panel.js';
import { EStopButton } from './views/estop_button.js';
import { PlaceView } from './views/place_view.js';
import { facetById, facetsRequest, needsFacets, setFor, stepFacet } from './state/facets.js';
import { clearingRunning } from './state/clearing.js';
import { FacetView } from './views/facet_view.js';
import { FacetMenuView } from './views/facet_menu.js';
import { ClearingPanel } from './views/clearing_panel.js';

/** @typedef {import('./state/update.js').AppState} AppState */
/** @typedef {import('./state/update.js').Action} Action */
/** @typedef {import('./views/shortcuts.js').ActionId} ActionId */
/** @typedef {import('./protocol/wire.js').SelectionAnswer} SelectionAnswer */
/** @typedef {import('./protocol/wire.js').SegmentationMode} SegmentationMode */
/** @typedef {import('./state/selection.js').SelectionOp} SelectionOp */
/** @typedef {import('./protocol/wire.js').Job} Job */
/** @typedef {import('./protocol/wire.js').CompliantActionKind} CompliantActionKind */
/** @typedef {import('./protocol/wire.js').JobRequest} JobRequest */

const DEG = Math.PI / 180;

// The token arrives once in the URL; the server has put it in an HttpOnly cookie, so take it
// out of the address bar (and of screenshots and history).
const params = new URLSearchParams(location.search);
const token = params.get('token');
if (token) history.replaceState(null, '', location.pathname);

/** @type {import('./state/store.js').Store<AppState, Action>} */
const store = createStore(INITIAL_STATE, reduce);
const { dispatch } = store;
const http = new HttpClient({
  token,
  timeoutMs: 10000,
  onLatency: (ms) => dispatch({ type: 'latency', latencyMs: ms }),
});
const api = new TandemApi(http);

/**
 * Adds a line to the activity log.
 * @param {string} text @param {import('./state/update.js').LogEntry['tone']} [tone]
 */
const log = (text, tone = 'info') => dispatch({ type: 'log', entry: { time_ms: Date.now(), text, tone } });

/** @param {unknown} e */
const messageOf = (e) => (e instanceof ApiError || e instanceof Error ? e.message : String(e));

// --- Views ---------------------------------------------------------------------------------

const events = new EventStream({
  url: api.eventsUrl(),
  probe: () => api.version().then(() => 200, (e) => (e instanceof ApiError ? e.status : 0)),
  onEvent,
  onConnection: (connection) => {
    const was = store.get().connection.kind;
    dispatch({ type: 'connection', connection });
    if (connection.kind === was) return;
    if (connection.kind === 'connected') void onConnected();
    else if (connection.kind === 'reconnecting' && was === 'connected') log('connection lost · reconnecting', 'warn');
    else if (connection.kind === 'offline') log('workstation unreachable · still retrying', 'bad');
    else if (connection.kind === 'unauthorized') log('access token rejected', 'bad');
  },
});
const topBar = new TopBar(() => events.retryNow());
const live = new LiveView(api.liveUrl(), (l) => dispatch({ type: 'live', live: l }));
const snapshotView = new SnapshotView(
  (url) => http.blob(url),
  (mode) => dispatch({ type: 'snapshot/mode', mode }),
  reportError,
  (id) => api.facetImageUrl(id, 'normals.png'));
snapshotView.onSnapshot(() => void takeSnapshot());
const orbitView = new OrbitView(
  (o, width, height, facet) => http.blob(api.viewUrl({ ...o, width, height, ...(facet ? { facets_id: facet.facets_id, facet: facet.id } : {}) })),
  () => store.get().orbit,
  (orbit) => dispatch({ type: 'orbit', orbit }),
  reportError);
const headSender = new LatestWins(async (/** @type {{ pan_rad: number, tilt_rad: number }} */ t) => {
  try {
    const h = await api.setHead(t.pan_rad, t.tilt_rad);
    dispatch({ type: 'head/confirmed', head: h });
    if (!headSender.pending) log(`head at pan ${formatDeg(h.pan_rad)}, tilt ${formatDeg(h.tilt_rad)}`);
  } catch (e) {
    dispatch({ type: 'head/failed', message: messageOf(e) });
    log(`head: ${messageOf(e)}`, 'bad');
  }
});
const head = new HeadControls(setHeadTarget, () => setHeadTarget(0, store.get().head?.tilt_rad ?? 0));
const status = new StatusBar();
const help = new HelpOverlay((open) => dispatch({ type: 'help', open }));
const objects = new ObjectsList(async (name, xyzM) => {
  try {
    const h = await api.lookAt(xyzM);
    dispatch({ type: 'head/confirmed', head: h });
    const off = h.aim?.status === 'aimed' ? '' : ` (as far as the head turns, ${formatDeg(h.aim?.error_rad ?? 0)} off)`;
    log(`head looks at the ${name.replaceAll('_', ' ')}${off}`);
  } catch (e) {
    log(`look at ${name}: ${messageOf(e)}`, 'bad');
  }
});
const historyView = new HistoryView((id) => dispatch({ type: 'snapshot/select', id }));
const activity = new ActivityLog();
const selectionView = new SelectionView({
  onRect: (rect, releasedAt) => void startSelection(rect, releasedAt),
  onStroke: (stroke, releasedAt) => void sendSelectionOp({ op: 'stroke', stroke }, releasedAt),
  onTool: (tool) => dispatch({ type: 'selection/tool', tool }),
  onBrush: (brushPx) => dispatch({ type: 'selection/brush', brushPx }),
  onEdit: (op) => void sendSelectionOp({ op }, performance.now()),
  onMode: (mode) => setSelectionMode(mode),
  fetchBlob: (url) => http.blob(url),
});
const robotPanel = new RobotPanel({
  onPick: () => void pick(),
  onConfirm: (id) => void confirmJob(id),
  onCancel: (id) => void cancelJob(id),
  onGrasp: (grasp) => dispatch({ type: 'robot/grasp', grasp }),
  onChoosePlace: () => dispatch({ type: 'robot/choose-place', on: !store.get().robot.choosingPlace }),
  onClearPlace: () => dispatch({ type: 'robot/place', place: null }),
});
const estop = new EStopButton(() => void engageEStop(), () => void releaseEStop());
const placeView = new PlaceView(placeAtPixel);
const facetView = new FacetView({
  onHover: (facet) => dispatch({ type: 'facets/hover', facet }),
  onSelect: (facet) => {
    dispatch({ type: 'facets/menu', menu: null });
    dispatch({ type: 'facets/select', facet });
  },
  onMenu: (u, v, facet) => openFacetMenu(u, v, facet, 'pointer'),
  onSupportPoint: (u, v) => void addSupportPoint(u, v),
  onToggle: () => toggleFacets(),
  onMarkSupport: () => markSupport(),
  onClearSupport: () => void clearSupport(),
  fetchBlob: (url) => http.blob(url),
  facetsPngUrl: (id) => api.facetImageUrl(id, 'facets.png'),
});
const facetMenu = new FacetMenuView({
  onChoose: (target, action) => void actFromMenu(target, action),
  onClose: () => dispatch({ type: 'facets/menu', menu: null }),
});
const clearingPanel = new ClearingPanel({ onStart: () => void startClearing(), onStop: () => void stopClearing() });

/** @param {AppState} s */
function render(s) {
  topBar.render(s, performance.now());
  live.render(s);
  snapshotView.render(s);
  selectionView.render(s);
  facetView.render(s);
  facetMenu.render(s);
  placeView.render(s);
  robotPanel.render(s);
  clearingPanel.render(s);
  estop.render(s);
  orbitView.render(s);
  head.render(s);
  status.render(s);
  help.render(s.helpOpen);
  objects.render(s);
  historyView.render(s);
  activity.render(s);
}
store.subscribe(render);
// The snapshot list has summaries; projecting the fit needs the full JSON (intrinsics, X_WC).
store.subscribe((s, prev) => {
  const snap = s.snapshot;
  if (snap && snap !== prev.snapshot && !snap.intrinsics) {
    api.snapshot(snap.id).then((d) => dispatch({ type: 'snapshot/detail', snapshot: d }), () => {});
  }
});
// The reconnect countdown ticks without state changes.
setInterval(() => topBar.render(store.get(), performance.now()), 500);

// --- Actions -------------------------------------------------------------------------------

/** @param {string} message */
function reportError(message) {
  dispatch({ type: 'error', message });
  log(message, 'bad');
}

async function onConnected() {
  live.restart();
  try {
    const w = await api.state();
    dispatch({ type: 'workstation', workstation: w });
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
    log(`connected · ${w.scene.name}, ${w.scene.objects.length} objects, ${w.source} camera ${w.camera.width}×${w.camera.height}`, 'ok');
  } catch (e) {
    reportError(messageOf(e));
  }
}

/** @param {string} name @param {any} data */
function onEvent(name, data) {
  if (name === 'hello') dispatch({ type: 'hello', server: data.server, session: data.session });
  if (name === 'state' && data.robot?.head) dispatch({ type: 'head/confirmed', head: data.robot.head });
  if (name === 'snapshot' && !store.get().snapshots.some((x) => x.id === data.id)) {
    // Our own snapshot's event may overtake the POST's answer; only others' are news here.
    const ours = store.get().snapshotBusy;
    dispatch({ type: 'snapshot/taken', snapshot: data });
    if (!ours) log(`snapshot ${data.id} (another session)`, 'ok');
  }
  if (name === 'selection_fit') dispatch({ type: 'selection/fit', event: data });
  if (name === 'job') onJob(data);
  if (name === 'clearing') onClearing(data);
  if (name === 'estop') {
    const was = store.get().robot.estop.engaged;
    dispatch({ type: 'robot/estop', estop: data });
    if (data.engaged && !was) log(`E-STOP engaged${data.reason ? `: ${data.reason}` : ''}`, 'bad');
    if (!data.engaged && was) log('e-stop released: jobs accepted again', 'warn');
  }
  // Missed events: the state may be stale, so refetch it.
  if (name === 'dropped') void onConnected();
}

async function takeSnapshot() {
  if (store.get().snapshotBusy) return;
  dispatch({ type: 'snapshot/requested' });
  try {
    const t0 = performance.now();
    const snap = await api.takeSnapshot();
    dispatch({ type: 'snapshot/taken', snapshot: snap });
    log(`snapshot ${snap.id} · ${snap.width}×${snap.height} · ${Math.round(performance.now() - t0)} ms`, 'ok');
  } catch (e) {
    dispatch({ type: 'snapshot/failed', message: messageOf(e) });
    log(`snapshot failed: ${messageOf(e)}`, 'bad');
  }
}

// --- Object selection ----------------------------------------------------------------------

/** Without an SSE "selection_fit" this long after a pending answer, GET the selection. */
const FIT_FALLBACK_MS = 3000;
/** Fallback GETs per revision while the fit is still pending (the first one builds the model database). */
const FIT_FALLBACK_TRIES = 20;
/** @type {ReturnType<typeof setTimeout> | null} */
let fitTimer = null;

/**
 * Arms the fallback for the drawn answer's pending fit: the event normally comes first; if
 * not (stream reconnecting, events dropped), one GET brings the stored fit.
 * @param {number} [tries]
 */
function watchFit(tries = FIT_FALLBACK_TRIES) {
  if (fitTimer) clearTimeout(fitTimer);
  fitTimer = null;
  const a = store.get().selection.answer;
  if (!a || !fitPending(store.get().selection) || tries <= 0) return;
  const { id, revision } = a;
  fitTimer = setTimeout(async () => {
    fitTimer = null;
    const now = store.get().selection.answer;
    if (!now || now.id !== id || now.revision !== revision || !fitPending(store.get().selection)) return;
    try {
      const got = await api.selection(id);
      const fit = got.fit;
      if (got.revision !== revision) return;
      if (fit === null || fit.status !== 'pending') {
        dispatch({ type: 'selection/fit', event: { id, snapshot_id: got.snapshot_id, revision, fit } });
      } else {
        watchFit(tries - 1);
      }
    } catch (e) {
      log(`selection fit: ${messageOf(e)}`, 'bad');
    }
  }, FIT_FALLBACK_MS);
}
// Any newly drawn answer re-arms (or clears) the fallback.
store.subscribe((s, prev) => {
  const a = s.selection.answer, b = prev.selection.answer;
  if (a?.id !== b?.id || a?.revision !== b?.revision) watchFit();
});

/** The start request in flight, so strokes drawn meanwhile wait for the selection's id. */
/** @type {Promise<void> | null} */
let starting = null;

/**
 * Draws an answer and, for the operator's own gesture, records release -> overlay drawn
 * (render() runs synchronously inside dispatch, so the overlay is drawn when it returns).
 * @param {SelectionAnswer} a @param {number} releasedAt @param {number} revisionBefore
 */
function drawAnswer(a, releasedAt, revisionBefore) {
  const drawn = store.get().selection.answer;
  if (drawn !== a || a.revision === revisionBefore) return;
  const t = a.timing_ms;
  dispatch({ type: 'selection/latency', pageMs: performance.now() - releasedAt, serverMs: t.total, flowMs: t.flow });
}

/** @param {import('./protocol/wire.js').PixelRect} rect @param {number} releasedAt */
async function startSelection(rect, releasedAt) {
  const snap = store.get().snapshot;
  if (!snap) return;
  dispatch({ type: 'selection/starting', snapshotId: snap.id, rect });
  const seq = store.get().selection.startSeq;
  const mode = store.get().selection.wantedMode;
  const run = (async () => {
    try {
      const a = await api.startSelection(snap.id, mode ? { rect, mode } : { rect });
      dispatch({ type: 'selection/started', answer: a, startSeq: seq });
      drawAnswer(a, releasedAt, 0);
      log(`selection ${a.id} · ${a.mode} · ${a.area_px} px · ${Math.round(a.timing_ms.total)} ms`, 'ok');
    } catch (e) {
      if (store.get().selection.startSeq === seq) dispatch({ type: 'selection/failed', message: messageOf(e) });
      log(`selection: ${messageOf(e)}`, 'bad');
    } finally {
      dispatch({ type: 'selection/settled' });
    }
  })();
  starting = run;
  await run;
  if (starting === run) starting = null;
}

/**
 * Sends one operation; its change shows at once (the mirror), its answer when it arrives.
 * A 409 "superseded" answer is expected when the operator is faster than the segmenter: the
 * newer request's answer includes this change, so it is dropped quietly.
 * @param {SelectionOp} op @param {number} releasedAt
 */
async function sendSelectionOp(op, releasedAt) {
  if (starting) await starting;
  const sel = store.get().selection;
  const id = sel.id;
  if (!id) return;
  if (op.op === 'undo' && sel.cursor === 0) return;
  if (op.op === 'redo' && sel.cursor + 1 >= sel.history.length) return;
  if (op.op === 'clear' && !currentDoc(sel)?.strokes.length) return;
  const before = sel.answer?.revision ?? 0;
  dispatch({ type: 'selection/sent', op });
  try {
    const a = op.op === 'stroke' ? await api.addStroke(id, op.stroke)
      : op.op === 'mode' ? await api.setSelectionMode(id, op.mode)
        : await api.editSelection(id, op.op);
    dispatch({ type: 'selection/answer', answer: a });
    drawAnswer(a, releasedAt, before);
  } catch (e) {
    const stale = e instanceof ApiError && e.status === 409;
    if (!stale) {
      dispatch({ type: 'selection/failed', message: messageOf(e) });
      log(`selection ${op.op}: ${messageOf(e)}`, 'bad');
    }
  } finally {
    dispatch({ type: 'selection/settled' });
  }
  // Requests can overtake each other on the way, or one may have been refused: when all are
  // answered and the page's copy disagrees with the server's, take the server's.
  const now = store.get().selection;
  if (now.id === id && needsResync(now)) {
    try {
      dispatch({ type: 'selection/answer', answer: await api.selection(id), resync: true });
    } catch (e) {
      log(`selection: ${messageOf(e)}`, 'bad');
    }
  }
}

/** @param {SegmentationMode} mode */
function setSelectionMode(mode) {
  const sel = store.get().selection;
  if (!sel.id) return dispatch({ type: 'selection/wanted-mode', mode });
  if (currentDoc(sel)?.mode !== mode) void sendSelectionOp({ op: 'mode', mode }, performance.now());
}

// --- Robot jobs (issue 4) ------------------------------------------------------------------

/** While the robot moves, the 3D view is fetched this often (the live camera streams itself). */
const MOVING_VIEW_MS = 250;
/** @type {ReturnType<typeof setInterval> | null} */
let movingTimer = null;

/**
 * A job changed (SSE "job" or an answer): store it, refresh the 3D view when its state
 * changed (the server draws the previewed plan, then the moving robot), log transitions.
 * @param {Job} job
 */
function onJob(job) {
  const before = store.get().robot.jobs.find((j) => j.id === job.id);
  dispatch({ type: 'robot/job', job });
  const now = store.get().robot.jobs.find((j) => j.id === job.id);
  if (now !== job || before?.state === job.state) return;
  orbitView.refresh();
  const what = `${job.id} ${jobTitle(job)}`;
  if (job.state === 'planning') log(`${what}: planning…`);
  if (job.state === 'awaiting_confirmation' && job.preview) {
    log(`${what}: plan ready in ${Math.round(job.preview.plan_ms)} ms · Enter runs it`, 'ok');
  }
  if (job.state === 'running') log(`${what}: running`);
  if (isTerminal(job.state)) {
    log(`${what}: ${job.state} · ${outcomeLine(job)}`, job.state === 'done' ? 'ok' : job.state === 'cancelled' ? 'warn' : 'bad');
    // Objects moved in physics: the scene's positions follow.
    api.state().then((w) => dispatch({ type: 'workstation', workstation: w }), () => {});
    if (job.kind === 'compliant' && store.get().facets.on && !clearingRunning(store.get().clearing)) {
      log('the scene changed: take a new snapshot (Space) for fresh facets');
    }
  }
}
// The 3D view follows the robot at a few Hz while a job runs.
store.subscribe((s) => {
  const moving = robotMoving(s.robot);
  if (moving && !movingTimer) movingTimer = setInterval(() => orbitView.refresh(), MOVING_VIEW_MS);
  if (!moving && movingTimer) {
    clearInterval(movingTimer);
    movingTimer = null;
    orbitView.refresh();
  }
});

/** @param {unknown} e */
const refusal = (e) => (e instanceof ApiError && e.code ? `${e.code.replaceAll('_', ' ')}: ${e.message}` : messageOf(e));

/** Pick the selected object: a job that plans, then waits for Confirm. */
async function pick() {
  const s = store.get();
  const r = s.robot;
  const fit = pickableFit(s);
  const sel = s.selection.answer;
  if (!r.available || r.submitting) return;
  if (r.estop.engaged) return dispatch({ type: 'robot/refused', message: 'the e-stop is engaged: release it first (Ctrl Shift E)' });
  if (!fit || !sel) return dispatch({ type: 'robot/refused', message: 'select an object on the snapshot and wait for its fit' });
  dispatch({ type: 'robot/submitting' });
  /** @type {import('./protocol/wire.js').JobRequest} */
  const req = { selection_id: sel.id, confirm_first: true };
  if (r.grasp !== null) req.grasp = r.grasp;
  if (r.place) req.place_xy_m = r.place;
  try {
    const job = await api.submitJob(req);
    dispatch({ type: 'robot/submitted', job });
    const where = r.place ? `place at ${r.place.map((v) => v.toFixed(2)).join(', ')}` : 'put back';
    log(`${job.id}: pick ${job.object.replaceAll('_', ' ')} · grasp ${r.grasp === null ? 'auto' : r.grasp + 1} · ${where}`);
    dispatch({ type: 'action', action: `pick ${job.object}` });
  } catch (e) {
    dispatch({ type: 'robot/refused', message: refusal(e) });
    log(`pick refused: ${refusal(e)}`, 'bad');
  }
}

/** @param {string} id */
async function confirmJob(id) {
  try {
    onJob(await api.confirmJob(id));
    dispatch({ type: 'action', action: `${id} confirmed` });
  } catch (e) {
    dispatch({ type: 'robot/refused', message: refusal(e) });
    log(`confirm ${id}: ${refusal(e)}`, 'bad');
  }
}

/** @param {string} id */
async function cancelJob(id) {
  try {
    onJob(await api.cancelJob(id));
  } catch (e) {
    dispatch({ type: 'robot/refused', message: refusal(e) });
    log(`cancel ${id}: ${refusal(e)}`, 'bad');
  }
}

async function engageEStop() {
  if (!store.get().robot.available) return;
  try {
    const st = await api.engageEStop('e-stop from the operator page');
    dispatch({ type: 'robot/estop', estop: { ...st, reason: store.get().robot.estop.reason } });
    dispatch({ type: 'action', action: 'E-STOP engaged' });
  } catch (e) {
    // The stop did not reach the server: say so loudly.
    reportError(`E-STOP FAILED: ${messageOf(e)}`);
  }
}

async function releaseEStop() {
  if (!store.get().robot.estop.engaged) return;
  try {
    dispatch({ type: 'robot/estop', estop: await api.releaseEStop() });
    dispatch({ type: 'action', action: 'e-stop released' });
  } catch (e) {
    reportError(`e-stop release: ${messageOf(e)}`);
  }
}

/** A click on the snapshot while choosing the place target. @param {number} u @param {number} v */
function placeAtPixel(u, v) {
  const s = store.get();
  const table = s.workstation?.scene.table;
  if (!s.snapshot || !table) return;
  const xy = tablePointAtPixel(s.snapshot, table, u, v);
  if (!xy) {
    dispatch({ type: 'robot/refused', message: 'that point is not on the table: click the table top' });
    return;
  }
  dispatch({ type: 'robot/place', place: xy });
  log(`place target x ${xy[0].toFixed(3)}, y ${xy[1].toFixed(3)} m`);
}

/** Steps the grasp choice: auto, 1, 2, … (or back). @param {number} step */
function stepGrasp(step) {
  const fit = pickableFit(store.get());
  if (!fit || fit.grasps.length === 0) return;
  const n = fit.grasps.length + 1;
  const g = store.get().robot.grasp;
  const i = ((g === null ? 0 : g + 1) + step + n) % n;
  dispatch({ type: 'robot/grasp', grasp: i === 0 ? null : i - 1 });
}

// --- Facets and compliant actions (issue 5; paper 001) ------------------------------------

/**
 * Computes the facets of a snapshot (with the operator's support points when three are
 * marked on it) and shows them.
 * @param {string} snapshotId
 */
async function computeFacets(snapshotId) {
  const request = facetsRequest(store.get().facets, snapshotId);
  dispatch({ type: 'facets/computing', snapshotId });
  try {
    const set = await api.computeFacets(snapshotId, request);
    dispatch({ type: 'facets/computed', set });
    const n = set.facets.filter((f) => !f.is_support).length;
    log(`${set.id} on ${snapshotId} · ${n} facet${n === 1 ? '' : 's'} · support ${set.support.source} · ${Math.round(set.timings_ms.total ?? 0)} ms`, 'ok');
    dispatch({ type: 'action', action: `${set.id}: ${n} facets` });
  } catch (e) {
    dispatch({ type: 'facets/failed', message: `facets: ${refusal(e)}`, snapshotId });
    log(`facets of ${snapshotId}: ${refusal(e)}`, 'bad');
  }
}
// With the facet view on, every snapshot shown gets its facets (once; not again after a
// failure). While the clearing task runs, its own facet sets are shown instead (onClearing).
store.subscribe((s) => {
  if (needsFacets(s.facets, s.snapshot?.id) && s.snapshot && !clearingRunning(s.clearing)) void computeFacets(s.snapshot.id);
});

/** Facets on / off; on a snapshot without facets, turning them on computes them. */
function toggleFacets() {
  const s = store.get();
  if (!s.snapshot && !s.facets.on) return reportError('facets: take a snapshot first (Space)');
  const on = !s.facets.on;
  dispatch({ type: 'facets/show', on });
  // Retry a failed snapshot when the operator asks again.
  if (on && s.snapshot && s.facets.failedSnapshotId === s.snapshot.id && s.facets.computing === null) void computeFacets(s.snapshot.id);
}

/**
 * Opens the context menu at an image pixel, on the facet under it (or none).
 * @param {number} u @param {number} v @param {number | null} facet @param {'pointer' | 'keyboard'} via
 */
function openFacetMenu(u, v, facet, via) {
  const s = store.get();
  if (!s.snapshot) return;
  const set = setFor(s.facets, s.snapshot.id);
  dispatch({ type: 'facets/menu', menu: { snapshotId: s.snapshot.id, u, v, facet, facetsId: set?.id ?? null, via } });
}

/** Enter on the chosen facet (Tab cycles): the menu at its centroid. */
function openMenuOnSelected() {
  const s = store.get();
  const set = setFor(s.facets, s.snapshot?.id);
  const f = facetById(set, s.facets.selected ?? stepFacet(set, null, 1));
  if (!f) return;
  dispatch({ type: 'facets/select', facet: f.id });
  openFacetMenu(f.centroid_px[0], f.centroid_px[1], f.id, 'keyboard');
}

/** @param {1 | -1} step */
function cycleFacet(step) {
  const s = store.get();
  const set = setFor(s.facets, s.snapshot?.id);
  dispatch({ type: 'facets/menu', menu: null });
  dispatch({ type: 'facets/select', facet: stepFacet(set, s.facets.selected, step) });
}

/**
 * A menu choice: the facet's action or "act here" on the menu's pixel, as a compliant job that
 * runs at once (the robot panel shows its progress).
 * @param {'facet' | 'pixel'} target @param {CompliantActionKind} action
 */
async function actFromMenu(target, action) {
  const s = store.get();
  const m = s.facets.menu;
  if (!m || s.facets.acting) return;
  const u = Math.round(m.u), v = Math.round(m.v);
  /** @type {JobRequest} */
  const req = target === 'facet' && m.facetsId !== null && m.facet !== null
    ? { facet: { facets_id: m.facetsId, id: m.facet }, action, confirm_first: false }
    : { pixel: { snapshot_id: m.snapshotId, u, v }, action, confirm_first: false };
  const what = req.facet ? `${action} facet ${req.facet.id}` : `${action} at pixel ${u}, ${v}`;
  dispatch({ type: 'facets/acting', what });
  try {
    const job = await api.submitJob(req);
    onJob(job);
    dispatch({ type: 'robot/accepted', job });
    dispatch({ type: 'facets/acted', jobId: job.id });
    log(`${job.id}: ${what}${job.target_m ? ` · target ${job.target_m.map((x) => x.toFixed(3)).join(', ')} m` : ''}`);
    dispatch({ type: 'action', action: `${job.id} ${what}` });
  } catch (e) {
    dispatch({ type: 'facets/failed', message: `${what}: ${refusal(e)}` });
    dispatch({ type: 'robot/refused', message: `${what}: ${refusal(e)}` });
    log(`${what} refused: ${refusal(e)}`, 'bad');
  }
}

/** A support point (Shift-click, or a click while marking); the third one recomputes. @param {number} u @param {number} v */
async function addSupportPoint(u, v) {
  const snap = store.get().snapshot;
  if (!snap) return;
  dispatch({ type: 'facets/support-point', snapshotId: snap.id, u, v });
  const f = store.get().facets;
  log(`support point ${f.supportPoints.length}/3 at ${Math.round(u)}, ${Math.round(v)}`);
  if (f.supportPoints.length === 3) await computeFacets(snap.id);
}

/** O: start marking three support points (again from the first). */
function markSupport() {
  const f = store.get().facets;
  if (f.markingSupport) return dispatch({ type: 'facets/marking-support', on: false });
  dispatch({ type: 'facets/support-clear' });
  dispatch({ type: 'facets/marking-support', on: true });
  if (!f.on) dispatch({ type: 'facets/show', on: true });
}

/** Shift O: forget the marked support; facets found on the operator's plane are computed again. */
async function clearSupport() {
  const s = store.get();
  dispatch({ type: 'facets/support-clear' });
  const set = setFor(s.facets, s.snapshot?.id);
  if (s.snapshot && set?.support.source === 'operator') await computeFacets(s.snapshot.id);
}

// --- Clearing task (issue 5, item 6) ------------------------------------------------------

/** SSE "clearing". @param {import('./protocol/wire.js').ClearingDoc} doc */
function onClearing(doc) {
  const before = store.get().clearing.doc;
  dispatch({ type: 'clearing/doc', doc });
  const last = doc.actions.at(-1);
  if (last && last.n !== before?.actions.at(-1)?.n) {
    log(`clearing #${last.n}: ${last.action} facet ${last.facet}${last.object ? ` (${last.object.replaceAll('_', ' ')})` : ''} · ${last.status} · ${last.time_s.toFixed(1)} s`,
      last.status === 'success' ? 'ok' : 'warn');
  }
  // The task's latest facet set (on the snapshot it took, which SSE "snapshot" shows).
  const id = doc.facets_id;
  if (id && !store.get().facets.sets.some((x) => x.id === id)) {
    api.facetSet(id).then((set) => dispatch({ type: 'facets/computed', set }), () => {});
  }
  if (doc.state !== before?.state && (doc.state === 'done' || doc.state === 'stopped')) {
    log(`clearing ${doc.state}: ${doc.actions.length} actions, ${doc.remaining_facets} facets left`, doc.state === 'done' ? 'ok' : 'warn');
  }
}

async function startClearing() {
  const s = store.get();
  if (!s.robot.available || s.clearing.busy || clearingRunning(s.clearing)) return;
  if (s.robot.estop.engaged) return dispatch({ type: 'clearing/failed', message: 'the e-stop is engaged: release it first (Ctrl Shift E)' });
  dispatch({ type: 'clearing/busy' });
  try {
    dispatch({ type: 'clearing/doc', doc: await api.startClearing({ mode: 'auto' }), fresh: true });
    log('clearing the table (auto)…');
    dispatch({ type: 'action', action: 'clearing started' });
  } catch (e) {
    dispatch({ type: 'clearing/failed', message: refusal(e) });
    log(`clearing: ${refusal(e)}`, 'bad');
  }
}

async function stopClearing() {
  if (!clearingRunning(store.get().clearing)) return;
  dispatch({ type: 'clearing/busy' });
  try {
    dispatch({ type: 'clearing/doc', doc: await api.stopClearing(), fresh: true });
    dispatch({ type: 'action', action: 'clearing stopped' });
  } catch (e) {
    dispatch({ type: 'clearing/failed', message: refusal(e) });
    log(`clearing stop: ${refusal(e)}`, 'bad');
  }
}

/** @param {number} pan @param {number} tilt */
function setHeadTarget(pan, tilt) {
  const h = store.get().head;
  if (!h) return;
  const t = nudgeHead(h, { pan_rad: pan, tilt_rad: tilt }, 0, 0);
  dispatch({ type: 'head/target', ...t });
  dispatch({ type: 'action', action: `head → pan ${(t.pan_rad / DEG).toFixed(1)}°, tilt ${(t.tilt_rad / DEG).toFixed(1)}°` });
  headSender.push(t);
}

/** @param {number} dPan @param {number} dTilt */
function nudge(dPan, dTilt) {
  const s = store.get();
  if (!s.head) return;
  const t = nudgeHead(s.head, s.headTarget, dPan, dTilt);
  setHeadTarget(t.pan_rad, t.tilt_rad);
}

/** @param {ActionId} id @param {boolean} fine */
function perform(id, fine) {
  const step = (fine ? 1 : 5) * DEG;
  const o = store.get().orbit;
  /** @param {import('./state/update.js').Orbit} orbit */
  const orbit = (orbit) => dispatch({ type: 'orbit', orbit });
  switch (id) {
    case 'snapshot': return void takeSnapshot();
    case 'mode-color': return dispatch({ type: 'snapshot/mode', mode: 'color' });
    case 'mode-depth': return dispatch({ type: 'snapshot/mode', mode: 'depth' });
    case 'mode-labels': return dispatch({ type: 'snapshot/mode', mode: 'labels' });
    case 'mode-normals': return setFor(store.get().facets, store.get().snapshot?.id) ? dispatch({ type: 'snapshot/mode', mode: 'normals' }) : undefined;
    case 'mode-live': return dispatch({ type: 'snapshot/mode', mode: 'live' });
    case 'facets': return toggleFacets();
    case 'facet-next': return cycleFacet(1);
    case 'facet-prev': return cycleFacet(-1);
    case 'facet-menu': return openMenuOnSelected();
    case 'support-mark': return markSupport();
    case 'support-clear': return void clearSupport();
    case 'clear-table': return clearingRunning(store.get().clearing) ? void stopClearing() : void startClearing();
    case 'pan-left': return nudge(step, 0);
    case 'pan-right': return nudge(-step, 0);
    case 'tilt-up': return nudge(0, -step);
    case 'tilt-down': return nudge(0, step);
    case 'head-center': return setHeadTarget(0, store.get().head?.tilt_rad ?? 0);
    case 'orbit-left': return orbit(orbitDrag(o, 25, 0));
    case 'orbit-right': return orbit(orbitDrag(o, -25, 0));
    case 'orbit-up': return orbit(orbitDrag(o, 0, 12));
    case 'orbit-down': return orbit(orbitDrag(o, 0, -12));
    case 'zoom-in': return orbit(orbitZoom(o, 1 / 1.15));
    case 'zoom-out': return orbit(orbitZoom(o, 1.15));
    case 'orbit-reset': return orbit(DEFAULT_ORBIT);
    case 'reconnect': return events.retryNow();
    case 'sel-rect': case 'sel-fg': case 'sel-bg': {
      // A selection tool brings the selection layer back (the facet layer would hide it).
      if (store.get().facets.on) dispatch({ type: 'facets/show', on: false });
      return dispatch({ type: 'selection/tool', tool: id === 'sel-rect' ? 'rect' : id === 'sel-fg' ? 'fg' : 'bg' });
    }
    case 'brush-smaller': return dispatch({ type: 'selection/brush', brushPx: store.get().selection.brushPx - (fine ? 1 : 2) });
    case 'brush-larger': return dispatch({ type: 'selection/brush', brushPx: store.get().selection.brushPx + (fine ? 1 : 2) });
    case 'sel-undo': return void sendSelectionOp({ op: 'undo' }, performance.now());
    case 'sel-redo': return void sendSelectionOp({ op: 'redo' }, performance.now());
    case 'sel-clear': return void sendSelectionOp({ op: 'clear' }, performance.now());
    case 'sel-mode': {
      const m = shownMode(store.get().selection) ?? 'color+range';
      return setSelectionMode(MODES[(MODES.indexOf(m) + 1) % MODES.length]);
    }
    case 'sel-overlay': return dispatch({ type: 'selection/overlay', overlay: !store.get().selection.overlay });
    case 'help': return dispatch({ type: 'help', open: !store.get().helpOpen });
    case 'close': return dispatch({ type: 'help', open: false });
    case 'estop': return void engageEStop();
    case 'estop-release': return void releaseEStop();
    case 'pick': return void pick();
    case 'confirm': {
      const j = awaitingJob(store.get().robot);
      return j ? void confirmJob(j.id) : undefined;
    }
    case 'cancel-job': {
      const j = focusJob(store.get().robot);
      return j && !isTerminal(j.state) ? void cancelJob(j.id) : undefined;
    }
    case 'grasp-next': return stepGrasp(1);
    case 'grasp-prev': return stepGrasp(-1);
    case 'place-choose': return dispatch({ type: 'robot/choose-place', on: !store.get().robot.choosingPlace });
    case 'place-clear': return dispatch({ type: 'robot/place', place: null });
  }
}

/**
 * Keys whose meaning depends on the facet view: with it on, ← / → step through the facets
 * (↑ / ↓ still tilt the head), Enter opens the chosen facet's menu unless a job awaits
 * confirmation.
 * @param {ActionId | null} id @returns {ActionId | null}
 */
function inFacetView(id) {
  const s = store.get();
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
 * @param {ActionId} id
 */
function applies(id) {
  const r = store.get().robot;
  if (id === 'facet-next' || id === 'facet-prev' || id === 'facet-menu') return store.get().facets.on && !!setFor(store.get().facets, store.get().snapshot?.id);
  if (id === 'confirm') return awaitingJob(r) !== null;
  if (id === 'cancel-job') {
    const j = focusJob(r);
    return j !== null && !isTerminal(j.state);
  }
  return true;
}

document.addEventListener('keydown', (e) => {
  let id = inFacetView(actionForKey(e));
  // Esc closes a dialog (the help; the facet menu while the robot stands still) when one is
  // open, else it is the e-stop (as is Pause, always).
  if (e.key === 'Escape' && !e.ctrlKey && !e.metaKey && !e.altKey) {
    const s = store.get();
    if (s.facets.menu && !s.helpOpen && !robotMoving(s.robot)) {
      e.preventDefault();
      return void dispatch({ type: 'facets/menu', menu: null });
    }
    if (s.facets.menu && !s.helpOpen) dispatch({ type: 'facets/menu', menu: null });
    id = s.helpOpen ? 'close' : 'estop';
  }
  if (e.key === 'Pause') id = 'estop';
  if (!id || !applies(id)) return;
  // Buttons would also "click" on Space; the shortcut is the one action.
  e.preventDefault();
  if (e.repeat && (id === 'snapshot' || id === 'sel-mode' || id === 'sel-clear' || id === 'pick' || id === 'confirm' ||
    id === 'place-choose' || id === 'estop-release' || id === 'facets' || id === 'facet-menu' || id === 'support-mark' ||
    id === 'clear-table')) return;
  perform(id, e.shiftKey);
});

render(store.get());
events.start();
