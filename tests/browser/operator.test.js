// The operator's page as a new operator meets it (issue 9), in Chromium against the real server:
// - the E-STOP from every overlay and menu while a job moves the arm (help, jog dialog,
//   enlarged 3D view, place mode, facet menu; by Esc, Pause and a click where the button is),
//   the second Esc closing the overlay; the refusal said while e-stopped; the stale e-stop
//   message gone after Release; Home arm after the stop;
// - the layout at 1440x900, 1280x720 and a 390x844 phone: no sideways scrolling, the E-STOP
//   in view wherever the page is scrolled, the Head panel's sliders visible, the snapshot,
//   robot panel and e-stop all in view at 1280x720;
// - the 3D view enlarged (D) frames a previewed plan (the plan covers >= 10 % of it);
// - the page without a token; the activity log after a reload (the store keeps it);
// - a facet grasp that fails its lift (a 60 kg box) ends the job at the lift, its recovery
//   moves reported as such.
// Screenshots of each state at the three sizes go to the artifacts folder.
import { after, afterEach, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { apiClient, artifactsDir, launchBrowser, snapshotByButton, startServer } from './harness.js';

const shots = artifactsDir();
/** A bound on hangs, not a timing. */
const LONG_MS = 240000;
const SIZES = /** @type {const} */ ([['desktop', 1440, 900], ['laptop', 1280, 720], ['phone', 390, 844]]);

const client = apiClient;

/** @param {import('playwright-core').Page} page @param {string} name */
const screenshot = (page, name) => page.screenshot({ path: path.join(shots, name) });

/** Opens the page and waits until it is connected and knows the robot. @param {import('playwright-core').Page} page @param {string} url */
async function open(page, url) {
  await page.goto(url);
  await page.waitForSelector('#conn[data-tone="ok"]', { timeout: 30000 });
  await page.waitForSelector('#robot-panel[data-available="true"]', { timeout: 30000 });
}

/** The element's box against the viewport. @param {import('playwright-core').Page} page @param {string} sel */
function boxOf(page, sel) {
  return page.evaluate((sel) => {
    const el = document.querySelector(sel);
    if (!el) return null;
    const r = el.getBoundingClientRect();
    const cs = getComputedStyle(el);
    return { x: r.left, y: r.top, w: r.width, h: r.height, vw: innerWidth, vh: innerHeight, shown: cs.display !== 'none' && cs.visibility !== 'hidden' };
  }, sel);
}

/** Whether the whole element lies in the viewport. @param {NonNullable<Awaited<ReturnType<typeof boxOf>>>} b */
const inView = (b) => b.shown && b.w > 0 && b.h > 0 && b.x >= -0.5 && b.y >= -0.5 && b.x + b.w <= b.vw + 0.5 && b.y + b.h <= b.vh + 0.5;

/** Whether the topmost element at the E-STOP's center is the E-STOP (no overlay over it). @param {import('playwright-core').Page} page */
function estopOnTop(page) {
  return page.evaluate(() => {
    const b = /** @type {HTMLElement} */ (document.querySelector('#estop-btn'));
    const r = b.getBoundingClientRect();
    const top = document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2);
    return !!top && b.contains(top);
  });
}

const snapshot = snapshotByButton;

// --- Layout, the page without a token, the activity log ------------------------------------

