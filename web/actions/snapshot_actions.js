// @ts-check
/**
 * @file Snapshots: taking one (Space, the Snapshot button), choosing which one and which
 * channel is shown, and the full JSON of the shown one (the list has summaries; projecting a
 * fit needs its intrinsics and X_WC).
 */
import { setFor } from '../state/facets.js';
import { messageOf } from './context.js';

/** @typedef {import('./context.js').Context} Context */
/** @typedef {import('../state/update.js').SnapshotMode} SnapshotMode */

/** @param {Context} ctx */
export function createSnapshotActions(ctx) {
  const { store, dispatch, api, log } = ctx;
  store.subscribe((s, prev) => {
    const snap = s.snapshot;
    if (snap && snap !== prev.snapshot && !snap.intrinsics) {
      api.snapshot(snap.id).then((d) => dispatch({ type: 'snapshot/detail', snapshot: d }), () => {});
    }
  });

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

  /** The channel shown (1-5, the mode buttons). @param {SnapshotMode} mode */
  const setMode = (mode) => dispatch({ type: 'snapshot/mode', mode });

  return {
    takeSnapshot,
    setMode,
    /** 4: the facet set's normals, once the shown snapshot has one. */
    showNormals() {
      const s = store.get();
      if (setFor(s.facets, s.snapshot?.id)) setMode('normals');
    },
    /** A history thumbnail. @param {string} id */
    select: (id) => dispatch({ type: 'snapshot/select', id }),
    /** The normals image of a facet set. @param {string} facetsId */
    normalsUrl: (facetsId) => api.facetImageUrl(facetsId, 'normals.png'),
  };
}
