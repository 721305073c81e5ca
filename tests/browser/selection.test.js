// Interactive object selection in Chromium against the real server (issue 3, item 3): drag a
// rectangle around an object of the default scene, see the mask overlay, add a background
// stroke, undo and redo it, and check the mask against the label image (IoU >= 0.9); the
// model fit follows in the background and its chip names the object. Also prints stroke
// release -> overlay drawn latency over 20 strokes (no timed assertion).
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
// An opaque object in the middle of the default scene's first view.
const TARGET = 'soup_can';
const MARGIN_PX = 10;

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

/** GET with the token. @param {string} url */
async function get(url) {
  const res = await fetch(`${server.origin}${url}`, { headers: { 'X-Tandem-Token': server.token } });
  assert.equal(res.status, 200, `${url}: ${res.status}`);
  return res;
}

/** @param {string} url */
async function png(url) {
  return decodeGrayPng(Buffer.from(await (await get(url)).arrayBuffer()));
}

/**
 * Opens the page, takes a snapshot and returns its id, the target's label id, the label image
 * and the target's bounding box.
 * @param {import('playwright-core').Page} page
 */
async function snapshotWithTarget(page) {
  await page.goto(server.url);
  await page.waitForSelector('#conn[data-tone="ok"]', { timeout: 30000 });
  // The page first shows the newest earlier snapshot; wait for the one the click takes.
  const [taken] = await Promise.all([
    page.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/v1/snapshots', { timeout: 30000 }),
    page.click('#snapshot-btn'),
  ]);
  const snapshotId = (await taken.json()).id;
  await page.waitForFunction((id) => document.querySelector('#snapshot-canvas')?.getAttribute('data-drawn') === `${id}:color`, snapshotId, { timeout: 30000 });
  const state = await (await get('/api/v1/state')).json();
  const object = state.scene.objects.find((/** @type {{ name: string }} */ o) => o.name === TARGET);
  assert.ok(object, `${TARGET} is not in the default scene`);
  const labels = await png(`/api/v1/snapshots/${snapshotId}/labels16.png`);
  const box = labelBoxes(labels).get(object.label);
  assert.ok(box && box.area > 1000, `${TARGET} (label ${object.label}) hardly visible: ${JSON.stringify(box)}`);
  return { snapshotId, label: object.label, labels, box };
}

/**
 * Client coordinates of image point (u, v) (pixel-edge coordinates) on the selection layer,
 * which shows the image with object-fit: contain.
 * @param {import('playwright-core').Page} page
 */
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

/**
 * A mouse drag through image points (pixel-edge coordinates), in `steps` moves per segment.
 * @param {import('playwright-core').Page} page @param {[number, number][]} points
 * @param {{ button?: 'left' | 'right', steps?: number }} [o]
 */
async function drag(page, points, o = {}) {
  const at = await imageToClient(page);
  const p0 = at(...points[0]);
  await page.mouse.move(p0.x, p0.y);
  await page.mouse.down({ button: o.button ?? 'left' });
  for (const p of points.slice(1)) {
    const q = at(...p);
    await page.mouse.move(q.x, q.y, { steps: o.steps ?? 6 });
  }
  await page.mouse.up({ button: o.button ?? 'left' });
}

/**
 * Waits until the selection layer shows `revision` (or a newer one) and nothing is in flight;
 * answers its data attributes. Observed by a MutationObserver on the canvas, not by polling
 * every animation frame: rAF polling makes the page produce a frame per vsync (2-7 ms of the
 * main thread each here) and so slowed the very latency the 20-stroke test reads. Call it
 * before a gesture to have the waiter in the page while the gesture is timed.
 * @param {import('playwright-core').Page} page @param {number} revision
 */
async function waitRevision(page, revision) {
  return page.evaluate((r) => new Promise((resolve, reject) => {
    const c = /** @type {HTMLElement} */ (document.querySelector('#selection-canvas'));
    const timer = setTimeout(() => { mo.disconnect(); reject(new Error(`revision ${r} not drawn in 30 s`)); }, 30000);
    const check = () => {
      if (Number(c.dataset.revision || 0) < r || c.dataset.busy !== 'false') return;
      mo.disconnect();
      clearTimeout(timer);
      resolve({ revision: Number(c.dataset.revision), strokes: Number(c.dataset.strokes), area: Number(c.dataset.area), id: c.dataset.selection ?? '' });
    };
    const mo = new MutationObserver(check);
    mo.observe(c, { attributes: true, attributeFilter: ['data-revision', 'data-busy'] });
    check();
  }), revision);
}

/**
 * waitRevision, then until that revision's answer is settled: a refinement answers first and
 * its polish (the model iteration, SSE "selection_polished") redraws it.
 * @param {import('playwright-core').Page} page @param {number} revision
 */
