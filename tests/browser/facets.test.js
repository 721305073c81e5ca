// The facet view of the operator page (issue 5, item 5; paper 001, sections 6 and 8) in
// Chromium against the real server on the rubble scene (scenes/arm_table.json while that
// does not exist): take a snapshot, compute the facets (Shift F), check that each facet's own
// color lies over its pixels (labels16.png decoded here), hover and Tab through facets,
// right-click a facet with a feasible grasp and find the menu items the server's facet doc
// lists (infeasible ones disabled with their reason), choose grasp and watch the job reach a
// terminal state with its progress shown; then "act here" on an object pixel no facet
// covers, the server's 400 for a pixel it refuses (the support: the page shows the message as
// it would for a pixel without depth), the long press, and the support plane by three points.
// The first part checks web/state/facets.js in node.
import { after, afterEach, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { REPO, apiClient, artifactsDir, launchBrowser, snapshotByButton, startServer } from './harness.js';
import { decodeGrayPng } from './png.js';
import {
  INITIAL_FACETS, facetAtPixel, facetMenuItems, facetsRequest, labelsFromRgba, reduceFacets, stepFacet,
} from '../../web/state/facets.js';

const shots = artifactsDir();
const extraShots = process.env.TANDEM_SCREENSHOTS ?? null;
/** A bound on hangs (physics runs as fast as it goes; a grasp is tens of simulated seconds), not a timing. */
const LONG_MS = 300000;
const TERMINAL = ['done', 'failed', 'cancelled'];

// --- web/state/facets.js in node ------------------------------------------------------------

/**
 * A 6x4 facet set with two facets (ids 2 and 5) and a support facet, and its facets.png as a
 * canvas would read it back (alpha 150, colors off by one from premultiplication).
 */
function tinySet() {
  const facet = (/** @type {number} */ id, /** @type {[number, number, number]} */ rgb, support = false) => ({
    id, pixel_count: 4, bbox_px: /** @type {[number, number, number, number]} */ ([0, 0, 5, 3]), centroid_px: /** @type {[number, number]} */ ([1, 1]),
    color_rgb: rgb, cog_m: /** @type {[number, number, number]} */ ([0, 0, 0]), cog_px: /** @type {[number, number]} */ ([1, 1]),
    axes: /** @type {any} */ ([[1, 0, 0], [0, 1, 0], [0, 0, 1]]), axes_px: [[2, 1], [1, 2], [1, 1]],
    extent_m: /** @type {[number, number, number]} */ ([0.1, 0.05, 0.02]), normal: /** @type {[number, number, number]} */ ([0, 0, 1]),
    cog_height_m: 0.01, top_height_m: 0.02, grasp_width_m: 0.05, is_support: support, object: null,
    actions: support ? [] : [{ kind: /** @type {const} */ ('grasp'), feasible: true, reason: '' },
      { kind: /** @type {const} */ ('pull'), feasible: false, reason: 'no IK for the launch pose' }],
  });
  const set = {
    id: 'facets-0001', snapshot_id: 'snap-1', width: 6, height: 4,
    support: { n: /** @type {[number, number, number]} */ ([0, 0, 1]), d: -0.75, source: /** @type {const} */ ('table') },
    timings_ms: { total: 1 },
    facets: [facet(2, [230, 25, 75]), facet(5, [60, 180, 75]), facet(1, [128, 128, 128], true)],
  };
  // Columns 0-1 facet 2, columns 3-4 facet 5, the rest transparent.
  const rgba = new Uint8ClampedArray(6 * 4 * 4);
  for (let v = 0; v < 4; v++) {
    for (let u = 0; u < 6; u++) {
      const p = 4 * (v * 6 + u);
      const c = u < 2 ? [231, 24, 75] : u === 3 || u === 4 ? [60, 181, 74] : null;
      if (c) rgba.set([...c, 150], p);
    }
  }
  return { set, rgba };
}

describe('web/state/facets.js', () => {
  test('facets.png colors map back to facet ids; the support never matches', () => {
    const { set, rgba } = tinySet();
    const labels = labelsFromRgba(rgba, 6, 4, set);
    assert.deepEqual([...labels.slice(0, 6)], [2, 2, 0, 5, 5, 0]);
    assert.equal(facetAtPixel(set, labels, 0.4, 2), 2);
    assert.equal(facetAtPixel(set, labels, 2, 2), null);
    assert.equal(facetAtPixel(set, labels, 6, 0), null, 'off the image');
  });

  test('Tab order wraps over the actionable facets; the menu lists grasp, push, pull', () => {
    const { set } = tinySet();
    assert.equal(stepFacet(set, null, 1), 2);
    assert.equal(stepFacet(set, 2, 1), 5);
    assert.equal(stepFacet(set, 5, 1), 2);
    assert.equal(stepFacet(set, 2, -1), 5);
    const items = facetMenuItems(set.facets[0]);
    assert.deepEqual(items.map((i) => i.kind), ['grasp', 'push', 'pull']);
    assert.equal(items[0].feasible, true);
    assert.equal(items[1].feasible, false, 'a kind the doc does not list is not offered');
    assert.equal(items[2].reason, 'no IK for the launch pose');
  });

  test('support points: three per snapshot go into the request; a new set resets the choice', () => {
    let s = reduceFacets(INITIAL_FACETS, { type: 'facets/show', on: true });
    for (const [u, v] of [[10.4, 20], [30, 40.6], [50, 60]]) s = reduceFacets(s, { type: 'facets/support-point', snapshotId: 'snap-1', u, v });
    assert.deepEqual(facetsRequest(s, 'snap-1'), { support_points_px: [[10, 20], [30, 41], [50, 60]] });
    assert.deepEqual(facetsRequest(s, 'snap-2'), {}, 'points belong to their snapshot');
    s = reduceFacets(s, { type: 'facets/support-point', snapshotId: 'snap-1', u: 1, v: 1 });
    assert.equal(s.supportPoints.length, 1, 'a fourth point starts again');
    s = reduceFacets(s, { type: 'facets/select', facet: 5 });
    s = reduceFacets(s, { type: 'facets/computed', set: tinySet().set });
    assert.equal(s.selected, null);
  });
});

// --- The page in Chromium -------------------------------------------------------------------

describe('facet view in Chromium', () => {
  /** @type {Awaited<ReturnType<typeof startServer>>} */
  let server;
  /** @type {Awaited<ReturnType<typeof launchBrowser>>} */
  let browser;
  // $TANDEM_FACETS_SCENE overrides (a scene path, or "default" for the server's own).
  const rubble = path.join(REPO, 'scenes/rubble.json');
  const wanted = process.env.TANDEM_FACETS_SCENE ?? (existsSync(rubble) ? rubble : path.join(REPO, 'scenes/arm_table.json'));
  const sceneArgs = wanted === 'default' ? [] : ['--scene', wanted];

  before(async () => {
    server = await startServer([...sceneArgs, '--sim-speed', '0']);
    browser = await launchBrowser();
  });
  after(async () => {
    await browser?.close();
    await server?.stop();
  });
  // A failed test leaves its page open and maybe a job waiting; the next one starts clean.
  afterEach(async () => {
    for (const p of browser?.context.pages() ?? []) await p.close();
    for (const j of (await get('/api/v1/jobs')).jobs) {
      if (!TERMINAL.includes(j.state)) await call(`/api/v1/jobs/${j.id}/cancel`, { method: 'POST', body: '{}' });
    }
  });

  /** @param {string} url @param {RequestInit} [init] */
  const call = (url, init) => apiClient(server).call(url, init);
  /** @param {string} url */
  const get = (url) => apiClient(server).get(url);

  /** @param {import('playwright-core').Page} page @param {string} name */
  async function screenshot(page, name) {
    await page.screenshot({ path: path.join(shots, name) });
    if (extraShots) await page.screenshot({ path: path.join(extraShots, name) });
  }

  /** Opens the page and takes a snapshot with the button; resolves to its JSON. @param {import('playwright-core').Page} page */
  async function openWithSnapshot(page) {
    await page.goto(server.url);
    await page.waitForSelector('#conn[data-tone="ok"]', { timeout: 30000 });
    await page.waitForSelector('#robot-panel[data-available="true"]', { timeout: 30000 });
    return snapshotByButton(page);
  }

  /** Shift F, then the facet set the page drew. @param {import('playwright-core').Page} page */
  async function showFacets(page) {
    const [answer] = await Promise.all([
      page.waitForResponse((r) => r.request().method() === 'POST' && /\/facets$/.test(new URL(r.url()).pathname), { timeout: 120000 }),
      page.keyboard.press('Shift+F'),
    ]);
    assert.equal(answer.status(), 201, await answer.text());
    const set = await answer.json();
    await page.waitForSelector(`#facet-canvas[data-drawn="${set.id}"]`, { timeout: 30000, state: 'attached' });
    return set;
  }

  /**
   * Maps image pixels (centers at integers) to client and to facet-canvas device pixels.
   * @param {import('playwright-core').Page} page @param {{ width: number, height: number }} img
   */
  async function mapping(page, img) {
    const m = await page.evaluate(() => {
      const c = /** @type {HTMLCanvasElement} */ (document.querySelector('#facet-canvas'));
      const r = c.getBoundingClientRect();
      return { left: r.left, top: r.top, w: r.width, h: r.height, cw: c.width };
    });
    const s = Math.min(m.w / img.width, m.h / img.height);
    const ox = (m.w - img.width * s) / 2, oy = (m.h - img.height * s) / 2;
    const dpr = m.cw / m.w;
    return {
      client: (/** @type {number} */ u, /** @type {number} */ v) => ({ x: m.left + ox + (u + 0.5) * s, y: m.top + oy + (v + 0.5) * s }),
      device: (/** @type {number} */ u, /** @type {number} */ v) => [Math.floor((ox + (u + 0.5) * s) * dpr), Math.floor((oy + (v + 0.5) * s) * dpr)],
    };
  }

  /** RGBA of device pixels of the facet layer. @param {import('playwright-core').Page} page @param {number[][]} pts */
  async function layerPixels(page, pts) {
    return page.evaluate((pts) => {
      const c = /** @type {HTMLCanvasElement} */ (document.querySelector('#facet-canvas'));
      const ctx = /** @type {CanvasRenderingContext2D} */ (c.getContext('2d'));
      return pts.map(([x, y]) => Array.from(ctx.getImageData(x, y, 1, 1).data));
    }, pts);
  }

  /** Distance from p to the segment a-b. @param {number[]} p @param {number[]} a @param {number[]} b */
  function segmentDistance(p, a, b) {
    const dx = b[0] - a[0], dy = b[1] - a[1];
    const t = Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy || 1)));
    return Math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
  }

  /**
   * Whether the page draws a mark near image pixel p: a COG circle, an axis line or the id
   * label of any facet (those cover the facet colors there).
   * @param {any[]} facets @param {number[]} p
   */
  function nearMark(facets, p) {
    return facets.some((f) => {
      if (!f.cog_px) return false;
      const [x, y] = f.cog_px;
      if (Math.hypot(p[0] - x, p[1] - y) < 9) return true;
      if (p[0] > x + 2 && p[0] < x + 30 && p[1] > y - 22 && p[1] < y + 2) return true;
      return f.axes_px.some((/** @type {number[] | null} */ e) => e && segmentDistance(p, f.cog_px, e) < 6);
    });
  }

  /**
   * One interior pixel per facet (its 5x5 neighbourhood all that facet) clear of every mark,
   * the one nearest the facet's centroid; null when there is none.
   * @param {{ width: number, height: number, data: Uint16Array }} labels @param {any} f @param {any[]} all
   */
  function interiorPixel(labels, f, all) {
    const { width: w } = labels;
    let best = null, bestD = Infinity;
    const [u0, v0, u1, v1] = f.bbox_px;
    for (let v = Math.max(2, v0); v <= Math.min(labels.height - 3, v1); v++) {
      for (let u = Math.max(2, u0); u <= Math.min(w - 3, u1); u++) {
        if (labels.data[v * w + u] !== f.id) continue;
        if (nearMark(all, [u, v])) continue;
        let inside = true;
        for (let dv = -2; dv <= 2 && inside; dv++) for (let du = -2; du <= 2; du++) if (labels.data[(v + dv) * w + u + du] !== f.id) { inside = false; break; }
        if (!inside) continue;
        const d = Math.hypot(u - f.centroid_px[0], v - f.centroid_px[1]);
        if (d < bestD) { bestD = d; best = [u, v]; }
      }
    }
    return best;
  }

  /** The 3D view's RGBA. @param {import('playwright-core').Page} page @returns {Promise<number[]>} */
  const orbitPixels = (page) => page.evaluate(() => {
    const c = /** @type {HTMLCanvasElement} */ (document.querySelector('#orbit-canvas'));
    return Array.from(c.getContext('2d')?.getImageData(0, 0, c.width, c.height).data ?? []);
  });

  /** @param {import('playwright-core').Page} page @param {string} key @returns {Promise<(string | null)[]>} */
  const recorded = (page, key) => page.evaluate((k) => /** @type {any} */ (window)[k], key);

  /**
   * Chooses a menu item and returns the job the POST created (201), after the page shows it
   * in a terminal state; also the progress values its bar showed.
   * @param {import('playwright-core').Page} page @param {string} selector
   */
  async function chooseAndWatch(page, selector) {
    // Every value the featured job's bar takes, with the job it belonged to.
    await page.evaluate(() => {
      const bar = /** @type {HTMLElement} */ (document.querySelector('#job-bar'));
      const panel = /** @type {HTMLElement} */ (document.querySelector('#robot-panel'));
      const w = /** @type {any} */ (window);
      w.progress = [];
      new MutationObserver(() => w.progress.push([panel.dataset.job, bar.dataset.progress])).observe(bar, { attributes: true, attributeFilter: ['data-progress'] });
    });
    const [posted] = await Promise.all([
      page.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/v1/jobs', { timeout: 30000 }),
      page.click(selector),
    ]);
    const body = await posted.json();
    assert.equal(posted.status(), 201, JSON.stringify(body));
    await page.waitForSelector('#facet-menu', { state: 'hidden' });
    // The robot does not move until Enter (issue 9, item 5): the job plans its launch and
    // approach, waits with the preview shown and the path in the 3D view.
    await page.waitForSelector(`#robot-panel[data-job="${body.id}"][data-job-state="awaiting_confirmation"]`, { timeout: LONG_MS, state: 'attached' });
    const waiting = await get(`/api/v1/jobs/${body.id}`);
    assert.equal(waiting.state, 'awaiting_confirmation');
    assert.equal(waiting.preview?.status, 'planned', JSON.stringify(waiting.preview));
    assert.ok(waiting.preview.tool_path_m.length >= 2, 'no previewed path');
    const moved = (await get('/api/v1/state')).robot;
    await page.waitForSelector(`#orbit-overlay[data-plan="${body.id}"]`, { timeout: 30000, state: 'attached' });
    assert.ok(Number(await page.getAttribute('#orbit-overlay', 'data-plan-cover')) > 0, 'the previewed path is outside the 3D view');
    assert.match(await page.textContent('#job-preview') ?? '', /\w/, 'no preview text');
    // Still waiting a moment later: nothing ran without the operator.
    await page.waitForTimeout(500);
    assert.equal((await get(`/api/v1/jobs/${body.id}`)).state, 'awaiting_confirmation', 'the facet job ran without Enter');
    const still = (await get('/api/v1/state')).robot;
    assert.deepEqual(still.joints.map((/** @type {any} */ j) => j.position.toFixed(3)), moved.joints.map((/** @type {any} */ j) => j.position.toFixed(3)), 'the arm moved before Enter');
    await page.keyboard.press('Enter');
    await page.waitForFunction((id) => {
      const st = document.querySelector(`#job-list li[data-job="${id}"]`)?.getAttribute('data-state');
      return st === 'done' || st === 'failed' || st === 'cancelled';
    }, body.id, { timeout: LONG_MS });
    const seen = /** @type {[string, string | undefined][]} */ (/** @type {unknown} */ (await recorded(page, 'progress')));
    const progress = seen.filter(([id, p]) => id === body.id && p !== undefined).map(([, p]) => Number(p));
    const job = await get(`/api/v1/jobs/${body.id}`);
    return { request: JSON.parse(posted.request().postData() ?? '{}'), job, progress };
  }

  /** @param {any} job @param {number[]} progress */
  function assertTerminal(job, progress) {
    assert.ok(TERMINAL.includes(job.state), `job ${job.id} is ${job.state}`);
    assert.notEqual(job.state, 'cancelled', `job ${job.id} was cancelled: ${job.message}`);
    assert.equal(job.kind, 'compliant');
    if (job.state === 'failed') assert.ok(job.message || job.outcome?.reason, `failed without a reason: ${JSON.stringify(job)}`);
    assert.ok(job.outcome, 'no outcome');
    assert.ok(progress.length >= 2, `progress values shown: ${progress}`);
    for (let i = 1; i < progress.length; i++) assert.ok(progress[i] >= progress[i - 1], `progress went back: ${progress}`);
    if (job.state === 'done') assert.equal(progress.at(-1), 1, `the bar ends at ${progress.at(-1)}`);
  }

  test('facets over the snapshot, hover, keys, right-click menu from the facet doc, grasp runs as a job', async () => {
    const page = await browser.context.newPage();
    /** @type {string[]} */
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const snap = await openWithSnapshot(page);
    const set = await showFacets(page);
    assert.equal(set.snapshot_id, snap.id);
    const doc = await get(`/api/v1/facets/${set.id}`);
    // Facets off the support or out of the arm's reach are hidden unless Y shows them all.
    const all = doc.facets.filter((/** @type {any} */ f) => !f.is_support);
    const facets = all.filter((/** @type {any} */ f) => f.in_work_area);
    const offArea = all.filter((/** @type {any} */ f) => !f.in_work_area);
    console.log(`# ${set.id}: ${facets.length} facets in the work area (+${offArea.length} off it, +${doc.facets.length - all.length} support), ${Math.round(doc.timings_ms.total)} ms, support ${doc.support.source}`);
    assert.ok(facets.length > 0, 'no facets on the scene');
    for (const f of offArea) assert.ok(f.work_area_reason, `facet ${f.id} is off the work area without a reason`);
    assert.match(await page.textContent('#facet-count') ?? '', new RegExp(`^${facets.length} facet`));
    if (offArea.length) assert.match(await page.textContent('#facet-count') ?? '', new RegExp(`\\(\\+${offArea.length} hidden\\)`));
    const labels = decodeGrayPng(/** @type {Buffer} */ (await get(`/api/v1/facets/${set.id}/labels16.png`)));
    assert.equal(labels.width, doc.width);

    // Each facet's color lies over its own pixels in the page's layer.
    const map = await mapping(page, doc);
    const samples = facets.map((/** @type {any} */ f) => ({ f, px: interiorPixel(labels, f, facets) })).filter((/** @type {any} */ x) => x.px);
    assert.ok(samples.length > 0, 'no facet has an interior pixel');
    const colors = await layerPixels(page, samples.map((/** @type {any} */ x) => map.device(x.px[0], x.px[1])));
    const matching = samples.filter((/** @type {any} */ x, /** @type {number} */ i) => {
      const c = colors[i];
      return c[3] > 100 && Math.max(...x.f.color_rgb.map((/** @type {number} */ k, /** @type {number} */ j) => Math.abs(k - c[j]))) <= 12;
    });
    console.log(`# facet colors found over ${matching.length} of ${samples.length} facets' interior pixels`);
    assert.ok(matching.length >= 0.8 * samples.length, `facet colors over their pixels: ${matching.length} of ${samples.length}`);

    // Hover: the facet under the mouse is named and tinted.
    const probe = matching[0] ?? samples[0];
    const at = map.client(probe.px[0], probe.px[1]);
    const before = (await layerPixels(page, [map.device(probe.px[0], probe.px[1])]))[0];
    await page.mouse.move(at.x, at.y);
    await page.waitForSelector(`#facet-canvas[data-hover="${probe.f.id}"]`, { state: 'attached', timeout: 5000 });
    const hovered = (await layerPixels(page, [map.device(probe.px[0], probe.px[1])]))[0];
    assert.notDeepEqual(hovered, before, 'the hovered facet is not highlighted');
    assert.match(await page.textContent('#facet-info') ?? '', new RegExp(`facet ${probe.f.id}\\b`));

    // Keys: Tab chooses the facets in id order, Enter opens the menu with the focus in it,
    // Esc closes the menu and does not stop the robot.
    await page.mouse.move(5, 5);
    const view0 = await orbitPixels(page);
    await page.keyboard.press('Tab');
    const ids = facets.map((/** @type {any} */ f) => f.id).sort((/** @type {number} */ a, /** @type {number} */ b) => a - b);
    assert.equal(await page.getAttribute('#facet-canvas', 'data-selected'), String(ids[0]));
    if (ids.length > 1) {
      await page.keyboard.press('Tab');
      assert.equal(await page.getAttribute('#facet-canvas', 'data-selected'), String(ids[1]));
      await page.keyboard.press('Shift+Tab');
      assert.equal(await page.getAttribute('#facet-canvas', 'data-selected'), String(ids[0]));
    }
    // The 3D view is fetched with the chosen facet (the server draws its COG and axes).
    await page.waitForSelector(`#orbit-canvas[data-facet="${set.id}:${ids[0]}"]`, { state: 'attached', timeout: 30000 });
    const view1 = await orbitPixels(page);
    let changed = 0;
    if (view0.length === view1.length) for (let i = 0; i < view1.length; i += 4) if (Math.abs(view1[i] - view0[i]) + Math.abs(view1[i + 1] - view0[i + 1]) + Math.abs(view1[i + 2] - view0[i + 2]) > 60) changed++;
    console.log(`# 3D view with facet ${ids[0]}'s axes: ${changed} pixels changed`);
    assert.ok(changed > 10, `the 3D view did not change with the chosen facet: ${changed} pixels`);
    await page.keyboard.press('Enter');
    await page.waitForSelector(`#facet-menu[data-facet="${ids[0]}"]`, { timeout: 5000 });
    assert.ok(await page.evaluate(() => document.querySelector('#facet-menu')?.contains(document.activeElement)), 'the menu has no focus');
    await page.keyboard.press('Escape');
    await page.waitForSelector('#facet-menu', { state: 'hidden' });
    assert.equal(await page.getAttribute('#estop-btn', 'data-engaged'), 'false', 'Esc closing the menu engaged the e-stop');

    // Right-click a facet: the menu shows grasp, push and pull as the doc says (the hit test
    // reads the facet ids, so any interior pixel of a facet will do, marks or not).
    // Pixels of hidden facets are not drawn: no hidden facet's color over its pixels.
    const hiddenSamples = offArea.map((/** @type {any} */ f) => ({ f, px: interiorPixel(labels, f, []) })).filter((/** @type {any} */ x) => x.px).slice(0, 8);
    const hiddenColors = await layerPixels(page, hiddenSamples.map((/** @type {any} */ x) => map.device(x.px[0], x.px[1])));
    const drawnHidden = hiddenSamples.filter((/** @type {any} */ x, /** @type {number} */ i) => hiddenColors[i][3] > 100
      && Math.max(...x.f.color_rgb.map((/** @type {number} */ k, /** @type {number} */ j) => Math.abs(k - hiddenColors[i][j]))) <= 12);
    assert.equal(drawnHidden.length, 0, `hidden facets drawn: ${drawnHidden.map((/** @type {any} */ x) => x.f.id)}`);

    const targets = facets.map((/** @type {any} */ f) => ({ f, px: interiorPixel(labels, f, []) })).filter((/** @type {any} */ x) => x.px);
    const withInfeasible = targets.find((/** @type {any} */ x) => x.f.actions.some((/** @type {any} */ a) => !a.feasible));
    for (const x of [...new Set([withInfeasible, ...targets])].filter(Boolean).slice(0, 2)) {
      const p = map.client(x.px[0], x.px[1]);
      await page.mouse.click(p.x, p.y, { button: 'right' });
      await page.waitForSelector(`#facet-menu[data-facet="${x.f.id}"]`, { timeout: 5000 });
      const items = await page.$$eval('#facet-menu button[data-target="facet"]', (bs) => bs.map((b) => ({
        action: b.getAttribute('data-action'), disabled: /** @type {HTMLButtonElement} */ (b).disabled, reason: b.getAttribute('data-reason'),
      })));
      assert.deepEqual(items.map((i) => i.action), ['grasp', 'push', 'pull']);
      for (const it of items) {
        const a = x.f.actions.find((/** @type {any} */ y) => y.kind === it.action);
        assert.equal(it.disabled, !a?.feasible, `${it.action} on facet ${x.f.id}: disabled ${it.disabled}, doc ${JSON.stringify(a)}`);
        if (a && !a.feasible) assert.equal(it.reason, a.reason, `the reason shown for ${it.action}`);
      }
      const here = await page.$$eval('#facet-menu button[data-target="pixel"]', (bs) => bs.map((b) => b.getAttribute('data-action')));
      assert.deepEqual(here, ['grasp', 'push', 'pull'], 'act-here items');
      if (x === withInfeasible) {
        const shown = await page.textContent('#facet-menu');
        const why = x.f.actions.find((/** @type {any} */ a) => !a.feasible).reason;
        assert.ok(shown?.includes(why), `the menu does not say "${why}"`);
        console.log(`# facet ${x.f.id}: infeasible shown with its reason "${why}"`);
        await screenshot(page, 'f_menu.png');
      }
      await page.keyboard.press('Escape');
      await page.waitForSelector('#facet-menu', { state: 'hidden' });
    }

    // Grasp a facet that offers it: the job runs and ends, the bar showed its progress.
    const graspable = targets.filter((/** @type {any} */ x) => x.f.actions.some((/** @type {any} */ a) => a.kind === 'grasp' && a.feasible))
      .sort((/** @type {any} */ a, /** @type {any} */ b) => b.f.pixel_count - a.f.pixel_count)[0];
    assert.ok(graspable, `no facet offers a feasible grasp: ${JSON.stringify(facets.map((/** @type {any} */ f) => [f.id, f.actions]))}`);
    const g = map.client(graspable.px[0], graspable.px[1]);
    await page.mouse.click(g.x, g.y, { button: 'right' });
    await page.waitForSelector(`#facet-menu[data-facet="${graspable.f.id}"]`, { timeout: 5000 });
    await screenshot(page, 'f_facets.png');
    const { request, job, progress } = await chooseAndWatch(page, '#facet-menu button[data-target="facet"][data-action="grasp"]');
    assert.deepEqual(request.facet, { facets_id: set.id, id: graspable.f.id });
    assert.equal(request.action, 'grasp');
    assert.equal(request.confirm_first, true, 'the page asks for the preview unless "act now" is on');
    assert.deepEqual(job.facet, { facets_id: set.id, id: graspable.f.id });
    assert.equal(job.action, 'grasp');
    assertTerminal(job, progress);
    console.log(`# grasp facet ${graspable.f.id} (${graspable.f.object ?? 'no object'}): ${job.state} · ${job.outcome.status} ${job.outcome.reason} · lifted ${job.outcome.lifted} · in bin ${job.outcome.in_bin} · ${progress.length} progress values`);
    assert.match(await page.textContent(`#job-list li[data-job="${job.id}"]`) ?? '', new RegExp(`grasp facet ${graspable.f.id}`));
    await screenshot(page, 'f_grasp_done.png');
    assert.deepEqual(errors, [], 'uncaught errors in the page');
    await page.close();
  });

  test('act here: an object pixel no facet covers gets a job; a support pixel the server\'s 400', async () => {
    const page = await browser.context.newPage();
    /** @type {string[]} */
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    try {
      const snap = await openWithSnapshot(page);
      const set = await showFacets(page);
      const doc = await get(`/api/v1/facets/${set.id}`);
      const labels = decodeGrayPng(/** @type {Buffer} */ (await get(`/api/v1/facets/${set.id}/labels16.png`)));
      const objects = decodeGrayPng(/** @type {Buffer} */ (await get(`/api/v1/snapshots/${snap.id}/labels16.png`)));
      const map = await mapping(page, doc);
      const kind = new Map(doc.facets.map((/** @type {any} */ f) => [f.id, f.is_support ? 'support' : 'object']));
      const sceneLabels = new Set((await get('/api/v1/state')).scene.objects.map((/** @type {any} */ o) => o.label));

      // A pixel of the support: the server refuses to act there (400, field "pixel") and the page says why.
      const support = doc.facets.filter((/** @type {any} */ f) => f.is_support).sort((/** @type {any} */ a, /** @type {any} */ b) => b.pixel_count - a.pixel_count)[0];
      assert.ok(support, 'no support facet');
      const sp = interiorPixel(labels, support, []);
      assert.ok(sp, 'no interior pixel of the support');
      let p = map.client(sp[0], sp[1]);
      await page.mouse.click(p.x, p.y, { button: 'right' });
      await page.waitForSelector('#facet-menu:not([hidden])', { timeout: 5000 });
      assert.equal(await page.getAttribute('#facet-menu', 'data-facet'), '', 'the support offered as a facet');
      const [answer] = await Promise.all([
        page.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/v1/jobs', { timeout: 30000 }),
        page.click('#facet-menu button[data-target="pixel"][data-action="push"]'),
      ]);
      assert.equal(answer.status(), 400);
      const err = (await answer.json()).error;
      assert.equal(err.field, 'pixel');
      await page.waitForFunction((m) => document.querySelector('#facet-info')?.textContent?.includes(m), err.message, { timeout: 5000 });
      assert.ok((await page.textContent('#robot-error'))?.includes(err.message), 'the robot panel does not show the refusal');
      console.log(`# act here on the support at ${sp}: 400 "${err.message}" shown`);

      // An object's pixel that no object facet covers (perception dropped it), well inside the
      // object; else the largest object facet's centroid ("act here" works on any pixel).
      /** @type {number[] | null} */
      let target = null;
      const w = objects.width;
      for (let v = 3; v < objects.height - 3 && !target; v++) {
        for (let u = 3; u < w - 3; u++) {
          const id = objects.data[v * w + u];
          if (!sceneLabels.has(id) || labels.data[v * w + u] !== 0) continue;
          let inside = true;
          for (let dv = -3; dv <= 3 && inside; dv++) for (let du = -3; du <= 3; du++) if (objects.data[(v + dv) * w + u + du] !== id) { inside = false; break; }
          if (inside) { target = [u, v]; break; }
        }
      }
      const uncovered = target !== null;
      if (!target) {
        const big = doc.facets.filter((/** @type {any} */ f) => !f.is_support).sort((/** @type {any} */ a, /** @type {any} */ b) => b.pixel_count - a.pixel_count)[0];
        target = interiorPixel(labels, big, []);
      }
      assert.ok(target, 'no pixel to act on');
      p = map.client(target[0], target[1]);
      await page.mouse.click(p.x, p.y, { button: 'right' });
      await page.waitForSelector('#facet-menu:not([hidden])', { timeout: 5000 });
      assert.equal(await page.getAttribute('#facet-menu', 'data-pixel'), `${target[0]},${target[1]}`);
      const { request, job, progress } = await chooseAndWatch(page, '#facet-menu button[data-target="pixel"][data-action="push"]');
      assert.deepEqual(request.pixel, { snapshot_id: snap.id, u: target[0], v: target[1] });
      assert.equal(job.facet ?? null, null);
      assert.equal(job.target_m.length, 3);
      assertTerminal(job, progress);
      console.log(`# act here (push) at ${target}${uncovered ? ' (an object pixel no facet covers)' : ' (in a facet)'}: ${job.state} · ${job.outcome.status} · moved ${(100 * job.outcome.object_moved_m).toFixed(1)} cm`);

      // Live instead of the snapshot: the facets stay on top of the live image.
      await page.keyboard.press('5');
      await page.waitForSelector(`#snapshot-canvas[data-drawn="${snap.id}:live"]`, { state: 'attached', timeout: 10000 });
      assert.equal(await page.getAttribute('#facet-canvas', 'data-drawn'), set.id);
      await screenshot(page, 'f_live.png');
      await page.keyboard.press('1');
      assert.deepEqual(errors, [], 'uncaught errors in the page');
    } finally {
      await page.close();
    }
  });

  test('a long press opens the menu by touch', async () => {
    const page = await browser.context.newPage();
    await openWithSnapshot(page);
    const set = await showFacets(page);
    const doc = await get(`/api/v1/facets/${set.id}`);
    const f = doc.facets.find((/** @type {any} */ x) => !x.is_support && x.cog_px);
    assert.ok(f, 'no facet');
    const map = await mapping(page, doc);
    const p = map.client(f.centroid_px[0], f.centroid_px[1]);
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 2 });
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: p.x, y: p.y }] });
    // Held: the menu opens while the finger is still down (the page's long press, not a timed assertion).
    await page.waitForSelector('#facet-menu:not([hidden])', { timeout: 5000 });
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    const [mu, mv] = (await page.getAttribute('#facet-menu', 'data-pixel'))?.split(',').map(Number) ?? [];
    assert.ok(Math.abs(mu - f.centroid_px[0]) <= 1 && Math.abs(mv - f.centroid_px[1]) <= 1, `menu at ${mu}, ${mv}, pressed at ${f.centroid_px}`);
    await page.close();
  });

  test('support plane by three points: O and three clicks recompute on the operator\'s plane; Shift O goes back', async () => {
    const page = await browser.context.newPage();
    /** @type {string[]} */
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await openWithSnapshot(page);
    const first = await showFacets(page);
    const map = await mapping(page, first);
    // Three pixels of the largest support facet (the table top), spread over its bounding box.
    const labels = decodeGrayPng(/** @type {Buffer} */ (await get(`/api/v1/facets/${first.id}/labels16.png`)));
    const support = first.facets.filter((/** @type {any} */ f) => f.is_support).sort((/** @type {any} */ a, /** @type {any} */ b) => b.pixel_count - a.pixel_count)[0];
    assert.ok(support, 'no support facet');
    /** @type {number[][]} */
    const pts = [];
    const [u0, v0, u1, v1] = support.bbox_px;
    for (const [fu, fv] of [[0.2, 0.8], [0.8, 0.8], [0.5, 0.3]]) {
      const u = Math.round(u0 + fu * (u1 - u0)), v = Math.round(v0 + fv * (v1 - v0));
      // The nearest pixel of the support facet to that spot.
      let best = null, bd = Infinity;
      for (let y = v0; y <= v1; y++) for (let x = u0; x <= u1; x++) {
        if (labels.data[y * labels.width + x] !== support.id) continue;
        const d = Math.hypot(x - u, y - v);
        if (d < bd) { bd = d; best = [x, y]; }
      }
      assert.ok(best);
      pts.push(best);
    }
    await page.keyboard.press('o');
    assert.equal(await page.getAttribute('#support-btn', 'aria-pressed'), 'true');
    const answered = page.waitForResponse((r) => r.request().method() === 'POST' && /\/facets$/.test(new URL(r.url()).pathname), { timeout: 60000 });
    for (const [u, v] of pts) {
      const p = map.client(u, v);
      await page.mouse.click(p.x, p.y);
    }
    const answer = await answered;
    assert.deepEqual(JSON.parse(answer.request().postData() ?? '{}').support_points_px, pts);
    assert.equal(answer.status(), 201, await answer.text());
    const second = await answer.json();
    assert.equal(second.support.source, 'operator');
    await page.waitForSelector(`#facet-canvas[data-drawn="${second.id}"]`, { timeout: 30000, state: 'attached' });
    assert.equal(await page.getAttribute('#facet-canvas', 'data-support'), '3');
    assert.match(await page.textContent('#facet-count') ?? '', /support operator/);
    console.log(`# operator support: ${second.facets.filter((/** @type {any} */ f) => !f.is_support).length} facets (table: ${first.facets.filter((/** @type {any} */ f) => !f.is_support).length}), n ${second.support.n.map((/** @type {number} */ x) => x.toFixed(3))}`);
    // 4: the normals of that set under the facets.
    await page.keyboard.press('4');
    await page.waitForSelector(`#snapshot-canvas[data-drawn$=":normals:${second.id}"]`, { state: 'attached', timeout: 10000 });
    // Shift O forgets the points: the next set is on the table again.
    const [back] = await Promise.all([
      page.waitForResponse((r) => r.request().method() === 'POST' && /\/facets$/.test(new URL(r.url()).pathname), { timeout: 60000 }),
      page.keyboard.press('Shift+O'),
    ]);
    assert.deepEqual(JSON.parse(back.request().postData() ?? '{}'), {});
    assert.notEqual((await back.json()).support.source, 'operator');
    assert.equal(await page.getAttribute('#facet-canvas', 'data-support'), '0');
    await page.keyboard.press('1');
    assert.deepEqual(errors, [], 'uncaught errors in the page');
    await page.close();
  });

  test('clear table: Q while e-stopped says why; Stop cancels the current action and the badge follows the server to "stopped"', async () => {
    const page = await browser.context.newPage();
    /** @type {string[]} */
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await openWithSnapshot(page);
    // E-stopped: Q is refused with the reason in the panel.
    await page.keyboard.press('Pause');
    await page.waitForSelector('#estop-btn[data-engaged="true"]', { timeout: 5000 });
    await page.keyboard.press('q');
    await page.waitForFunction(() => /e-stop/.test(document.querySelector('#clearing-error')?.textContent ?? ''), null, { timeout: 5000 });
    assert.equal((await get('/api/v1/clearing')).state === 'running', false, 'the clearing started while e-stopped');
    await page.keyboard.press('Control+Shift+E');
    await page.waitForSelector('#estop-btn[data-engaged="false"]', { timeout: 10000 });
    await page.waitForSelector('#clearing-error', { state: 'hidden', timeout: 5000 });
    // Every badge value the page shows, and the server's record at the end.
    await page.evaluate(() => {
      const b = /** @type {HTMLElement} */ (document.querySelector('#clearing-state'));
      const w = /** @type {any} */ (window);
      w.badges = [b.textContent];
      new MutationObserver(() => w.badges.push(b.textContent)).observe(b, { childList: true, characterData: true, subtree: true });
    });
    await page.keyboard.press('q');
    await page.waitForSelector('#clearing-state:text("running")', { timeout: 30000 });
    // Stop once the task's first job moves the arm: that job is cancelled at once.
    const deadline = Date.now() + LONG_MS;
    /** @type {any} */
    let running = null;
    while (!running && Date.now() < deadline) {
      running = (await get('/api/v1/jobs')).jobs.find((/** @type {any} */ j) => j.origin === 'clearing' && j.state === 'running');
      if (!running) await page.waitForTimeout(50);
    }
    assert.ok(running, 'the clearing task never moved the arm');
    await page.click('#clearing-stop');
    await page.waitForSelector('#clearing-state:text("stopped")', { timeout: 30000 });
    const doc = await get('/api/v1/clearing');
    assert.equal(doc.state, 'stopped', JSON.stringify(doc));
    const job = await get(`/api/v1/jobs/${running.id}`);
    assert.equal(job.state, 'cancelled', `Stop did not cancel the running action: ${job.state}`);
    const badges = /** @type {string[]} */ (await page.evaluate(() => /** @type {any} */ (window).badges));
    console.log(`# clearing badge: ${badges.join(' -> ')}; job ${job.id} ${job.state} at ${job.stage}`);
    assert.equal(badges.at(-1), 'stopped');
    assert.ok(!badges.slice(badges.indexOf('stopped')).includes('running'), `the badge went back to running: ${badges}`);
    // Still "stopped" a moment later, as the server says.
    await page.waitForTimeout(1000);
    assert.equal(await page.textContent('#clearing-state'), 'stopped');
    assert.equal((await get('/api/v1/clearing')).state, 'stopped');
    await screenshot(page, 'f_clearing_stopped.png');
    assert.deepEqual(errors, [], 'uncaught errors in the page');
    await page.close();
  });
});
