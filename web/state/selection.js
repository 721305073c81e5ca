// @ts-check
/**
 * @file The interactive selection's page state (paper 000, sections IV-V; issue 3): the
 * newest server answer, the page's mirror of the selection's document history (so strokes show
 * the moment they are drawn and undo/redo enable without a round trip), the tools, and the
 * latency samples. Pure functions, no DOM, no network.
 *
 * Ordering: every operation bumps the server's revision by one; an answer is drawn only when
 * its revision is newer than the one drawn, so a late or superseded (409) answer never
 * overwrites a newer mask.
 *
 * Model fit: answers come back with fit "pending"; the fit arrives later for that revision
 * (SSE "selection_fit", or the fallback GET) and replaces the answer's fit only while that
 * revision is the one drawn. A fit that overtakes its own answer waits in `earlyFit`.
 *
 * Polish: a refinement's answer may say `polishing` (its model iteration runs after it); the
 * settled answer of that revision follows (SSE "selection_polished") and replaces the drawn
 * one while that revision is drawn. One that overtakes its own answer comes with it (the
 * actions keep it outside the state, so that it costs no render of its own).
 */
import { add, axis, rigidFromPose, scale } from './camera.js';

/** @typedef {import('../protocol/wire.js').SelectionAnswer} SelectionAnswer */
/** @typedef {import('../protocol/wire.js').SegmentationMode} SegmentationMode */
/** @typedef {import('../protocol/wire.js').Stroke} Stroke */
/** @typedef {import('../protocol/wire.js').PixelRect} PixelRect */
/** @typedef {import('../protocol/wire.js').SelectionFit} SelectionFit */
/** @typedef {import('../protocol/wire.js').SelectionFitEvent} SelectionFitEvent */
/** @typedef {import('./camera.js').Vec3} Vec3 */

/** @typedef {'rect' | 'fg' | 'bg'} SelectionTool */

/**
 * Where the time of one answer went, ms: `pageMs` from the gesture's release to its overlay
 * drawn, of which `waitMs` before the request left (an earlier request in flight) and
 * `requestMs` the request's round trip (network, server, JSON); `serverMs` and `flowMs` are
 * the server's own figures.
 * @typedef {{ pageMs: number, waitMs: number, requestMs: number, serverMs: number, flowMs: number }} SelectionLatency
 */

/** One document of the selection: the strokes in effect and the mode. @typedef {{ strokes: Stroke[], mode: SegmentationMode }} SelectionDoc */

/**
 * @typedef {object} SelectionState
 * @property {string | null} id            Server id of the current selection.
 * @property {string | null} snapshotId    The snapshot it belongs to.
 * @property {PixelRect | null} rect       Its rectangle (set when the drag ends, before the answer).
 * @property {SelectionAnswer | null} answer  The newest answer drawn.
 * @property {SelectionDoc[]} history      Mirror of the server's undo history.
 * @property {number} cursor               Index of the document in effect.
 * @property {number} inFlight             Requests sent and not answered yet.
 * @property {SelectionTool} tool
 * @property {number} brushPx              Brush radius, image pixels.
 * @property {SegmentationMode | null} wantedMode  The operator's choice before a selection (null: server default).
 * @property {boolean} overlay             Whether mask and fit are drawn.
 * @property {number[]} latencies          Stroke release -> overlay drawn, ms, newest last.
 * @property {SelectionLatency | null} last  Of the newest answer drawn.
 * @property {string | null} error
 * @property {number} startSeq             Counts rectangles, so a slow older start is ignored.
 * @property {SelectionFitEvent | null} earlyFit  A fit for a revision not answered yet.
 */

export const BRUSH_LIMITS_PX = /** @type {const} */ ([1, 60]);
export const LATENCY_SAMPLES = 200;
export const MODES = /** @type {const} */ (['color', 'range', 'color+range']);

/** @type {SelectionState} */
export const INITIAL_SELECTION = {
  id: null,
  snapshotId: null,
  rect: null,
  answer: null,
  history: [],
  cursor: 0,
  inFlight: 0,
  tool: 'rect',
  brushPx: 6,
  wantedMode: null,
  overlay: true,
  latencies: [],
  last: null,
  error: null,
  startSeq: 0,
  earlyFit: null,
};