async function waitSettled(page, revision) {
  await waitRevision(page, revision);
  await page.waitForFunction(() => document.querySelector('#selection-canvas')?.getAttribute('data-polishing') === 'false', null, { timeout: 30000 });
  return waitRevision(page, revision);
}

/**
 * Mask-colored pixels on the selection layer inside the image rectangle (u0, v0, u1, v1).
 * @param {import('playwright-core').Page} page @param {{ x: number, y: number, width: number, height: number }} r
 */
async function overlayPixels(page, r) {
  const at = await imageToClient(page);
  const a = at(r.x, r.y), b = at(r.x + r.width, r.y + r.height);
  return page.evaluate(({ a, b }) => {
    const c = /** @type {HTMLCanvasElement} */ (document.querySelector('#selection-canvas'));
    const box = c.getBoundingClientRect();
    const k = c.width / box.width;
    const x0 = Math.round((a.x - box.left) * k), y0 = Math.round((a.y - box.top) * k);
    const w = Math.max(1, Math.round((b.x - a.x) * k)), h = Math.max(1, Math.round((b.y - a.y) * k));
    const d = c.getContext('2d')?.getImageData(x0, y0, w, h).data ?? new Uint8ClampedArray();
    let tinted = 0;
    // The mask fill is amber (R high, B low) and translucent.
    for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 40 && d[i] > 180 && d[i + 2] < 120) tinted++;
    return tinted;
  }, { a, b });
}

/**
 * IoU of the selection's mask.png with one label of the label image.
 * @param {string} selectionId @param {{ data: Uint16Array }} labels @param {number} label
 */
async function maskIou(selectionId, labels, label) {
  const mask = await png(`/api/v1/selections/${selectionId}/mask.png`);
  assert.equal(mask.data.length, labels.data.length, 'mask and label image differ in size');
  let inter = 0, union = 0;
  for (let i = 0; i < mask.data.length; i++) {
    const m = mask.data[i] > 127, l = labels.data[i] === label;
    if (m && l) inter++;
    if (m || l) union++;
  }
  return union ? inter / union : 0;
}

/** @param {number[]} v @param {number} p */
function percentile(v, p) {
  const s = [...v].sort((x, y) => x - y);
  return s[Math.min(s.length - 1, Math.max(0, Math.ceil((p / 100) * s.length) - 1))];
}

