// @ts-check
/**
 * @file The "Clear table" panel (paper 001, Fig. 9; issue 5, item 6): start the clearing task
 * (the robot repeats snapshot -> facets -> action until no facets remain), stop it, and see
 * each action's row (facet, action, object, status, time) as the server reports it.
 */
import { clearingRunning, clearingSummary } from '../state/clearing.js';
import { byId, make, assign } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../protocol/wire.js').ClearingRecord} ClearingRecord */

export class ClearingPanel {
  /** @param {{ onStart: () => void, onStop: () => void }} cb */
  constructor(cb) {
    this.root = byId('clearing-panel', HTMLElement);
    this.badge = byId('clearing-state', HTMLElement);
    this.start = byId('clearing-start', HTMLButtonElement);
    this.stop = byId('clearing-stop', HTMLButtonElement);
    this.summary = byId('clearing-summary', HTMLElement);
    this.rows = byId('clearing-rows', HTMLTableSectionElement);
    this.error = byId('clearing-error', HTMLElement);
    /** @type {unknown} */
    this.drawnActions = null;
    this.start.addEventListener('click', () => cb.onStart());
    this.stop.addEventListener('click', () => cb.onStop());
  }

  /** @param {AppState} s */
  render(s) {
    const c = s.clearing;
    const doc = c.doc;
    const running = clearingRunning(c);
    const state = doc?.state ?? 'idle';
    assign(this.root.dataset, 'state', state);
    assign(this.badge.dataset, 'state', state === 'running' ? 'running' : state === 'done' ? 'idle' : 'off');
    assign(this.badge, 'textContent', state);
    const off = !s.robot.available ? 'This server runs no robot jobs'
      : s.robot.estop.engaged ? 'The e-stop is engaged: release it first (Ctrl Shift E)' : '';
    assign(this.start, 'disabled', running || c.busy || off !== '');
    assign(this.start, 'title', off || 'Clear the table: the robot takes snapshots, finds facets and acts until none remain (Q)');
    assign(this.stop, 'disabled', !running || c.busy);
    const actions = doc?.actions ?? [];
    const sum = clearingSummary(actions);
    const left = doc && doc.remaining_facets >= 0 ? ` · ${doc.remaining_facets} facet${doc.remaining_facets === 1 ? '' : 's'} left` : '';
    const why = doc?.message && state !== 'running' ? ` · ${doc.message}` : '';
    assign(this.summary, 'textContent', doc && (doc.state !== 'idle' || actions.length)
      ? `${sum.count} action${sum.count === 1 ? '' : 's'} · ${sum.ok} succeeded${sum.count ? ` · mean ${sum.meanS.toFixed(1)} s` : ''}${left}${why}`
      : 'The robot clears the table by itself: snapshot, facets, the best action, again.');
    assign(this.summary, 'title', this.summary.textContent);
    assign(this.error, 'hidden', !c.error);
    assign(this.error, 'textContent', c.error ?? '');
    this.renderRows(actions);
  }

  /** @param {ClearingRecord[]} actions */
  renderRows(actions) {
    if (this.drawnActions === actions) return;
    this.drawnActions = actions;
    if (actions.length === 0) {
      const td = make('td', 'empty muted', 'Actions appear here as the robot clears the table.');
      td.colSpan = 6;
      const tr = make('tr');
      tr.append(td);
      this.rows.replaceChildren(tr);
      return;
    }
    this.rows.replaceChildren(...[...actions].reverse().map((a) => {
      const tr = make('tr');
      assign(tr.dataset, 'n', String(a.n));
      assign(tr.dataset, 'status', a.status);
      const cells = [String(a.n), `${a.facet}`, a.action, (a.object || '—').replaceAll('_', ' '), a.status.replaceAll('_', ' '), `${a.time_s.toFixed(1)} s`];
      tr.append(...cells.map((t, i) => make('td', i === 4 ? 'st-cell' : i === 0 || i === 5 ? 'mono' : '', t)));
      assign(tr, 'title', `${a.facets_id} facet ${a.facet}${a.job_id ? ` · ${a.job_id}` : ''}${a.reason ? ` · ${a.reason}` : ''}`);
      return tr;
    }));
  }
}
