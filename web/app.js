// @ts-check
/**
 * @file The composition root: creates the store, the transport, the actions and the views, and
 * wires them: SSE and answers -> actions -> store -> views; operator input -> views' callbacks
 * -> actions -> API. Behaviour lives in state/ (pure), actions/ (what an input or event does)
 * and transport/; views only draw and report input.
 */
import { TandemApi } from './protocol/api.js';
import { HttpClient } from './transport/http.js';
import { EventStream } from './transport/events.js';
import { createStore } from './state/store.js';
import { INITIAL_STATE, reduce } from './state/update.js';
import { createContext } from './actions/context.js';
import { createActivityLog } from './actions/activity.js';
import { createSelectionActions } from './actions/selection_actions.js';
import { createRobotActions } from './actions/robot_actions.js';
import { createFacetActions } from './actions/facet_actions.js';
import { createClearingActions } from './actions/clearing_actions.js';
import { createFetchActions } from './actions/fetch_actions.js';
import { createVoiceActions } from './actions/voice_actions.js';
import { createSnapshotActions } from './actions/snapshot_actions.js';
import { createHeadActions } from './actions/head_actions.js';
import { createOrbitActions } from './actions/orbit_actions.js';
import { createConnectionActions } from './actions/connection_actions.js';
import { createShortcutActions } from './actions/shortcut_actions.js';
import { installKeyboard } from './actions/keyboard.js';
import { TopBar } from './views/top_bar.js';
import { AccessNotice } from './views/access_notice.js';
import { LiveView } from './views/live_view.js';
import { SnapshotView } from './views/snapshot_view.js';
import { SelectionView } from './views/selection_view.js';
import { FacetView } from './views/facet_view.js';
import { FacetMenuView } from './views/facet_menu.js';
import { PlaceView } from './views/place_view.js';
import { RobotPanel } from './views/robot_panel.js';
import { JogDialog } from './views/jog_dialog.js';
import { ClearingPanel } from './views/clearing_panel.js';
import { TableView } from './views/table_view.js';
import { FetchPanel } from './views/fetch_panel.js';
import { VoicePanel } from './views/voice_panel.js';
import { EStopButton } from './views/estop_button.js';
import { OrbitView } from './views/orbit_view.js';
import { HeadControls } from './views/head_controls.js';
import { StatusBar } from './views/status_bar.js';
import { HelpOverlay } from './views/help_overlay.js';
import { ObjectsList } from './views/objects_list.js';
import { messageOf } from './actions/context.js';
import { HistoryView } from './views/history_view.js';
import { ActivityLog } from './views/activity_log.js';
import { ScrollCue } from './views/scroll_cue.js';

/** @typedef {import('./state/update.js').AppState} AppState */
/** @typedef {import('./state/update.js').Action} Action */

// The token arrives once in the URL; the server has put it in an HttpOnly cookie, so take it
// out of the address bar (and of screenshots and history).
const token = new URLSearchParams(location.search).get('token');
if (token) history.replaceState(null, '', location.pathname);

// --- State and transport -------------------------------------------------------------------

/** @type {import('./state/store.js').Store<AppState, Action>} */
const store = createStore(INITIAL_STATE, reduce);
const http = new HttpClient({ token, timeoutMs: 10000, onLatency: (ms) => store.dispatch({ type: 'latency', latencyMs: ms }) });
const api = new TandemApi(http);
const activityLog = createActivityLog(store, api);
const ctx = createContext(store, api, activityLog.log);

// --- Actions (their store subscriptions run before the views' render, in this order) -------

const selection = createSelectionActions(ctx);
const robot = createRobotActions(ctx, () => orbitView.refresh());
const facets = createFacetActions(ctx, robot.onJob);
const clearing = createClearingActions(ctx);
const fetchBack = createFetchActions(ctx, robot);
const voice = createVoiceActions(ctx, fetchBack);
const snapshot = createSnapshotActions(ctx);
const head = createHeadActions(ctx);
const orbit = createOrbitActions(ctx);
const connection = createConnectionActions(ctx, {
  retryNow: () => events.retryNow(),
  openLive: () => live.open(),
  loadActivity: activityLog.load,
  onJob: robot.onJob,
  onClearing: clearing.onClearing,
  onPolished: selection.onPolished,
});
const shortcuts = createShortcutActions(ctx, { snapshot, selection, robot, facets, clearing, head, orbit, connection, voice });
const events = new EventStream({
  url: api.eventsUrl(), probe: connection.probe, onEvent: connection.onEvent, onConnection: connection.onConnection,
});

