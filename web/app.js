// @ts-check
/**
 * @file Wires the page: transport -> store -> views, and operator input -> controllers ->
 * API calls. Behaviour lives in state/ (pure), controller/ (what an action does) and
 * transport/; views only draw and report input.
 */
import { TandemApi } from './protocol/api.js';
import { ApiError, HttpClient, LatestWins } from './transport/http.js';
import { EventStream } from './transport/events.js';
import { createStore } from './state/store.js';
import { DEFAULT_ORBIT, INITIAL_STATE, nudgeHead, orbitDrag, orbitZoom, reduce } from './state/update.js';
import { MODES, shownMode } from './state/selection.js';
import { awaitingJob, focusJob, isTerminal } from './state/robot.js';
import { setFor } from './state/facets.js';
import { clearingRunning } from './state/clearing.js';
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
import { SelectionView } from './views/selection_view.js';
import { RobotPanel } from './views/robot_panel.js';
import { EStopButton } from './views/estop_button.js';
import { PlaceView } from './views/place_view.js';
import { FacetView } from './views/facet_view.js';
import { FacetMenuView } from './views/facet_menu.js';
import { ClearingPanel } from './views/clearing_panel.js';
import { JogDialog } from './views/jog_dialog.js';
import { AccessNotice } from './views/access_notice.js';
import { ScrollCue } from './views/scroll_cue.js';
import { messageOf } from './controller/context.js';
import { createSelectionActions } from './controller/selection_actions.js';
import { createRobotActions } from './controller/robot_actions.js';
import { createFacetActions } from './controller/facet_actions.js';
import { createActivityLog } from './controller/activity.js';
import { installKeyboard } from './controller/keyboard.js';

/** @typedef {import('./state/update.js').AppState} AppState */
/** @typedef {import('./state/update.js').Action} Action */
/** @typedef {import('./views/shortcuts.js').ActionId} ActionId */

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
const activityLog = createActivityLog(store, api);

/** @type {import('./controller/context.js').Context} */
const ctx = {
  store,
  dispatch,
  api,
  log: activityLog.log,
  reportError(message) {
    dispatch({ type: 'error', message });
    activityLog.log(message, 'bad');
  },
  refuse(message) {
    dispatch({ type: 'error', message });
    activityLog.log(message, 'warn');
  },
};
const { log, reportError } = ctx;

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
const orbitView = new OrbitView({
  fetchView: (o, width, height, extra) => http.blob(api.viewUrl({ ...o, width, height, ...extra, target: o.target_m })),
  fetchCloud: (id) => http.blob(api.snapshotFileUrl(id, 'cloud.pcd')).then((b) => b.arrayBuffer()),
  getOrbit: () => store.get().orbit,
  setOrbit: (orbit) => dispatch({ type: 'orbit', orbit }),
  // Without access the notice says what to do; a failed view fetch adds nothing to it.
  onError: (m) => { if (store.get().connection.kind !== 'unauthorized') reportError(m); },
  onEnlarge: () => perform('orbit-enlarge', false),
  onLayer: (layer) => dispatch({ type: 'orbit/layer', layer, on: !store.get().orbitLayers[layer] }),
});
const selection = createSelectionActions(ctx);
const robot = createRobotActions(ctx, () => orbitView.refresh());
const facets = createFacetActions(ctx, robot.onJob);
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
  onRect: (rect, releasedAt) => void selection.startSelection(rect, releasedAt),
  onStroke: (stroke, releasedAt) => void selection.sendSelectionOp({ op: 'stroke', stroke }, releasedAt),
  onTool: (tool) => dispatch({ type: 'selection/tool', tool }),
  onBrush: (brushPx) => dispatch({ type: 'selection/brush', brushPx }),
  onEdit: (op) => void selection.sendSelectionOp({ op }, performance.now()),
  onMode: (mode) => selection.setSelectionMode(mode),
  fetchBlob: (url) => http.blob(url),
});
const robotPanel = new RobotPanel({
  onPick: () => void robot.pick(),
  onConfirm: (id) => void robot.confirmJob(id),
  onCancel: (id) => void robot.cancelJob(id),
  onGrasp: (grasp) => dispatch({ type: 'robot/grasp', grasp }),
  onChoosePlace: () => dispatch({ type: 'robot/choose-place', on: !store.get().robot.choosingPlace }),
  onClearPlace: () => dispatch({ type: 'robot/place', place: null }),
  onHome: () => void robot.homeArm(),
  onGripper: (open) => void robot.gripper(open),
  onJog: () => dispatch({ type: 'jog/open', open: !store.get().jogOpen }),
});
const jogDialog = new JogDialog({
  onJog: (joint, deltaRad) => void robot.jog(joint, deltaRad),
  onClose: () => dispatch({ type: 'jog/open', open: false }),
});
const estop = new EStopButton(() => void robot.engageEStop(), () => void robot.releaseEStop());
const placeView = new PlaceView(robot.placeAtPixel);
const facetView = new FacetView({
  onHover: (facet) => dispatch({ type: 'facets/hover', facet }),
  onSelect: (facet) => {
    dispatch({ type: 'facets/menu', menu: null });
    dispatch({ type: 'facets/select', facet });
  },
  onMenu: (u, v, facet) => facets.openFacetMenu(u, v, facet, 'pointer'),
  onSupportPoint: (u, v) => void facets.addSupportPoint(u, v),
  onToggle: () => facets.toggleFacets(),
  onMarkSupport: () => facets.markSupport(),
  onClearSupport: () => void facets.clearSupport(),
  onShowAll: () => dispatch({ type: 'facets/show-all', on: !store.get().facets.showAll }),
  onActNow: (on) => dispatch({ type: 'act-now', on }),
  fetchBlob: (url) => http.blob(url),
  facetsPngUrl: (id) => api.facetImageUrl(id, 'facets.png'),
});
const facetMenu = new FacetMenuView({
  onChoose: (target, action) => void facets.actFromMenu(target, action),
  onClose: () => dispatch({ type: 'facets/menu', menu: null }),
});
const clearingPanel = new ClearingPanel({ onStart: () => void facets.startClearing(), onStop: () => void facets.stopClearing() });
const accessNotice = new AccessNotice();
const sidebarCue = new ScrollCue('sidebar');
const mainCue = new ScrollCue('main-column');

