// Paper 002's "fetch from the back row" on the operator page (issue 14), in Chromium against
// the real server on scenes/doro_rows.json (a 0.80 m table; front: red box, green bottle, blue
// box; back: yellow bottle, orange box, purple bottle), physics in real time so that the fetch
// is still moving when the E-STOP comes. Segment table: the objects and rows shown are the
// server's; a click on an object takes its row, a click on the other row's object or on
// nothing says so, then a click on an object of the row makes it the target (hit-tested on
// table_labels.png, decoded here too). Voice: espeak-ng says "pick the back row yellow
// bottle" (its own sample rate, 0.3 s of silence before, 2.5 s after), Chromium's fake
// microphone plays it; held ` records it (the page posts 16 kHz 16-bit mono WAV), Refuse drops
// it; the Hold to talk button held 2.5 s records it again, Confirm sets the target and starts
// the fetch, whose stages and progress show in the Fetch panel and the Robot panel; the
// E-STOP ends it cancelled and the server refuses the next fetch until Release. Then the
// panel at 390x844: nothing wider than the screen. Screenshots `k_*.png`.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { REPO, apiClient, artifactsDir, launchBrowser, snapshotByButton, startServer } from './harness.js';
import { decodeGrayPng } from './png.js';
import { containFit } from '../../web/state/camera.js';
import { encodeWav, wavInfo } from '../../web/protocol/wav.js';

const PHRASE = 'pick the back row yellow bottle';
/** How long the talk button (or key) is held: the phrase (~1.9 s) after 0.3 s of silence, and some. */
const HOLD_MS = 2500;
/** A bound on hangs, not a timing: the fetch's first stages in real-time physics. */
const LONG_MS = 120000;
/** The voice needs espeak-ng to speak the phrase. */
const ESPEAK = spawnSync('espeak-ng', ['--version']).status === 0;

/** @type {Awaited<ReturnType<typeof startServer>>} */
let server;
/** @type {Awaited<ReturnType<typeof launchBrowser>>} */
let browser;
/** @type {string} */
let tmp;
const shots = artifactsDir();

/**
 * espeak-ng's WAV of `phrase` with `leadS` of silence before and `tailS` after, at espeak's
 * own sample rate (Chromium's fake microphone resamples it; the padding keeps its loop from
 * starting the phrase again while the button is held).
 * @param {string} phrase @param {string} file @param {number} leadS @param {number} tailS
 */
function spokenWav(phrase, file, leadS, tailS) {
  const raw = path.join(path.dirname(file), 'espeak.wav');
  const r = spawnSync('espeak-ng', ['-v', 'en-us', '-w', raw, phrase], { encoding: 'utf8' });
  assert.equal(r.status, 0, `espeak-ng: ${r.error ?? r.stderr}`);
  const b = readFileSync(raw);
  const buf = b.buffer.slice(b.byteOffset, b.byteOffset + b.length);
  const info = wavInfo(buf);
  assert.ok(info && info.channels === 1 && info.bits === 16, `espeak-ng wrote ${JSON.stringify(info)}`);
  const n = info.dataBytes / 2;
  const lead = Math.round(leadS * info.sampleRate);
  const samples = new Float32Array(lead + n + Math.round(tailS * info.sampleRate));
  const v = new DataView(buf, info.dataOffset, info.dataBytes);
  for (let i = 0; i < n; i++) {
    const x = v.getInt16(2 * i, true);
    samples[lead + i] = x < 0 ? x / 0x8000 : x / 0x7fff;
  }
  writeFileSync(file, Buffer.from(encodeWav(samples, info.sampleRate)));
  return { sampleRate: info.sampleRate, phraseS: info.seconds, totalS: samples.length / info.sampleRate };
}

