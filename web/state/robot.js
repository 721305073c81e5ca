// @ts-check
/**
 * @file The robot side of the page (issue 4, item 7): the jobs as the server last reported
 * them, the e-stop, and the operator's choices for the next pick (grasp, place target, the
 * place-picking mode). Pure functions, no DOM, no network.
 *
 * Jobs arrive as whole JSON objects (POST answers, SSE "job" on every change, GET /jobs); a
 * job replaces the stored one unless it is older: a terminal state is never overwritten by a
 * non-terminal one, and progress within one state never goes back (events and answers may
 * cross on the way).
 */
import { apply, rigidFromPose } from './camera.js';

/** @typedef {import('../protocol/wire.js').Job} Job */
/** @typedef {import('../protocol/wire.js').JobStateName} JobStateName */
/** @typedef {import('../protocol/wire.js').EStopState} EStopState */
/** @typedef {import('../protocol/wire.js').SnapshotInfo} SnapshotInfo */
/** @typedef {import('../protocol/wire.js').Scene} Scene */
/** @typedef {import('./camera.js').Vec3} Vec3 */

/**
 * @typedef {object} RobotState
 * @property {boolean} available   The server runs robot jobs (GET /state "robot_jobs").
 * @property {Job[]} jobs          Known jobs, oldest first (at most JOB_LIMIT).
 * @property {EStopState} estop
 * @property {number | null} grasp  Index into the selection fit's grasps; null: the server chooses.
 * @property {[number, number] | null} place  Place target on the table, world x/y, m; null: put back.
 * @property {boolean} choosingPlace  The next click on the snapshot sets the place target.
 * @property {boolean} submitting  A POST /jobs is in flight.
 * @property {string | null} error  The last refusal (e.g. "estop_engaged: ..."), cleared by the next success.
 */

export const JOB_LIMIT = 50;
/** The stages of a pick in order (backend planning::PickStage). */
export const STAGES = /** @type {const} */ (['pregrasp', 'approach', 'close', 'lift', 'carry', 'lower', 'release', 'retreat', 'home']);

/** @type {RobotState} */
export const INITIAL_ROBOT = {
  available: false,
  jobs: [],
  estop: { engaged: false },
  grasp: null,
  place: null,
  choosingPlace: false,
  submitting: false,
  error: null,
};

/**
 * @typedef {{ type: 'robot/available', available: boolean, estop: EStopState | null }
 *   | { type: 'robot/jobs', jobs: Job[], estop: EStopState }
 *   | { type: 'robot/job', job: Job }
 *   | { type: 'robot/estop', estop: EStopState }
 *   | { type: 'robot/grasp', grasp: number | null }
 *   | { type: 'robot/choose-place', on: boolean }
 *   | { type: 'robot/place', place: [number, number] | null }
 *   | { type: 'robot/submitting' }
 *   | { type: 'robot/submitted', job: Job }
 *   | { type: 'robot/accepted', job: Job }
 *   | { type: 'robot/refused', message: string }
 *   | { type: 'robot/selection-changed' }} RobotAction
 */

/** @param {JobStateName} state */
export const isTerminal = (state) => state === 'done' || state === 'failed' || state === 'cancelled';

/**
 * Whether `next` may replace `prev` (the same job): never back from a terminal state, and
 * within one state never back in progress.
 * @param {Job} prev @param {Job} next
 */
export function isNewer(prev, next) {
  // The server numbers every change of a job: with numbers, the larger is newer.
  if (typeof prev.seq === 'number' && typeof next.seq === 'number') return next.seq >= prev.seq;
  if (isTerminal(prev.state)) return isTerminal(next.state) && next.finished_unix_ms >= prev.finished_unix_ms;
  if (isTerminal(next.state)) return true;
  const rank = (/** @type {JobStateName} */ s) => ['queued', 'planning', 'awaiting_confirmation', 'running'].indexOf(s);
  if (rank(next.state) !== rank(prev.state)) return rank(next.state) > rank(prev.state);
  return next.progress >= prev.progress;
}

/** @param {Job[]} jobs @param {Job} job @returns {Job[]} */
function upsert(jobs, job) {
  const i = jobs.findIndex((j) => j.id === job.id);
  if (i < 0) return [...jobs, job].slice(-JOB_LIMIT);
  if (!isNewer(jobs[i], job)) return jobs;
  return jobs.map((j, k) => (k === i ? job : j));
}

