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
  reportError);
snapshotView.onSnapshot(() => void takeSnapshot());
const orbitView = new OrbitView(
  (o, width, height) => http.blob(api.viewUrl({ ...o, width, height })),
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
const objects = new ObjectsList();
const historyView = new HistoryView((id) => dispatch({ type: 'snapshot/select', id }));
const activity = new ActivityLog();

/** @param {AppState} s */
function render(s) {
  topBar.render(s, performance.now());
  live.render(s);
  snapshotView.render(s);
  orbitView.render(s);
  head.render(s);
  status.render(s);
  help.render(s.helpOpen);
  objects.render(s);
  historyView.render(s);
  activity.render(s);
}
store.subscribe(render);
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
    case 'help': return dispatch({ type: 'help', open: !store.get().helpOpen });
    case 'close': return dispatch({ type: 'help', open: false });
  }
}

document.addEventListener('keydown', (e) => {
  const id = actionForKey(e);
  if (!id) return;
  // Buttons would also "click" on Space; the shortcut is the one action.
  e.preventDefault();
  if (e.repeat && id === 'snapshot') return;
  perform(id, e.shiftKey);
});

render(store.get());
events.start();
