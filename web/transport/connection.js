// @ts-check
/**
 * @file The connection state of the event stream and its reconnect backoff. Pure: the
 * transport reports, the top bar (views/top_bar.js) describes.
 */

/**
 * @typedef {object} ConnectionState
 * @property {'connecting' | 'connected' | 'reconnecting' | 'offline' | 'unauthorized'} kind
 * @property {number} attempt       Failed attempts since the last success.
 * @property {number | null} retryAtMs  performance.now() of the next attempt, when reconnecting.
 */

/** @type {ConnectionState} */
export const INITIAL_CONNECTION = { kind: 'connecting', attempt: 0, retryAtMs: null };

/** Attempts after which the page reads as "offline" (it keeps retrying). */
export const OFFLINE_AFTER_ATTEMPTS = 4;

/**
 * Backoff before attempt `attempt` (1-based): 0.5 s doubling to 15 s, with up to 20 % jitter
 * so that many pages do not reconnect in step.
 * @param {number} attempt @param {number} [random01]
 */
export function backoffMs(attempt, random01 = Math.random()) {
  const base = Math.min(15000, 500 * 2 ** Math.max(0, attempt - 1));
  return Math.round(base * (1 + 0.2 * random01));
}
