// @ts-check
/**
 * @file What every controller module shares: the store, the API client, the activity log and
 * how errors are worded. app.js builds one and hands it to each controller.
 */
import { ApiError } from '../transport/http.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../state/update.js').Action} Action */
/** @typedef {import('../state/update.js').LogEntry} LogEntry */

/**
 * @typedef {object} Context
 * @property {import('../state/store.js').Store<AppState, Action>} store
 * @property {(a: Action) => void} dispatch
 * @property {import('../protocol/api.js').TandemApi} api
 * @property {(text: string, tone?: LogEntry['tone']) => void} log  Adds a line to the activity log.
 * @property {(message: string) => void} reportError  Status bar error and a log line.
 * @property {(message: string) => void} refuse  An action the page will not do: why, where the operator looks (status bar, log).
 */

/** The message of anything thrown. @param {unknown} e */
export const messageOf = (e) => (e instanceof ApiError || e instanceof Error ? e.message : String(e));

/** A server refusal in words: "estop engaged: release it first". @param {unknown} e */
export const refusal = (e) => (e instanceof ApiError && e.code ? `${e.code.replaceAll('_', ' ')}: ${e.message}` : messageOf(e));
