// @ts-check
/**
 * @file The 3D view (issue 9, item 7): its images, requested with at most one in flight and
 * the newest request winning (drags and refreshes come faster than the server renders), the
 * snapshot's point cloud, orbiting and zooming, Enlarge and the Cloud / Frames layers.
 */
import { LatestWins } from '../transport/http.js';
import { DEFAULT_ORBIT, orbitDrag, orbitZoom } from '../state/update.js';

/** @typedef {import('./context.js').Context} Context */
/** @typedef {import('../state/update.js').Orbit} Orbit */
/** @typedef {import('../state/update.js').OrbitLayers} OrbitLayers */
/** @typedef {import('../views/orbit_view.js').ViewRequest} ViewRequest */
/** @typedef {import('../views/orbit_view.js').ViewSink} ViewSink */

/** @param {Context} ctx */
export function createOrbitActions(ctx) {
  const { store, dispatch, api, fetchBlob, reportError } = ctx;
  /** Without access the notice says what to do; a failed view fetch adds nothing to it. @param {string} m */
  const onError = (m) => { if (store.get().connection.kind !== 'unauthorized') reportError(m); };
  const loader = new LatestWins(async (/** @type {{ req: ViewRequest, sink: ViewSink }} */ { req, sink }) => {
    // The size when the request goes out: the panel may have been enlarged meanwhile.
    const { w, h } = sink.requestSize();
    const { orbit, facet, frames } = req;
    try {
      const extra = { ...(facet ? { facets_id: facet.facets_id, facet: facet.id } : {}), ...(frames ? { frames: true } : {}) };
      const blob = await fetchBlob(api.viewUrl({ ...orbit, width: w, height: h, ...extra, target: orbit.target_m }));
      sink.show(await createImageBitmap(blob), req);
    } catch (e) {
      onError(`3D view: ${e instanceof Error ? e.message : e}`);
    }
  });
  /** @param {Orbit} orbit */
  const setOrbit = (orbit) => dispatch({ type: 'orbit', orbit });
  /** @param {keyof OrbitLayers} layer */
  const toggleLayer = (layer) => dispatch({ type: 'orbit/layer', layer, on: !store.get().orbitLayers[layer] });

  return {
    /** Asks for an image; `sink` draws it unless a newer request came meanwhile. @param {ViewRequest} req @param {ViewSink} sink */
    requestView: (req, sink) => loader.push({ req, sink }),
    /** The snapshot's cloud.pcd. @param {string} snapshotId @returns {Promise<ArrayBuffer>} */
    loadCloud: (snapshotId) => fetchBlob(api.snapshotFileUrl(snapshotId, 'cloud.pcd')).then((b) => b.arrayBuffer()),
    onError,
    getOrbit: () => store.get().orbit,
    setOrbit,
    /** Orbit keys: a drag of (dx, dy) px. @param {number} dx @param {number} dy */
    drag: (dx, dy) => setOrbit(orbitDrag(store.get().orbit, dx, dy)),
    /** + / -: the distance times `factor`. @param {number} factor */
    zoom: (factor) => setOrbit(orbitZoom(store.get().orbit, factor)),
    reset: () => setOrbit(DEFAULT_ORBIT),
    /** D, the Enlarge button: into the snapshot's place and back. */
    toggleEnlarge: () => dispatch({ type: 'orbit/enlarge', on: !store.get().orbitEnlarged }),
    closeEnlarged: () => dispatch({ type: 'orbit/enlarge', on: false }),
    toggleLayer,
  };
}
