// The operator page in Chromium against the real server: live image, snapshot, orbit.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { artifactsDir, launchBrowser, startServer } from './harness.js';
import { decodeGrayPng, labelBoxes } from './png.js';

/** @type {Awaited<ReturnType<typeof startServer>>} */
let server;
/** @type {Awaited<ReturnType<typeof launchBrowser>>} */
let browser;
const shots = artifactsDir();

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

/**
 * Pixel statistics of a canvas, computed in the page: distinct colours (quantised to 5 bits
 * per channel) and the standard deviation of luminance. A blank or one-colour image has 1
 * distinct colour and a deviation near 0.
 * @param {import('playwright-core').Page} page @param {string} selector
 */
function canvasStats(page, selector) {
  return page.evaluate((sel) => {
    const c = /** @type {HTMLCanvasElement} */ (document.querySelector(sel));
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    let sum = 0;
    let sum2 = 0;
    let hash = 0;
    for (let i = 0; i < d.length; i += 4) {
      colours.add(((d[i] >> 3) << 10) | ((d[i + 1] >> 3) << 5) | (d[i + 2] >> 3));
      const y = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      sum += y;
      sum2 += y * y;
      hash = (hash * 31 + d[i] + d[i + 1] * 7 + d[i + 2] * 13) >>> 0;
    }
    const n = d.length / 4;
    return { width: c.width, height: c.height, colours: colours.size, stddev: Math.sqrt(sum2 / n - (sum / n) ** 2), hash };
  }, selector);
}

/** @param {{ colours: number, stddev: number }} s @param {string} what */
function assertNotBlank(s, what) {
  // Thresholds far below any real scene (hundreds of colours, deviation > 20) and far above
  // a blank canvas (1 colour, deviation 0).
  assert.ok(s.colours >= 16, `${what}: only ${s.colours} distinct colours`);
  assert.ok(s.stddev >= 5, `${what}: luminance deviation ${s.stddev.toFixed(2)} (blank?)`);
}

test('page shows the live camera, takes a snapshot and orbits the 3D view', async () => {
  const page = await browser.context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(server.url);

  // Live camera: the MJPEG stream has delivered at least one frame.
  await page.waitForSelector('#live-badge[data-state="live"]', { timeout: 30000 });
  const live = await page.$eval('#live-img', (img) => ({ w: img.naturalWidth, h: img.naturalHeight }));
  assert.ok(live.w > 0 && live.h > 0, `live image ${live.w}x${live.h}`);
  await page.waitForSelector('#conn[data-tone="ok"]');
  assert.equal(new URL(page.url()).searchParams.get('token'), null, 'token left in the address bar');
  await page.screenshot({ path: path.join(shots, '01-live.png') });

  // Snapshot by button: the canvas gets the color image of the new snapshot.
  await page.click('#snapshot-btn');
  await page.waitForFunction(() => /:color$/.test(document.querySelector('#snapshot-canvas')?.getAttribute('data-drawn') ?? ''), null, { timeout: 30000 });
  const color = await canvasStats(page, '#snapshot-canvas');
  assertNotBlank(color, 'snapshot color');
  // Depth by keyboard.
  await page.keyboard.press('2');
  await page.waitForFunction(() => /:depth$/.test(document.querySelector('#snapshot-canvas')?.getAttribute('data-drawn') ?? ''));
  const depth = await canvasStats(page, '#snapshot-canvas');
  assertNotBlank(depth, 'snapshot depth');
  assert.notEqual(depth.hash, color.hash, 'depth view draws the same pixels as color');
  await page.screenshot({ path: path.join(shots, '02-snapshot-depth.png') });
  await page.keyboard.press('1');

  // 3D view: wait for the first image, drag across it, wait for a different one.
  await page.waitForFunction(() => Number(document.querySelector('#orbit-canvas')?.getAttribute('data-frames') ?? 0) >= 1, null, { timeout: 30000 });
  const before3d = await canvasStats(page, '#orbit-canvas');
  assertNotBlank(before3d, '3D view');
  const framesBefore = Number(await page.getAttribute('#orbit-canvas', 'data-frames'));
  const box = await page.locator('#orbit-area').boundingBox();
  assert.ok(box);
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + box.width * 0.3, y);
  await page.mouse.down();
  for (let i = 1; i <= 10; i++) await page.mouse.move(box.x + box.width * (0.3 + 0.04 * i), y - 3 * i);
  await page.mouse.up();
  const readout = await page.textContent('#orbit-readout');
  assert.match(readout ?? '', /az \d+°/);
  assert.doesNotMatch(readout ?? '', /az 215° +el 28°/, 'orbit pose unchanged by the drag');
  await page.waitForFunction((n) => Number(document.querySelector('#orbit-canvas')?.getAttribute('data-frames') ?? 0) > n, framesBefore, { timeout: 30000 });
  // The latest-wins loader may still be fetching the final pose: wait until the image shown is
  // of the newest orbit asked for (an event, not a quiet period).
  await page.waitForFunction(() => {
    const c = document.querySelector('#orbit-canvas');
    return !!c?.getAttribute('data-wanted') && c.getAttribute('data-orbit') === c.getAttribute('data-wanted');
  }, null, { timeout: 30000 });
  const after3d = await canvasStats(page, '#orbit-canvas');
  assertNotBlank(after3d, '3D view after orbit');
  assert.notEqual(after3d.hash, before3d.hash, '3D view image did not change after the drag');
  await page.screenshot({ path: path.join(shots, '03-orbited.png') });

  // Help overlay by keyboard.
  await page.keyboard.press('?');
  await page.waitForSelector('#help:not([hidden])');
  await page.screenshot({ path: path.join(shots, '04-help.png') });
  await page.keyboard.press('Escape');
  await page.waitForSelector('#help', { state: 'hidden' });

  assert.deepEqual(errors, [], 'uncaught errors in the page');
  await page.close();
});

