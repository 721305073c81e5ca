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
 *   | { type: 'clearing/failed', message: string }} ClearingAction
 */

/**
 * Whether `next` may replace `prev`: an answer to our own start (`fresh`) always does; else a
 * running doc with fewer actions than the one shown is an older copy.
 * @param {ClearingDoc | null} prev @param {ClearingDoc} next @param {boolean} fresh
 */
export function isNewerClearing(prev, next, fresh) {
  if (!prev || fresh) return true;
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
  }
}

/** True while the task runs. @param {ClearingState} s */
export const clearingRunning = (s) => s.doc?.state === 'running';

/**
 * Totals of the actions so far: how many, how many succeeded, the mean time per action (s).
 * @param {ClearingRecord[]} actions
 */
export function clearingSummary(actions) {
  const ok = actions.filter((x) => x.status === 'success').length;
  const mean = actions.length ? actions.reduce((t, x) => t + x.time_s, 0) / actions.length : 0;
  return { count: actions.length, ok, meanS: mean };
}