/** @param {RobotState} s @param {RobotAction} a @returns {RobotState} */
export function reduceRobot(s, a) {
  switch (a.type) {
    case 'robot/available':
      return { ...s, available: a.available, estop: a.estop ?? s.estop };
    case 'robot/jobs': {
      // The server's list is authoritative for what it has; keep newer copies from events.
      let jobs = a.jobs.slice(-JOB_LIMIT);
      for (const j of s.jobs) {
        const k = jobs.findIndex((x) => x.id === j.id);
        if (k >= 0 && isNewer(jobs[k], j) && jobs[k] !== j) jobs = jobs.map((x, i) => (i === k ? j : x));
      }
      return { ...s, jobs, estop: a.estop };
    }
    case 'robot/job': return { ...s, jobs: upsert(s.jobs, a.job) };
    // Released: a refusal because of the e-stop no longer holds.
    case 'robot/estop': return { ...s, estop: a.estop, error: !a.estop.engaged && s.estop.engaged ? null : s.error };
    case 'robot/grasp': return { ...s, grasp: a.grasp };
    case 'robot/choose-place': return { ...s, choosingPlace: a.on };
    case 'robot/place': return { ...s, place: a.place, choosingPlace: false };
    case 'robot/submitting': return { ...s, submitting: true, error: null };
    // The place target was for this pick (the job keeps it); the next one puts back by default.
    case 'robot/submitted': return { ...s, submitting: false, error: null, place: null, jobs: upsert(s.jobs, a.job) };
    // A job that is not a pick (a compliant action from the facet menu): the pick's choices stay.
    case 'robot/accepted': return { ...s, error: null, jobs: upsert(s.jobs, a.job) };
    case 'robot/refused': return { ...s, submitting: false, error: a.message };
    case 'robot/selection-changed': return s.grasp === null ? s : { ...s, grasp: null };
  }
}

/**
 * The job the panel features: the one that holds the robot (running, planning or awaiting
 * confirmation; the newest of them), else the next queued one, else the newest. A job queued
 * behind a running one never takes the card from it.
 * @param {RobotState} s @returns {Job | null}
 */
export function focusJob(s) {
  for (let i = s.jobs.length - 1; i >= 0; i--) {
    const st = s.jobs[i].state;
    if (st === 'running' || st === 'planning' || st === 'awaiting_confirmation') return s.jobs[i];
  }
  const queued = s.jobs.find((j) => j.state === 'queued');
  return queued ?? s.jobs.at(-1) ?? null;
}

/**
 * How many jobs the robot runs before `job` (0 when it is next or not queued).
 * @param {RobotState} s @param {Job} job
 */
export function jobsAhead(s, job) {
  if (job.state !== 'queued') return 0;
  return s.jobs.filter((j) => j.id !== job.id && !isTerminal(j.state) && (j.state !== 'queued' || j.created_unix_ms < job.created_unix_ms ||
    (j.created_unix_ms === job.created_unix_ms && j.id < job.id))).length;
}

/** The newest job waiting for Confirm. @param {RobotState} s @returns {Job | null} */
export function awaitingJob(s) {
  for (let i = s.jobs.length - 1; i >= 0; i--) if (s.jobs[i].state === 'awaiting_confirmation') return s.jobs[i];
  return null;
}

/**
 * The place target to draw: the operator's choice for the next pick, else the target of the
 * job that has not ended yet.
 * @param {RobotState} s @returns {[number, number] | null}
 */
export function shownPlace(s) {
  if (s.place) return s.place;
  const j = focusJob(s);
  return j && !isTerminal(j.state) ? j.place_xy_m ?? null : null;
}

/** True while some job moves the robot. @param {RobotState} s */
export const robotMoving = (s) => s.jobs.some((j) => j.state === 'running');

/**
 * True while anything may move the robot: a running job, or the clearing task (it moves
 * between its jobs too: snapshots, the next action). Esc is the e-stop then, whatever is open.
 * @param {RobotState} s @param {import('./clearing.js').ClearingState} clearing
 */
export const somethingMoves = (s, clearing) => robotMoving(s) || clearing.doc?.state === 'running' || clearing.doc?.state === 'stopping';

