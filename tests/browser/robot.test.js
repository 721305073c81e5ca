// The robot side of the operator page in Chromium against the real server (issue 4, item 7):
// select the soup can (rectangle from its label box), wait for the fit, choose a place on the
// table by clicking the snapshot, Pick, see the preview in the panel and the plan in the 3D
// view, Confirm with Enter, watch the progress bar reach done with the live camera on, and
// find the can at the place in /api/v1/state and in the next snapshot's labels. Then the
// e-stop by key during a running job: the job is cancelled, jobs are refused until Release.
// The server runs physics as fast as it goes (--sim-speed 0).
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { apiClient, artifactsDir, launchBrowser, snapshotByButton, startServer } from './harness.js';
import { decodeGrayPng, labelBoxes } from './png.js';
import { project, rigidFromPose } from '../../web/state/camera.js';

/** @type {Awaited<ReturnType<typeof startServer>>} */
let server;
/** @type {Awaited<ReturnType<typeof launchBrowser>>} */
let browser;
const shots = artifactsDir();
// $TANDEM_SCREENSHOTS: also save the awaiting-confirmation and done screenshots there.
const extraShots = process.env.TANDEM_SCREENSHOTS ?? null;
const TARGET = 'soup_can';
const MARGIN_PX = 10;
// Where the can goes: on the table in front of the row it stands in, clear of the others
// (the default scene's objects stand 20 cm apart; this is 11 cm from the can's start).
const PLACE_XY = /** @type {[number, number]} */ ([0.53, -0.05]);
/** A bound on hangs (first fit builds the model database; a pick is ~18 s of physics), not a timing. */
const LONG_MS = 240000;

