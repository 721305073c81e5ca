// @ts-check
/**
 * @file What the page shows when it has no access (issue 9, item 8): opened without the
 * token, or with one the server rejects. Instead of broken images and buttons that do
 * nothing, it says what to do; `body[data-access]` hides the workspace meanwhile.
 */
import { byId, assign } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */

export class AccessNotice {
  constructor() {
    this.root = byId('access', HTMLElement);
  }

  /** @param {AppState} s */
  render(s) {
    const denied = s.connection.kind === 'unauthorized';
    const state = denied ? 'denied' : s.connection.kind === 'connected' ? 'ok' : 'pending';
    if (document.body.dataset.access !== state) assign(document.body.dataset, 'access', state);
    assign(this.root, 'hidden', !denied);
  }
}
