// @ts-check
/**
 * @file Robot jobs (issue 4; issue 9): pick with preview and confirm, cancel, the e-stop, the
 * place target and the grasp choice. Jobs are the server's: every answer and SSE "job" event
 * goes through onJob into the store, which never lets a late copy move a job back.
 */
import { awaitingJob, focusJob, isTerminal, jobTitle, outcomeLine, robotMoving, tablePointAtPixel } from '../state/robot.js';
import { clearingRunning } from '../state/clearing.js';
import { pickableFit } from '../views/robot_panel.js';
import { messageOf, refusal } from './context.js';

/** @typedef {import('./context.js').Context} Context */
/** @typedef {import('../protocol/wire.js').Job} Job */

/**
 * @param {Context} ctx
 * @param {() => void} refreshView  Fetches the 3D view again (the server draws plans and the moving robot).
 */
export function createRobotActions(ctx, refreshView) {
  const { store, dispatch, api, log, reportError } = ctx;
  /** A robot action the page will not do: why, in the Robot panel too. @param {string} message */
  const refuse = (message) => {
    dispatch({ type: 'robot/refused', message });
    ctx.refuse(message);
  };
  /** While the robot moves, the 3D view is fetched this often (the live camera streams itself). */
  const MOVING_VIEW_MS = 250;
  /** @type {ReturnType<typeof setInterval> | null} */
  let movingTimer = null;

  /**
   * A job changed (SSE "job" or an answer): store it, refresh the 3D view when its state
   * changed (the server draws the previewed plan, then the moving robot), log transitions.
   * @param {Job} job
   */
  function onJob(job) {
    const before = store.get().robot.jobs.find((j) => j.id === job.id);
    dispatch({ type: 'robot/job', job });
    const now = store.get().robot.jobs.find((j) => j.id === job.id);
    if (now !== job || before?.state === job.state) return;
    refreshView();
    const what = `${job.id} ${jobTitle(job)}`;
    if (job.state === 'planning') log(`${what}: planning…`);
    if (job.state === 'awaiting_confirmation' && job.preview) {
      const plan = job.preview.drive_first
        ? 'out of reach from here: the base drives near it first, then plans the pick'
        : `plan ready in ${Math.round(job.preview.plan_ms)} ms`;
      log(`${what}: ${plan} · Enter runs it`, 'ok');
    }
    if (job.state === 'running') log(`${what}: running`);
    if (isTerminal(job.state)) {
      log(`${what}: ${job.state} · ${outcomeLine(job)}`, job.state === 'done' ? 'ok' : job.state === 'cancelled' ? 'warn' : 'bad');
      // Objects moved in physics: the scene's positions follow.
      api.state().then((w) => dispatch({ type: 'workstation', workstation: w }), () => {});
      if (job.kind === 'compliant' && store.get().facets.on && !clearingRunning(store.get().clearing)) {
        log('the scene changed: take a new snapshot (Space) for fresh facets');
      }
    }
  }
  // The 3D view follows the robot at a few Hz while a job runs.
  store.subscribe((s) => {
    const moving = robotMoving(s.robot);
    if (moving && !movingTimer) movingTimer = setInterval(() => refreshView(), MOVING_VIEW_MS);
    if (!moving && movingTimer) {
      clearInterval(movingTimer);
      movingTimer = null;
      refreshView();
    }
  });

  /** Pick the selected object: a job that plans, then waits for Confirm. */
  async function pick() {
    const s = store.get();
    const r = s.robot;
    const fit = pickableFit(s);
    const sel = s.selection.answer;
    if (!r.available) return refuse('pick: this server runs no robot jobs');
    if (r.submitting) return;
    if (r.estop.engaged) return refuse('pick: the e-stop is engaged: release it first (Ctrl Shift E)');
    if (!fit || !sel) return refuse('pick: select an object on the snapshot and wait for its fit');
    dispatch({ type: 'robot/submitting' });
    /** @type {import('../protocol/wire.js').JobRequest} */
    const req = { selection_id: sel.id, confirm_first: true };
    if (r.grasp !== null) req.grasp = r.grasp;
    if (r.place) req.place_xy_m = r.place;
    try {
      const job = await api.submitJob(req);
      dispatch({ type: 'robot/submitted', job });
      const where = r.place ? `place at ${r.place.map((v) => v.toFixed(2)).join(', ')}` : 'put back';
      log(`${job.id}: pick ${job.object.replaceAll('_', ' ')} · grasp ${r.grasp === null ? 'auto' : r.grasp + 1} · ${where}${queuedNote(job)}`);
      dispatch({ type: 'action', action: `pick ${job.object}` });
    } catch (e) {
      dispatch({ type: 'robot/refused', message: refusal(e) });
      log(`pick refused: ${refusal(e)}`, 'bad');
    }
  }

  /** " · queued behind job-0003" when another job holds the robot. @param {Job} job */
  function queuedNote(job) {
    const ahead = store.get().robot.jobs.filter((j) => j.id !== job.id && !isTerminal(j.state) && j.created_unix_ms <= job.created_unix_ms);
    return ahead.length ? ` · queued behind ${ahead.map((j) => j.id).join(', ')}` : '';
  }

  /**
   * A recovery motion (issue 9, item 6) as a job that runs at once: home the arm, open or
   * close the gripper, jog one joint. Refused with the reason while the e-stop is engaged.
   * @param {import('../protocol/wire.js').MotionRequest} motion @param {string} what
   */
  async function submitMotion(motion, what) {
    const r = store.get().robot;
    if (!r.available) return refuse(`${what}: this server runs no robot jobs`);
    if (r.estop.engaged) return refuse(`${what}: the e-stop is engaged: release it first (Ctrl Shift E)`);
    try {
      const job = await api.submitJob({ motion, confirm_first: false });
      onJob(job);
      dispatch({ type: 'robot/accepted', job });
      log(`${job.id}: ${what}${queuedNote(job)}`);
      dispatch({ type: 'action', action: `${job.id} ${what}` });
    } catch (e) {
      dispatch({ type: 'robot/refused', message: `${what}: ${refusal(e)}` });
      log(`${what} refused: ${refusal(e)}`, 'bad');
    }
  }

  const homeArm = () => submitMotion({ kind: 'home' }, 'home the arm');
  /** @param {boolean} open */
  const gripper = (open) => submitMotion({ kind: 'gripper', open }, open ? 'open the gripper' : 'close the gripper');
  /** @param {string} joint @param {number} deltaRad */
  const jog = (joint, deltaRad) => submitMotion({ kind: 'jog', joint, delta_rad: deltaRad },
    `jog ${joint} ${deltaRad >= 0 ? '+' : '−'}${Math.abs(deltaRad * 180 / Math.PI).toFixed(0)}°`);

  /** @param {string} id */
  async function confirmJob(id) {
    try {
      onJob(await api.confirmJob(id));
      dispatch({ type: 'action', action: `${id} confirmed` });
    } catch (e) {
      dispatch({ type: 'robot/refused', message: refusal(e) });
      log(`confirm ${id}: ${refusal(e)}`, 'bad');
    }
  }

  /** @param {string} id */
  async function cancelJob(id) {
    try {
      onJob(await api.cancelJob(id));
    } catch (e) {
      dispatch({ type: 'robot/refused', message: refusal(e) });
      log(`cancel ${id}: ${refusal(e)}`, 'bad');
    }
  }

  async function engageEStop() {
    if (!store.get().robot.available) return;
    try {
      const st = await api.engageEStop('e-stop from the operator page');
      dispatch({ type: 'robot/estop', estop: { ...st, reason: store.get().robot.estop.reason } });
      dispatch({ type: 'action', action: 'E-STOP engaged' });
    } catch (e) {
      // The stop did not reach the server: say so loudly.
      reportError(`E-STOP FAILED: ${messageOf(e)}`);
    }
  }

  async function releaseEStop() {
    if (!store.get().robot.estop.engaged) return;
    try {
      dispatch({ type: 'robot/estop', estop: await api.releaseEStop() });
      dispatch({ type: 'action', action: 'e-stop released' });
    } catch (e) {
      reportError(`e-stop release: ${messageOf(e)}`);
    }
  }

  /** A click on the snapshot while choosing the place target. @param {number} u @param {number} v */
  function placeAtPixel(u, v) {
    const s = store.get();
    const table = s.workstation?.scene.table;
    if (!s.snapshot || !table) return;
    const xy = tablePointAtPixel(s.snapshot, table, u, v);
    if (!xy) return refuse('place: that point is not on the table: click the table top');
    dispatch({ type: 'robot/place', place: xy });
    log(`place target x ${xy[0].toFixed(3)}, y ${xy[1].toFixed(3)} m`);
  }

  /** Steps the grasp choice: auto, 1, 2, … (or back). @param {number} step */
  function stepGrasp(step) {
    const fit = pickableFit(store.get());
    if (!fit || fit.grasps.length === 0) return;
    const n = fit.grasps.length + 1;
    const g = store.get().robot.grasp;
    const i = ((g === null ? 0 : g + 1) + step + n) % n;
    dispatch({ type: 'robot/grasp', grasp: i === 0 ? null : i - 1 });
  }
  return {
    onJob, pick, confirmJob, cancelJob, engageEStop, releaseEStop, placeAtPixel, stepGrasp, homeArm, gripper, jog,
    /** Enter: runs the job that awaits confirmation. */
    confirmAwaiting() {
      const j = awaitingJob(store.get().robot);
      if (j) void confirmJob(j.id);
    },
    /** Backspace: cancels the featured job unless it has ended. */
    cancelFocused() {
      const j = focusJob(store.get().robot);
      if (j && !isTerminal(j.state)) void cancelJob(j.id);
    },
    /** A grasp chip (null: auto). @param {number | null} grasp */
    chooseGrasp: (grasp) => dispatch({ type: 'robot/grasp', grasp }),
    /** T, Place at: the next click on the snapshot chooses the place target (again: not). */
    toggleChoosePlace: () => dispatch({ type: 'robot/choose-place', on: !store.get().robot.choosingPlace }),
    /** U: no place target (put it back where it was). */
    clearPlace: () => dispatch({ type: 'robot/place', place: null }),
    /** E, Jog…: the jog dialog open / closed. */
    toggleJog: () => dispatch({ type: 'jog/open', open: !store.get().jogOpen }),
    closeJog: () => dispatch({ type: 'jog/open', open: false }),
  };
}
