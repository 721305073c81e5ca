// Development aid: opens the page against a running server and saves a screenshot.
//   node screenshot.js URL OUT.png [width height]
// SNAP=1 takes a snapshot first, FETCH=1 then segments its table and shows the Fetch panel,
// HELP=1 opens the shortcut list.
import { launchBrowser } from './harness.js';

const [url, out, w = '1440', h = '900'] = process.argv.slice(2);
const b = await launchBrowser({ width: Number(w), height: Number(h) });
const page = await b.context.newPage();
page.on('console', (m) => console.log('console:', m.type(), m.text()));
page.on('pageerror', (e) => console.log('pageerror:', e.message));
await page.goto(url);
await page.waitForSelector('#live-badge[data-state="live"]', { timeout: 20000 }).catch(() => console.log('live not ready'));
if (process.env.SNAP) {
  await page.keyboard.press('Space');
  await page.waitForFunction(() => document.querySelector('#snapshot-canvas')?.getAttribute('data-drawn'), null, { timeout: 10000 });
}
if (process.env.FETCH) {
  // The Fetch panel with the snapshot's table segmented (SNAP=1 too), scrolled into view.
  await page.evaluate(() => document.querySelector('#fetch-panel')?.scrollIntoView({ block: 'start' }));
  await page.click('#table-btn');
  await page.waitForFunction(() => document.querySelector('#table-canvas')?.getAttribute('data-drawn'), null, { timeout: 30000 });
  await page.evaluate(() => document.querySelector('#fetch-panel')?.scrollIntoView({ block: 'start' }));
}
if (process.env.HELP) await page.keyboard.press('?');
await page.waitForTimeout(800);
await page.screenshot({ path: out });
await b.close();