/** Length of a polyline, m. @param {[number, number, number][]} path */
export function pathLengthM(path) {
  let len = 0;
  for (let i = 1; i < path.length; i++) {
    const a = path[i - 1], b = path[i];
    len += Math.hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
  }
  return len;
}

/** @typedef {import('../protocol/wire.js').PickOutcome} PickOutcome */
/** @typedef {import('../protocol/wire.js').CompliantOutcome} CompliantOutcome */

/** @typedef {import('../protocol/wire.js').FetchOutcome} FetchOutcome */
/** A pick's outcome, or null (none yet, or a compliant or fetch job). @param {Job} j @returns {PickOutcome | null} */
export const pickOutcome = (j) => (j.kind !== 'compliant' && j.kind !== 'fetch' && j.outcome ? /** @type {PickOutcome} */ (j.outcome) : null);
/** A fetch job's outcome (paper 002), or null. @param {Job} j @returns {FetchOutcome | null} */
export const fetchOutcome = (j) => (j.kind === 'fetch' && j.outcome ? /** @type {FetchOutcome} */ (j.outcome) : null);
/** A compliant job's outcome, or null. @param {Job} j @returns {CompliantOutcome | null} */
export const compliantOutcome = (j) => (j.kind === 'compliant' && j.outcome ? /** @type {CompliantOutcome} */ (j.outcome) : null);

/** Whether the job's outcome is a success. @param {Job} j */
export function jobSucceeded(j) {
  const c = compliantOutcome(j);
  if (c) return c.status === 'success';
  const f = fetchOutcome(j);
  if (f) return f.success === true;
  return pickOutcome(j)?.success === true;
}

/**
 * What a job is about in a few words: "soup can" for a pick, "grasp facet 3 · rock 2" or
 * "push here" for a compliant action, "fetch back yellow bottle" for a fetch.
 * @param {Job} j @returns {string}
 */
export function jobTitle(j) {
  const obj = (j.object ?? '').replaceAll('_', ' ');
  if (j.kind === 'motion') {
    const m = j.motion;
    if (!m) return 'motion';
    if (m.kind === 'home') return 'home the arm';
    if (m.kind === 'gripper') return m.open ? 'open the gripper' : 'close the gripper';
    return `jog ${m.joint} ${m.delta_rad >= 0 ? '+' : '−'}${Math.abs((m.delta_rad * 180) / Math.PI).toFixed(0)}°`;
  }
  if (j.kind === 'fetch') return `fetch ${j.fetch?.target ?? obj}`;
  if (j.kind !== 'compliant') return obj;
  const what = `${j.action ?? 'act'} ${j.facet ? `facet ${j.facet.id}` : 'here'}`;
  return obj ? `${what} · ${obj}` : what;
}

/**
 * What a job's outcome says in a line. Picks: lifted / placed / collisions; compliant
 * actions: lifted / in the bin / how far the object moved / contact force; fetches: the
 * strategy, the object, lifted, collisions; the reason on failure.
 * @param {Job} j @returns {string}
 */
export function outcomeLine(j) {
  const yes = (/** @type {boolean} */ b) => (b ? 'yes' : 'no');
  if (j.kind === 'motion') return j.state === 'done' ? 'done' : j.message || j.state;
  const c = compliantOutcome(j);
  if (c) {
    const parts = c.action === 'grasp' ? [`lifted ${yes(c.lifted)}`, `in bin ${yes(c.in_bin)}`] : [];
    parts.push(`moved ${(100 * c.object_moved_m).toFixed(1)} cm`, `contact ${c.contact_force_N.toFixed(1)} N`);
    if (c.status !== 'success') parts.push(c.reason || j.message || c.status);
    return parts.join(' · ');
  }
  const f = fetchOutcome(j);
  if (f) {
    // Strategy 0: it ended before the table was seen and eq. (1) chose one.
    const parts = [f.strategy ? `strategy ${f.strategy}${f.strategy_auto ? ' (eq. 1)' : ''}` : '', f.object ? f.object.replaceAll('_', ' ') : '',
      `lifted ${yes(f.lifted)}`, `collisions ${f.collisions.minor} minor / ${f.collisions.major} major`].filter((x) => x);
    if (!f.success) parts.push(f.reason || j.message || f.status.replaceAll('_', ' '));
    return parts.join(' · ');
  }
  const o = pickOutcome(j);
  if (!o) return j.message || (j.state === 'cancelled' ? 'cancelled' : '');
  const place = o.place_error_m !== undefined ? ` (${(100 * o.place_error_m).toFixed(1)} cm off)` : '';
  const parts = [`lifted ${yes(o.lifted)}`, `placed ${yes(o.placed)}${place}`,
    `collisions ${o.collisions.minor} minor / ${o.collisions.major} major`];
  if (!o.success) parts.push(o.reason || j.message || o.status);
  return parts.join(' · ');
}

