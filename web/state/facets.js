// @ts-check
/**
 * @file The facet view's page state (paper 001, sections 4 and 6; issue 5): the facet sets
 * computed on snapshots, which facet the pointer or the keyboard is on, the context menu, and
 * the support plane the operator marks by three pixels. Pure functions, no DOM, no network.
 *
 * facets.png colors each facet with the doc's `color_rgb` (alpha 150); `labelsFromRgba`
 * turns that image back into facet ids by nearest color, so the page finds the facet under
 * any pixel without the 16-bit labels (browsers reduce 16-bit PNGs to 8 bits).
 */

/** @typedef {import('../protocol/wire.js').FacetSet} FacetSet */
/** @typedef {import('../protocol/wire.js').Facet} Facet */
/** @typedef {import('../protocol/wire.js').FacetAction} FacetAction */
/** @typedef {import('../protocol/wire.js').FacetsRequest} FacetsRequest */
/** @typedef {import('../protocol/wire.js').CompliantActionKind} CompliantActionKind */

/**
 * The context menu: opened at an image pixel, on the facet under it (or none: "act here" only).
 * @typedef {object} FacetMenu
 * @property {string} snapshotId
 * @property {number} u  Image pixel, centers at integers.
 * @property {number} v
 * @property {number | null} facet  Facet id under (u, v) in the menu's facet set, or null.
 * @property {string | null} facetsId
 * @property {'pointer' | 'keyboard'} via  Opened by the keyboard: its first item takes the focus.
 */

/**
 * @typedef {object} FacetsState
 * @property {boolean} on  The facet view lies over the snapshot (and takes its pointer).
 * @property {FacetSet[]} sets  Computed this session, newest last (at most FACET_SET_LIMIT).
 * @property {string | null} computing  Snapshot whose facets are being computed.
 * @property {string | null} error  The last failure (computing or acting), cleared by the next success.
 * @property {string | null} failedSnapshotId  Not computed again by itself after a failure.
 * @property {number | null} hover  Facet id under the pointer.
 * @property {number | null} selected  The facet the operator chose (click, Tab, menu): the 3D view draws its axes.
 * @property {FacetMenu | null} menu
 * @property {boolean} markingSupport  Clicks and taps mark support points (Shift-click always does).
 * @property {[number, number][]} supportPoints  On `supportSnapshotId`, at most 3, pixel centers.
 * @property {string | null} supportSnapshotId
 * @property {string | null} acting  What a POST /jobs in flight asks ("grasp facet 3"), else null.
 * @property {string | null} lastJob  The job the last menu choice started.
 * @property {boolean} showAll  Also facets the server marks out of the work area (off the support,
 *   out of reach: wall, floor, table edge); hidden by default (issue 9, item 8).
 */

export const FACET_SET_LIMIT = 12;
/** Largest per-channel difference between a facets.png pixel and its facet's color_rgb (PNG -> canvas rounding). */
export const COLOR_TOLERANCE = 6;
/** A touch held this long opens the context menu (a right click's twin). */
export const LONG_PRESS_MS = 500;
/** A touch that moves farther than this (CSS px) is not a long press. */
export const LONG_PRESS_SLOP_PX = 10;
export const ACTION_KINDS = /** @type {const} */ (['grasp', 'push', 'pull']);

/** @type {FacetsState} */
export const INITIAL_FACETS = {
  on: false,
  sets: [],
  computing: null,
  error: null,
  failedSnapshotId: null,
  hover: null,
  selected: null,
  menu: null,
  markingSupport: false,
  supportPoints: [],
  supportSnapshotId: null,
  acting: null,
  lastJob: null,
  showAll: false,
};

/**
 * @typedef {{ type: 'facets/show', on: boolean }
 *   | { type: 'facets/computing', snapshotId: string }
 *   | { type: 'facets/computed', set: FacetSet }
 *   | { type: 'facets/failed', message: string, snapshotId?: string }
 *   | { type: 'facets/hover', facet: number | null }
 *   | { type: 'facets/select', facet: number | null }
 *   | { type: 'facets/menu', menu: FacetMenu | null }
 *   | { type: 'facets/marking-support', on: boolean }
 *   | { type: 'facets/support-point', snapshotId: string, u: number, v: number }
 *   | { type: 'facets/support-clear' }
 *   | { type: 'facets/acting', what: string }
 *   | { type: 'facets/acted', jobId: string }
 *   | { type: 'facets/snapshot-changed', snapshotId: string }
 *   | { type: 'facets/show-all', on: boolean }} FacetsAction
 */