test('head moves by arrow key and the server confirms it', async () => {
  const page = await browser.context.newPage();
  await page.goto(server.url);
  await page.waitForSelector('#conn[data-tone="ok"]', { timeout: 30000 });
  await page.waitForFunction(() => !document.querySelector('#pan')?.hasAttribute('disabled'));
  const start = await page.inputValue('#pan');
  await page.keyboard.press('ArrowLeft');
  // Confirmed: the readout loses its pending mark and the slider moved by +5 degrees.
  await page.waitForFunction((s) => {
    const out = document.querySelector('#pan-out')?.textContent ?? '';
    const v = Number(/** @type {HTMLInputElement} */ (document.querySelector('#pan')).value);
    return !out.includes('…') && Math.abs(v - (Number(s) + (5 * Math.PI) / 180)) < 1e-3;
  }, start, { timeout: 30000 });
  await page.close();
});

test('the perceived list shows the table and each fit, never the scene file; clicking a fit points the head at it', async (t) => {
  const page = await browser.context.newPage();
  const probe = await page.request.get(`${server.origin}/api/v1/world`, { headers: { Authorization: `Bearer ${server.token}` } });
  if (probe.status() === 404) {
    t.skip('this server keeps no world model (tests/server/fake_workstation)');
    await page.close();
    return;
  }
  await page.goto(server.url);
  await page.waitForSelector('#conn[data-tone="ok"]', { timeout: 30000 });
  await page.waitForSelector('#objects li', { hasText: 'Nothing perceived yet' });
  const auth = { headers: { Authorization: `Bearer ${server.token}` } };
  const state = await (await page.request.get(`${server.origin}/api/v1/state`, auth)).json();
  // The object farthest to a side of the robot: the head must pan towards that side.
  const side = state.scene.objects.reduce((a, o) => (Math.abs(o.xyz_m[1]) > Math.abs(a.xyz_m[1]) ? o : a));
  await page.keyboard.press('Space');  // a snapshot: the table is perceived, nothing is fitted
  await page.waitForSelector('#objects li.support', { hasText: 'table', timeout: 60000 });
  assert.equal(await page.locator('#objects li.clickable').count(), 0, 'listed objects nobody fitted');
  // The operator selects the object (a rectangle around its pixels); its fit joins the list.
  const snaps = await (await page.request.get(`${server.origin}/api/v1/snapshots`, auth)).json();
  const snap = snaps.snapshots.at(-1);
  const labels = decodeGrayPng(/** @type {Buffer} */ (await (await page.request.get(
    `${server.origin}/api/v1/snapshots/${snap.id}/labels16.png`, auth)).body()));
  const box = labelBoxes(labels).get(side.label);
  assert.ok(box, `${side.name} is not in the snapshot`);
  // The object's box plus 8 px, kept inside the image (an object near an edge would otherwise
  // give a rectangle the server rightly refuses).
  const x0 = Math.max(0, box.x - 8), y0 = Math.max(0, box.y - 8);
  const x1 = Math.min(labels.width, box.x + box.width + 8), y1 = Math.min(labels.height, box.y + box.height + 8);
  const rect = { x: x0, y: y0, width: x1 - x0, height: y1 - y0 };
  const started = await page.request.post(`${server.origin}/api/v1/snapshots/${snap.id}/selections`,
    { ...auth, data: { rect } });
  const sel = await started.json();
  assert.equal(started.status(), 201, `POST selections ${JSON.stringify(rect)}: ${JSON.stringify({ ...sel, outline: undefined })}`);
  assert.equal(sel.status, 'ok', `segmentation of ${side.name} in ${JSON.stringify(rect)}: ${sel.status}`);
  let fit = sel.fit;
  for (let i = 0; i < 600 && fit?.status === 'pending'; i++) {
    await page.waitForTimeout(200);
    const got = await page.request.get(`${server.origin}/api/v1/selections/${sel.id}`, auth);
    const body = await got.json();
    assert.equal(got.status(), 200, `GET selection ${sel.id}: ${JSON.stringify({ ...body, outline: undefined })}`);
    fit = body.fit;
  }
  assert.equal(fit?.status, 'ok', `fit of ${side.name}: ${JSON.stringify(fit)}`);
  await page.keyboard.press('Space');  // the list reloads with the next snapshot
  const item = page.locator('#objects li.clickable', { hasText: fit.model.replaceAll('_', ' ') }).first();
  await item.waitFor({ timeout: 60000 });
  const sign = Math.sign(side.xyz_m[1]);
  await item.click();
  await page.waitForFunction((sgn) => {
    const v = Number(/** @type {HTMLInputElement} */ (document.querySelector('#pan')).value);
    return v * sgn > 0.05;
  }, sign, { timeout: 30000 });
  const after = await (await page.request.get(`${server.origin}/api/v1/state`, auth)).json();
  assert.ok(after.robot.head.pan_rad * sign > 0.05, `pan ${after.robot.head.pan_rad} towards ${side.name}`);
  // A wrong fit is removed with its button.
  await item.locator('button.forget').click();
  await page.waitForFunction(() => document.querySelectorAll('#objects li.clickable').length === 0, null, { timeout: 30000 });
  const world = await (await page.request.get(`${server.origin}/api/v1/world`, auth)).json();
  assert.equal(world.objects.length, 0);
  await page.close();
});