describe('layout at three sizes', () => {
  /** @type {Awaited<ReturnType<typeof startServer>>} */
  let server;
  /** @type {Awaited<ReturnType<typeof launchBrowser>>} */
  let browser;
  before(async () => {
    server = await startServer(['--sim-speed', '0']);
    browser = await launchBrowser();
  });
  after(async () => {
    await browser?.close();
    await server?.stop();
  });
  afterEach(async () => {
    for (const p of browser?.context.pages() ?? []) await p.close();
  });

  for (const [name, width, height] of SIZES) {
    test(`${name} ${width}x${height}: no sideways scrolling, the E-STOP always in view, the Head panel shown`, async () => {
      const page = await browser.context.newPage();
      /** @type {string[]} */
      const errors = [];
      page.on('pageerror', (e) => errors.push(e.message));
      await page.setViewportSize({ width, height });
      await open(page, server.url);
      await snapshot(page);
      const wide = await page.evaluate(() => ({ scroll: document.scrollingElement?.scrollWidth ?? 0, client: document.documentElement.clientWidth }));
      console.log(`# ${name}: page ${wide.scroll} px wide in ${wide.client} px`);
      assert.ok(wide.scroll <= wide.client, `the page scrolls sideways: ${wide.scroll} px in ${wide.client}`);
      const estop0 = await boxOf(page, '#estop-btn');
      assert.ok(estop0 && inView(estop0), `E-STOP out of view: ${JSON.stringify(estop0)}`);
      await screenshot(page, `o_${name}_snapshot.png`);

      // Each panel in turn scrolled into view: the E-STOP stays pinned and on top.
      for (const sel of ['#snapshot-panel', '#robot-panel', '#head-panel', '#objects-panel', '#activity-panel']) {
        await page.evaluate((s) => document.querySelector(s)?.scrollIntoView({ block: 'end' }), sel);
        const b = await boxOf(page, '#estop-btn');
        assert.ok(b && inView(b), `E-STOP out of view with ${sel} scrolled into view: ${JSON.stringify(b)}`);
        assert.ok(await estopOnTop(page), `something covers the E-STOP with ${sel} in view`);
      }
      await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight));
      await screenshot(page, `o_${name}_scrolled.png`);
      const bottom = await boxOf(page, '#estop-btn');
      assert.ok(bottom && inView(bottom), `E-STOP out of view at the bottom: ${JSON.stringify(bottom)}`);
      await page.evaluate(() => window.scrollTo(0, 0));

      // The Head panel: its sliders and Center button have room (issue 9, item 3).
      await page.evaluate(() => document.querySelector('#head-panel')?.scrollIntoView({ block: 'nearest' }));
      const head = await boxOf(page, '#head-panel');
      assert.ok(head && head.h >= 80, `Head panel ${head?.h} px tall`);
      for (const sel of ['#pan', '#tilt', '#head-center']) {
        const b = await boxOf(page, sel);
        assert.ok(b && b.shown && b.h >= 10 && b.w >= 20, `${sel} squeezed: ${JSON.stringify(b)}`);
        assert.ok(await page.isVisible(sel), `${sel} not visible`);
      }
      if (width >= 1280) {
        // Desktop sizes: the snapshot, the robot panel's Pick row and the e-stop at once, unscrolled.
        await page.evaluate(() => { window.scrollTo(0, 0); document.querySelector('#sidebar')?.scrollTo(0, 0); });
        for (const sel of ['#snapshot-canvas', '#pick-btn', '#estop-btn', '#robot-state']) {
          const b = await boxOf(page, sel);
          assert.ok(b && inView(b), `${sel} not in view at ${width}x${height}: ${JSON.stringify(b)}`);
        }
        // The side panels scroll; when some lie below, a cue names them.
        const side = await page.evaluate(() => {
          const s = /** @type {HTMLElement} */ (document.querySelector('#sidebar'));
          return { scroll: s.scrollHeight, client: s.clientHeight };
        });
        if (side.scroll > side.client + 4) {
          // The cue follows the scroll position (it updates on the scroll event).
          await page.waitForSelector('#sidebar-cue', { state: 'visible', timeout: 5000 }).catch(() => {});
          assert.ok(await page.isVisible('#sidebar-cue'), 'panels below the fold and no cue');
          assert.match(await page.textContent('#sidebar-cue') ?? '', /\w/);
        }
      }
      // The help: above everything but the E-STOP, which stays clickable.
      await page.keyboard.press('?');
      await page.waitForSelector('#help', { state: 'visible' });
      assert.ok(await estopOnTop(page), 'the help covers the E-STOP');
      await screenshot(page, `o_${name}_help.png`);
      await page.keyboard.press('Escape');
      await page.waitForSelector('#help', { state: 'hidden' });
      assert.equal(await page.getAttribute('#estop-btn', 'data-engaged'), 'false', 'Esc closing the help (nothing moving) stopped the robot');
      assert.deepEqual(errors, [], 'uncaught errors in the page');
    });
  }

  test('without the token the page says what to do and shows nothing broken', async () => {
    const page = await browser.context.newPage();
    await page.goto(server.origin + '/');
    await page.waitForSelector('#access', { state: 'visible', timeout: 15000 });
    const text = await page.textContent('#access') ?? '';
    assert.match(text, /token/i, `the notice does not name the token: "${text}"`);
    assert.equal(await page.getAttribute('body', 'data-access'), 'denied');
    // No image shown broken, no live "Connecting…" promise, no enabled robot buttons.
    const broken = await page.$$eval('img', (imgs) => imgs.filter((i) => {
      const cs = getComputedStyle(i);
      const shown = cs.display !== 'none' && cs.visibility !== 'hidden' && i.getClientRects().length > 0;
      return shown && (!i.complete || i.naturalWidth === 0);
    }).map((i) => i.id));
    assert.deepEqual(broken, [], 'broken images shown');
    assert.equal(await page.isVisible('#main-column'), false, 'the workspace is shown without access');
    for (const sel of ['#snapshot-btn', '#pick-btn', '#home-btn']) assert.equal(await page.isVisible(sel), false, `${sel} offered without access`);
    await screenshot(page, 'o_no_token.png');
    await page.setViewportSize({ width: 390, height: 844 });
    await screenshot(page, 'o_phone_no_token.png');
  });

  test('the activity log survives a reload (the store keeps it)', async () => {
    const page = await browser.context.newPage();
    await open(page, server.url);
    const snap = await snapshot(page);
    await page.waitForFunction((id) => document.querySelector('#activity')?.textContent?.includes(id), snap.id, { timeout: 10000 });
    // The page posts its lines in batches; the server has them before the reload.
    const deadline = Date.now() + 15000;
    const c = client(server);
    while (Date.now() < deadline) {
      const got = await c.get('/api/v1/activity');
      if (JSON.stringify(got).includes(snap.id)) break;
      await new Promise((r) => setTimeout(r, 200));
    }
    await page.reload();
    await page.waitForSelector('#conn[data-tone="ok"]', { timeout: 30000 });
    await page.waitForFunction((id) => document.querySelector('#activity')?.textContent?.includes(id), snap.id, { timeout: 10000 });
  });
});

