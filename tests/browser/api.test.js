// The API's auth and error shapes, as a browser-less client sees them.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { startServer } from './harness.js';

/** @type {Awaited<ReturnType<typeof startServer>>} */
let server;
before(async () => { server = await startServer(); });
after(async () => { await server?.stop(); });

/** @param {Response} res @param {number} status */
async function errorOf(res, status) {
  assert.equal(res.status, status);
  assert.match(res.headers.get('content-type') ?? '', /^application\/json/);
  const body = await res.json();
  assert.equal(typeof body.error?.code, 'string');
  assert.equal(typeof body.error?.message, 'string');
  assert.ok('field' in body.error);
  return body.error;
}

test('an API call without the token gets 401 JSON', async () => {
  const e = await errorOf(await fetch(`${server.origin}/api/v1/state`), 401);
  assert.equal(e.code, 'unauthorized');
  await errorOf(await fetch(`${server.origin}/api/v1/state`, { headers: { 'X-Tandem-Token': 'wrong' } }), 401);
  // With it, the same call answers.
  const ok = await fetch(`${server.origin}/api/v1/state`, { headers: { Authorization: `Bearer ${server.token}` } });
  assert.equal(ok.status, 200);
});

test('a malformed JSON body to POST /api/v1/head gets 400 JSON naming the field', async () => {
  const res = await fetch(`${server.origin}/api/v1/head`, {
    method: 'POST',
    headers: { 'X-Tandem-Token': server.token, 'Content-Type': 'application/json' },
    body: '{"pan_rad": 0.1, "tilt_rad": ',
  });
  const e = await errorOf(res, 400);
  assert.equal(typeof e.field, 'string');
  assert.ok(e.field.length > 0);
});

test('an out-of-range head command gets 400 naming the field and its limits', async () => {
  const res = await fetch(`${server.origin}/api/v1/head`, {
    method: 'POST',
    headers: { 'X-Tandem-Token': server.token, 'Content-Type': 'application/json' },
    body: JSON.stringify({ pan_rad: 99, tilt_rad: 0 }),
  });
  const e = await errorOf(res, 400);
  assert.equal(e.field, 'pan_rad');
  assert.match(e.message, /99/);
});
