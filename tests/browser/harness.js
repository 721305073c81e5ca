// Shared set-up of the browser tests: start the real server executable, parse its ready
// line, launch Debian's Chromium through playwright-core (never a downloaded browser).
import { spawn } from 'node:child_process';
import { mkdtempSync, mkdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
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

/** Chromium with a fresh profile and no network side-channels. */
export async function launchBrowser(viewport = { width: 1440, height: 900 }) {
  const profile = mkdtempSync(path.join(tmpdir(), 'tandem-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    viewport,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  return {
    context,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}