test('rectangle, background stroke, undo and redo; the mask matches the label image', async () => {
  const page = await browser.context.newPage();
  /** @type {string[]} */
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const { labels, label, box } = await snapshotWithTarget(page);
  const W = labels.width, H = labels.height;
  const rect = {
    x: Math.max(0, box.x - MARGIN_PX), y: Math.max(0, box.y - MARGIN_PX),
    width: Math.min(W, box.x + box.width + MARGIN_PX) - Math.max(0, box.x - MARGIN_PX),
    height: Math.min(H, box.y + box.height + MARGIN_PX) - Math.max(0, box.y - MARGIN_PX),
  };
  assert.ok(await page.isVisible('#selection-hint'), 'no hint to draw a rectangle');

  // Rectangle by mouse: the overlay appears inside it once the first answer arrives.
  await drag(page, [[rect.x + 0.2, rect.y + 0.2], [rect.x + rect.width - 0.2, rect.y + rect.height - 0.2]]);
  const first = await waitRevision(page, 1);
  assert.match(first.id, /^sel-/);
  assert.equal(first.strokes, 0);
  assert.ok(first.area > 0.5 * box.area, `first mask has ${first.area} px, the object ${box.area}`);
  assert.ok(await overlayPixels(page, rect) > 100, 'no mask overlay drawn inside the rectangle');
  assert.ok(!(await page.isVisible('#selection-hint')), 'hint still shown');
  const sel = await (await get(`/api/v1/selections/${first.id}`)).json();
  assert.deepEqual(sel.rect, rect, 'the page sent a different rectangle');
  const iouRect = await maskIou(first.id, labels, label);
  await page.screenshot({ path: path.join(shots, '10-selection-rect.png') });

  // The answer did not wait for the model fit: the chip says "fitting…" until the fit's event
  // (or the page's fallback GET) names the object. The first fit also builds the scene's
  // model database, hence the long wait (a bound on a hang, not a timing).
  const model = TARGET.replaceAll('_', ' ');
  const chip0 = await page.textContent('#fit-chip');
  assert.ok(chip0 === 'fitting…' || chip0?.startsWith(model), `fit chip shows "${chip0}"`);
  await page.waitForFunction((m) => {
    const c = document.querySelector('#fit-chip');
    return c && !c.hasAttribute('hidden') && c.getAttribute('data-status') === 'ok' && c.textContent?.startsWith(m);
  }, model, { timeout: 240000 });
  const chip = await page.textContent('#fit-chip');
  assert.match(chip ?? '', /grasp/, `fit chip without grasps: "${chip}"`);
  const fitted = await (await get(`/api/v1/selections/${first.id}`)).json();
  assert.equal(fitted.fit.status, 'ok');
  assert.equal(fitted.fit.model, TARGET);
  console.log(`# fit ${TARGET}: ${fitted.fit.fit_ms.toFixed(0)} ms on the server after an answer of ${sel.timing_ms.total.toFixed(0)} ms; chip "${chip}"`);
  await page.screenshot({ path: path.join(shots, '10b-selection-fit.png') });

  // Background stroke (B, then drag) along the rectangle's top margin, off the object.
  const v = rect.y + 3;
  const bgPoints = /** @type {[number, number][]} */ ([[rect.x + 4, v], [rect.x + rect.width / 2, v + 1], [rect.x + rect.width - 4, v]]);
  for (const [u, vv] of bgPoints) assert.notEqual(labels.data[Math.round(vv) * W + Math.round(u)], label, 'stroke would touch the object');
  await page.keyboard.press('b');
  await drag(page, bgPoints);
  const stroked = await waitSettled(page, 2);
  assert.equal(stroked.strokes, 1);
  const afterStroke = await (await get(`/api/v1/selections/${first.id}`)).json();
  assert.equal(afterStroke.strokes.length, 1);
  assert.equal(afterStroke.strokes[0].label, 'bg');
  assert.equal(afterStroke.polished, true, 'the stroke\'s answer was not polished');
  assert.equal(afterStroke.area_px, stroked.area, 'the page does not show the polished mask');
  assert.ok(!(await page.isDisabled('#sel-undo')));
  await page.screenshot({ path: path.join(shots, '11-selection-bg-stroke.png') });

  // Undo by Ctrl+Z: the stroke is gone and the first mask is back (from the history).
  await page.keyboard.press('Control+z');
  const undone = await waitRevision(page, 3);
  assert.equal(undone.strokes, 0);
  assert.equal(undone.area, first.area, 'undo did not restore the first mask');
  assert.ok(!(await page.isDisabled('#sel-redo')));
  // Redo by Ctrl+Shift+Z.
  await page.keyboard.press('Control+Shift+Z');
  const redone = await waitRevision(page, 4);
  assert.equal(redone.strokes, 1);
  assert.equal(redone.area, stroked.area, 'redo did not restore the stroke\'s mask');
  const now = await (await get(`/api/v1/selections/${first.id}`)).json();
  assert.equal(now.revision, 4);
  assert.equal(now.strokes.length, 1);

  const iou = await maskIou(first.id, labels, label);
  console.log(`# selection ${TARGET}: IoU rect only ${iouRect.toFixed(3)}, after bg stroke ${iou.toFixed(3)} (${redone.area} px, object ${box.area} px)`);
  assert.ok(iou >= 0.9, `mask IoU ${iou.toFixed(3)} with ${TARGET}'s labels < 0.9`);
  assert.ok(await overlayPixels(page, rect) > 100, 'overlay gone after redo');

  // The help lists the selection's shortcuts.
  await page.keyboard.press('?');
  await page.waitForSelector('#help:not([hidden])');
  const help = await page.textContent('#help-body');
  for (const want of ['Undo', 'Redo', 'Ctrl Z', 'Ctrl Shift Z', 'Smaller brush']) assert.ok(help?.includes(want), `help lacks "${want}"`);
  await page.screenshot({ path: path.join(shots, '12-help-selection.png') });
  await page.keyboard.press('Escape');
  assert.deepEqual(errors, [], 'uncaught errors in the page');
  await page.close();
});

