// @ts-check
/**
 * @file The clearing task (paper 001, Fig. 9; issue 5, item 6): Start (Q) has the server
 * repeat snapshot -> facets -> action until no facets remain, Stop (Q again) cancels the
 * current action; the task's record arrives in the answers and as SSE "clearing", each new
 * action logged and the task's latest facet set fetched for the facet view.
 */
import { clearingRunning } from '../state/clearing.js';
import { refusal } from './context.js';

/** @typedef {import('./context.js').Context} Context */

/** @param {Context} ctx */
export function createClearingActions(ctx) {
  const { store, dispatch, api, log, refuse } = ctx;

  /** SSE "clearing". @param {import('../protocol/wire.js').ClearingDoc} doc */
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
    if (!s.robot.available) return refuse('clear table: this server runs no robot jobs');
    if (s.clearing.busy || clearingRunning(s.clearing)) return;
    if (s.robot.estop.engaged) {
      dispatch({ type: 'clearing/failed', message: 'the e-stop is engaged: release it first (Ctrl Shift E)' });
      return refuse('clear table: the e-stop is engaged: release it first (Ctrl Shift E)');
    }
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

  return {
    onClearing, startClearing, stopClearing,
    /** Q: starts the task, or stops it while it runs. */
    toggle: () => (clearingRunning(store.get().clearing) ? stopClearing() : startClearing()),
  };
}
