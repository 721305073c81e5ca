// @ts-check
/**
 * @file The Fetch panel's controls (issue 14; paper 002): Segment table and what it found (the
 * table's height, eq. (2)'s neck angle, eq. (1)'s strategy, the rows), the operator's choice
 * as the paper has it (Front row / Back row, then an object of that row: a button per object
 * besides the clicks on the table image), the target's words, the front object blocking it,
 * the one to look behind for strategy 3, the strategy (auto / 1 / 2 / 3), Fetch, and the
 * fetch job's stages and outcome. Draws from AppState and reports clicks; never calls the API.
 */
import { behindOffered, blockerOf, effectiveStrategy, latestFetchJob, objectWords, objectsNamed, rowObjects, rowTitle } from '../state/fetch.js';
import { isTerminal, jobSucceeded, jobsAhead, outcomeLine, progressText } from '../state/robot.js';
import { byId, make, assign, setAttr } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../protocol/wire.js').TableRowName} TableRowName */
/** @typedef {import('../protocol/wire.js').FetchStrategy} FetchStrategy */
/** @typedef {import('../protocol/wire.js').TableDoc} TableDoc */

/**
 * @typedef {object} FetchPanelCallbacks
 * @property {() => void} onSegment
 * @property {(row: TableRowName) => void} onRow
 * @property {(id: number) => void} onObject  An object's button: like a click on it in the image.
 * @property {(id: number | null) => void} onBehind
 * @property {(strategy: FetchStrategy | null) => void} onStrategy
 * @property {() => void} onFetch
 * @property {() => void} onCancel
 */

/** Paper 002's strategies in a few words. */
const STRATEGY_TEXT = { 1: 'reach over and rotate', 2: 'remove the blocker first', 3: 'look behind the blocker' };

export class FetchPanel {
  /** @param {FetchPanelCallbacks} cb */
  constructor(cb) {
    this.cb = cb;
    this.root = byId('fetch-panel', HTMLElement);
    this.badge = byId('fetch-state', HTMLElement);
    this.segment = byId('table-btn', HTMLButtonElement);
    this.summary = byId('table-summary', HTMLElement);
    this.rowFront = byId('fetch-row-front', HTMLButtonElement);
    this.rowBack = byId('fetch-row-back', HTMLButtonElement);
    this.objects = byId('table-objects', HTMLElement);
    this.target = byId('fetch-target', HTMLElement);
    this.blockerRow = byId('fetch-blocker-row', HTMLElement);
    this.blocker = byId('fetch-blocker', HTMLElement);
    this.behindRow = byId('fetch-behind-row', HTMLElement);
    this.behind = byId('fetch-behind', HTMLSelectElement);
    this.strategy = byId('fetch-strategy', HTMLElement);
    this.strategyNote = byId('fetch-strategy-note', HTMLElement);
    this.note = byId('fetch-note', HTMLElement);
    this.fetchBtn = byId('fetch-btn', HTMLButtonElement);
    this.cancel = byId('fetch-cancel', HTMLButtonElement);
    this.job = byId('fetch-job', HTMLElement);
    this.jobTitle = byId('fetch-job-title', HTMLElement);
    this.bar = byId('fetch-job-bar', HTMLElement);
    this.barFill = byId('fetch-job-fill', HTMLElement);
    this.barText = byId('fetch-job-text', HTMLElement);
    this.outcome = byId('fetch-job-outcome', HTMLElement);
    this.error = byId('fetch-error', HTMLElement);
    /** @type {unknown[]} */
    this.drawnObjects = [];
    /** @type {unknown} */
    this.drawnBehind = null;
    this.segment.addEventListener('click', () => cb.onSegment());
    this.rowFront.addEventListener('click', () => cb.onRow('front'));
    this.rowBack.addEventListener('click', () => cb.onRow('back'));
    this.behind.addEventListener('change', () => cb.onBehind(this.behind.value ? Number(this.behind.value) : null));
    for (const b of this.strategy.querySelectorAll('button')) {
      b.addEventListener('click', () => {
        const v = b.dataset.strategy;
        cb.onStrategy(v === '1' || v === '2' || v === '3' ? /** @type {FetchStrategy} */ (Number(v)) : null);
      });
    }
    this.fetchBtn.addEventListener('click', () => cb.onFetch());
    this.cancel.addEventListener('click', () => cb.onCancel());
  }