before(async () => {
  tmp = mkdtempSync(path.join(tmpdir(), 'tandem-fetch-'));
  const wav = path.join(tmp, 'phrase.wav');
  if (ESPEAK) {
    const w = spokenWav(PHRASE, wav, 0.3, 2.5);
    console.log(`# "${PHRASE}": ${w.phraseS.toFixed(2)} s at ${w.sampleRate} Hz, ${w.totalS.toFixed(2)} s with the silence`);
  }
  server = await startServer(['--scene', path.join(REPO, 'scenes/doro_rows.json')]);
  browser = await launchBrowser({ width: 1440, height: 900 }, [
    '--use-fake-ui-for-media-stream', '--use-fake-device-for-media-stream', `--use-file-for-fake-audio-capture=${wav}`,
  ]);
});
after(async () => {
  await browser?.close();
  await server?.stop();
  if (tmp) rmSync(tmp, { recursive: true, force: true });
});

/** GET that must answer 200. @param {string} url */
const get = (url) => apiClient(server).get(url);

/** @param {import('playwright-core').Page} page @param {string} name */
const screenshot = (page, name) => page.screenshot({ path: path.join(shots, name) });

/** Scrolls the Fetch panel to the top of its column (no scroll cue over it). @param {import('playwright-core').Page} page */
const showPanel = (page) => page.evaluate(() => document.querySelector('#fetch-panel')?.scrollIntoView({ block: 'start' }));

/**
 * The client point of image pixel (u, v) (centers at integers) on the table view.
 * @param {import('playwright-core').Page} page @param {{ width: number, height: number }} t
 */
async function tableToClient(page, t) {
  const r = await page.evaluate(() => {
    const b = /** @type {HTMLElement} */ (document.querySelector('#table-canvas')).getBoundingClientRect();
    return { left: b.left, top: b.top, width: b.width, height: b.height };
  });
  const f = containFit(r.width, r.height, t.width, t.height);
  return (/** @type {number} */ u, /** @type {number} */ v) => ({ x: r.left + f.x + (u + 0.5) * f.scale, y: r.top + f.y + (v + 0.5) * f.scale });
}

/**
 * A pixel inside object `id` of the label image, 3 px from its edges (the center of its
 * largest run on its middle rows), or a pixel of no object when id is 0.
 * @param {{ width: number, height: number, data: Uint16Array }} labels @param {number} id
 * @returns {[number, number]}
 */
function pixelOf(labels, id) {
  const { width: w, height: h, data } = labels;
  const inside = (/** @type {number} */ u, /** @type {number} */ v) => {
    for (let dv = -3; dv <= 3; dv++) for (let du = -3; du <= 3; du++) {
      const x = u + du, y = v + dv;
      if (x < 0 || y < 0 || x >= w || y >= h || data[y * w + x] !== id) return false;
    }
    return true;
  };
  /** @type {[number, number][]} */
  const hits = [];
  for (let v = 3; v < h - 3; v += 2) for (let u = 3; u < w - 3; u += 2) if (inside(u, v)) hits.push([u, v]);
  assert.ok(hits.length > 0, `no pixel well inside label ${id}`);
  if (id === 0) return hits[Math.floor(hits.length / 2)];
  const cu = hits.reduce((t, p) => t + p[0], 0) / hits.length, cv = hits.reduce((t, p) => t + p[1], 0) / hits.length;
  hits.sort((a, b) => Math.hypot(a[0] - cu, a[1] - cv) - Math.hypot(b[0] - cu, b[1] - cv));
  return hits[0];
}

/**
 * Holds the talk key or button for HOLD_MS, then waits for the answer; resolves to the WAV the
 * page posted and the answer.
 * @param {import('playwright-core').Page} page @param {'key' | 'button'} how
 */