// --- E-STOP from every overlay while the arm moves; recovery --------------------------------

describe('the e-stop from every overlay while the arm moves', () => {
  /** @type {Awaited<ReturnType<typeof startServer>>} */
  let server;
  /** @type {Awaited<ReturnType<typeof launchBrowser>>} */
  let browser;
  /** @type {ReturnType<typeof client>} */
  let c;
  // Real time: a 0.5 rad jog at 0.25 rad/s moves the arm for 2 s.
  before(async () => {
    server = await startServer([]);
    browser = await launchBrowser();
    c = client(server);
  });
  after(async () => {
    await browser?.close();
    await server?.stop();
  });

  /** The planning joints' positions, rad. */
  async function joints() {
    const s = await c.get('/api/v1/state');
    return Object.fromEntries(s.robot.joints.map((/** @type {any} */ j) => [j.name, j.position]));
  }

  test('Esc, Pause and a click stop the arm from each overlay; the second Esc closes it; Home arm after the stop', async () => {
    const page = await browser.context.newPage();
    /** @type {string[]} */
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await open(page, server.url);
    const home = await joints();
    const state = await c.get('/api/v1/state');
    const jogJoint = state.robot.joints.find((/** @type {any} */ j) => j.jog && j.name === 'shoulder_pan_joint')
      ?? state.robot.joints.find((/** @type {any} */ j) => j.jog);
    assert.ok(jogJoint, 'no joint to jog');
    await snapshot(page);
    // The facet view on (the facet menu is one of the overlays).
    await page.keyboard.press('Shift+F');
    await page.waitForSelector('#facet-canvas[data-drawn]:not([data-drawn=""])', { timeout: 120000, state: 'attached' });

    /**
     * @typedef {{ name: string, open: () => Promise<void>, isOpen: () => Promise<boolean>, stop: 'Escape' | 'Pause' | 'click' }} Overlay
     * @type {Overlay[]}
     */
    const overlays = [
      { name: 'help', stop: 'Escape', open: () => page.keyboard.press('?'), isOpen: () => page.isVisible('#help') },
      { name: 'help (click)', stop: 'click', open: () => page.keyboard.press('?'), isOpen: () => page.isVisible('#help') },
      {
        name: 'jog dialog (focus on a button)', stop: 'Escape',
        open: async () => { await page.keyboard.press('e'); await page.waitForSelector('#jog .jog-btn'); await page.focus('#jog .jog-btn'); },
        isOpen: () => page.isVisible('#jog'),
      },
      { name: 'enlarged 3D view', stop: 'Escape', open: () => page.keyboard.press('d'), isOpen: async () => (await page.getAttribute('#orbit-panel', 'data-enlarged')) === 'true' },
      { name: 'place mode', stop: 'Pause', open: () => page.keyboard.press('t'), isOpen: async () => !!(await page.$('#place-canvas.choosing')) },
      {
        name: 'facet menu (focus in it)', stop: 'Escape',
        open: async () => {
          const b = await boxOf(page, '#facet-canvas');
          assert.ok(b);
          await page.mouse.click(b.x + b.w / 2, b.y + b.h * 0.6, { button: 'right' });
          await page.waitForSelector('#facet-menu:not([hidden])', { timeout: 5000 });
        },
        isOpen: () => page.isVisible('#facet-menu'),
      },
    ];
    let sign = 1;
    for (const o of overlays) {
      // A slow jog: the arm moves for about 2 s.
      const before = await joints();
      const r = await c.post('/api/v1/jobs', { motion: { kind: 'jog', joint: jogJoint.name, delta_rad: 0.5 * sign } });
      assert.equal(r.status, 201, JSON.stringify(r.body));
      sign = -sign;
      await page.waitForSelector(`#robot-panel[data-job="${r.body.id}"][data-job-state="running"]`, { timeout: 30000, state: 'attached' });
      await o.open();
      assert.ok(await o.isOpen(), `${o.name} did not open`);
      assert.ok(await estopOnTop(page), `the ${o.name} covers the E-STOP`);
      if (o.stop === 'click') {
        const b = await boxOf(page, '#estop-btn');
        assert.ok(b);
        await page.mouse.click(b.x + b.w / 2, b.y + b.h / 2);
      } else {
        await page.keyboard.press(o.stop);
      }
      await page.waitForSelector('#estop-btn[data-engaged="true"]', { timeout: 5000 });
      const job = await c.get(`/api/v1/jobs/${r.body.id}`);
      await page.waitForSelector(`#job-list li[data-job="${r.body.id}"][data-state="cancelled"]`, { timeout: 30000 });
      const stopped = await c.get(`/api/v1/jobs/${r.body.id}`);
      assert.equal(stopped.state, 'cancelled', `${o.name}: ${JSON.stringify(stopped)}`);
      // Stopped part way: the joint moved, and less than the whole jog.
      const at = await joints();
      const moved = Math.abs(at[jogJoint.name] - before[jogJoint.name]);
      console.log(`# ${o.name}: ${o.stop} stopped the jog after ${moved.toFixed(3)} rad of 0.5 (job was ${job.state})`);
      assert.ok(moved < 0.49, `${o.name}: the jog ran to its end (${moved} rad): the stop came too late`);
      await new Promise((res) => setTimeout(res, 300));
      assert.equal((await joints())[jogJoint.name].toFixed(4), at[jogJoint.name].toFixed(4), `${o.name}: the arm still moves after the e-stop`);
      if (o.stop === 'Escape' || o.stop === 'Pause') {
        // The key stopped the robot and left the overlay; a second Esc closes what Esc closes.
        assert.ok(await o.isOpen(), `${o.stop} closed the ${o.name} instead of only stopping`);
      }
      if (o.name === 'help') {
        await screenshot(page, 'o_estop_help.png');
        for (const [name, width, height] of SIZES) {
          await page.setViewportSize({ width, height });
          await screenshot(page, `o_${name}_estopped_help.png`);
        }
        await page.setViewportSize({ width: 1440, height: 900 });
      }
      await page.keyboard.press('Escape');
      if (o.name !== 'place mode') {
        let open = true;
        for (let i = 0; i < 20 && open; i++) {
          open = await o.isOpen();
          if (open) await page.waitForTimeout(100);
        }
        assert.equal(open, false, `the second Esc did not close the ${o.name}`);
      } else {
        await page.keyboard.press('t'); // place mode toggles off with its own key
      }
      // Refused while e-stopped, and the page says why (Q: the clearing task; H: home).
      await page.keyboard.press('h');
      await page.waitForFunction(() => /e-stop/i.test(document.querySelector('#robot-error')?.textContent ?? ''), null, { timeout: 5000 });
      await page.keyboard.press('Control+Shift+E');
      await page.waitForSelector('#estop-btn[data-engaged="false"]', { timeout: 10000 });
      // Released: no stale "e-stop is engaged" anywhere.
      await page.waitForFunction(() => !/e-stop is engaged/i.test(document.querySelector('#robot-error')?.textContent ?? '')
        && !/e-stop is engaged/i.test(document.querySelector('#st-error')?.textContent ?? ''), null, { timeout: 5000 });
      assert.equal(await page.isVisible('#robot-error'), false, 'a refusal still shown after Release');
    }

    // Home arm after an e-stop: a job with progress; the arm ends at home.
    const away = await joints();
    const off = Math.max(...Object.keys(home).map((k) => Math.abs(away[k] - home[k])));
    console.log(`# after the stops the arm is ${off.toFixed(3)} rad from home`);
    await page.keyboard.press('Pause');
    await page.waitForSelector('#estop-btn[data-engaged="true"]', { timeout: 5000 });
    await page.keyboard.press('Control+Shift+E');
    await page.waitForSelector('#estop-btn[data-engaged="false"]', { timeout: 10000 });
    const [posted] = await Promise.all([
      page.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/v1/jobs', { timeout: 10000 }),
      page.click('#home-btn'),
    ]);
    const homeJob = await posted.json();
    assert.equal(posted.status(), 201, JSON.stringify(homeJob));
    assert.equal(homeJob.kind, 'motion');
    assert.equal(homeJob.motion.kind, 'home');
    await page.waitForFunction((id) => {
      const st = document.querySelector(`#job-list li[data-job="${id}"]`)?.getAttribute('data-state');
      return st === 'done' || st === 'failed' || st === 'cancelled';
    }, homeJob.id, { timeout: LONG_MS });
    const done = await c.get(`/api/v1/jobs/${homeJob.id}`);
    assert.equal(done.state, 'done', JSON.stringify(done));
    assert.equal(done.outcome.status, 'success');
    const now = await joints();
    const left = Math.max(...Object.keys(home).map((k) => Math.abs(now[k] - home[k])));
    console.log(`# Home arm: ${done.outcome.status}, ${left.toFixed(4)} rad from home after, ${done.outcome.sim_time_s.toFixed(1)} s`);
    assert.ok(left < 0.02, `the arm is ${left} rad from home after Home arm`);
    assert.match(await page.textContent(`#job-list li[data-job="${homeJob.id}"]`) ?? '', /home/i);
    for (const [name, width, height] of SIZES) {
      await page.setViewportSize({ width, height });
      await screenshot(page, `o_${name}_after_home.png`);
    }
    await page.setViewportSize({ width: 1440, height: 900 });
    assert.deepEqual(errors, [], 'uncaught errors in the page');
    await page.close();
  });

  test('the enlarged 3D view frames a previewed pick (the plan covers >= 10 % of it) and keeps the path while it runs', async () => {
    const page = await browser.context.newPage();
    await open(page, server.url);
    await page.keyboard.press('d');
    await page.waitForSelector('#orbit-panel[data-enlarged="true"]', { state: 'attached' });
    const big = await boxOf(page, '#orbit-canvas');
    assert.ok(big && big.w >= 600, `the enlarged 3D view is ${big?.w} px wide`);
    const r = await c.post('/api/v1/jobs', { perceived_object: await c.placeByHand('coffee_cup') });
    assert.equal(r.status, 201, JSON.stringify(r.body));
    await page.waitForSelector(`#robot-panel[data-job="${r.body.id}"][data-job-state="awaiting_confirmation"]`, { timeout: LONG_MS, state: 'attached' });
    await page.waitForSelector(`#orbit-overlay[data-plan="${r.body.id}"]`, { timeout: 30000, state: 'attached' });
    // Framed: the view's target moves to the plan (a fetch), then the path is drawn over it.
    await page.waitForFunction(() => Number(document.querySelector('#orbit-overlay')?.getAttribute('data-plan-cover')) >= 0.10, null, { timeout: 30000 })
      .catch(() => {});
    const cover = Number(await page.getAttribute('#orbit-overlay', 'data-plan-cover'));
    console.log(`# the previewed plan covers ${(100 * cover).toFixed(1)} % of the enlarged 3D view (${big?.w.toFixed(0)}x${big?.h.toFixed(0)} px)`);
    assert.ok(cover >= 0.10, `the plan covers ${(100 * cover).toFixed(1)} % of the enlarged view`);
    for (const [name, width, height] of SIZES) {
      await page.setViewportSize({ width, height });
      await screenshot(page, `o_${name}_plan_enlarged.png`);
    }
    await page.setViewportSize({ width: 1440, height: 900 });
    // Layers: the snapshot's cloud (W) and the frames (A).
    await snapshot(page).catch(() => {}); // the snapshot panel is hidden while enlarged; the button still works
    await page.keyboard.press('w');
    await page.waitForFunction(() => Number(document.querySelector('#orbit-overlay')?.getAttribute('data-cloud')) > 100, null, { timeout: 30000 });
    await page.keyboard.press('a');
    await page.waitForSelector('#orbit-canvas[data-axes="true"]', { timeout: 30000, state: 'attached' });
    await screenshot(page, 'o_desktop_cloud_frames.png');
    // Running: the executing path stays drawn.
    await page.keyboard.press('Enter');
    await page.waitForSelector(`#robot-panel[data-job="${r.body.id}"][data-job-state="running"]`, { timeout: 30000, state: 'attached' });
    assert.equal(await page.getAttribute('#orbit-overlay', 'data-plan'), r.body.id, 'the path vanished once the job ran');
    await page.keyboard.press('Escape');
    await page.waitForSelector('#estop-btn[data-engaged="true"]', { timeout: 5000 });
    await page.keyboard.press('Control+Shift+E');
    await page.waitForSelector('#estop-btn[data-engaged="false"]', { timeout: 10000 });
    await page.close();
  });
});