/** @param {AppState} s */
function render(s) {
  topBar.render(s, performance.now());
  accessNotice.render(s);
  live.render(s);
  snapshotView.render(s);
  selectionView.render(s);
  facetView.render(s);
  facetMenu.render(s);
  placeView.render(s);
  robotPanel.render(s);
  jogDialog.render(s);
  clearingPanel.render(s);
  estop.render(s);
  orbitView.render(s);
  head.render(s);
  status.render(s);
  help.render(s.helpOpen);
  objects.render(s);
  historyView.render(s);
  activity.render(s);
  sidebarCue.update();
  mainCue.update();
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

// --- Connection and events -----------------------------------------------------------------

async function onConnected() {
  live.restart();
  try {
    const w = await api.state();
    dispatch({ type: 'workstation', workstation: w });
    void activityLog.load();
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
  if (name === 'job') robot.onJob(data);
  if (name === 'clearing') facets.onClearing(data);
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

// --- Head ----------------------------------------------------------------------------------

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

// --- Keys ----------------------------------------------------------------------------------

/** @param {ActionId} id @param {boolean} fine */
function perform(id, fine) {
  const step = (fine ? 1 : 5) * DEG;
  const s = store.get();
  const o = s.orbit;
  /** @param {import('./state/update.js').Orbit} orbit */
  const orbit = (orbit) => dispatch({ type: 'orbit', orbit });
  switch (id) {
    case 'snapshot': return void takeSnapshot();
    case 'mode-color': return dispatch({ type: 'snapshot/mode', mode: 'color' });
    case 'mode-depth': return dispatch({ type: 'snapshot/mode', mode: 'depth' });
    case 'mode-labels': return dispatch({ type: 'snapshot/mode', mode: 'labels' });
    case 'mode-normals': return setFor(s.facets, s.snapshot?.id) ? dispatch({ type: 'snapshot/mode', mode: 'normals' }) : undefined;
    case 'mode-live': return dispatch({ type: 'snapshot/mode', mode: 'live' });
    case 'facets': return facets.toggleFacets();
    case 'facets-all': return dispatch({ type: 'facets/show-all', on: !s.facets.showAll });
    case 'facet-next': return facets.cycleFacet(1);
    case 'facet-prev': return facets.cycleFacet(-1);
    case 'facet-menu': return facets.openMenuOnSelected();
    case 'support-mark': return facets.markSupport();
    case 'support-clear': return void facets.clearSupport();
    case 'clear-table': return clearingRunning(s.clearing) ? void facets.stopClearing() : void facets.startClearing();
    case 'pan-left': return nudge(step, 0);
    case 'pan-right': return nudge(-step, 0);
    case 'tilt-up': return nudge(0, -step);
    case 'tilt-down': return nudge(0, step);
    case 'head-center': return setHeadTarget(0, s.head?.tilt_rad ?? 0);
    case 'orbit-left': return orbit(orbitDrag(o, 25, 0));
    case 'orbit-right': return orbit(orbitDrag(o, -25, 0));
    case 'orbit-up': return orbit(orbitDrag(o, 0, 12));
    case 'orbit-down': return orbit(orbitDrag(o, 0, -12));
    case 'zoom-in': return orbit(orbitZoom(o, 1 / 1.15));
    case 'zoom-out': return orbit(orbitZoom(o, 1.15));
    case 'orbit-reset': return orbit(DEFAULT_ORBIT);
    case 'orbit-enlarge': return dispatch({ type: 'orbit/enlarge', on: !s.orbitEnlarged });
    case 'orbit-cloud': return dispatch({ type: 'orbit/layer', layer: 'cloud', on: !s.orbitLayers.cloud });
    case 'orbit-frames': return dispatch({ type: 'orbit/layer', layer: 'frames', on: !s.orbitLayers.frames });
    case 'reconnect': return events.retryNow();
    case 'sel-rect': case 'sel-fg': case 'sel-bg': {
      // A selection tool brings the selection layer back (the facet layer would hide it).
      if (s.facets.on) dispatch({ type: 'facets/show', on: false });
      return dispatch({ type: 'selection/tool', tool: id === 'sel-rect' ? 'rect' : id === 'sel-fg' ? 'fg' : 'bg' });
    }
    case 'brush-smaller': return dispatch({ type: 'selection/brush', brushPx: s.selection.brushPx - (fine ? 1 : 2) });
    case 'brush-larger': return dispatch({ type: 'selection/brush', brushPx: s.selection.brushPx + (fine ? 1 : 2) });
    case 'sel-undo': return void selection.sendSelectionOp({ op: 'undo' }, performance.now());
    case 'sel-redo': return void selection.sendSelectionOp({ op: 'redo' }, performance.now());
    case 'sel-clear': return void selection.sendSelectionOp({ op: 'clear' }, performance.now());
    case 'sel-mode': {
      const m = shownMode(s.selection) ?? 'color+range';
      return selection.setSelectionMode(MODES[(MODES.indexOf(m) + 1) % MODES.length]);
    }
    case 'sel-overlay': return dispatch({ type: 'selection/overlay', overlay: !s.selection.overlay });
    case 'help': return dispatch({ type: 'help', open: !s.helpOpen });
    case 'close': return dispatch({ type: 'help', open: false });
    case 'estop': return void robot.engageEStop();
    case 'estop-release': return void robot.releaseEStop();
    case 'pick': return void robot.pick();
    case 'confirm': {
      const j = awaitingJob(s.robot);
      return j ? void robot.confirmJob(j.id) : undefined;
    }
    case 'cancel-job': {
      const j = focusJob(s.robot);
      return j && !isTerminal(j.state) ? void robot.cancelJob(j.id) : undefined;
    }
    case 'grasp-next': return robot.stepGrasp(1);
    case 'grasp-prev': return robot.stepGrasp(-1);
    case 'place-choose': return dispatch({ type: 'robot/choose-place', on: !s.robot.choosingPlace });
    case 'place-clear': return dispatch({ type: 'robot/place', place: null });
    case 'home-arm': return void robot.homeArm();
    case 'gripper-open': return void robot.gripper(true);
    case 'gripper-close': return void robot.gripper(false);
    case 'jog': return dispatch({ type: 'jog/open', open: !s.jogOpen });
  }
}

installKeyboard(ctx, perform, (what) => {
  switch (what) {
    case 'estop': return void robot.engageEStop();
    case 'close-menu': return dispatch({ type: 'facets/menu', menu: null });
    case 'close-help': return dispatch({ type: 'help', open: false });
    case 'close-jog': return dispatch({ type: 'jog/open', open: false });
    case 'close-orbit': return dispatch({ type: 'orbit/enlarge', on: false });
  }
});

render(store.get());
events.start();