  /** @param {AppState} s */
  render(s) {
    const f = s.fetch;
    const t = f.table;
    const r = s.robot;
    const job = latestFetchJob(r.jobs);
    const running = job !== null && !isTerminal(job.state);
    assign(this.root.dataset, 'table', t?.snapshot ?? '');
    assign(this.root.dataset, 'row', f.row ?? '');
    assign(this.root.dataset, 'target', f.target?.words ?? '');
    assign(this.badge.dataset, 'state', f.segmenting ? 'planning' : running && job ? job.state : t ? 'idle' : 'off');
    assign(this.badge, 'textContent', f.segmenting ? 'segmenting' : running && job ? job.state.replace('_', ' ') : t ? (t.table_found ? `${t.objects.length} objects` : 'no table') : 'no table');
    assign(this.segment, 'disabled', !s.snapshot || f.segmenting !== null);
    assign(this.segment, 'title', s.snapshot ? `Find the table and the objects on it, in rows, on ${s.snapshot.id}` : 'Take a snapshot first (Space)');
    assign(this.summary, 'textContent', summaryLine(t, s.snapshot?.id ?? null));
    assign(this.summary, 'title', t ? `${t.snapshot}: ${t.table_inliers} table points · ${Object.entries(t.timing_ms).map(([k, v]) => `${k} ${v.toFixed(0)} ms`).join(', ')}` : '');
    this.renderChoice(s);
    this.renderStrategy(s);
    const why = !r.available ? 'This server runs no robot jobs'
      : r.estop.engaged ? 'The e-stop is engaged: release it first (Ctrl Shift E)'
        : !f.target ? 'Choose a row, then the object to fetch' : '';
    assign(this.fetchBtn, 'disabled', why !== '' || f.submitting);
    assign(this.fetchBtn, 'title', why || `Fetch the ${f.target?.words}: the robot runs the strategy's stages (the E-STOP stops it)`);
    assign(this.cancel, 'hidden', !running);
    this.renderJob(s);
    assign(this.error, 'hidden', !f.error);
    assign(this.error, 'textContent', f.error ?? '');
  }

  /** Rows, the objects' buttons, the target and what blocks it, the behind choice. @param {AppState} s */
  renderChoice(s) {
    const f = s.fetch;
    const t = f.table;
    const has = t !== null && t.table_found;
    for (const [b, row] of /** @type {[HTMLButtonElement, TableRowName][]} */ ([[this.rowFront, 'front'], [this.rowBack, 'back']])) {
      setAttr(b, 'aria-checked', String(f.row === row));
      assign(b, 'disabled', !has || rowObjects(t, row).length === 0);
      assign(b, 'textContent', `${rowTitle(row)}${has ? ` (${rowObjects(t, row).length})` : ''}`);
    }
    this.renderObjects(s);
    assign(this.target.dataset, 'id', String(f.target?.id ?? ''));
    const same = f.target && t ? objectsNamed(t, f.target.words).length : 0;
    assign(this.target, 'textContent', !f.target ? (f.row ? `click an object of the ${f.row} row` : 'choose a row, then an object')
      : `${f.target.words}${f.target.id !== null ? ` · object ${f.target.id}` : ' · not in view'}${same > 1 ? ` · ${same} objects answer to these words` : ''}`);
    assign(this.target.dataset, 'ready', String(f.target !== null));
    const blocker = blockerOf(f);
    assign(this.blockerRow, 'hidden', !blocker);
    assign(this.blocker, 'textContent', blocker ? `${objectWords(blocker)} · object ${blocker.id}` : '');
    assign(this.blocker.dataset, 'id', String(blocker?.id ?? ''));
    // The front object to look behind: for strategy 3, whose target the camera does not see.
    assign(this.behindRow, 'hidden', !behindOffered(f));
    if (this.drawnBehind !== t) {
      this.drawnBehind = t;
      const opts = [make('option', '', '— none: the robot finds it —')];
      opts[0].value = '';
      for (const o of rowObjects(t, 'front')) {
        const op = make('option', '', `${o.id} ${objectWords(o)}`);
        op.value = String(o.id);
        opts.push(op);
      }
      this.behind.replaceChildren(...opts);
    }
    assign(this.behind, 'value', f.behind && f.behind.id !== null ? String(f.behind.id) : '');
    assign(this.note, 'hidden', !f.note);
    assign(this.note, 'textContent', f.note ?? '');
  }