/** @param {FacetsState} s @param {FacetsAction} a @returns {FacetsState} */
export function reduceFacets(s, a) {
  switch (a.type) {
    case 'facets/show':
      return { ...s, on: a.on, menu: a.on ? s.menu : null, hover: a.on ? s.hover : null, markingSupport: a.on && s.markingSupport };
    case 'facets/computing': return { ...s, computing: a.snapshotId, error: null };
    case 'facets/computed': {
      const sets = [...s.sets.filter((x) => x.id !== a.set.id), a.set].slice(-FACET_SET_LIMIT);
      // A new set of the same snapshot renumbers the facets: the old choice means nothing there.
      return {
        ...s, sets, computing: s.computing === a.set.snapshot_id ? null : s.computing, error: null,
        failedSnapshotId: null, hover: null, selected: null, menu: null,
      };
    }
    case 'facets/failed':
      return {
        ...s, error: a.message, computing: a.snapshotId !== undefined && s.computing === a.snapshotId ? null : s.computing,
        failedSnapshotId: a.snapshotId ?? s.failedSnapshotId, acting: a.snapshotId === undefined ? null : s.acting,
      };
    case 'facets/hover': return s.hover === a.facet ? s : { ...s, hover: a.facet };
    case 'facets/select': return s.selected === a.facet ? s : { ...s, selected: a.facet };
    case 'facets/menu': return { ...s, menu: a.menu, selected: a.menu?.facet ?? s.selected };
    case 'facets/marking-support': return { ...s, markingSupport: a.on };
    case 'facets/support-point': {
      const same = s.supportSnapshotId === a.snapshotId && s.supportPoints.length < 3;
      const pts = same ? [...s.supportPoints, /** @type {[number, number]} */ ([a.u, a.v])] : [/** @type {[number, number]} */ ([a.u, a.v])];
      return { ...s, supportPoints: pts, supportSnapshotId: a.snapshotId, markingSupport: pts.length < 3 && s.markingSupport };
    }
    case 'facets/support-clear': return { ...s, supportPoints: [], supportSnapshotId: null, markingSupport: false };
    case 'facets/acting': return { ...s, acting: a.what, error: null, menu: null };
    case 'facets/acted': return { ...s, acting: null, error: null, lastJob: a.jobId };
    case 'facets/show-all': {
      // A hidden facet cannot stay chosen.
      const set = s.sets.find((x) => x.facets.some((f) => f.id === s.selected));
      const keep = a.on || !set || isShown(facetById(set, s.selected), false);
      return { ...s, showAll: a.on, selected: keep ? s.selected : null, hover: null, menu: keep ? s.menu : null };
    }
    case 'facets/snapshot-changed': {
      // Hover, choice and menu belong to the facets of the snapshot shown; support points to theirs.
      const keep = s.supportSnapshotId === a.snapshotId;
      return {
        ...s, hover: null, selected: null, menu: null,
        supportPoints: keep ? s.supportPoints : [], supportSnapshotId: keep ? s.supportSnapshotId : null,
        error: s.failedSnapshotId === a.snapshotId ? s.error : null,
      };
    }
  }
}

/**
 * The newest facet set computed on a snapshot.
 * @param {FacetsState} s @param {string | null | undefined} snapshotId @returns {FacetSet | null}
 */
export function setFor(s, snapshotId) {
  if (!snapshotId) return null;
  for (let i = s.sets.length - 1; i >= 0; i--) if (s.sets[i].snapshot_id === snapshotId) return s.sets[i];
  return null;
}

/**
 * Whether the page should compute facets for the shown snapshot now: the view is on, none
 * are known or underway, and the last try on it did not fail.
 * @param {FacetsState} s @param {string | null | undefined} snapshotId
 */
export function needsFacets(s, snapshotId) {
  return s.on && !!snapshotId && !setFor(s, snapshotId) && s.computing === null && s.failedSnapshotId !== snapshotId;
}

/**
 * Whether a facet is shown: never the support; facets out of the work area only with `all`.
 * @param {Facet | null} f @param {boolean} all
 */
export const isShown = (f, all) => !!f && !f.is_support && (all || f.in_work_area !== false);

/**
 * The facets an operator acts on (not the support), by id; with `all` false only those in
 * the work area.
 * @param {FacetSet | null} set @param {boolean} [all] @returns {Facet[]}
 */
export function actionable(set, all = true) {
  return set ? set.facets.filter((f) => isShown(f, all)).sort((a, b) => a.id - b.id) : [];
}

/** @param {FacetSet | null} set @param {number | null} id @returns {Facet | null} */
export function facetById(set, id) {
  if (!set || id === null) return null;
  return set.facets.find((f) => f.id === id) ?? null;
}

/**
 * The next (step 1) or previous (-1) facet after `current`, wrapping; the first (or last)
 * when nothing is chosen.
 * @param {FacetSet | null} set @param {number | null} current @param {1 | -1} step
 * @param {boolean} [all]  Step through the facets out of the work area too.
 * @returns {number | null}
 */