async function speak(page, how) {
  const posted = page.waitForRequest((r) => r.method() === 'POST' && new URL(r.url()).pathname === '/api/v1/voice', { timeout: HOLD_MS + 15000 });
  const answered = page.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/v1/voice', { timeout: HOLD_MS + 30000 });
  if (how === 'key') {
    await page.keyboard.down('`');
    await page.waitForSelector('#voice-box[data-phase="recording"]', { timeout: 10000 });
    await page.waitForTimeout(HOLD_MS);
    await page.keyboard.up('`');
  } else {
    const b = await page.locator('#talk-btn').boundingBox();
    assert.ok(b, 'no talk button');
    await page.mouse.move(b.x + b.width / 2, b.y + b.height / 2);
    await page.mouse.down();
    await page.waitForSelector('#voice-box[data-phase="recording"]', { timeout: 10000 });
    assert.equal(await page.getAttribute('#talk-btn', 'aria-pressed'), 'true');
    await page.waitForTimeout(HOLD_MS);
    await page.mouse.up();
  }
  const req = await posted;
  const res = await answered;
  // 503: the server has no speech model (pocketsphinx-en-us; ./tandem.sh install).
  assert.equal(res.status(), 200, `POST /voice: ${res.status()} ${await res.text()}`);
  await page.waitForSelector('#voice-box[data-phase="heard"]', { timeout: 10000 });
  assert.equal(req.headers()['content-type'], 'audio/wav');
  const body = /** @type {Buffer} */ (req.postDataBuffer());
  const info = wavInfo(body.buffer.slice(body.byteOffset, body.byteOffset + body.length));
  return { info, answer: await res.json(), snapshot: new URL(req.url()).searchParams.get('snapshot') };
}

