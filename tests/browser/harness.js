// Shared set-up of the browser tests: start the real server executable, parse its ready
// line, launch Debian's Chromium through playwright-core (never a downloaded browser).
import { spawn } from 'node:child_process';
import { mkdtempSync, mkdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';

export const REPO = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');

/** The executable under test: $TANDEM_BIN, else the lead's build/backend/app/tandem. */
export function tandemBin() {
  return process.env.TANDEM_BIN ?? path.join(REPO, 'build/backend/app/tandem');
}

/** Where screenshots go: $TANDEM_BROWSER_ARTIFACTS, else build/browser-artifacts. */
export function artifactsDir() {
  const dir = process.env.TANDEM_BROWSER_ARTIFACTS ?? path.join(REPO, 'build/browser-artifacts');
  mkdirSync(dir, { recursive: true });
  return dir;
}

const READY = /^Tandem ready: (http:\/\/\S+)$/m;

/**
 * Starts `<bin> serve --port 0 --data-dir <fresh tmp>` and resolves once it prints
 * "Tandem ready: http://127.0.0.1:PORT/?token=TOKEN".
 * @param {string[]} [extraArgs]
 */
export async function startServer(extraArgs = []) {
  const dataDir = mkdtempSync(path.join(tmpdir(), 'tandem-browser-'));
  const bin = tandemBin();
  // $TANDEM_WEB_ROOT serves the page from a folder (web/ while editing) instead of the copy
  // embedded at build time.
  const webRoot = process.env.TANDEM_WEB_ROOT ? ['--web-root', process.env.TANDEM_WEB_ROOT] : [];
  const proc = spawn(bin, ['serve', '--port', '0', '--data-dir', dataDir, ...webRoot, ...extraArgs], {
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let out = '';
  let err = '';
  proc.stderr.on('data', (d) => { err += d; });
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`${bin}: no ready line in 60 s\n${out}${err}`)), 60000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = READY.exec(out);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`${bin} exited ${code}\n${out}${err}`)); });
    proc.on('error', reject);
  });
  const parsed = new URL(url);
  return {
    url,
    origin: parsed.origin,
    token: parsed.searchParams.get('token') ?? '',
    stderr: () => err,
    async stop() {
      if (proc.exitCode === null) {
        const exited = new Promise((r) => proc.once('exit', r));
        proc.kill('SIGTERM');
        await exited;
      }
      rmSync(dataDir, { recursive: true, force: true });
    },
  };
}

/**
 * Chromium with a fresh profile and no network side-channels.
 * @param {{ width: number, height: number }} [viewport]
 * @param {string[]} [extraArgs]  More Chromium switches (a fake microphone: fetch.test.js).
 */
export async function launchBrowser(viewport = { width: 1440, height: 900 }, extraArgs = []) {
  const profile = mkdtempSync(path.join(tmpdir(), 'tandem-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    viewport,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync', ...extraArgs],
  });
  return {
    context,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/**
 * Calls to a started server with its token: `call` answers status and body (JSON parsed, else
 * a Buffer), `get` must answer 200, `post` sends a JSON body.
 * @param {{ origin: string, token: string }} server
 */
export function apiClient(server) {
  /** @param {string} url @param {RequestInit} [init] */
  async function call(url, init = {}) {
    const res = await fetch(`${server.origin}${url}`, {
      ...init, headers: { 'X-Tandem-Token': server.token, 'Content-Type': 'application/json' },
    });
    const type = res.headers.get('content-type') ?? '';
    return { status: res.status, body: type.includes('json') ? await res.json() : Buffer.from(await res.arrayBuffer()) };
  }
  /** @param {string} url */
  async function get(url) {
    const r = await call(url);
    assert.equal(r.status, 200, `${url}: ${r.status} ${r.body instanceof Buffer ? '' : JSON.stringify(r.body)}`);
    return r.body;
  }
  /** @param {string} url @param {unknown} body */
  const post = (url, body) => call(url, { method: 'POST', body: JSON.stringify(body) });
  /**
   * The operator, who sees where scene object `name` stands (the simulation's state), places
   * its model in the world model by hand; resolves to the perceived object's id a job names.
   * @param {string} name
   */
  async function placeByHand(name) {
    const state = await get('/api/v1/state');
    const o = state.scene.objects.find((/** @type {{ name: string }} */ x) => x.name === name);
    assert.ok(o, `${name} is not in the scene`);
    const r = await post('/api/v1/world/objects', { model: name, xyz_m: o.xyz_m, yaw_rad: o.yaw_rad });
    assert.equal(r.status, 201, JSON.stringify(r.body));
    return /** @type {number} */ (r.body.id);
  }
  return { call, get, post, placeByHand };
}

/**
 * Takes a snapshot with the page's Snapshot button; resolves to its JSON once the page drew it.
 * @param {import('playwright-core').Page} page
 */
export async function snapshotByButton(page) {
  const [taken] = await Promise.all([
    page.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/v1/snapshots', { timeout: 30000 }),
    page.click('#snapshot-btn'),
  ]);
  const snap = await taken.json();
  await page.waitForFunction((id) => document.querySelector('#snapshot-canvas')?.getAttribute('data-drawn') === `${id}:color`, snap.id, { timeout: 30000 });
  return snap;
}
