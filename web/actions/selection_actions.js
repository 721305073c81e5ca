// @ts-check
/**
 * @file Object selection (issue 3; paper 000, sections IV-V): the rectangle starts a selection
 * session, strokes and edits change it; answers are drawn as they arrive and the model fit,
 * which comes later (SSE "selection_fit"), is fetched if its event does not come.
 */
import { ApiError } from '../transport/http.js';
import { currentDoc, fitPending, MODES, needsResync, polishIsEarly, shownMode } from '../state/selection.js';
import { messageOf } from './context.js';

/** @typedef {import('./context.js').Context} Context */
/** @typedef {import('../protocol/wire.js').SelectionAnswer} SelectionAnswer */
/** @typedef {import('../protocol/wire.js').SegmentationMode} SegmentationMode */
/** @typedef {import('../state/selection.js').SelectionOp} SelectionOp */
/** @typedef {import('../state/selection.js').SelectionTool} SelectionTool */

/** @param {Context} ctx */
export function createSelectionActions(ctx) {
  const { store, dispatch, api, log } = ctx;
  const FIT_FALLBACK_MS = 3000;
  /** Fallback GETs per revision while the fit is still pending (the first one builds the model database). */
  const FIT_FALLBACK_TRIES = 20;
  /** @type {ReturnType<typeof setTimeout> | null} */
  let fitTimer = null;

  /**
   * Arms the fallback for the drawn answer's pending fit: the event normally comes first; if
   * not (stream reconnecting, events dropped), one GET brings the stored fit.
   * @param {number} [tries]
   */
  function watchFit(tries = FIT_FALLBACK_TRIES) {
    if (fitTimer) clearTimeout(fitTimer);
    fitTimer = null;
    const a = store.get().selection.answer;
    if (!a || !fitPending(store.get().selection) || tries <= 0) return;
    const { id, revision } = a;
    fitTimer = setTimeout(async () => {
      fitTimer = null;
      const now = store.get().selection.answer;
      if (!now || now.id !== id || now.revision !== revision || !fitPending(store.get().selection)) return;
      try {
        const got = await api.selection(id);
        const fit = got.fit;
        if (got.revision !== revision) return;
        // The polish's event was missed too: the stored answer is the settled one.
        if (got.polished && store.get().selection.answer?.polishing) dispatch({ type: 'selection/polished', answer: got });
        if (fit === null || fit.status !== 'pending') {
          dispatch({ type: 'selection/fit', event: { id, snapshot_id: got.snapshot_id, revision, fit } });
        } else {
          watchFit(tries - 1);
        }
      } catch (e) {
        log(`selection fit: ${messageOf(e)}`, 'bad');
      }
    }, FIT_FALLBACK_MS);
  }
  // Any newly drawn answer re-arms (or clears) the fallback.
  store.subscribe((s, prev) => {
    const a = s.selection.answer, b = prev.selection.answer;
    if (a?.id !== b?.id || a?.revision !== b?.revision) watchFit();
  });

  /**
   * A polished answer (SSE "selection_polished") that overtook its own answer: kept here, not
   * in the state, and drawn with that answer in one render.
   * @type {SelectionAnswer | null}
   */
  let earlyPolish = null;
  /** The early polish for answer `a`, taken. @param {SelectionAnswer} a */
  function polishFor(a) {
    const p = earlyPolish;
    if (!p || p.id !== a.id || p.revision < a.revision) return undefined;
    if (p.revision === a.revision) earlyPolish = null;
    return p.revision === a.revision ? p : undefined;
  }

  /** The start request in flight, so strokes drawn meanwhile wait for the selection's id. */
  /** @type {Promise<void> | null} */
  let starting = null;

  /**
   * Draws an answer and, for the operator's own gesture, records release -> overlay drawn
   * (render() runs synchronously inside dispatch, so the overlay is drawn when it returns).
   * @param {SelectionAnswer} a @param {number} releasedAt @param {number} revisionBefore
   * @param {number} sentAt  When its request left. @param {number} answeredAt  When its JSON was read.
   */
  function drawAnswer(a, releasedAt, revisionBefore, sentAt, answeredAt) {
    // Drawn: this revision is on screen (as answered, or already settled by its polish).
    const drawn = store.get().selection.answer;
    if (!drawn || drawn.id !== a.id || drawn.revision !== a.revision || a.revision === revisionBefore) return;
    const t = a.timing_ms;
    dispatch({
      type: 'selection/latency', pageMs: performance.now() - releasedAt, waitMs: sentAt - releasedAt,
      requestMs: answeredAt - sentAt, serverMs: t.total, flowMs: t.flow,
    });
  }

  /** @param {import('../protocol/wire.js').PixelRect} rect @param {number} releasedAt */
  async function startSelection(rect, releasedAt) {
    const snap = store.get().snapshot;
    if (!snap) return;
    dispatch({ type: 'selection/starting', snapshotId: snap.id, rect });
    const seq = store.get().selection.startSeq;
    const mode = store.get().selection.wantedMode;
    const run = (async () => {
      try {
        const sentAt = performance.now();
        const a = await api.startSelection(snap.id, mode ? { rect, mode } : { rect });
        const answeredAt = performance.now();
        dispatch({ type: 'selection/started', answer: a, startSeq: seq, polish: polishFor(a) });
        drawAnswer(a, releasedAt, 0, sentAt, answeredAt);
        log(`selection ${a.id} · ${a.mode} · ${a.area_px} px · ${Math.round(a.timing_ms.total)} ms`, 'ok');
      } catch (e) {
        if (store.get().selection.startSeq === seq) dispatch({ type: 'selection/failed', message: messageOf(e) });
        log(`selection: ${messageOf(e)}`, 'bad');
      } finally {
        dispatch({ type: 'selection/settled' });
      }
    })();
    starting = run;
    await run;
    if (starting === run) starting = null;
  }

  /**
   * Sends one operation; its change shows at once (the mirror), its answer when it arrives.
   * A 409 "superseded" answer is expected when the operator is faster than the segmenter: the
   * newer request's answer includes this change, so it is dropped quietly.
   * @param {SelectionOp} op @param {number} releasedAt
   */
  async function sendSelectionOp(op, releasedAt) {
    if (starting) await starting;
    const sel = store.get().selection;
    const id = sel.id;
    if (!id) return;
    if (op.op === 'undo' && sel.cursor === 0) return;
    if (op.op === 'redo' && sel.cursor + 1 >= sel.history.length) return;
    if (op.op === 'clear' && !currentDoc(sel)?.strokes.length) return;
    const before = sel.answer?.revision ?? 0;
    dispatch({ type: 'selection/sent', op });
    try {
      const sentAt = performance.now();
      const a = op.op === 'stroke' ? await api.addStroke(id, op.stroke)
        : op.op === 'mode' ? await api.setSelectionMode(id, op.mode)
          : await api.editSelection(id, op.op);
      const answeredAt = performance.now();
      dispatch({ type: 'selection/answer', answer: a, polish: polishFor(a) });
      drawAnswer(a, releasedAt, before, sentAt, answeredAt);
    } catch (e) {
      const stale = e instanceof ApiError && e.status === 409;
      if (!stale) {
        dispatch({ type: 'selection/failed', message: messageOf(e) });
        log(`selection ${op.op}: ${messageOf(e)}`, 'bad');
      }
    } finally {
      dispatch({ type: 'selection/settled' });
    }
    // Requests can overtake each other on the way, or one may have been refused: when all are
    // answered and the page's copy disagrees with the server's, take the server's.
    const now = store.get().selection;
    if (now.id === id && needsResync(now)) {
      try {
        dispatch({ type: 'selection/answer', answer: await api.selection(id), resync: true });
      } catch (e) {
        log(`selection: ${messageOf(e)}`, 'bad');
      }
    }
  }

  /** @param {SegmentationMode} mode */
  function setSelectionMode(mode) {
    const sel = store.get().selection;
    if (!sel.id) return dispatch({ type: 'selection/wanted-mode', mode });
    if (currentDoc(sel)?.mode !== mode) void sendSelectionOp({ op: 'mode', mode }, performance.now());
  }

  /** @param {number} brushPx */
  const setBrush = (brushPx) => dispatch({ type: 'selection/brush', brushPx });

  return {
    /** SSE "selection_polished". @param {SelectionAnswer} p */
    onPolished(p) {
      if (polishIsEarly(store.get().selection, p)) {
        earlyPolish = p;
      } else {
        dispatch({ type: 'selection/polished', answer: p });
      }
    },
    startSelection,
    sendSelectionOp,
    setSelectionMode,
    /** A stroke released on the snapshot. @param {import('../protocol/wire.js').Stroke} stroke @param {number} releasedAt */
    stroke: (stroke, releasedAt) => sendSelectionOp({ op: 'stroke', stroke }, releasedAt),
    /** Undo, redo, clear (buttons and keys). @param {'undo' | 'redo' | 'clear'} op */
    edit: (op) => sendSelectionOp({ op }, performance.now()),
    /** M: the next cues (RGB, range, RGB+D). */
    cycleMode() {
      const m = shownMode(store.get().selection) ?? 'color+range';
      setSelectionMode(MODES[(MODES.indexOf(m) + 1) % MODES.length]);
    },
    /** The tool buttons. @param {SelectionTool} tool */
    setTool: (tool) => dispatch({ type: 'selection/tool', tool }),
    /** N, F, B: the tool, and the selection layer back (the facet layer would hide it). @param {SelectionTool} tool */
    useTool(tool) {
      if (store.get().facets.on) dispatch({ type: 'facets/show', on: false });
      dispatch({ type: 'selection/tool', tool });
    },
    setBrush,
    /** [ / ]: the brush by `stepPx`. @param {number} stepPx */
    stepBrush: (stepPx) => setBrush(store.get().selection.brushPx + stepPx),
    /** V: the mask overlay on / off. */
    toggleOverlay: () => dispatch({ type: 'selection/overlay', overlay: !store.get().selection.overlay }),
  };
}
