// ctest entry point: checks the prerequisites, then runs the given test files with node's
// test runner. Exits 77 (ctest SKIP) when playwright-core, Chromium or the server binary is
// missing, so a machine without them reports "skipped", not "passed".
import { existsSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { createRequire } from 'node:module';
import { tandemBin } from './harness.js';

const files = process.argv.slice(2);
const chromium = process.env.CHROMIUM ?? '/usr/bin/chromium';
try {
  createRequire(import.meta.url).resolve('playwright-core');
} catch {
  console.log('SKIP: playwright-core missing; run `npm install` in tests/browser');
  process.exit(77);
}
for (const [what, p] of [['Chromium', chromium], ['server', tandemBin()]]) {
  if (!existsSync(p)) {
    console.log(`SKIP: ${what} not found at ${p}`);
    process.exit(77);
  }
}
const r = spawnSync(process.execPath, ['--test', '--test-concurrency=1', ...files], { stdio: 'inherit' });
process.exit(r.status ?? 1);
