// The page's selection state (web/state/selection.js) without a browser: the history mirror,
// late and superseded answers, the resync after a disagreement, the background fit arriving
// for its revision, and the percentile.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  INITIAL_SELECTION, canRedo, canUndo, currentDoc, fitPending, needsResync, percentile, polishIsEarly, reduceSelection as reduce,
} from '../../web/state/selection.js';

const RECT = { x: 10, y: 10, width: 50, height: 40 };
const STROKE = /** @type {const} */ ({ label: 'fg', radius_px: 2, points: [[20, 20], [30, 22]] });

/** A server answer with the given fields. @param {object} fields @returns {any} */
const answer = (fields) => ({
  id: 'sel-1', snapshot_id: 'snap-1', revision: 1, operation: 'start', rect: RECT, mode: 'color+range',
  stroke_count: 0, can_undo: false, can_redo: false, status: 'ok', area_px: 900, bbox: null, outline: [],
  outline_truncated: false, mask_url: '/api/v1/selections/sel-1/mask.png', refined: false, iterations: 1,
  from_history: false, timing_ms: {}, fit: null, ...fields,
});

function started() {
  let s = reduce(INITIAL_SELECTION, { type: 'selection/starting', snapshotId: 'snap-1', rect: RECT });
  s = reduce(s, { type: 'selection/started', answer: answer({ strokes: [] }), startSeq: s.startSeq });
  return reduce(s, { type: 'selection/settled' });
}

test('a start answer opens the selection and switches to the object brush', () => {
  const s = started();
  assert.equal(s.id, 'sel-1');
  assert.equal(s.tool, 'fg');
  assert.equal(s.answer?.revision, 1);
  assert.equal(s.inFlight, 0);
  assert.deepEqual(currentDoc(s), { strokes: [], mode: 'color+range' });
});

test('the answer to an older rectangle is ignored', () => {
  let s = reduce(INITIAL_SELECTION, { type: 'selection/starting', snapshotId: 'snap-1', rect: RECT });
  const first = s.startSeq;
  s = reduce(s, { type: 'selection/starting', snapshotId: 'snap-1', rect: { ...RECT, x: 100 } });
  const after = reduce(s, { type: 'selection/started', answer: answer({ strokes: [] }), startSeq: first });
  assert.equal(after, s);
});

test('strokes show when sent; late and older answers never replace a newer one', () => {
  let s = started();
  s = reduce(s, { type: 'selection/sent', op: { op: 'stroke', stroke: STROKE } });
  s = reduce(s, { type: 'selection/sent', op: { op: 'stroke', stroke: { ...STROKE, label: 'bg' } } });
  assert.equal(currentDoc(s)?.strokes.length, 2);
  assert.ok(canUndo(s) && !canRedo(s));
  s = reduce(s, { type: 'selection/answer', answer: answer({ revision: 3, operation: 'stroke', stroke_count: 2, can_undo: true }) });
  const newest = s;
  assert.equal(reduce(s, { type: 'selection/answer', answer: answer({ revision: 2, operation: 'stroke', stroke_count: 1, can_undo: true }) }), newest);
  assert.equal(reduce(s, { type: 'selection/answer', answer: answer({ id: 'sel-0', revision: 9 }) }), newest);
});

test('undo and redo move through the mirror as the server does', () => {
  let s = started();
  s = reduce(s, { type: 'selection/sent', op: { op: 'stroke', stroke: STROKE } });
  s = reduce(s, { type: 'selection/sent', op: { op: 'undo' } });
  assert.equal(currentDoc(s)?.strokes.length, 0);
  assert.ok(!canUndo(s) && canRedo(s));
  s = reduce(s, { type: 'selection/sent', op: { op: 'redo' } });
  assert.equal(currentDoc(s)?.strokes.length, 1);
  s = reduce(s, { type: 'selection/sent', op: { op: 'mode', mode: 'color' } });
  s = reduce(s, { type: 'selection/sent', op: { op: 'clear' } });
  assert.deepEqual(currentDoc(s), { strokes: [], mode: 'color' });
  assert.equal(s.history.length, 4);
  // A new document after an undo drops the redo tail.
  s = reduce(s, { type: 'selection/sent', op: { op: 'undo' } });
  s = reduce(s, { type: 'selection/sent', op: { op: 'stroke', stroke: STROKE } });
  assert.ok(!canRedo(s));
  assert.equal(s.history.length, 4);
});

test('a disagreement with the server is detected when idle and the resync takes its document', () => {
  let s = started();
  s = reduce(s, { type: 'selection/sent', op: { op: 'stroke', stroke: STROKE } });
  assert.equal(needsResync(s), false, 'still in flight');
  s = reduce(s, { type: 'selection/settled' });
  // The server answered without the stroke (e.g. it was refused).
  s = reduce(s, { type: 'selection/answer', answer: answer({ revision: 2, operation: 'clear', stroke_count: 0, can_undo: true }) });
  assert.equal(needsResync(s), true);
  s = reduce(s, { type: 'selection/answer', answer: answer({ revision: 2, stroke_count: 0, can_undo: false, can_redo: true, strokes: [] }), resync: true });
  assert.equal(currentDoc(s)?.strokes.length, 0);
  assert.ok(!canUndo(s) && canRedo(s));
  assert.equal(needsResync(s), false);
});

