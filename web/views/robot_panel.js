// @ts-check
/**
 * @file The Robot panel (issue 4, item 7): the selected object and its grasps, the place
 * target, the Pick button, the featured job (planning…, the preview with Confirm / Cancel,
 * the progress bar, the outcome) and the list of jobs, each with its progress and outcome.
 * Draws from AppState and reports clicks; never calls the API.
 */
import { focusJob, isTerminal, jobSucceeded, jobTitle, jobsAhead, outcomeLine, pathLengthM, progressText } from '../state/robot.js';
import { byId, make, assign, setAttr } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../protocol/wire.js').Job} Job */
/** @typedef {import('../protocol/wire.js').FittedModel} FittedModel */

/**
 * @typedef {object} RobotPanelCallbacks
 * @property {() => void} onPick
 * @property {(id: string) => void} onConfirm
 * @property {(id: string) => void} onCancel
 * @property {(grasp: number | null) => void} onGrasp
 * @property {() => void} onChoosePlace
 * @property {() => void} onClearPlace
 * @property {() => void} onHome  Recovery: home the arm.
 * @property {(open: boolean) => void} onGripper  Recovery: open / close the gripper.
 * @property {() => void} onJog  Recovery: open / close the joint jog dialog.
 */

/** Grasp chips shown before "+N more" (the rest by G or by expanding). */
const GRASP_CHIPS = 8;

/** @type {Record<Job['state'], string>} */
const STATE_TEXT = {
  queued: 'queued: waits for the robot',
  planning: 'planning…',
  awaiting_confirmation: 'plan ready: confirm to run',
  running: 'running',
  done: 'done',
  failed: 'failed',
  cancelled: 'cancelled',
};

/** The fit of the drawn selection when it is usable for a pick. @param {AppState} s @returns {FittedModel | null} */
export function pickableFit(s) {
  const fit = s.selection.answer?.fit;
  return fit && fit.status === 'ok' ? fit : null;
}

export class RobotPanel {
  /** @param {RobotPanelCallbacks} cb */
  constructor(cb) {
    this.cb = cb;
    this.root = byId('robot-panel', HTMLElement);
    this.badge = byId('robot-state', HTMLElement);
    this.pick = byId('pick-btn', HTMLButtonElement);
    this.target = byId('robot-target', HTMLElement);
    this.grasps = byId('grasp-list', HTMLElement);
    this.placeBtn = byId('place-btn', HTMLButtonElement);
    this.placeOut = byId('place-out', HTMLElement);
    this.placeClear = byId('place-clear', HTMLButtonElement);
    this.card = byId('job-card', HTMLElement);
    this.cardTitle = byId('job-title', HTMLElement);
    this.cardState = byId('job-state', HTMLElement);
    this.preview = byId('job-preview', HTMLElement);
    this.bar = byId('job-bar', HTMLElement);
    this.barFill = byId('job-bar-fill', HTMLElement);
    this.barText = byId('job-bar-text', HTMLElement);
    this.outcome = byId('job-outcome', HTMLElement);
    this.confirm = byId('job-confirm', HTMLButtonElement);
    this.cancel = byId('job-cancel', HTMLButtonElement);
    this.error = byId('robot-error', HTMLElement);
    this.list = byId('job-list', HTMLOListElement);
    this.home = byId('home-btn', HTMLButtonElement);
    this.open = byId('gripper-open-btn', HTMLButtonElement);
    this.close = byId('gripper-close-btn', HTMLButtonElement);
    this.jog = byId('jog-btn', HTMLButtonElement);
    this.home.addEventListener('click', () => cb.onHome());
    this.open.addEventListener('click', () => cb.onGripper(true));
    this.close.addEventListener('click', () => cb.onGripper(false));
    this.jog.addEventListener('click', () => cb.onJog());
    /** All grasp chips shown (after "+N more"). */
    this.allGrasps = false;
    this.count = byId('jobs-count', HTMLElement);
    /** @type {unknown[]} */
    this.drawnGrasps = [];
    /** @type {unknown} */
    this.drawnJobs = null;
    this.pick.addEventListener('click', () => cb.onPick());
    this.placeBtn.addEventListener('click', () => cb.onChoosePlace());
    this.placeClear.addEventListener('click', () => cb.onClearPlace());
    this.confirm.addEventListener('click', () => { if (this.root.dataset.job) cb.onConfirm(this.root.dataset.job); });
    this.cancel.addEventListener('click', () => { if (this.root.dataset.job) cb.onCancel(this.root.dataset.job); });
  }