/**
 * An operation the page sends, mirrored into the history at send time.
 * @typedef {{ op: 'stroke', stroke: Stroke } | { op: 'undo' } | { op: 'redo' } | { op: 'clear' }
 *   | { op: 'mode', mode: SegmentationMode }} SelectionOp
 */

/**
 * @typedef {{ type: 'selection/starting', snapshotId: string, rect: PixelRect }
 *   | { type: 'selection/sent', op: SelectionOp }
 *   | { type: 'selection/started', answer: SelectionAnswer, startSeq: number, polish?: SelectionAnswer }
 *   | { type: 'selection/answer', answer: SelectionAnswer, resync?: boolean, polish?: SelectionAnswer }
 *   | { type: 'selection/fit', event: SelectionFitEvent }
 *   | { type: 'selection/polished', answer: SelectionAnswer }
 *   | { type: 'selection/settled' }
 *   | { type: 'selection/failed', message: string }
 *   | ({ type: 'selection/latency' } & SelectionLatency)
 *   | { type: 'selection/tool', tool: SelectionTool }
 *   | { type: 'selection/brush', brushPx: number }
 *   | { type: 'selection/wanted-mode', mode: SegmentationMode }
 *   | { type: 'selection/overlay', overlay: boolean }
 *   | { type: 'selection/reset' }} SelectionAction
 */

/** The document in effect. @param {SelectionState} s @returns {SelectionDoc | null} */
export const currentDoc = (s) => s.history[s.cursor] ?? null;

/** @param {SelectionState} s */
export const canUndo = (s) => s.id !== null && s.cursor > 0;
/** @param {SelectionState} s */
export const canRedo = (s) => s.id !== null && s.cursor + 1 < s.history.length;

/** True while the drawn answer waits for its fit. @param {SelectionState} s */
export const fitPending = (s) => s.answer?.fit?.status === 'pending';

/**
 * The answer with a finished fit in place of "pending".
 * @param {SelectionAnswer} a @param {SelectionFitEvent} e @returns {SelectionAnswer}
 */
function withFit(a, e) {
  return { ...a, fit: e.fit, timing_ms: { ...a.timing_ms, fit: e.fit?.fit_ms ?? 0 } };
}

/**
 * A finished fit: applied to the drawn answer when it is for that revision and still pending,
 * kept for later when it is for a newer one, ignored when older.
 * @param {SelectionState} s @param {SelectionFitEvent} e @returns {SelectionState}
 */
function takeFit(s, e) {
  const a = s.answer;
  if (a && a.id === e.id) {
    if (e.revision < a.revision) return s;
    if (e.revision === a.revision) return a.fit?.status === 'pending' ? { ...s, answer: withFit(a, e) } : s;
  } else if (s.id !== null && s.id !== e.id) {
    return s;
  }
  return { ...s, earlyFit: e };
}

/**
 * The settled answer of a polished refinement: drawn in place of its revision's answer while
 * that one waits for it (keeping a fit that arrived meanwhile), ignored otherwise.
 * @param {SelectionState} s @param {SelectionAnswer} p @returns {SelectionState}
 */
function takePolish(s, p) {
  const a = s.answer;
  if (!a || a.id !== p.id || a.revision !== p.revision || !a.polishing) return s;
  return { ...s, answer: settle(a, p) };
}

/**
 * True when the polished answer `p` is for a revision the page has not drawn yet (its answer
 * is on its way): the actions keep it and hand it in with that answer.
 * @param {SelectionState} s @param {SelectionAnswer} p
 */
export function polishIsEarly(s, p) {
  const a = s.answer;
  if (a && a.id === p.id) return p.revision > a.revision;
  return s.id === null || s.id === p.id;
}

/**
 * @param {SelectionAnswer} a the drawn answer @param {SelectionAnswer} p its polish
 * @returns {SelectionAnswer} p with a's strokes and, if it came first, a's finished fit
 */
