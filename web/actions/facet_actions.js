// @ts-check
/**
 * @file Facets and compliant actions (issue 5; paper 001, sections 4-8): the facet view on a
 * snapshot, the context menu's actions as compliant jobs and the operator's support points.
 * The clearing task is in clearing_actions.js.
 */
import { facetById, facetsRequest, needsFacets, setFor, stepFacet } from '../state/facets.js';
import { clearingRunning } from '../state/clearing.js';
import { refusal } from './context.js';

/** @typedef {import('./context.js').Context} Context */
/** @typedef {import('../protocol/wire.js').Job} Job */
/** @typedef {import('../protocol/wire.js').JobRequest} JobRequest */
/** @typedef {import('../protocol/wire.js').CompliantActionKind} CompliantActionKind */

/**
 * @param {Context} ctx
 * @param {(job: Job) => void} onJob  The job intake of robot_actions.js.
 */
export function createFacetActions(ctx, onJob) {
  const { store, dispatch, api, log, refuse } = ctx;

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
    if (!s.snapshot && !s.facets.on) return refuse('facets: take a snapshot first (Space)');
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
    const f = facetById(set, s.facets.selected ?? stepFacet(set, null, 1, s.facets.showAll));
    if (!f) return;
    dispatch({ type: 'facets/select', facet: f.id });
    openFacetMenu(f.centroid_px[0], f.centroid_px[1], f.id, 'keyboard');
  }

  /** @param {1 | -1} step */
  function cycleFacet(step) {
    const s = store.get();
    const set = setFor(s.facets, s.snapshot?.id);
    dispatch({ type: 'facets/menu', menu: null });
    dispatch({ type: 'facets/select', facet: stepFacet(set, s.facets.selected, step, s.facets.showAll) });
  }

  /**
   * A menu choice: the facet's action or "act here" on the menu's pixel, as a compliant job that
   * plans its launch and approach and waits for Enter (the 3D view shows them), like a pick; with
   * "act now" on it runs at once. The robot panel shows its progress.
   * @param {'facet' | 'pixel'} target @param {CompliantActionKind} action
   */
  async function actFromMenu(target, action) {
    const s = store.get();
    const m = s.facets.menu;
    if (!m || s.facets.acting) return;
    if (s.robot.estop.engaged) {
      dispatch({ type: 'facets/menu', menu: null });
      dispatch({ type: 'robot/refused', message: `${action}: the e-stop is engaged: release it first (Ctrl Shift E)` });
      return refuse(`${action}: the e-stop is engaged: release it first (Ctrl Shift E)`);
    }
    const confirmFirst = !s.actNow;
    const u = Math.round(m.u), v = Math.round(m.v);
    /** @type {JobRequest} */
    const req = target === 'facet' && m.facetsId !== null && m.facet !== null
      ? { facet: { facets_id: m.facetsId, id: m.facet }, action, confirm_first: confirmFirst }
      : { pixel: { snapshot_id: m.snapshotId, u, v }, action, confirm_first: confirmFirst };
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

  /** @param {number | null} facet */
  const select = (facet) => {
    dispatch({ type: 'facets/menu', menu: null });
    dispatch({ type: 'facets/select', facet });
  };

  return {
    computeFacets, toggleFacets, openFacetMenu, openMenuOnSelected, cycleFacet, actFromMenu,
    addSupportPoint, markSupport, clearSupport, select,
    /** The facet under the pointer (null: none). @param {number | null} facet */
    hover: (facet) => dispatch({ type: 'facets/hover', facet }),
    /** A right-click or long press on the snapshot. @param {number} u @param {number} v @param {number | null} facet */
    openMenuAt: (u, v, facet) => openFacetMenu(u, v, facet, 'pointer'),
    closeMenu: () => dispatch({ type: 'facets/menu', menu: null }),
    /** Y, All: facets out of the work area shown too (or not). */
    toggleShowAll: () => dispatch({ type: 'facets/show-all', on: !store.get().facets.showAll }),
    /** The "act now" setting (no preview, no Enter). @param {boolean} on */
    setActNow: (on) => dispatch({ type: 'act-now', on }),
    /** facets.png of a set. @param {string} facetsId */
    facetsPngUrl: (facetsId) => api.facetImageUrl(facetsId, 'facets.png'),
  };
}