test('segment the table, choose a row and then an object; voice picks the back yellow bottle; the E-STOP stops the fetch', { skip: !ESPEAK && 'espeak-ng is not installed' }, async () => {
  const page = await browser.context.newPage();
  /** @type {string[]} */
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(server.url);
  await page.waitForSelector('#conn[data-tone="ok"]', { timeout: 30000 });
  await page.waitForSelector('#robot-panel[data-available="true"]', { timeout: 30000 });
  const snap = await snapshotByButton(page);

  // Segment table: the server's objects, by row, with the table's height and eq. (1).
  await showPanel(page);
  const [answer] = await Promise.all([
    page.waitForResponse((r) => new URL(r.url()).pathname === `/api/v1/snapshots/${snap.id}/table`, { timeout: 60000 }),
    page.click('#table-btn'),
  ]);
  const table = await answer.json();
  assert.equal(table.table_found, true, JSON.stringify(table));
  assert.ok(Math.abs(table.table_height_m - 0.8) < 0.02, `table at ${table.table_height_m} m`);
  await page.waitForSelector(`#table-canvas[data-drawn="${snap.id}"][data-labels="ready"]`, { timeout: 30000, state: 'attached' });
  /** @param {string} row */
  const wordsOf = (row) => table.objects.filter((/** @type {any} */ o) => o.row === row).map((/** @type {any} */ o) => `${o.color} ${o.kind}`).sort();
  assert.deepEqual(wordsOf('front'), ['blue box', 'green bottle', 'red box']);
  assert.deepEqual(wordsOf('back'), ['orange box', 'purple bottle', 'yellow bottle']);
  const shown = await page.$$eval('#table-objects button[data-object]', (bs) => bs.map((b) => ({ id: Number(b.dataset.object), row: b.dataset.row, text: b.textContent })));
  assert.deepEqual(shown.map((x) => x.id).sort(), table.objects.map((/** @type {any} */ o) => o.id).sort(), 'the buttons are not the table\'s objects');
  for (const o of table.objects) {
    const b = shown.find((x) => x.id === o.id);
    assert.equal(b?.row, o.row, `object ${o.id}'s row`);
    assert.equal(b?.text, `${o.id} ${o.color} ${o.kind}`);
  }
  assert.match(await page.textContent('#fetch-row-front') ?? '', /Front row \(3\)/);
  assert.match(await page.textContent('#fetch-row-back') ?? '', /Back row \(3\)/);
  const summary = await page.textContent('#table-summary') ?? '';
  assert.match(summary, new RegExp(`table 0\\.8\\d m .*eq\\. \\(1\\): strategy ${table.strategy} · front 3, back 3`), `summary "${summary}"`);
  assert.match(await page.textContent('#fetch-strategy button[data-strategy="auto"]') ?? '', new RegExp(`auto \\(${table.strategy}\\)`));
  // The overlay is drawn: table.png is greyed with the rows tinted, so it is not blank.
  const colors = await page.evaluate(() => {
    const c = /** @type {HTMLCanvasElement} */ (document.querySelector('#table-canvas'));
    const d = c.getContext('2d')?.getImageData(0, 0, c.width, c.height).data ?? new Uint8ClampedArray();
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4 * 97) seen.add((d[i] >> 4) << 8 | (d[i + 1] >> 4) << 4 | d[i + 2] >> 4);
    return seen.size;
  });
  assert.ok(colors >= 16, `the table view looks blank: ${colors} colours`);
  await screenshot(page, 'k_table_1440.png');

  const labels = decodeGrayPng(Buffer.from(/** @type {ArrayBuffer} */ (await get(table.urls.labels))));
  assert.deepEqual([labels.width, labels.height], [table.width, table.height]);
  const named = (/** @type {string} */ row, /** @type {string} */ color, /** @type {string} */ kind) => {
    const o = table.objects.find((/** @type {any} */ x) => x.row === row && x.color === color && x.kind === kind);
    assert.ok(o, `no ${row} ${color} ${kind}`);
    return o;
  };
  const yellow = named('back', 'yellow', 'bottle');
  const green = named('front', 'green', 'bottle');
  const red = named('front', 'red', 'box');
  const at = await tableToClient(page, table);
  const click = async (/** @type {number} */ id) => {
    const [u, v] = pixelOf(labels, id);
    const p = at(u, v);
    await page.mouse.click(p.x, p.y);
  };
  // Nothing there; then an object with no row chosen: its row, not yet a target.
  await click(0);
  assert.match(await page.textContent('#fetch-note') ?? '', /nothing there/);
  await click(red.id);
  assert.equal(await page.getAttribute('#fetch-panel', 'data-row'), 'front');
  assert.equal(await page.getAttribute('#fetch-row-front', 'aria-checked'), 'true');
  assert.equal(await page.getAttribute('#fetch-panel', 'data-target'), '');
  // The Back row button; a click on a front object says so and chooses nothing.
  await page.click('#fetch-row-back');
  assert.equal(await page.getAttribute('#fetch-panel', 'data-row'), 'back');
  await click(green.id);
  assert.equal(await page.getAttribute('#fetch-panel', 'data-target'), '');
  assert.match(await page.textContent('#fetch-note') ?? '', new RegExp(`object ${green.id} \\(front green bottle\\) is in the front row, not the back row`));
  // An object of the back row: the target, by its words, and the front object blocking it.
  await click(yellow.id);
  assert.equal(await page.getAttribute('#fetch-panel', 'data-target'), 'back yellow bottle');
  assert.equal(await page.getAttribute('#fetch-target', 'data-id'), String(yellow.id));
  assert.match(await page.textContent('#fetch-target') ?? '', /^back yellow bottle · object \d+/);
  assert.equal(await page.getAttribute('#table-canvas', 'data-target'), String(yellow.id));
  const blocker = table.blocking[String(yellow.id)];
  assert.ok(blocker !== undefined, `no blocker of the yellow bottle in ${JSON.stringify(table.blocking)}`);
  assert.equal(await page.getAttribute('#fetch-blocker', 'data-id'), String(blocker));
  assert.ok(await page.isVisible('#fetch-blocker'), 'the blocking front object is not shown');
  assert.ok(!(await page.isDisabled('#fetch-btn')), 'Fetch disabled with a target');
  // Strategy 3 offers the front object to look behind.
  assert.ok(!(await page.isVisible('#fetch-behind')) || table.strategy === 3, 'behind offered for a strategy that sees its target');
  await page.click('#fetch-strategy button[data-strategy="3"]');
  assert.ok(await page.isVisible('#fetch-behind'), 'no behind choice for strategy 3');
  await page.selectOption('#fetch-behind', String(blocker));
  await page.click('#fetch-strategy button[data-strategy="auto"]');
  assert.equal(await page.getAttribute('#fetch-strategy button[data-strategy="auto"]', 'aria-checked'), 'true');
  await screenshot(page, 'k_target_1440.png');

  // Another target first, so that the voice's is seen to replace it.
  await page.click('#fetch-row-front');
  await click(green.id);
  assert.equal(await page.getAttribute('#fetch-panel', 'data-target'), 'front green bottle');

  // Held `: the page records, posts 16 kHz 16-bit mono WAV, shows the phrase; Refuse drops it.
  await page.evaluate(() => /** @type {HTMLElement} */ (document.activeElement)?.blur());
  const byKey = await speak(page, 'key');
  console.log(`# by key: ${byKey.info?.seconds.toFixed(2)} s posted, heard "${byKey.answer.phrase}" (${Math.round(byKey.answer.decode_ms)} ms)`);
  assert.deepEqual(byKey.info && [byKey.info.sampleRate, byKey.info.channels, byKey.info.bits], [16000, 1, 16]);
  assert.ok(byKey.info && byKey.info.seconds > 2 && byKey.info.seconds < 4, `posted ${byKey.info?.seconds} s`);
  assert.equal(byKey.snapshot, snap.id);
  assert.equal(byKey.answer.phrase, PHRASE);
  assert.equal(await page.textContent('#voice-phrase'), PHRASE);
  await page.click('#voice-refuse');
  assert.ok(!(await page.isVisible('#voice-heard')), 'the refused phrase is still shown');
  assert.equal(await page.getAttribute('#fetch-panel', 'data-target'), 'front green bottle', 'Refuse changed the target');

  // Hold to talk, 2.5 s: the phrase and what it selects, then Confirm.
  const byButton = await speak(page, 'button');
  const a = byButton.answer;
  console.log(`# by button: ${byButton.info?.seconds.toFixed(2)} s posted, heard "${a.phrase}" accepted ${a.accepted} · ${JSON.stringify(a.selection)} (${Math.round(a.decode_ms)} ms)`);
  assert.equal(a.phrase, PHRASE);
  assert.equal(a.accepted, true, a.reason);
  assert.equal(a.command?.kind, 'pick');
  assert.deepEqual(a.selection?.object_ids, [yellow.id]);
  assert.equal(await page.textContent('#voice-phrase'), PHRASE);
  assert.equal(await page.textContent('#voice-selection'), `fetch back yellow bottle → object ${yellow.id}`);
  assert.ok(await page.isVisible('#voice-confirm') && await page.isVisible('#voice-refuse'), 'no Confirm / Refuse');
  await screenshot(page, 'k_heard_1440.png');
  await page.evaluate(() => {
    const bar = /** @type {HTMLElement} */ (document.querySelector('#fetch-job-bar'));
    const w = /** @type {any} */ (window);
    w.fetchBar = [];
    new MutationObserver(() => w.fetchBar.push([bar.dataset.progress, bar.dataset.stage, bar.dataset.state])).observe(bar, { attributes: true });
  });
  const [jobRes] = await Promise.all([
    page.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/v1/jobs', { timeout: 30000 }),
    page.click('#voice-confirm'),
  ]);
  assert.equal(jobRes.status(), 201, await jobRes.text());
  assert.deepEqual(jobRes.request().postDataJSON(), { fetch: { target: 'back yellow bottle' } });
  const job = await jobRes.json();
  assert.equal(job.kind, 'fetch');
  assert.equal(await page.getAttribute('#fetch-panel', 'data-target'), 'back yellow bottle');
  assert.equal(await page.getAttribute('#fetch-target', 'data-id'), String(yellow.id));

  // The fetch runs: its stage and progress in the Fetch panel and the Robot panel.
  await page.waitForSelector(`#fetch-job[data-job="${job.id}"][data-state="running"]`, { timeout: LONG_MS, state: 'attached' });
  await page.waitForFunction(() => {
    const bar = document.querySelector('#fetch-job-bar');
    return /^\w[\w ]* \d+\/\d+ · \d+%$/.test(bar?.textContent ?? '') && Number(/** @type {HTMLElement} */ (bar).dataset.progress) > 0;
  }, null, { timeout: LONG_MS });
  const running = await page.textContent('#fetch-job-text') ?? '';
  console.log(`# ${job.id}: "${running}"`);
  assert.match(await page.textContent(`#job-list li[data-job="${job.id}"]`) ?? '', /fetch back yellow bottle/);
  assert.match(await page.textContent(`#job-list li[data-job="${job.id}"] .bar-text`) ?? '', /\d+\/\d+ · \d+%/);
  await showPanel(page);
  await screenshot(page, 'k_running_1440.png');

  // The E-STOP: the fetch ends cancelled, the next is refused until Release.
  await page.click('#estop-btn');
  await page.waitForSelector('#estop-btn[data-engaged="true"]', { timeout: 10000 });
  await page.waitForSelector(`#fetch-job[data-job="${job.id}"][data-state="cancelled"]`, { timeout: 30000, state: 'attached' });
  const stopped = await get(`/api/v1/jobs/${job.id}`);
  assert.equal(stopped.state, 'cancelled', JSON.stringify(stopped));
  assert.match(await page.textContent('#fetch-job-text') ?? '', /^cancelled at \w/);
  assert.match(await page.textContent(`#job-list li[data-job="${job.id}"]`) ?? '', /cancelled/);
  assert.ok(await page.isDisabled('#fetch-btn'), 'Fetch enabled while the e-stop is engaged');
  const refused = await apiClient(server).post('/api/v1/jobs', { fetch: { target: 'back yellow bottle' } });
  assert.equal(refused.status, 409);
  assert.equal(refused.body.error.code, 'estop_engaged');
  const progress = (await page.evaluate(() => /** @type {any} */ (window).fetchBar)).filter((/** @type {any[]} */ p) => p[2] === 'running').map((/** @type {any[]} */ p) => Number(p[0]));
  console.log(`# progress values shown while running: ${progress.length}, last ${progress.at(-1)}`);
  for (let i = 1; i < progress.length; i++) assert.ok(progress[i] >= progress[i - 1], `progress went back: ${progress}`);
  await showPanel(page);
  await screenshot(page, 'k_estop_1440.png');
  await page.click('#estop-release');
  await page.waitForSelector('#estop-btn[data-engaged="false"]', { timeout: 10000 });
  assert.ok(!(await page.isDisabled('#fetch-btn')), 'Fetch still disabled after Release');
  assert.deepEqual(errors, [], 'uncaught errors in the page');
  await page.close();
});

