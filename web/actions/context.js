// @ts-check
/**
 * @file What every action module shares: the store, the API client, the activity log and
 * how errors are worded. app.js builds one (createContext) and hands it to each module.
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
 * @property {(url: string) => Promise<Blob>} fetchBlob  A binary file of the API (image, cloud), with the page's token.
 * @property {(text: string, tone?: LogEntry['tone']) => void} log  Adds a line to the activity log.
 * @property {(message: string) => void} reportError  Status bar error and a log line.
 * @property {(message: string) => void} refuse  An action the page will not do: why, where the operator looks (status bar, log).
 */

/**
 * @param {Context['store']} store @param {Context['api']} api
 * @param {Context['log']} log  The activity log's (actions/activity.js).
 * @returns {Context}
 */
export function createContext(store, api, log) {
  const { dispatch } = store;
  return {
    store,
    dispatch,
    api,
    fetchBlob: (url) => api.http.blob(url),
    log,
    reportError(message) {
      dispatch({ type: 'error', message });
      log(message, 'bad');
    },
    refuse(message) {
      dispatch({ type: 'error', message });
      log(message, 'warn');
    },
  };
}

/** The message of anything thrown. @param {unknown} e */
export const messageOf = (e) => (e instanceof ApiError || e instanceof Error ? e.message : String(e));

/** A server refusal in words: "estop engaged: release it first". @param {unknown} e */
export const refusal = (e) => (e instanceof ApiError && e.code ? `${e.code.replaceAll('_', ' ')}: ${e.message}` : messageOf(e));