  /** One button per object, by row (the keyboard's way to click them). @param {AppState} s */
  renderObjects(s) {
    const f = s.fetch;
    const t = f.table;
    const from = [t, f.row, f.target];
    if (from.every((v, i) => v === this.drawnObjects[i])) return;
    this.drawnObjects = from;
    if (!t || !t.table_found || t.objects.length === 0) {
      this.objects.replaceChildren(make('span', 'muted', t ? 'no objects on the table' : 'segment the table first'));
      return;
    }
    /** @type {HTMLElement[]} */
    const groups = [];
    for (const row of /** @type {TableRowName[]} */ (['front', 'back'])) {
      const list = rowObjects(t, row);
      if (list.length === 0) continue;
      const g = make('div', 'object-group');
      g.setAttribute('role', 'group');
      g.setAttribute('aria-label', rowTitle(row));
      assign(g.dataset, 'row', row);
      g.append(make('span', 'group-name', row));
      for (const o of list) {
        const b = make('button', '', `${o.id} ${o.color} ${o.kind}`);
        b.type = 'button';
        assign(b.dataset, 'object', String(o.id));
        assign(b.dataset, 'row', o.row);
        setAttr(b, 'aria-pressed', String(f.target?.id === o.id));
        assign(b, 'title', f.row && f.row !== o.row ? `In the ${o.row} row: choose ${rowTitle(o.row)} first` : f.row ? `Fetch the ${objectWords(o)}` : `Take the ${o.row} row`);
        b.classList.toggle('other-row', f.row !== null && f.row !== o.row);
        b.addEventListener('click', () => this.cb.onObject(o.id));
        g.append(b);
      }
      groups.push(g);
    }
    this.objects.replaceChildren(...groups);
  }

  /** @param {AppState} s */
  renderStrategy(s) {
    const f = s.fetch;
    const auto = f.table?.strategy ?? null;
    for (const b of this.strategy.querySelectorAll('button')) {
      const v = b.dataset.strategy ?? 'auto';
      setAttr(b, 'aria-checked', String(v === String(f.strategy ?? 'auto')));
      if (v === 'auto') assign(b, 'textContent', auto ? `auto (${auto})` : 'auto');
    }
    const k = effectiveStrategy(f);
    const h = f.table?.table_height_m;
    assign(this.strategyNote, 'textContent', k
      ? `${k}: ${STRATEGY_TEXT[k]}${f.strategy === null && h != null ? ` · eq. (1) at ${h.toFixed(2)} m` : ''}`
      : 'eq. (1) chooses on the table height');
  }

  /** The newest fetch job: its stage and progress, then its outcome. @param {AppState} s */
  renderJob(s) {
    const r = s.robot;
    const j = latestFetchJob(r.jobs);
    assign(this.job, 'hidden', j === null);
    assign(this.job.dataset, 'job', j?.id ?? '');
    assign(this.job.dataset, 'state', j?.state ?? '');
    if (!j) return;
    assign(this.jobTitle, 'textContent', `${j.id} · fetch ${j.fetch?.target ?? ''}${j.fetch?.behind ? ` behind ${j.fetch.behind}` : ''}${j.fetch?.strategy ? ` · strategy ${j.fetch.strategy}` : ''}`);
    const p = j.state === 'done' ? 1 : Math.min(1, Math.max(0, j.progress));
    assign(this.barFill.style, 'width', `${(100 * p).toFixed(1)}%`);
    assign(this.bar.dataset, 'state', j.state);
    assign(this.bar.dataset, 'progress', p.toFixed(3));
    assign(this.bar.dataset, 'stage', j.stage);
    assign(this.barText, 'textContent', progressText(j, jobsAhead(r, j)));
    const line = isTerminal(j.state) ? outcomeLine(j) : '';
    assign(this.outcome, 'hidden', !line);
    assign(this.outcome, 'textContent', line);
    assign(this.outcome.dataset, 'success', String(jobSucceeded(j)));
  }
}

/**
 * "table 0.80 m · neck 38.2° · eq. (1): strategy 2 · front 3, back 3 (split 1.05 m)".
 * @param {TableDoc | null} t @param {string | null} shown  The snapshot shown.
 */
function summaryLine(t, shown) {
  if (!t) return shown ? `Segment the table of ${shown} to fetch from it.` : 'Take a snapshot first.';
  if (!t.table_found) return `${t.snapshot}: no table found${t.reason ? ` · ${t.reason}` : ''}`;
  const parts = [];
  if (t.table_height_m !== null) parts.push(`table ${t.table_height_m.toFixed(2)} m`);
  if (t.neck_angle_rad !== null) parts.push(`neck ${((t.neck_angle_rad * 180) / Math.PI).toFixed(1)}°`);
  parts.push(t.strategy ? `eq. (1): strategy ${t.strategy}` : 'eq. (1): no strategy');
  const n = (/** @type {TableRowName} */ row) => t.objects.filter((o) => o.row === row).length;
  parts.push(`front ${n('front')}, back ${n('back')}${t.row_split_m !== null ? ` (split ${t.row_split_m.toFixed(2)} m)` : ''}`);
  if (shown && shown !== t.snapshot) parts.push(`of ${t.snapshot}, not the one shown`);
  return parts.join(' · ');
}
