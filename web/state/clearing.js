// @ts-check
/**
 * @file The clearing task as the page knows it (paper 001, Fig. 9; issue 5, item 6): the
 * server repeats snapshot -> facets -> action until no facets remain and reports each action.
 * Docs arrive whole (POST and GET answers, SSE "clearing"); a late copy of a running task
 * never takes actions back. Pure functions, no DOM, no network.
 */

/** @typedef {import('../protocol/wire.js').ClearingDoc} ClearingDoc */
/** @typedef {import('../protocol/wire.js').ClearingRecord} ClearingRecord */

/**
 * @typedef {object} ClearingState
 * @property {ClearingDoc | null} doc  The server's newest doc (null before the first).
 * @property {boolean} busy  A start or stop request is in flight.
 * @property {string | null} error  The last refusal, cleared by the next success.
 */

/** @type {ClearingState} */
export const INITIAL_CLEARING = { doc: null, busy: false, error: null };

/**
 * @typedef {{ type: 'clearing/doc', doc: ClearingDoc, fresh?: boolean }
 *   | { type: 'clearing/busy' }
 *   | { type: 'clearing/failed', message: string }
 *   | { type: 'clearing/estop-released' }} ClearingAction
 */

/**
 * Whether `next` may replace `prev`. The server numbers its docs (`seq` grows with every
 * change, a new run included), so an answer that crossed a newer event on the way (a Stop's
 * answer saying "stopping" after the event saying "stopped") never takes the panel back.
 * Without numbers: an answer to our own start (`fresh`) always does, and a running doc with
 * fewer actions than the one shown is an older copy.
 * @param {ClearingDoc | null} prev @param {ClearingDoc} next @param {boolean} fresh
 */
export function isNewerClearing(prev, next, fresh) {
  if (!prev) return true;
  if (typeof prev.seq === 'number' && typeof next.seq === 'number') return next.seq >= prev.seq;
  if (fresh) return true;
  if (prev.state === 'running' && next.state === 'running') return next.actions.length >= prev.actions.length;
  if (prev.state !== 'running' && next.state === 'running') return next.actions.length === 0 || next.actions.length >= prev.actions.length;
  return true;
}

/** @param {ClearingState} s @param {ClearingAction} a @returns {ClearingState} */
export function reduceClearing(s, a) {
  switch (a.type) {
    case 'clearing/doc': {
      const fresh = a.fresh === true;
      const doc = isNewerClearing(s.doc, a.doc, fresh) ? a.doc : s.doc;
      return { ...s, doc, busy: fresh ? false : s.busy, error: fresh ? null : s.error };
    }
    case 'clearing/busy': return { ...s, busy: true, error: null };
    case 'clearing/failed': return { ...s, busy: false, error: a.message };
    case 'clearing/estop-released': return s.error ? { ...s, error: null } : s;
  }
}

/** True while the task runs (and until a stop has taken effect). @param {ClearingState} s */
export const clearingRunning = (s) => s.doc?.state === 'running' || s.doc?.state === 'stopping';

/**
 * Totals of the actions so far: how many, how many succeeded, the mean time per action (s).
 * @param {ClearingRecord[]} actions
 */
export function clearingSummary(actions) {
  const ok = actions.filter((x) => x.status === 'success').length;
  const mean = actions.length ? actions.reduce((t, x) => t + x.time_s, 0) / actions.length : 0;
  return { count: actions.length, ok, meanS: mean };
}