export function stepFacet(set, current, step, all = true) {
  const list = actionable(set, all);
  if (list.length === 0) return null;
  const i = list.findIndex((f) => f.id === current);
  if (i < 0) return (step > 0 ? list[0] : list[list.length - 1]).id;
  return list[(i + step + list.length) % list.length].id;
}

/**
 * The menu's facet entries: the three kinds in a fixed order, each as the server doc says
 * (feasible, or the reason it is not); a kind the doc does not list is shown as not offered.
 * @param {Facet} f @returns {FacetAction[]}
 */
export function facetMenuItems(f) {
  return ACTION_KINDS.map((kind) => f.actions.find((x) => x.kind === kind) ??
    { kind, feasible: false, reason: 'not offered for this facet' });
}

/**
 * The body of the next facets request: the operator's three support points when marked on
 * this snapshot (paper 001, 5.1), else empty (the server finds the support itself).
 * @param {FacetsState} s @param {string} snapshotId @returns {import('../protocol/wire.js').FacetsRequest}
 */
export function facetsRequest(s, snapshotId) {
  if (s.supportSnapshotId !== snapshotId || s.supportPoints.length !== 3) return {};
  const [a, b, c] = s.supportPoints.map(([u, v]) => /** @type {[number, number]} */ ([Math.round(u), Math.round(v)]));
  return { support_points_px: [a, b, c] };
}

/**
 * Facet ids per pixel from facets.png's RGBA (as a canvas reads it back): a pixel belongs to
 * the facet whose color_rgb is nearest, when no channel differs by more than COLOR_TOLERANCE
 * and alpha is not 0; else 0. Support facets are not drawn in facets.png and never match.
 * @param {ArrayLike<number>} rgba  width * height * 4 bytes.
 * @param {number} width @param {number} height @param {FacetSet} set
 * @returns {Uint16Array} width * height ids, 0 for no facet.
 */
export function labelsFromRgba(rgba, width, height, set) {
  const facets = actionable(set);
  const out = new Uint16Array(width * height);
  /** @type {Map<number, number>} Packed color -> id, for the exact hits (most pixels). */
  const exact = new Map();
  for (const f of facets) exact.set((f.color_rgb[0] << 16) | (f.color_rgb[1] << 8) | f.color_rgb[2], f.id);
  let lastKey = -1, lastId = 0;
  for (let i = 0, p = 0; i < out.length; i++, p += 4) {
    if (rgba[p + 3] === 0) continue;
    const r = rgba[p], g = rgba[p + 1], b = rgba[p + 2];
    const key = (r << 16) | (g << 8) | b;
    if (key === lastKey) { out[i] = lastId; continue; }
    let id = exact.get(key) ?? 0;
    if (!id) {
      let best = COLOR_TOLERANCE + 1;
      for (const f of facets) {
        const d = Math.max(Math.abs(f.color_rgb[0] - r), Math.abs(f.color_rgb[1] - g), Math.abs(f.color_rgb[2] - b));
        if (d < best) { best = d; id = f.id; }
      }
    }
    lastKey = key; lastId = id;
    out[i] = id;
  }
  return out;
}

/**
 * The facet under image pixel (u, v) (centers at integers): from the label map when there is
 * one, else the smallest facet whose bounding box holds the pixel.
 * A facet hidden (out of the work area, without `all`) is not found.
 * @param {FacetSet} set @param {Uint16Array | null} labels @param {number} u @param {number} v
 * @param {boolean} [all]
 * @returns {number | null}
 */
export function facetAtPixel(set, labels, u, v, all = true) {
  const x = Math.round(u), y = Math.round(v);
  if (x < 0 || y < 0 || x >= set.width || y >= set.height) return null;
  if (labels) {
    const id = labels[y * set.width + x] || null;
    return id !== null && (all || isShown(facetById(set, id), false)) ? id : null;
  }
  let best = null, area = Infinity;
  for (const f of actionable(set, all)) {
    const [u0, v0, u1, v1] = f.bbox_px;
    if (x >= u0 && x <= u1 && y >= v0 && y <= v1 && f.pixel_count < area) { best = f.id; area = f.pixel_count; }
  }
  return best;
}

/**
 * What a facet is in a line: "facet 3 · rock 2 · 2,345 px · 6.1 × 3.2 × 1.8 cm".
 * @param {Facet} f @returns {string}
 */
export function facetLine(f) {
  const cm = f.extent_m.map((e) => (100 * e).toFixed(1)).join(' × ');
  const obj = f.object ? ` · ${f.object.replaceAll('_', ' ')}` : '';
  return `facet ${f.id}${obj} · ${f.pixel_count.toLocaleString('en-US')} px · ${cm} cm`;
}