test('stroke release to overlay drawn over 20 strokes; fast strokes supersede quietly', async () => {
  const page = await browser.context.newPage();
  /** @type {string[]} */
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const { labels, box } = await snapshotWithTarget(page);
  const rect = { x: box.x - MARGIN_PX, y: box.y - MARGIN_PX, width: box.width + 2 * MARGIN_PX, height: box.height + 2 * MARGIN_PX };
  assert.ok(rect.x >= 0 && rect.y >= 0 && rect.x + rect.width <= labels.width && rect.y + rect.height <= labels.height);
  await drag(page, [[rect.x, rect.y], [rect.x + rect.width, rect.y + rect.height]]);
  let rev = (await waitRevision(page, 1)).revision;

  // Alternate object strokes across the object's middle and background strokes in the margin.
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  /** @type {number[]} */
  const pageMs = [];
  /** @type {number[]} */
  const serverMs = [];
  /** @type {number[]} */
  const waitMs = [];
  /** @type {number[]} */
  const requestMs = [];
  for (let i = 0; i < 20; i++) {
    const fg = i % 2 === 0;
    await page.keyboard.press(fg ? 'f' : 'b');
    const t = (i % 5) / 5;
    const pts = /** @type {[number, number][]} */ (fg
      ? [[cx - box.width * 0.25, cy - box.height * (0.3 - 0.1 * t)], [cx + box.width * 0.25, cy - box.height * (0.3 - 0.1 * t)]]
      : [[rect.x + 3, rect.y + rect.height * (0.2 + 0.6 * t)], [rect.x + 3, rect.y + rect.height * (0.3 + 0.6 * t)]]);
    // The waiter is in the page before the gesture, so no test command runs while it is timed.
    const drawn = waitRevision(page, rev + 1);
    await drag(page, pts, { steps: 4 });
    rev = (await drawn).revision;
    const m = await page.evaluate(() => {
      const at = (/** @type {string} */ k) => Number(document.querySelector('#selection-latency')?.getAttribute(k));
      return { page: at('data-ms'), server: at('data-server-ms'), wait: at('data-wait-ms'), request: at('data-request-ms') };
    });
    pageMs.push(m.page);
    serverMs.push(m.server);
    waitMs.push(m.wait);
    requestMs.push(m.request);
  }
  const fmt = (/** @type {number[]} */ v) => `p50 ${percentile(v, 50).toFixed(1)} ms, p95 ${percentile(v, 95).toFixed(1)} ms, max ${Math.max(...v).toFixed(1)} ms`;
  // Baseline in the same run: the page's own fetch of the smallest route, idle (what the
  // browser and the HTTP server add on this machine before any segmentation).
  const floorMs = await page.evaluate(async () => {
    const t = [];
    for (let i = 0; i < 20; i++) {
      const t0 = performance.now();
      await (await fetch('/api/v1/version', { credentials: 'same-origin' })).json();
      t.push(performance.now() - t0);
    }
    return t;
  });
  console.log(`# baseline, the page's idle fetch of GET /api/v1/version (20): ${fmt(floorMs)}`);
  console.log(`# stroke release -> overlay drawn (${pageMs.length} strokes, 640x480): ${fmt(pageMs)}`);
  console.log(`# of which waiting to send: ${fmt(waitMs)}; request round trip: ${fmt(requestMs)}`);
  console.log(`# server time of those answers: ${fmt(serverMs)}`);
  assert.ok(pageMs.every((x) => Number.isFinite(x) && x > 0), `latency readout missing: ${pageMs}`);
  await page.screenshot({ path: path.join(shots, '13-selection-20-strokes.png') });

  // Three strokes without waiting: older ones may be superseded (409); the page shows no
  // error and ends with every stroke in place, as the server has them.
  const strokesBefore = (await waitRevision(page, rev)).strokes;
  await page.keyboard.press('b');
  for (let i = 0; i < 3; i++) {
    await drag(page, [[rect.x + rect.width - 3, rect.y + 5 + 10 * i], [rect.x + rect.width - 3, rect.y + 12 + 10 * i]], { steps: 1 });
  }
  await page.waitForFunction((n) => {
    const c = document.querySelector('#selection-canvas');
    return c?.getAttribute('data-busy') === 'false' && Number(c?.getAttribute('data-strokes')) === n;
  }, strokesBefore + 3, { timeout: 30000 });
  const final = await waitRevision(page, rev + 1);
  const server = await (await get(`/api/v1/selections/${final.id}`)).json();
  assert.equal(server.strokes.length, strokesBefore + 3);
  assert.equal(await page.getAttribute('#selection-info', 'data-tone'), '', 'the page shows an error');
  assert.deepEqual(errors, [], 'uncaught errors in the page');
  await page.close();
});

test('a rectangle drawn by touch starts a selection', async () => {
  const page = await browser.context.newPage();
  const { box } = await snapshotWithTarget(page);
  const at = await imageToClient(page);
  const a = at(box.x - MARGIN_PX, box.y - MARGIN_PX), b = at(box.x + box.width + MARGIN_PX, box.y + box.height + MARGIN_PX);
  // Real touch input through the DevTools protocol: Chromium turns it into pointer events
  // with pointerType "touch".
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 2 });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: a.x, y: a.y }] });
  for (let i = 1; i <= 8; i++) {
    const f = i / 8;
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: a.x + (b.x - a.x) * f, y: a.y + (b.y - a.y) * f }] });
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  const first = await waitRevision(page, 1);
  assert.ok(first.area > 0.5 * box.area, `touch selection mask ${first.area} px, object ${box.area}`);
  await page.close();
});