  /** @param {AppState} s */
  render(s) {
    const r = s.robot;
    const fit = pickableFit(s);
    assign(this.root.dataset, 'available', String(r.available));
    const focus = focusJob(r);
    const busy = focus !== null && !isTerminal(focus.state);
    assign(this.badge.dataset, 'state', r.estop.engaged ? 'estop' : !r.available ? 'off' : busy ? focus.state : 'idle');
    assign(this.badge, 'textContent', r.estop.engaged ? 'E-STOP' : !r.available ? 'no robot' : busy ? focus.state.replace('_', ' ') : 'idle');
    assign(this.pick, 'disabled', !r.available || !fit || r.submitting || r.estop.engaged);
    assign(this.pick, 'title', !r.available ? 'This server runs no robot jobs'
      : r.estop.engaged ? 'The e-stop is engaged: release it first (Ctrl Shift E)'
        : !fit ? 'Select an object on the snapshot and wait for its fit'
          : 'Pick the selected object: plan, preview, then confirm (P)');
    this.renderTarget(s, fit);
    this.renderGrasps(fit, r.grasp);
    this.renderPlace(s);
    this.renderCard(focus, focus ? jobsAhead(r, focus) : 0);
    this.renderRecovery(s);
    assign(this.error, 'hidden', !r.error);
    assign(this.error, 'textContent', r.error ?? '');
    this.renderList(r);
  }

  /** @param {AppState} s @param {FittedModel | null} fit */
  renderTarget(s, fit) {
    const a = s.selection.answer;
    if (!s.robot.available) {
      assign(this.target, 'textContent', 'This server runs no robot jobs.');
    } else if (fit) {
      assign(this.target, 'textContent', `${fit.model.replaceAll('_', ' ')} · fit ${fit.fitness.toFixed(2)} · ${a?.id ?? ''}`);
    } else if (a?.fit?.status === 'pending') {
      assign(this.target, 'textContent', 'fitting the selected object…');
    } else if (a?.fit && a.fit.status !== 'ok') {
      // The server says why: a mask that is too small, or a clean mask of an object the
      // database has no model of (then refining does not help).
      const why = a.fit.message ? `: ${a.fit.message}` : '';
      assign(this.target, 'textContent', a.fit.status === 'error' ? `the fit failed${why}` : `no model fits the selection${why}`);
      assign(this.target, 'title', this.target.textContent);
    } else if (a) {
      assign(this.target, 'textContent', 'the selection has no 3D points to fit: draw the rectangle again');
    } else {
      assign(this.target, 'textContent', 'Select an object on the snapshot (drag a rectangle).');
    }
    assign(this.target.dataset, 'ready', String(fit !== null));
  }