function settle(a, p) {
  const fit = a.fit && a.fit.status !== 'pending' ? a.fit : p.fit;
  return { ...p, strokes: a.strokes, fit, polishing: false };
}

/** The mode shown on the mode switch. @param {SelectionState} s @returns {SegmentationMode | null} */
export const shownMode = (s) => currentDoc(s)?.mode ?? s.wantedMode;

/**
 * The history after the page sends `op` (the same rules as SelectionService: a new document
 * drops the redo tail; undo/redo move the cursor).
 * @param {SelectionState} s @param {SelectionOp} op @returns {SelectionState}
 */
function mirror(s, op) {
  const doc = currentDoc(s);
  if (!doc) return s;
  /** @param {SelectionDoc} next */
  const push = (next) => ({ ...s, history: [...s.history.slice(0, s.cursor + 1), next], cursor: s.cursor + 1 });
  switch (op.op) {
    case 'stroke': return push({ ...doc, strokes: [...doc.strokes, op.stroke] });
    case 'clear': return push({ ...doc, strokes: [] });
    case 'mode': return push({ ...doc, mode: op.mode });
    case 'undo': return { ...s, cursor: Math.max(0, s.cursor - 1) };
    case 'redo': return { ...s, cursor: Math.min(s.history.length - 1, s.cursor + 1) };
  }
}

/**
 * @param {SelectionState} s @param {SelectionAnswer} a @param {boolean} resync
 * @param {SelectionAnswer} [polish] a's polished answer, when it came first
 * @returns {SelectionState}
 */
function takeAnswer(s, a, resync, polish) {
  if (a.id !== s.id) return s;
  const drawn = s.answer && s.answer.id === a.id ? s.answer.revision : 0;
  if (a.revision < drawn || (a.revision === drawn && !resync)) return s;
  const early = s.earlyFit;
  if (early && early.id === a.id && early.revision === a.revision && a.fit?.status === 'pending') a = withFit(a, early);
  const keep = early && early.id === a.id && early.revision > a.revision ? early : null;
  if (polish && polish.id === a.id && polish.revision === a.revision && a.polishing) a = settle(a, polish);
  let next = { ...s, id: a.id, rect: a.rect, answer: a, error: null, earlyFit: keep };
  if (a.strokes) {
    // Start and GET carry the strokes: the server's document replaces the mirror's.
    const doc = { strokes: a.strokes, mode: a.mode };
    next = next.history.length === 0
      ? { ...next, history: [doc], cursor: 0 }
      : { ...next, history: next.history.map((d, i) => (i === next.cursor ? doc : d)) };
    if (resync && (a.can_undo !== canUndo(next) || a.can_redo !== canRedo(next))) {
      // The neighbours are unknown here: stand-ins keep Undo/Redo right, and the answer to
      // stepping onto one brings the next resync.
      next = {
        ...next,
        history: [...(a.can_undo ? [doc] : []), doc, ...(a.can_redo ? [doc] : [])],
        cursor: a.can_undo ? 1 : 0,
      };
    }
  }
  return next;
}

/**
 * True when the page's mirror disagrees with the server's newest answer while nothing is in
 * flight (requests reordered on the way, or one refused): fetch GET /selections/{id} then.
 * @param {SelectionState} s
 */
export function needsResync(s) {
  const a = s.answer;
  const doc = currentDoc(s);
  if (!a || !doc || s.inFlight > 0 || a.id !== s.id) return false;
  return a.stroke_count !== doc.strokes.length || a.mode !== doc.mode ||
    a.can_undo !== canUndo(s) || a.can_redo !== canRedo(s);
}