before(async () => {
  server = await startServer(['--sim-speed', '0']);
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

/** Requests with the token (after `before` started the server). @param {string} url @param {RequestInit} [init] */
const call = (url, init) => apiClient(server).call(url, init);
/** GET that must answer 200. @param {string} url */
const get = (url) => apiClient(server).get(url);

/** @param {string} snapshotId */
async function labelsOf(snapshotId) {
  return decodeGrayPng(Buffer.from(/** @type {ArrayBuffer} */ (await get(`/api/v1/snapshots/${snapshotId}/labels16.png`))));
}

/** @param {string} name */
async function objectNamed(name) {
  const state = await get('/api/v1/state');
  const o = state.scene.objects.find((/** @type {{ name: string }} */ x) => x.name === name);
  assert.ok(o, `${name} is not in the scene`);
  return { object: o, state };
}

const snapshot = snapshotByButton;

/** Client coordinates of image point (u, v) (pixel-edge coordinates) on the snapshot. @param {import('playwright-core').Page} page */
async function imageToClient(page) {
  const m = await page.evaluate(() => {
    const c = /** @type {HTMLCanvasElement} */ (document.querySelector('#selection-canvas'));
    const snap = /** @type {HTMLCanvasElement} */ (document.querySelector('#snapshot-canvas'));
    const r = c.getBoundingClientRect();
    const s = Math.min(r.width / snap.width, r.height / snap.height);
    return { left: r.left + (r.width - snap.width * s) / 2, top: r.top + (r.height - snap.height * s) / 2, s };
  });
  return (/** @type {number} */ u, /** @type {number} */ v) => ({ x: m.left + u * m.s, y: m.top + v * m.s });
}

/** The 3D view's pixels (RGBA) and frame count. @param {import('playwright-core').Page} page */
async function orbitImage(page) {
  return page.evaluate(() => {
    const c = /** @type {HTMLCanvasElement} */ (document.querySelector('#orbit-canvas'));
    const d = c.getContext('2d')?.getImageData(0, 0, c.width, c.height).data ?? new Uint8ClampedArray();
    return { frames: Number(c.dataset.frames || 0), width: c.width, height: c.height, data: Array.from(d) };
  });
}

/**
 * Pixels that changed between two images of the same size, and how many of those turned
 * amber (the previewed tool path's beads, rgb(255 184 26) shaded).
 * @param {{ data: number[] }} a @param {{ data: number[] }} b
 */
function imageChange(a, b) {
  assert.equal(a.data.length, b.data.length, '3D view images differ in size');
  let changed = 0, amber = 0;
  const d = b.data;
  for (let i = 0; i < d.length; i += 4) {
    const diff = Math.abs(a.data[i] - d[i]) + Math.abs(a.data[i + 1] - d[i + 1]) + Math.abs(a.data[i + 2] - d[i + 2]);
    if (diff <= 60) continue;
    changed++;
    if (d[i] > 110 && d[i + 1] > 0.5 * d[i] && d[i + 1] < 0.85 * d[i] && d[i + 2] < 0.3 * d[i]) amber++;
  }
  return { changed, amber, total: d.length / 4 };
}

/**
 * Records every value an attribute of an element takes (MutationObserver: none is missed,
 * however fast they change). Read them back with `recorded(page, key)`.
 * @param {import('playwright-core').Page} page @param {string} selector @param {string} attribute @param {string} key
 */
async function record(page, selector, attribute, key) {
  await page.evaluate(({ selector, attribute, key }) => {
    const el = /** @type {HTMLElement} */ (document.querySelector(selector));
    const w = /** @type {any} */ (window);
    w[key] = [el.getAttribute(attribute)];
    new MutationObserver(() => w[key].push(el.getAttribute(attribute))).observe(el, { attributes: true, attributeFilter: [attribute] });
  }, { selector, attribute, key });
}
/** @param {import('playwright-core').Page} page @param {string} key @returns {Promise<(string | null)[]>} */
const recorded = (page, key) => page.evaluate((k) => /** @type {any} */ (window)[k], key);

/** @param {import('playwright-core').Page} page @param {string} state */
async function waitJobState(page, state, timeout = LONG_MS) {
  await page.waitForSelector(`#robot-panel[data-job-state="${state}"]`, { timeout, state: 'attached' });
  return page.getAttribute('#robot-panel', 'data-job');
}

/** @param {import('playwright-core').Page} page @param {string} name */
async function screenshot(page, name) {
  await page.screenshot({ path: path.join(shots, name) });
  if (extraShots) await page.screenshot({ path: path.join(extraShots, name) });
}

test('select, place at a clicked table point, pick, preview, confirm, done: the can moved', async () => {
  const page = await browser.context.newPage();
  /** @type {string[]} */
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(server.url);
  await page.waitForSelector('#conn[data-tone="ok"]', { timeout: 30000 });
  await page.waitForSelector('#robot-panel[data-available="true"]', { timeout: 30000 });
  assert.ok(await page.isVisible('#estop-btn'), 'no E-STOP button');
  assert.equal(await page.getAttribute('#estop-btn', 'data-engaged'), 'false');
  assert.ok(await page.isDisabled('#pick-btn'), 'Pick enabled without a selection');

  // Snapshot, then a rectangle around the can from its label box.
  const snap = await snapshot(page);
  const { object: can0 } = await objectNamed(TARGET);
  const labels0 = await labelsOf(snap.id);
  const box0 = labelBoxes(labels0).get(can0.label);
  assert.ok(box0 && box0.area > 1000, `${TARGET} hardly visible: ${JSON.stringify(box0)}`);
  const at = await imageToClient(page);
  const a = at(box0.x - MARGIN_PX, box0.y - MARGIN_PX), b = at(box0.x + box0.width + MARGIN_PX, box0.y + box0.height + MARGIN_PX);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move(b.x, b.y, { steps: 6 });
  await page.mouse.up();
  // The fit names the can (the first fit builds the model database, hence the long bound).
  await page.waitForSelector('#robot-target[data-ready="true"]', { timeout: LONG_MS });
  assert.match(await page.textContent('#robot-target') ?? '', /soup can/);
  assert.ok(!(await page.isDisabled('#pick-btn')), 'Pick disabled with a fitted selection');
  const selectionId = await page.getAttribute('#selection-canvas', 'data-selection');
  const sel = await get(`/api/v1/selections/${selectionId}`);
  // Auto, then the first 8 grasps as chips ("3 side 0.81": index, kind, score) and "+N more",
  // which shows them all (issue 9, item 8).
  const n = sel.fit.grasps.length;
  const chipsShown = n <= 9 ? n : 8;
  let grasps = await page.$$eval('#grasp-list button[data-grasp]', (bs) => bs.map((x) => x.getAttribute('data-grasp')));
  assert.equal(grasps.length, chipsShown + 1, `grasp list: auto plus ${chipsShown} of ${n} grasps`);
  assert.equal(grasps[0], 'auto');
  const first = await page.textContent('#grasp-list button[data-grasp="0"]') ?? '';
  assert.match(first, new RegExp(`^1 ${sel.fit.grasps[0].kind ? `${sel.fit.grasps[0].kind} ` : ''}${sel.fit.grasps[0].score.toFixed(2)}$`), `chip "${first}"`);
  if (n > chipsShown) {
    assert.equal(await page.textContent('#grasp-list button.more'), `+${n - chipsShown} more`);
    await page.click('#grasp-list button.more');
    grasps = await page.$$eval('#grasp-list button[data-grasp]', (bs) => bs.map((x) => x.getAttribute('data-grasp')));
    assert.equal(grasps.length, n + 1, 'grasp list after "+N more": auto plus one per fitted grasp');
  }
  // G steps through the grasps and back to auto.
  await page.keyboard.press('g');
  assert.equal(await page.getAttribute('#grasp-list button[aria-checked="true"]', 'data-grasp'), '0');
  await page.keyboard.press('Shift+G');
  assert.equal(await page.getAttribute('#grasp-list button[aria-checked="true"]', 'data-grasp'), 'auto');

  // Place at: T, then a click on the table where PLACE_XY appears in the snapshot.
  const cam = { K: { width: snap.width, height: snap.height, ...snap.intrinsics }, X_WC: rigidFromPose(snap.X_WC) };
  const table = (await get('/api/v1/state')).scene.table;
  const uv = project(cam, [PLACE_XY[0], PLACE_XY[1], table.center_m[2]]);
  assert.ok(uv && uv[0] > 0 && uv[1] > 0 && uv[0] < snap.width - 1 && uv[1] < snap.height - 1, `place ${PLACE_XY} is outside the snapshot: ${uv}`);
  await page.keyboard.press('t');
  await page.waitForSelector('#place-canvas.choosing');
  const click = at(uv[0] + 0.5, uv[1] + 0.5);
  await page.mouse.click(click.x, click.y);
  const chosen = (await page.getAttribute('#place-out', 'data-place'))?.split(',').map(Number) ?? [];
  assert.equal(chosen.length, 2, 'no place target chosen');
  const clickErr = Math.hypot(chosen[0] - PLACE_XY[0], chosen[1] - PLACE_XY[1]);
  assert.ok(clickErr < 0.01, `the click chose ${chosen}, ${(100 * clickErr).toFixed(1)} cm from ${PLACE_XY}`);
  assert.ok(!(await page.$('#place-canvas.choosing')), 'still choosing after the click');
  assert.equal(await page.getAttribute('#place-canvas', 'data-marks'), '1', 'no place ring over the snapshot');

  // Pick (P): planning…, then the preview with Confirm; the 3D view draws the plan. Zoom
  // the 3D view in first (4 x "+") so the plan covers more pixels.
  for (let i = 0; i < 4; i++) await page.keyboard.press('+');
  await page.waitForSelector('#orbit-canvas[data-orbit$=" 1.830"]', { timeout: 30000, state: 'attached' });
  await record(page, '#robot-panel', 'data-job-state', 'jobStates');
  const before3d = await orbitImage(page);
  await page.keyboard.press('p');
  const jobId = await waitJobState(page, 'awaiting_confirmation');
  assert.ok(jobId, 'no job featured');
  const states = await recorded(page, 'jobStates');
  assert.ok(states.includes('planning') || states.includes('queued'), `no planning state shown: ${states}`);
  const preview = await page.textContent('#job-preview');
  assert.match(preview ?? '', /^grasp \d+ \(\w+\) · plan \d+ ms · path \d+\.\d\d m/, `preview "${preview}"`);
  assert.ok(await page.isVisible('#job-confirm') && await page.isVisible('#job-cancel'), 'no Confirm / Cancel');
  const job = await get(`/api/v1/jobs/${jobId}`);
  assert.equal(job.state, 'awaiting_confirmation');
  assert.equal(job.origin, selectionId);
  assert.deepEqual(job.place_xy_m.map((/** @type {number} */ v) => v.toFixed(4)), chosen.map((v) => v.toFixed(4)));
  assert.equal(job.preview.status, 'planned');
  // The 3D view was fetched again after the state change and shows the plan.
  await page.waitForFunction((f) => Number(document.querySelector('#orbit-canvas')?.getAttribute('data-frames')) > f, before3d.frames, { timeout: 30000 });
  await screenshot(page, 'd_awaiting.png');
  const preview3d = await orbitImage(page);
  const change = imageChange(before3d, preview3d);
  console.log(`# 3D view with the plan: ${change.changed} of ${change.total} pixels changed, ${change.amber} of them to amber`);
  assert.ok(change.changed > 0.002 * change.total, `the 3D view hardly changed: ${change.changed} pixels`);
  assert.ok(change.amber > 20, `no amber tool path in the 3D view: ${change.amber} pixels turned amber`);
  assert.equal(await page.getAttribute('#place-canvas', 'data-marks'), '2', 'no previewed path over the snapshot');

  // Enter confirms; the bar climbs to done while the live camera streams.
  await record(page, '#job-bar', 'data-progress', 'progress');
  await page.keyboard.press('Enter');
  await waitJobState(page, 'running', 30000);
  const liveWhileMoving = await page.evaluate(() => ({
    badge: document.querySelector('#live-badge')?.getAttribute('data-state'),
    width: /** @type {HTMLImageElement} */ (document.querySelector('#live-img')).naturalWidth,
  }));
  assert.ok(await page.isVisible('#live-img'), 'live camera hidden while the arm moves');
  await waitJobState(page, 'done');
  const progress = (await recorded(page, 'progress')).filter((p) => p !== null).map(Number);
  console.log(`# progress values shown: ${progress.length}, first ${progress[0]}, last ${progress.at(-1)}`);
  assert.equal(progress.at(-1), 1, `the bar ends at ${progress.at(-1)}`);
  assert.ok(progress.some((p) => p > 0 && p < 1), `no intermediate progress shown: ${progress}`);
  for (let i = 1; i < progress.length; i++) assert.ok(progress[i] >= progress[i - 1], `progress went back: ${progress}`);
  assert.equal(liveWhileMoving.badge, 'live', 'live camera not streaming while the arm moved');
  assert.ok(liveWhileMoving.width > 0);
  const outcomeText = await page.textContent('#job-outcome');
  assert.match(outcomeText ?? '', /lifted yes · placed yes/, `outcome "${outcomeText}"`);
  assert.match(await page.textContent(`#job-list li[data-job="${jobId}"]`) ?? '', /lifted yes/);
  const done = await get(`/api/v1/jobs/${jobId}`);
  assert.equal(done.state, 'done');
  assert.ok(done.outcome.lifted && done.outcome.placed, JSON.stringify(done.outcome));

  // Physics moved the can: /api/v1/state has it at the place, and so does the next snapshot.
  const { object: can1 } = await objectNamed(TARGET);
  const moved = Math.hypot(can1.xyz_m[0] - can0.xyz_m[0], can1.xyz_m[1] - can0.xyz_m[1]);
  const off = Math.hypot(can1.xyz_m[0] - chosen[0], can1.xyz_m[1] - chosen[1]);
  console.log(`# ${TARGET}: moved ${(100 * moved).toFixed(1)} cm, ${(100 * off).toFixed(1)} cm from the target; ${done.outcome.sim_time_s.toFixed(1)} s simulated in ${done.outcome.wall_s.toFixed(1)} s`);
  assert.ok(moved > 0.05, `${TARGET} moved only ${moved} m`);
  assert.ok(off < 0.03, `${TARGET} is ${off} m from the place target`);
  // The perceived list follows the robot: the fit now stands where the robot put it.
  const world = await get('/api/v1/world');
  const fitNow = world.objects.find((/** @type {{ model: string }} */ o) => o.model === TARGET);
  assert.ok(fitNow && Math.hypot(fitNow.xyz_m[0] - can1.xyz_m[0], fitNow.xyz_m[1] - can1.xyz_m[1]) < 0.03,
    `the perceived ${TARGET} is not where physics has it: ${JSON.stringify(world.objects)}`);
  await page.waitForFunction((x) => document.querySelector('#objects')?.textContent?.includes(x), fitNow.xyz_m[0].toFixed(2), { timeout: 10000 });
  await page.keyboard.press('Space');
  const snap2 = await page.waitForFunction((old) => {
    const d = document.querySelector('#snapshot-canvas')?.getAttribute('data-drawn');
    return d && !d.startsWith(`${old}:`) ? d.split(':')[0] : null;
  }, snap.id, { timeout: 30000 }).then((h) => h.jsonValue());
  const box1 = labelBoxes(await labelsOf(/** @type {string} */ (snap2))).get(can0.label);
  assert.ok(box1, `${TARGET} not visible in the new snapshot`);
  const shift = Math.hypot(box1.x + box1.width / 2 - (box0.x + box0.width / 2), box1.y + box1.height / 2 - (box0.y + box0.height / 2));
  console.log(`# label box center moved ${shift.toFixed(0)} px`);
  assert.ok(shift > 5, `the can's label box moved only ${shift.toFixed(1)} px`);
  const tol = 4;
  assert.ok(uv[0] >= box1.x - tol && uv[0] <= box1.x + box1.width + tol && uv[1] >= box1.y - tol && uv[1] <= box1.y + box1.height + tol,
    `the place pixel ${uv} is outside the can's new label box ${JSON.stringify(box1)}`);
  await screenshot(page, 'd_done.png');
  assert.deepEqual(errors, [], 'uncaught errors in the page');
  await page.close();
});

test('E-STOP by key during a running job cancels it; jobs are refused until Release', async () => {
  const page = await browser.context.newPage();
  /** @type {string[]} */
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(server.url);
  await page.waitForSelector('#robot-panel[data-available="true"]', { timeout: 30000 });
  // Whatever an earlier test left holding the robot goes first.
  for (const j of (await get('/api/v1/jobs')).jobs) {
    if (!['done', 'failed', 'cancelled'].includes(j.state)) await call(`/api/v1/jobs/${j.id}/cancel`, { method: 'POST', body: '{}' });
  }
  // The help lists the robot's keys.
  await page.keyboard.press('?');
  const help = await page.textContent('#help-body');
  for (const want of ['E-STOP', 'Pause', 'Esc', 'Confirm', 'Release the e-stop']) assert.ok(help?.includes(want), `help lacks "${want}"`);
  // Esc with the help open closes it and does not stop the robot.
  await page.keyboard.press('Escape');
  await page.waitForSelector('#help', { state: 'hidden' });
  assert.equal(await page.getAttribute('#estop-btn', 'data-engaged'), 'false', 'Esc closing the help engaged the e-stop');

  // A job from elsewhere (of a model the operator placed by hand) shows in the page; Enter runs it.
  const cup = await apiClient(server).placeByHand('coffee_cup');
  const submitted = await call('/api/v1/jobs', { method: 'POST', body: JSON.stringify({ perceived_object: cup }) });
  assert.equal(submitted.status, 201, JSON.stringify(submitted.body));
  const id = submitted.body.id;
  await page.waitForSelector(`#robot-panel[data-job="${id}"][data-job-state="awaiting_confirmation"]`, { timeout: LONG_MS, state: 'attached' });
  await page.keyboard.press('Enter');
  await page.waitForSelector(`#robot-panel[data-job="${id}"][data-job-state="running"]`, { timeout: 30000, state: 'attached' });
  await page.keyboard.press('Escape');
  await page.waitForSelector('#estop-btn[data-engaged="true"]', { timeout: 10000 });
  await page.waitForSelector(`#job-list li[data-job="${id}"][data-state="cancelled"]`, { timeout: 30000 });
  const stopped = await get(`/api/v1/jobs/${id}`);
  assert.equal(stopped.state, 'cancelled', JSON.stringify(stopped));
  assert.notEqual(stopped.outcome?.status, 'success');
  assert.equal((await get('/api/v1/estop')).engaged, true);
  assert.ok(await page.isVisible('#estop-release'), 'no Release shown');
  assert.match(await page.textContent('#estop-label') ?? '', /E-STOPPED/);
  await screenshot(page, 'd_estop.png');

  // Refused while engaged: by the server, and the page's Pick is off.
  const refused = await call('/api/v1/jobs', { method: 'POST', body: JSON.stringify({ perceived_object: cup }) });
  assert.equal(refused.status, 409);
  assert.equal(refused.body.error.code, 'estop_engaged');
  assert.ok(await page.isDisabled('#pick-btn'));
  assert.equal(await page.getAttribute('#robot-state', 'data-state'), 'estop');

  // Release (the button); jobs are accepted again, and Backspace cancels an awaiting one.
  await page.click('#estop-release');
  await page.waitForSelector('#estop-btn[data-engaged="false"]', { timeout: 10000 });
  assert.equal((await get('/api/v1/estop')).engaged, false);
  const again = await call('/api/v1/jobs', { method: 'POST', body: JSON.stringify({ perceived_object: cup }) });
  assert.equal(again.status, 201, JSON.stringify(again.body));
  await page.waitForSelector(`#robot-panel[data-job="${again.body.id}"][data-job-state="awaiting_confirmation"]`, { timeout: LONG_MS, state: 'attached' });
  await page.keyboard.press('Backspace');
  await page.waitForSelector(`#job-list li[data-job="${again.body.id}"][data-state="cancelled"]`, { timeout: 30000 });
  // Pause engages it too; Ctrl+Shift+E releases.
  await page.keyboard.press('Pause');
  await page.waitForSelector('#estop-btn[data-engaged="true"]', { timeout: 10000 });
  await page.keyboard.press('Control+Shift+E');
  await page.waitForSelector('#estop-btn[data-engaged="false"]', { timeout: 10000 });
  assert.deepEqual(errors, [], 'uncaught errors in the page');
  await page.close();
});