  /** @param {FittedModel | null} fit @param {number | null} chosen */
  renderGrasps(fit, chosen) {
    if (this.drawnGrasps[0] === fit && this.drawnGrasps[1] === chosen) return;
    this.drawnGrasps = [fit, chosen];
    const items = [{ index: /** @type {number | null} */ (null), text: 'auto', title: 'The server picks the best reachable grasp' }];
    const all = fit?.grasps ?? [];
    // The chosen one always shows, even past the first GRASP_CHIPS.
    const shown = this.allGrasps || all.length <= GRASP_CHIPS + 1 ? all.length : GRASP_CHIPS;
    all.forEach((g, i) => {
      if (i >= shown && i !== chosen) return;
      const kind = g.kind ? `${g.kind} ` : '';
      items.push({
        index: i, text: `${i + 1} ${kind}${g.score.toFixed(2)}`,
        title: `Grasp ${i + 1}${g.kind ? ` (${g.kind})` : ''}: score ${g.score.toFixed(3)}, opening ${(100 * g.width_m).toFixed(1)} cm, approach ${approachWord(g.approach)}`,
      });
    });
    const chips = items.map((it) => {
      const b = make('button', '', it.text);
      b.type = 'button';
      b.setAttribute('role', 'radio');
      setAttr(b, 'aria-checked', String(it.index === chosen));
      assign(b.dataset, 'grasp', it.index === null ? 'auto' : String(it.index));
      assign(b, 'title', it.title);
      assign(b, 'disabled', !fit);
      b.addEventListener('click', () => this.cb.onGrasp(it.index));
      return b;
    });
    if (shown < all.length) {
      const more = make('button', 'more', `+${all.length - shown} more`);
      more.type = 'button';
      assign(more, 'title', 'Show every grasp (G steps through all of them)');
      more.addEventListener('click', () => {
        this.allGrasps = true;
        this.drawnGrasps = [];
        this.renderGrasps(fit, chosen);
      });
      chips.push(more);
    }
    this.grasps.replaceChildren(...chips);
  }

  /** Home arm, gripper and jog: offered while the robot stands still and the e-stop is released. @param {AppState} s */
  renderRecovery(s) {
    const r = s.robot;
    const why = !r.available ? 'This server runs no robot jobs'
      : r.estop.engaged ? 'The e-stop is engaged: release it first (Ctrl Shift E)' : '';
    for (const b of [this.home, this.open, this.close, this.jog]) {
      assign(b, 'disabled', why !== '');
      if (why) assign(b, 'title', why);
    }
    if (!why) {
      assign(this.home, 'title', 'Home the arm: a planned, collision-checked motion (H)');
      assign(this.open, 'title', 'Open the gripper (,)');
      assign(this.close, 'title', 'Close the gripper (.)');
      assign(this.jog, 'title', 'Jog one joint at a time (E)');
    }
    setAttr(this.jog, 'aria-pressed', String(s.jogOpen));
  }

  /** @param {AppState} s */
  renderPlace(s) {
    const r = s.robot;
    setAttr(this.placeBtn, 'aria-pressed', String(r.choosingPlace));
    assign(this.placeBtn, 'disabled', !r.available || !s.snapshot);
    assign(this.placeBtn, 'textContent', r.choosingPlace ? 'Click the table…' : 'Place at…');
    assign(this.placeOut, 'textContent', r.place ? `${r.place[0].toFixed(3)}, ${r.place[1].toFixed(3)} m` : 'put back');
    assign(this.placeOut, 'title', r.place ? `Place target on the table: x ${r.place[0].toFixed(3)} m, y ${r.place[1].toFixed(3)} m (world)` : 'No place target: the object goes back where it was');
    assign(this.placeOut.dataset, 'place', r.place ? r.place.map((v) => v.toFixed(4)).join(',') : '');
    assign(this.placeClear, 'disabled', r.place === null);
  }