/**
 * The stage's position in its job: "lift 4/9", "guarded move 2/7", from the job's own stage
 * list (`stages`, the server's); picks without one count in STAGES.
 * @param {string} stage @param {string[]} [stages] @returns {string}
 */
export function stageLabel(stage, stages = [...STAGES]) {
  const name = stage.replaceAll('_', ' ');
  const i = stages.indexOf(stage);
  return i < 0 || stages.length < 2 ? name : `${name} ${i + 1}/${stages.length}`;
}

/**
 * The progress bar's words, consistent with the outcome line: "lift 4/9 · 41%" while it runs,
 * "lift failed · recovering: home" after a failure while the arm recovers, "failed at lift 4/9"
 * once it ended there, "cancelled at close 3/9", "done", "queued · 1 ahead".
 * @param {Job} j @param {number} [ahead]  Jobs before it in the queue.
 */
export function progressText(j, ahead = 0) {
  const stages = j.stages ?? (j.kind === 'pick' ? [...STAGES] : []);
  const where = j.stage ? stageLabel(j.stage, stages) : '';
  const pct = `${Math.round(100 * (j.state === 'done' ? 1 : Math.min(1, Math.max(0, j.progress))))}%`;
  switch (j.state) {
    case 'queued': return ahead > 0 ? `queued · ${ahead} ahead` : 'queued · next';
    case 'planning': return 'planning…';
    case 'awaiting_confirmation': return 'planned · Enter runs it';
    case 'running':
      if (j.failed_stage) return `${j.failed_stage.replaceAll('_', ' ')} failed · recovering${j.recovery_stage ? `: ${j.recovery_stage.replaceAll('_', ' ')}` : ''}`;
      return where ? `${where} · ${pct}` : `running · ${pct}`;
    case 'done': return 'done · 100%';
    case 'failed': {
      const rec = j.recovered?.length ? ` · recovered (${j.recovered.join(', ')})` : '';
      return `failed${where ? ` at ${where}` : ''}${rec}`;
    }
    case 'cancelled': return `cancelled${where ? ` at ${where}` : ''}`;
  }
}

/**
 * The world point on the table top seen at image pixel (u, v) (pixel centers at integers):
 * the camera ray through the pixel meets the plane z = the table top's height; null when it
 * does not (looking up, or the point lies off the table's top).
 * @param {SnapshotInfo} snap  Needs its full JSON (intrinsics, X_WC).
 * @param {Scene['table']} table @param {number} u @param {number} v
 * @returns {[number, number] | null}
 */
export function tablePointAtPixel(snap, table, u, v) {
  if (!snap.intrinsics || !snap.X_WC || !table.center_m) return null;
  const K = snap.intrinsics;
  const X_WC = rigidFromPose(snap.X_WC);
  const eye = X_WC.t;
  // A point on the ray 1 m in front of the camera, in the world.
  const p = apply(X_WC, [(u - K.cx_px) / K.fx_px, (v - K.cy_px) / K.fy_px, 1]);
  const d = /** @type {Vec3} */ ([p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]]);
  const z = table.center_m[2];
  if (!(d[2] < -1e-9)) return null;
  const t = (z - eye[2]) / d[2];
  if (!(t > 0)) return null;
  const x = eye[0] + t * d[0], y = eye[1] + t * d[1];
  return onTable(table, x, y) ? [x, y] : null;
}

/**
 * Whether (x, y) lies on the table's top (axis-aligned, as the server checks place_xy_m).
 * @param {Scene['table']} table @param {number} x @param {number} y
 */
export function onTable(table, x, y) {
  const c = table.center_m;
  if (!c) return false;
  return Math.abs(x - c[0]) <= table.size_m[0] / 2 && Math.abs(y - c[1]) <= table.size_m[1] / 2;
}
