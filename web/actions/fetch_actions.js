// @ts-check
/**
 * @file Fetch from the back row (issue 14; paper 002): segment the table of the snapshot shown
 * (GET .../table), choose a row and then an object in it (clicks on the table image, its
 * object buttons), the front object to look behind for a hidden target, the strategy, and
 * the fetch itself as a robot job (POST /api/v1/jobs {fetch}), which the Robot panel and the
 * Fetch panel show with its stages; the e-stop stops it like any job.
 */
import { fetchRequest, latestFetchJob, objectById, objectWords, rowTitle } from '../state/fetch.js';
import { isTerminal } from '../state/robot.js';
import { refusal } from './context.js';

/** @typedef {import('./context.js').Context} Context */
/** @typedef {import('../protocol/wire.js').Job} Job */
/** @typedef {import('../protocol/wire.js').TableRowName} TableRowName */
/** @typedef {import('../protocol/wire.js').FetchStrategy} FetchStrategy */

/**
 * @param {Context} ctx
 * @param {{ onJob: (job: Job) => void, cancelJob: (id: string) => Promise<void> }} robot  actions/robot_actions.js
 */
export function createFetchActions(ctx, robot) {
  const { store, dispatch, api, log } = ctx;
  /** A fetch action the page will not do: why, in the Fetch panel too. @param {string} message */
  const refuse = (message) => {
    dispatch({ type: 'fetch/refused', message });
    ctx.refuse(message);
  };

  /** Segment table: the table top and its objects in rows on the snapshot shown. */
  async function segmentTable() {
    const s = store.get();
    const snap = s.snapshot;
    if (!snap) return refuse('segment table: take a snapshot first (Space)');
    if (s.fetch.segmenting === snap.id) return;
    dispatch({ type: 'fetch/segmenting', snapshotId: snap.id });
    try {
      const t = await api.table(snap.id);
      dispatch({ type: 'fetch/table', table: t });
      if (!t.table_found) {
        log(`table of ${snap.id}: no table found${t.reason ? ` · ${t.reason}` : ''}`, 'warn');
        return;
      }
      const n = (/** @type {TableRowName} */ row) => t.objects.filter((o) => o.row === row).length;
      const h = t.table_height_m !== null ? ` · table ${t.table_height_m.toFixed(2)} m` : '';
      log(`table of ${snap.id}: ${t.objects.length} objects (front ${n('front')}, back ${n('back')})${h}${t.strategy ? ` · eq. (1): strategy ${t.strategy}` : ''}`, 'ok');
      dispatch({ type: 'action', action: `table of ${snap.id}` });
    } catch (e) {
      dispatch({ type: 'fetch/failed', message: `segment table: ${refusal(e)}` });
      log(`segment table: ${refusal(e)}`, 'bad');
    }
  }

  /** Starts the fetch of the chosen target (runs at once: no preview). */
  async function startFetch() {
    const s = store.get();
    const r = s.robot;
    const req = fetchRequest(s.fetch);
    if (!r.available) return refuse('fetch: this server runs no robot jobs');
    if (s.fetch.submitting) return;
    if (r.estop.engaged) return refuse('fetch: the e-stop is engaged: release it first (Ctrl Shift E)');
    if (!req) return refuse('fetch: choose a row, then the object to fetch (or say "pick the back row yellow bottle")');
    dispatch({ type: 'fetch/submitting' });
    try {
      const job = await api.submitJob({ fetch: req });
      robot.onJob(job);
      dispatch({ type: 'robot/accepted', job });
      dispatch({ type: 'fetch/submitted' });
      const how = req.strategy ? `strategy ${req.strategy}` : 'strategy by eq. (1)';
      log(`${job.id}: fetch ${req.target}${req.behind ? ` behind ${req.behind}` : ''} · ${how}`);
      dispatch({ type: 'action', action: `${job.id} fetch ${req.target}` });
    } catch (e) {
      dispatch({ type: 'fetch/refused', message: `fetch: ${refusal(e)}` });
      log(`fetch refused: ${refusal(e)}`, 'bad');
    }
  }

  /** Cancels the newest fetch job unless it has ended. */
  function cancelFetch() {
    const j = latestFetchJob(store.get().robot.jobs);
    if (!j || isTerminal(j.state)) return refuse('cancel: no fetch job is running');
    log(`${j.id}: cancel the fetch`, 'warn');
    return robot.cancelJob(j.id);
  }

  return {
    segmentTable, startFetch, cancelFetch,
    /** Front row / Back row (again: no row). @param {TableRowName} row */
    chooseRow(row) {
      dispatch({ type: 'fetch/row', row: store.get().fetch.row === row ? null : row });
    },
    /**
     * A click on the table image or an object's button (id 0: on no object): takes the row
     * first, then the object of that row.
     * @param {number} id
     */
    clickObject(id) {
      const before = store.get().fetch.target;
      dispatch({ type: 'fetch/click', id });
      const f = store.get().fetch;
      if (f.target && f.target !== before) log(`fetch target: ${f.target.words} (object ${f.target.id})`);
    },
    /** @param {number | null} id */
    hover: (id) => dispatch({ type: 'fetch/hover', id }),
    /** The front object a hidden target stands behind (null: none). @param {number | null} id */
    setBehind(id) {
      const o = objectById(store.get().fetch.table, id);
      dispatch({ type: 'fetch/behind', behind: o ? { id: o.id, words: objectWords(o) } : null });
    },
    /** Auto (null: eq. (1)), 1, 2 or 3. @param {FetchStrategy | null} strategy */
    setStrategy(strategy) {
      dispatch({ type: 'fetch/strategy', strategy });
      log(`fetch strategy: ${strategy === null ? 'auto (eq. 1)' : strategy}`);
    },
    /** The words' row, for the voice's row-only select. @param {TableRowName} row */
    takeRow(row) {
      dispatch({ type: 'fetch/row', row });
      log(`fetch row: ${rowTitle(row)}`);
    },
  };
}