// --- A facet grasp that fails its lift --------------------------------------------------------

describe('a facet grasp that fails its lift', () => {
  /** @type {Awaited<ReturnType<typeof startServer>>} */
  let server;
  /** @type {Awaited<ReturnType<typeof launchBrowser>>} */
  let browser;
  before(async () => {
    server = await startServer(['--scene', path.join(import.meta.dirname, 'scenes/heavy_box.json'), '--sim-speed', '0']);
    browser = await launchBrowser();
  });
  after(async () => {
    await browser?.close();
    await server?.stop();
  });

  test('a 60 kg box slips from the fingers: the job ends at the lift, recovery reported as such', async () => {
    const page = await browser.context.newPage();
    /** @type {string[]} */
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const c = client(server);
    await open(page, server.url);
    const snap = await snapshot(page);
    const [answer] = await Promise.all([
      page.waitForResponse((r) => r.request().method() === 'POST' && /\/facets$/.test(new URL(r.url()).pathname), { timeout: 120000 }),
      page.keyboard.press('Shift+F'),
    ]);
    const set = await answer.json();
    assert.equal(answer.status(), 201, JSON.stringify(set));
    await page.waitForSelector(`#facet-canvas[data-drawn="${set.id}"]`, { timeout: 30000, state: 'attached' });
    // The box's graspable facet (its top). The snapshot's labels name it: truth picks the
    // target, as the operator who sees the box would.
    assert.equal(snap.source, 'sim');
    const top = set.facets.filter((/** @type {any} */ f) => !f.is_support && f.in_work_area && f.object === 'heavy_box'
      && f.actions.some((/** @type {any} */ a) => a.kind === 'grasp' && a.feasible))
      .sort((/** @type {any} */ a, /** @type {any} */ b) => b.pixel_count - a.pixel_count)[0];
    assert.ok(top, `no graspable facet on the box: ${JSON.stringify(set.facets.map((/** @type {any} */ f) => [f.id, f.object, f.actions]))}`);
    await page.keyboard.press('Tab');
    for (let i = 0; i < 50 && (await page.getAttribute('#facet-canvas', 'data-selected')) !== String(top.id); i++) await page.keyboard.press('Tab');
    assert.equal(await page.getAttribute('#facet-canvas', 'data-selected'), String(top.id));
    await page.keyboard.press('Enter');
    await page.waitForSelector(`#facet-menu[data-facet="${top.id}"]`, { timeout: 5000 });
    const [posted] = await Promise.all([
      page.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/v1/jobs', { timeout: 30000 }),
      page.click('#facet-menu button[data-target="facet"][data-action="grasp"]'),
    ]);
    const job = await posted.json();
    assert.equal(posted.status(), 201, JSON.stringify(job));
    await page.waitForSelector(`#robot-panel[data-job="${job.id}"][data-job-state="awaiting_confirmation"]`, { timeout: LONG_MS, state: 'attached' });
    for (const [name, width, height] of SIZES) {
      await page.setViewportSize({ width, height });
      await page.evaluate(() => document.querySelector('#job-card')?.scrollIntoView({ block: 'center' }));
      await screenshot(page, `o_${name}_facet_grasp_awaiting.png`);
    }
    await page.setViewportSize({ width: 1440, height: 900 });
    // Everything the job card shows, every time it changes.
    await page.evaluate(() => {
      const w = /** @type {any} */ (window);
      const card = /** @type {HTMLElement} */ (document.querySelector('#job-card'));
      w.cardTexts = [];
      new MutationObserver(() => w.cardTexts.push(card.textContent)).observe(card, { subtree: true, childList: true, characterData: true });
    });
    await page.keyboard.press('Enter');
    await page.waitForFunction((id) => {
      const st = document.querySelector(`#job-list li[data-job="${id}"]`)?.getAttribute('data-state');
      return st === 'done' || st === 'failed' || st === 'cancelled';
    }, job.id, { timeout: LONG_MS });
    const end = await c.get(`/api/v1/jobs/${job.id}`);
    console.log(`# heavy box grasp: ${end.state} · ${end.outcome?.status} ${end.outcome?.reason} · stage ${end.stage} · failed ${end.failed_stage} · recovered ${end.recovered}`);
    assert.equal(end.state, 'failed', JSON.stringify(end));
    assert.equal(end.failed_stage, 'lift');
    assert.equal(end.stage, 'lift', 'the job does not end where it failed');
    assert.ok(end.recovered.includes('home'), `recovery moves: ${end.recovered}`);
    assert.ok(end.progress < 1, `progress ${end.progress} after a failed lift`);
    const card = await page.textContent('#job-card') ?? '';
    assert.match(card, /failed at lift/, `job card "${card}"`);
    assert.match(card, /recovered/, `job card "${card}"`);
    assert.doesNotMatch(card, /failed at home|100 %/, `job card "${card}"`);
    const seen = /** @type {string[]} */ (await page.evaluate(() => /** @type {any} */ (window).cardTexts));
    assert.ok(seen.some((t) => /recovering/.test(t)), 'the recovery moves were not shown as such while they ran');
    assert.ok(!seen.some((t) => /failed at (release|retreat|home)/.test(t)), `a recovery move shown as the failure: ${seen.find((t) => /failed at (release|retreat|home)/.test(t))}`);
    for (const [name, width, height] of SIZES) {
      await page.setViewportSize({ width, height });
      await page.evaluate(() => document.querySelector('#job-card')?.scrollIntoView({ block: 'center' }));
      await screenshot(page, `o_${name}_failed_lift.png`);
    }
    assert.deepEqual(errors, [], 'uncaught errors in the page');
    await page.close();
  });
});
