// The page's robot state (web/state/robot.js) without a browser: jobs from answers and events
// that cross on the way (never back from a terminal state, never back in progress), the
// featured job, the outcome line, and the table point under a snapshot pixel (the inverse of
// web/state/camera.js's projection).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  INITIAL_ROBOT, awaitingJob, focusJob, isNewer, onTable, outcomeLine, pathLengthM, reduceRobot as reduce,
  robotMoving, stageLabel, tablePointAtPixel,
} from '../../web/state/robot.js';
import { lookAt, project } from '../../web/state/camera.js';

/** A job with the given fields. @param {object} fields @returns {any} */
const job = (fields) => ({
  id: 'job-0001', kind: 'pick', state: 'queued', stage: '', progress: 0, sim_time_s: 0, message: '',
  object: 'soup_can', origin: 'sel-1', confirm_first: true, fitted: true, grasp: null, place_xy_m: null,
  created_unix_ms: 1, started_unix_ms: 0, finished_unix_ms: 0, preview: null, outcome: null, ...fields,
});

test('a job moves forward only: late events and answers do not undo a newer state', () => {
  let s = reduce(INITIAL_ROBOT, { type: 'robot/submitted', job: job({}) });
  s = reduce(s, { type: 'robot/job', job: job({ state: 'running', stage: 'lift', progress: 0.4 }) });
  // An older progress event, then the POST's queued answer, arrive late.
  s = reduce(s, { type: 'robot/job', job: job({ state: 'running', stage: 'approach', progress: 0.2 }) });
  s = reduce(s, { type: 'robot/submitted', job: job({}) });
  assert.equal(s.jobs.length, 1);
  assert.equal(s.jobs[0].progress, 0.4);
  assert.equal(s.jobs[0].stage, 'lift');
  s = reduce(s, { type: 'robot/job', job: job({ state: 'done', progress: 1, finished_unix_ms: 9 }) });
  s = reduce(s, { type: 'robot/job', job: job({ state: 'running', progress: 0.9 }) });
  assert.equal(s.jobs[0].state, 'done');
  assert.ok(isNewer(job({ state: 'planning' }), job({ state: 'awaiting_confirmation' })));
  assert.ok(!isNewer(job({ state: 'cancelled', finished_unix_ms: 5 }), job({ state: 'awaiting_confirmation' })));
});

test('the list from GET /jobs keeps copies that events made newer', () => {
  let s = reduce(INITIAL_ROBOT, { type: 'robot/job', job: job({ state: 'running', progress: 0.7 }) });
  s = reduce(s, {
    type: 'robot/jobs', estop: { engaged: false },
    jobs: [job({ id: 'job-0000', state: 'done', progress: 1 }), job({ state: 'running', progress: 0.5 })],
  });
  assert.deepEqual(s.jobs.map((j) => j.id), ['job-0000', 'job-0001']);
  assert.equal(s.jobs[1].progress, 0.7);
});

test('the featured job is the newest unfinished one; Enter confirms the newest awaiting one', () => {
  let s = INITIAL_ROBOT;
  assert.equal(focusJob(s), null);
  s = reduce(s, { type: 'robot/job', job: job({ id: 'job-0001', state: 'awaiting_confirmation' }) });
  s = reduce(s, { type: 'robot/job', job: job({ id: 'job-0002', state: 'done', finished_unix_ms: 3 }) });
  assert.equal(focusJob(s)?.id, 'job-0001');
  assert.equal(awaitingJob(s)?.id, 'job-0001');
  assert.ok(!robotMoving(s));
  s = reduce(s, { type: 'robot/job', job: job({ id: 'job-0001', state: 'cancelled', finished_unix_ms: 4 }) });
  assert.equal(focusJob(s)?.id, 'job-0002');
  assert.equal(awaitingJob(s), null);
});