/** @param {SelectionState} s @param {SelectionAction} a @returns {SelectionState} */
export function reduceSelection(s, a) {
  switch (a.type) {
    case 'selection/starting':
      return {
        ...s, id: null, snapshotId: a.snapshotId, rect: a.rect, answer: null, history: [], cursor: 0,
        inFlight: s.inFlight + 1, error: null, startSeq: s.startSeq + 1, earlyFit: null,
      };
    case 'selection/started':
      if (a.startSeq !== s.startSeq) return s;
      return takeAnswer({ ...s, id: a.answer.id, tool: s.tool === 'rect' ? 'fg' : s.tool }, a.answer, false, a.polish);
    case 'selection/sent': return { ...mirror(s, a.op), inFlight: s.inFlight + 1 };
    case 'selection/answer': return takeAnswer(s, a.answer, a.resync === true, a.polish);
    case 'selection/fit': return takeFit(s, a.event);
    case 'selection/polished': return takePolish(s, a.answer);
    case 'selection/settled': return { ...s, inFlight: Math.max(0, s.inFlight - 1) };
    case 'selection/failed': return { ...s, error: a.message };
    case 'selection/latency': {
      const { type: _, ...last } = a;
      return { ...s, last, latencies: [...s.latencies, a.pageMs].slice(-LATENCY_SAMPLES) };
    }
    case 'selection/tool': return { ...s, tool: a.tool };
    case 'selection/brush': {
      const [lo, hi] = BRUSH_LIMITS_PX;
      return { ...s, brushPx: Math.min(hi, Math.max(lo, Math.round(a.brushPx))) };
    }
    case 'selection/wanted-mode': return { ...s, wantedMode: a.mode };
    case 'selection/overlay': return { ...s, overlay: a.overlay };
    case 'selection/reset':
      return {
        ...INITIAL_SELECTION, brushPx: s.brushPx, wantedMode: s.wantedMode, overlay: s.overlay,
        latencies: s.latencies, last: s.last, startSeq: s.startSeq + 1, inFlight: s.inFlight,
        earlyFit: null,
      };
  }
}

/**
 * The p-th percentile (0..100) by nearest rank; NaN for no values.
 * @param {number[]} values @param {number} p
 */
export function percentile(values, p) {
  if (values.length === 0) return NaN;
  const sorted = [...values].sort((x, y) => x - y);
  const rank = Math.ceil((p / 100) * sorted.length);
  return sorted[Math.min(sorted.length - 1, Math.max(0, rank - 1))];
}

/**
 * World-frame primitives that show a fit: the model's axes and, per grasp, an arrow along the
 * approach ending at the grasp point and a bar across the jaw opening (G's y axis).
 * @typedef {object} FitMarkers
 * @property {Vec3} origin
 * @property {[Vec3, Vec3, Vec3]} axes   Ends of the model's x, y, z axes.
 * @property {{ from: Vec3, to: Vec3, jaw: [Vec3, Vec3], score: number, best: boolean }[]} grasps
 */

/**
 * `only`: the index (into fit.grasps) of the one grasp to show, the operator's choice while
 * stepping through them (issue 9, item 7); null or absent: the best `maxGrasps`.
 * @param {SelectionFit} fit @param {{ axisM?: number, approachM?: number, maxGrasps?: number, only?: number | null }} [o]
 * @returns {FitMarkers | null} null unless the fit's status is "ok".
 */
export function fitMarkers(fit, o = {}) {
  if (fit.status !== 'ok') return null;
  const axisM = o.axisM ?? 0.05, approachM = o.approachM ?? 0.09, maxGrasps = o.maxGrasps ?? 12;
  const X_WO = rigidFromPose(fit.X_WO);
  const origin = X_WO.t;
  const axes = /** @type {[Vec3, Vec3, Vec3]} */ ([0, 1, 2].map((i) => add(origin, scale(axis(X_WO, /** @type {0|1|2} */ (i)), axisM))));
  const one = o.only !== undefined && o.only !== null ? fit.grasps[o.only] : undefined;
  const ranked = one ? [one] : [...fit.grasps].sort((a, b) => b.score - a.score).slice(0, maxGrasps);
  const grasps = ranked.map((g, i) => {
    const X_WG = rigidFromPose(g.X_WG);
    const to = X_WG.t;
    const approach = /** @type {Vec3} */ (g.approach);
    const half = scale(axis(X_WG, 1), Math.max(0.005, g.width_m / 2));
    return {
      from: add(to, scale(approach, -approachM)), to,
      jaw: /** @type {[Vec3, Vec3]} */ ([add(to, half), add(to, scale(half, -1))]),
      score: g.score, best: i === 0,
    };
  });
  return { origin, axes, grasps };
}
