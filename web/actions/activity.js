// @ts-check
/**
 * @file The activity log, kept by the server (issue 9, item 8): each line the page logs is
 * shown at once and sent to POST /api/v1/activity (batched, one request in flight), and a
 * reload reads the last lines back from GET /api/v1/activity, so the log survives it. A
 * server without the route (404) just keeps the log in the page.
 */
import { LOG_LIMIT } from '../state/update.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../state/update.js').Action} Action */
/** @typedef {import('../state/update.js').LogEntry} LogEntry */

/** Lines sent in one request at most. */
const BATCH = 50;

/**
 * @param {import('../state/store.js').Store<AppState, Action>} store
 * @param {import('../protocol/api.js').TandemApi} api
 */
export function createActivityLog(store, api) {
  /** @type {LogEntry[]} */
  let unsent = [];
  let sending = false;
  let available = true;

  async function flush() {
    if (sending || !available) return;
    sending = true;
    try {
      while (unsent.length && available) {
        const batch = unsent.slice(0, BATCH);
        try {
          await api.addActivity(batch);
          unsent = unsent.slice(batch.length);
        } catch (e) {
          // 404: an older server; anything else: try again with the next line.
          if (/** @type {{ status?: number }} */ (e).status === 404) available = false;
          break;
        }
      }
    } finally {
      sending = false;
    }
  }

  return {
    /** Adds a line to the activity log. @param {string} text @param {LogEntry['tone']} [tone] */
    log(text, tone = 'info') {
      /** @type {LogEntry} */
      const entry = { time_ms: Date.now(), text, tone };
      store.dispatch({ type: 'log', entry });
      unsent.push(entry);
      void flush();
    },
    /** Reads the server's last lines (on connect) and shows them before this page's own. */
    async load() {
      try {
        const got = await api.activity(LOG_LIMIT);
        store.dispatch({ type: 'log/loaded', entries: got.entries });
        void flush();
      } catch (e) {
        if (/** @type {{ status?: number }} */ (e).status === 404) available = false;
      }
    },
  };
}