test('place target and grasp choices; the place is chosen once per click', () => {
  let s = reduce(INITIAL_ROBOT, { type: 'robot/choose-place', on: true });
  assert.ok(s.choosingPlace);
  s = reduce(s, { type: 'robot/place', place: [0.5, -0.1] });
  assert.deepEqual(s.place, [0.5, -0.1]);
  assert.ok(!s.choosingPlace);
  s = reduce(s, { type: 'robot/grasp', grasp: 2 });
  s = reduce(s, { type: 'robot/selection-changed' });
  assert.equal(s.grasp, null);
  s = reduce(s, { type: 'robot/refused', message: 'estop engaged: ...' });
  assert.equal(s.error, 'estop engaged: ...');
  assert.equal(reduce(s, { type: 'robot/submitting' }).error, null);
});

test('outcome line, path length and stage label', () => {
  const outcome = {
    status: 'place_failed', success: false, lifted: true, placed: false, reason: 'slipped while lowering',
    place_target_xy_m: [0, 0], place_error_m: 0.052, collisions: { minor: 1, major: 0 }, stages: [], sim_time_s: 1, wall_s: 1,
  };
  const line = outcomeLine(job({ state: 'failed', outcome }));
  assert.equal(line, 'lifted yes · placed no (5.2 cm off) · collisions 1 minor / 0 major · slipped while lowering');
  assert.equal(outcomeLine(job({ state: 'cancelled', message: 'e-stop from the operator page' })), 'e-stop from the operator page');
  assert.ok(Math.abs(pathLengthM([[0, 0, 0], [0.3, 0, 0], [0.3, 0.4, 0]]) - 0.7) < 1e-12);
  assert.equal(stageLabel('lift'), 'lift 4/9');
  assert.equal(stageLabel('drive'), 'drive');
});

test('the table point under a pixel projects back onto that pixel', () => {
  const table = { height_m: 0.75, size_m: /** @type {[number, number]} */ ([1.2, 0.8]), center_m: /** @type {[number, number, number]} */ ([0.9, 0, 0.75]) };
  // A head camera 1.4 m up looking down at the table, as the robot's is.
  const X_WC = lookAt([0, 0.1, 1.4], [0.9, 0, 0.75]);
  const R = X_WC.R;
  // Rotation matrix to a unit quaternion (w, x, y, z), R row-major; the trace is positive here.
  const w = Math.sqrt(1 + R[0] + R[4] + R[8]) / 2;
  const quat = /** @type {[number, number, number, number]} */ ([w, (R[7] - R[5]) / (4 * w), (R[2] - R[6]) / (4 * w), (R[3] - R[1]) / (4 * w)]);
  const intrinsics = { fx_px: 520, fy_px: 520, cx_px: 319.5, cy_px: 239.5 };
  const snap = /** @type {any} */ ({ id: 'snap-1', width: 640, height: 480, intrinsics, X_WC: { xyz: X_WC.t, quat_wxyz: quat } });
  const cam = { K: { width: 640, height: 480, ...intrinsics }, X_WC };
  for (const xy of [[0.9, 0], [0.6, -0.3], [1.3, 0.25]]) {
    const uv = project(cam, [xy[0], xy[1], 0.75]);
    assert.ok(uv, `${xy} behind the camera`);
    const back = tablePointAtPixel(snap, table, uv[0], uv[1]);
    assert.ok(back, `no table point at ${uv}`);
    assert.ok(Math.hypot(back[0] - xy[0], back[1] - xy[1]) < 1e-9, `${xy} came back as ${back}`);
  }
  // Above the horizon, and beside the table: no point.
  assert.equal(tablePointAtPixel(snap, table, 320, -2000), null);
  const off = project(cam, [0.9, 0.7, 0.75]);
  assert.ok(off);
  assert.equal(tablePointAtPixel(snap, table, off[0], off[1]), null);
  assert.ok(onTable(table, 1.5, 0.4) && !onTable(table, 1.51, 0));
});
