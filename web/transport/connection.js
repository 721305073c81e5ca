// @ts-check
/**
 * @file The connection state machine of the event stream and how it reads to an operator.
 * Pure functions: the transport reports, the views describe.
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

/**
 * The dot color and words for the top bar.
 * @param {ConnectionState} c @param {number} nowMs
 * @returns {{ tone: 'ok' | 'warn' | 'bad', text: string }}
 */
export function describeConnection(c, nowMs) {
  switch (c.kind) {
    case 'connected': return { tone: 'ok', text: 'connected' };
    case 'connecting': return { tone: 'warn', text: 'connecting…' };
    case 'unauthorized': return { tone: 'bad', text: 'no access: open the URL printed by tandem serve' };
    case 'reconnecting':
    case 'offline': {
      const s = c.retryAtMs === null ? 0 : Math.max(0, Math.ceil((c.retryAtMs - nowMs) / 1000));
      const prefix = c.kind === 'offline' ? 'offline' : 'reconnecting';
      return { tone: c.kind === 'offline' ? 'bad' : 'warn', text: s > 0 ? `${prefix} · retry in ${s}s` : `${prefix}…` };
    }
  }
}