test('the Fetch panel at 390x844: a segmented table, nothing wider than the screen', async () => {
  const page = await browser.context.newPage();
  await page.setViewportSize({ width: 390, height: 844 });
  await page.goto(server.url);
  await page.waitForSelector('#conn[data-tone="ok"]', { timeout: 30000 });
  const snap = await snapshotByButton(page);
  await showPanel(page);
  await page.click('#table-btn');
  await page.waitForSelector(`#table-canvas[data-drawn="${snap.id}"]`, { timeout: 30000, state: 'attached' });
  await page.click('#fetch-row-back');
  await page.click('#table-objects button[data-row="back"]');
  await page.waitForFunction(() => document.querySelector('#fetch-panel')?.getAttribute('data-target'), null, { timeout: 5000 });
  const wide = await page.evaluate(() => ({ scroll: document.scrollingElement?.scrollWidth ?? 0, client: document.documentElement.clientWidth }));
  assert.ok(wide.scroll <= wide.client, `the page scrolls sideways: ${wide.scroll} px in ${wide.client}`);
  for (const sel of ['#table-canvas', '#fetch-btn', '#talk-btn', '#fetch-strategy', '#table-btn']) {
    const b = await page.evaluate((s) => {
      const r = /** @type {HTMLElement} */ (document.querySelector(s)).getBoundingClientRect();
      return { x: r.left, w: r.width, h: r.height };
    }, sel);
    assert.ok(b.w > 0 && b.h > 0 && b.x >= 0 && b.x + b.w <= 390.5, `${sel} off the screen: ${JSON.stringify(b)}`);
  }
  await showPanel(page);
  await screenshot(page, 'k_table_390.png');
  await page.evaluate(() => document.querySelector('.fetch-controls')?.scrollIntoView({ block: 'start' }));
  await screenshot(page, 'k_controls_390.png');
  await page.close();
});