  /** @param {Job | null} j @param {number} ahead  Jobs before it in the queue. */
  renderCard(j, ahead) {
    assign(this.card, 'hidden', j === null);
    assign(this.root.dataset, 'job', j?.id ?? '');
    assign(this.root.dataset, 'jobState', j?.state ?? '');
    if (!j) return;
    assign(this.cardTitle, 'textContent', `${j.id} · ${jobTitle(j)}`);
    assign(this.cardState, 'textContent', j.state === 'queued' && ahead > 0 ? `queued: ${ahead} job${ahead === 1 ? '' : 's'} ahead` : STATE_TEXT[j.state]);
    assign(this.cardState.dataset, 'state', j.state);
    const p = j.preview;
    if (p) {
      const ok = p.status === 'planned';
      assign(this.preview, 'hidden', false);
      assign(this.preview.dataset, 'status', p.status);
      const what = j.kind === 'compliant' ? `${j.action ?? p.grasp_kind}: launch and approach`
        : `grasp ${p.grasp_index + 1} (${p.grasp_kind || '—'})`;
      const tried = j.kind === 'compliant' ? '' : ` · ${p.grasps_tried} tried`;
      assign(this.preview, 'textContent', ok && p.drive_first
        ? `out of reach from here: the base drives near it first, then plans the grasp${awaitingHint(j)}`
        : ok
        ? `${what} · plan ${Math.round(p.plan_ms)} ms · path ${pathLengthM(p.tool_path_m).toFixed(2)} m${tried}${awaitingHint(j)}`
        : `no plan: ${p.status}${p.reason ? ` · ${p.reason}` : ''}`);
    } else {
      assign(this.preview, 'hidden', true);
    }
    const showBar = j.state === 'running' || isTerminal(j.state);
    assign(this.bar, 'hidden', !showBar);
    if (showBar) this.drawBar(this.bar, this.barFill, this.barText, j, ahead);
    assign(this.outcome, 'hidden', !isTerminal(j.state));
    assign(this.outcome, 'textContent', outcomeLine(j));
    assign(this.outcome.dataset, 'success', String(jobSucceeded(j)));
    const awaiting = j.state === 'awaiting_confirmation';
    assign(this.confirm, 'hidden', !awaiting);
    assign(this.confirm, 'disabled', !awaiting || !(p && p.status === 'planned'));
    assign(this.cancel, 'hidden', isTerminal(j.state));
  }

  /**
   * @param {HTMLElement} bar @param {HTMLElement} fill @param {HTMLElement} text @param {Job} j
   * @param {number} ahead  Jobs before it in the queue.
   */
  drawBar(bar, fill, text, j, ahead) {
    const f = j.state === 'done' ? 1 : Math.min(1, Math.max(0, j.progress));
    assign(fill.style, 'width', `${(100 * f).toFixed(1)}%`);
    assign(bar.dataset, 'state', j.state);
    assign(bar.dataset, 'progress', f.toFixed(3));
    assign(bar.dataset, 'recovering', String(j.state === 'running' && !!j.failed_stage));
    assign(text, 'textContent', progressText(j, ahead));
  }

  /** @param {import('../state/robot.js').RobotState} r */
  renderList(r) {
    const jobs = r.jobs;
    if (this.drawnJobs === jobs) return;
    this.drawnJobs = jobs;
    assign(this.count, 'textContent', jobs.length ? String(jobs.length) : '');
    if (jobs.length === 0) {
      this.list.replaceChildren(make('li', 'empty muted', 'Jobs you start appear here.'));
      return;
    }
    this.list.replaceChildren(...[...jobs].reverse().map((j) => {
      const li = make('li');
      assign(li.dataset, 'job', j.id);
      assign(li.dataset, 'state', j.state);
      const head = make('div', 'job-head');
      head.append(make('span', 'mono', j.id), make('span', 'job-obj', jobTitle(j)),
        make('span', 'spacer'), make('span', 'job-st', j.state.replaceAll('_', ' ')));
      const bar = make('div', 'bar small');
      const fill = make('div', 'bar-fill');
      const text = make('span', 'bar-text mono');
      bar.append(fill, text);
      this.drawBar(bar, fill, text, j, jobsAhead(r, j));
      li.append(head, bar);
      const line = outcomeLine(j);
      if (isTerminal(j.state) && line) {
        const o = make('div', 'job-outcome', line);
        assign(o.dataset, 'success', String(jobSucceeded(j)));
        li.append(o);
      }
      return li;
    }));
  }
}

/**
 * The approach direction in a word: "top" (down), "side", "bottom" (up).
 * @param {[number, number, number]} a  Unit approach direction, world.
 */
function approachWord(a) {
  if (a[2] < -0.7) return 'from the top';
  if (a[2] > 0.7) return 'from below';
  return 'from the side';
}

/** " · 3D view: D enlarges" while a plan waits for Enter. @param {Job} j */
function awaitingHint(j) {
  return j.state === 'awaiting_confirmation' ? ' · check it in the 3D view (D enlarges)' : '';
}