test('brush radius is clamped and percentile uses the nearest rank', () => {
  assert.equal(reduce(INITIAL_SELECTION, { type: 'selection/brush', brushPx: 500 }).brushPx, 60);
  assert.equal(reduce(INITIAL_SELECTION, { type: 'selection/brush', brushPx: -3 }).brushPx, 1);
  assert.equal(percentile([5, 1, 3, 2, 4], 95), 5);
  assert.equal(percentile(Array.from({ length: 20 }, (_, i) => i + 1), 95), 19);
  assert.ok(Number.isNaN(percentile([], 95)));
});

const PENDING = /** @type {const} */ ({ status: 'pending' });
/** A finished fit event. @param {number} revision @param {string} [id] @returns {any} */
const fitEvent = (revision, id = 'sel-1') => ({
  id, snapshot_id: 'snap-1', revision,
  fit: { status: 'ok', model: 'soup_can', X_WO: { xyz: [0, 0, 0], quat_wxyz: [1, 0, 0, 0] }, fitness: 0.9, grasps: [], fit_ms: 420 },
});

test('a pending fit is filled in by the event for its revision; older and other events are ignored', () => {
  let s = started();
  s = reduce(s, { type: 'selection/answer', answer: answer({ revision: 2, operation: 'stroke', stroke_count: 1, can_undo: true, fit: PENDING, timing_ms: { fit: 0, total: 30 } }) });
  assert.ok(fitPending(s));
  const pending = s;
  assert.equal(reduce(s, { type: 'selection/fit', event: fitEvent(1) }), pending, 'an older revision');
  assert.equal(reduce(s, { type: 'selection/fit', event: fitEvent(2, 'sel-0') }), pending, 'another selection');
  s = reduce(s, { type: 'selection/fit', event: fitEvent(2) });
  assert.ok(!fitPending(s));
  assert.equal(s.answer?.fit?.status, 'ok');
  assert.equal(s.answer?.timing_ms.fit, 420);
  assert.equal(s.answer?.timing_ms.total, 30, 'the fit is not part of the answer time');
  assert.equal(s.answer?.revision, 2);
});

test('a fit that overtakes its answer waits for it; a newer answer drops an older early fit', () => {
  let s = started();
  s = reduce(s, { type: 'selection/fit', event: fitEvent(2) });
  assert.equal(s.answer?.revision, 1);
  s = reduce(s, { type: 'selection/answer', answer: answer({ revision: 2, stroke_count: 1, can_undo: true, fit: PENDING, timing_ms: {} }) });
  assert.equal(s.answer?.fit?.status, 'ok');
  assert.equal(s.earlyFit, null);
  s = reduce(s, { type: 'selection/fit', event: fitEvent(3) });
  s = reduce(s, { type: 'selection/answer', answer: answer({ revision: 4, stroke_count: 2, can_undo: true, fit: PENDING, timing_ms: {} }) });
  assert.ok(fitPending(s));
  assert.equal(s.earlyFit, null);
});

test('a polishing answer is replaced by its revision\'s polish; older, other and unasked polishes are ignored', () => {
  let s = started();
  s = reduce(s, { type: 'selection/answer', answer: answer({ revision: 2, operation: 'stroke', stroke_count: 1, can_undo: true, fit: PENDING, polishing: true, area_px: 900 }) });
  const fast = s;
  assert.equal(reduce(s, { type: 'selection/polished', answer: answer({ revision: 1, polished: true, area_px: 1 }) }), fast, 'an older revision');
  assert.equal(reduce(s, { type: 'selection/polished', answer: answer({ id: 'sel-0', revision: 2, polished: true }) }), fast, 'another selection');
  s = reduce(s, { type: 'selection/polished', answer: answer({ revision: 2, operation: 'stroke', stroke_count: 1, can_undo: true, fit: PENDING, polished: true, area_px: 850 }) });
  assert.equal(s.answer?.area_px, 850);
  assert.equal(s.answer?.polished, true);
  assert.equal(s.answer?.polishing, false);
  assert.ok(fitPending(s), 'the fit of the polished mask is still to come');
  assert.equal(reduce(s, { type: 'selection/polished', answer: answer({ revision: 2, polished: true, area_px: 3 }) }), s, 'polished once');
  // An answer that polishes nothing (from the history) keeps its mask.
  const undone = reduce(s, { type: 'selection/answer', answer: answer({ revision: 3, from_history: true, fit: PENDING }) });
  assert.equal(reduce(undone, { type: 'selection/polished', answer: answer({ revision: 3, polished: true, area_px: 3 }) }), undone);
});

test('a polish that overtakes its answer comes with it and keeps a fit that came first', () => {
  let s = started();
  const p = answer({ revision: 2, stroke_count: 1, can_undo: true, fit: PENDING, polished: true, area_px: 850 });
  assert.ok(polishIsEarly(s, p), 'its answer is not drawn yet');
  assert.equal(reduce(s, { type: 'selection/polished', answer: p }), s, 'not applied to an older answer');
  s = reduce(s, { type: 'selection/fit', event: fitEvent(2) });
  s = reduce(s, { type: 'selection/answer', answer: answer({ revision: 2, stroke_count: 1, can_undo: true, fit: PENDING, polishing: true, area_px: 900 }), polish: p });
  assert.equal(s.answer?.area_px, 850);
  assert.equal(s.answer?.polishing, false);
  assert.equal(s.answer?.fit?.status, 'ok');
  assert.ok(!polishIsEarly(s, p), 'drawn now');
  assert.ok(!polishIsEarly(s, answer({ id: 'sel-0', revision: 5 })), 'another selection');
});