// --- Views (built in this order: some share elements and listen in it) ---------------------

const { fetchBlob } = ctx;
const topBar = new TopBar(connection.reconnect);
const live = new LiveView(api.liveUrl(), { onFrame: connection.liveFrame, onError: connection.liveLost });
const snapshotView = new SnapshotView(fetchBlob, snapshot.setMode, ctx.reportError, snapshot.normalsUrl);
snapshotView.onSnapshot(snapshot.takeSnapshot);
const orbitView = new OrbitView({
  requestView: orbit.requestView, loadCloud: orbit.loadCloud, getOrbit: orbit.getOrbit, setOrbit: orbit.setOrbit,
  onError: orbit.onError, onEnlarge: orbit.toggleEnlarge, onLayer: orbit.toggleLayer,
});
const headControls = new HeadControls(head.setTarget, head.center);
const status = new StatusBar();
const help = new HelpOverlay(shortcuts.setHelp);
const objects = new ObjectsList({
  load: () => api.world(), forget: (id) => api.forgetObject(id), onLook: head.lookAt,
  onError: (e) => ctx.reportError(messageOf(e)),
});
const historyView = new HistoryView(snapshot.select);
const activity = new ActivityLog();
const selectionView = new SelectionView({
  onRect: selection.startSelection, onStroke: selection.stroke, onTool: selection.setTool, onBrush: selection.setBrush,
  onEdit: selection.edit, onMode: selection.setSelectionMode, fetchBlob,
});
const robotPanel = new RobotPanel({
  onPick: robot.pick, onConfirm: robot.confirmJob, onCancel: robot.cancelJob, onGrasp: robot.chooseGrasp,
  onChoosePlace: robot.toggleChoosePlace, onClearPlace: robot.clearPlace, onHome: robot.homeArm,
  onGripper: robot.gripper, onJog: robot.toggleJog,
});
const jogDialog = new JogDialog({ onJog: robot.jog, onClose: robot.closeJog });
const estop = new EStopButton(robot.engageEStop, robot.releaseEStop);
const placeView = new PlaceView(robot.placeAtPixel);
const facetView = new FacetView({
  onHover: facets.hover, onSelect: facets.select, onMenu: facets.openMenuAt, onSupportPoint: facets.addSupportPoint,
  onToggle: facets.toggleFacets, onMarkSupport: facets.markSupport, onClearSupport: facets.clearSupport,
  onShowAll: facets.toggleShowAll, onActNow: facets.setActNow, fetchBlob, facetsPngUrl: facets.facetsPngUrl,
});
const facetMenu = new FacetMenuView({ onChoose: facets.actFromMenu, onClose: facets.closeMenu });
const clearingPanel = new ClearingPanel({ onStart: clearing.startClearing, onStop: clearing.stopClearing });
const tableView = new TableView({ onClick: fetchBack.clickObject, onHover: fetchBack.hover, fetchBlob });
const fetchPanel = new FetchPanel({
  onSegment: fetchBack.segmentTable, onRow: fetchBack.chooseRow, onObject: fetchBack.clickObject, onBehind: fetchBack.setBehind,
  onStrategy: fetchBack.setStrategy, onFetch: fetchBack.startFetch, onCancel: fetchBack.cancelFetch,
});
const voicePanel = new VoicePanel({ onTalk: voice.startTalk, onRelease: voice.stopTalk, onConfirm: voice.confirm, onRefuse: voice.refuse });
const accessNotice = new AccessNotice();

/** Drawn in this order on every state change. @type {{ render(s: AppState): void }[]} */
const views = [
  topBar, accessNotice, live, snapshotView, selectionView, facetView, facetMenu, placeView, robotPanel, jogDialog,
  clearingPanel, tableView, fetchPanel, voicePanel, estop, orbitView, headControls, status, help, objects, historyView, activity,
];
new ScrollCue('sidebar');
new ScrollCue('main-column');
/** @param {AppState} s */
const render = (s) => { for (const v of views) v.render(s); };
store.subscribe(render);
// The reconnect countdown ticks without state changes.
setInterval(() => topBar.render(store.get()), 500);

installKeyboard(ctx, shortcuts.perform, shortcuts.escape, shortcuts.release);
render(store.get());
events.start();
