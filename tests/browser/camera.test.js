// The page's camera math (web/state/camera.js, used to draw the fitted model and its grasps
// over the snapshot and the 3D view) against the real server: scene objects projected with a
// snapshot's intrinsics and X_WC land on their own pixels in the label image.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { startServer } from './harness.js';
import { decodeGrayPng, labelBoxes } from './png.js';
import { orbitCamera, project, rigidFromPose } from '../../web/state/camera.js';

/** @type {Awaited<ReturnType<typeof startServer>>} */
let server;
before(async () => { server = await startServer(); });
after(async () => { await server?.stop(); });

/** @param {string} url @param {RequestInit} [init] */
async function call(url, init = {}) {
  const res = await fetch(`${server.origin}${url}`, {
    ...init, headers: { 'X-Tandem-Token': server.token, 'Content-Type': 'application/json' },
  });
  assert.ok(res.ok, `${url}: ${res.status}`);
  return res;
}

test('objects projected with the snapshot camera fall inside their label boxes', async () => {
  const snap = await (await call('/api/v1/snapshots', { method: 'POST', body: '{}' })).json();
  assert.ok(snap.intrinsics && snap.X_WC, 'the snapshot JSON lacks intrinsics or X_WC');
  const state = await (await call('/api/v1/state')).json();
  const labels = decodeGrayPng(Buffer.from(await (await call(`/api/v1/snapshots/${snap.id}/labels16.png`)).arrayBuffer()));
  const boxes = labelBoxes(labels);
  const cam = { K: { width: snap.width, height: snap.height, ...snap.intrinsics }, X_WC: rigidFromPose(snap.X_WC) };
  let checked = 0;
  for (const o of state.scene.objects) {
    const box = boxes.get(o.label);
    if (!box || box.area < 500) continue;
    const uv = project(cam, o.xyz_m);
    assert.ok(uv, `${o.name} projects behind the camera`);
    // xyz_m is the object's frame origin (on its base or at its center): inside the box,
    // allowing a few pixels for an origin on the silhouette's edge.
    const tol = 4;
    assert.ok(uv[0] >= box.x - tol && uv[0] <= box.x + box.width + tol &&
      uv[1] >= box.y - tol && uv[1] <= box.y + box.height + tol,
    `${o.name} projects to (${uv[0].toFixed(1)}, ${uv[1].toFixed(1)}), outside its label box ${JSON.stringify(box)}`);
    checked++;
  }
  assert.ok(checked >= 5, `only ${checked} objects visible enough to check`);
});

test('the orbit camera looks at its target with +z up in the image', () => {
  const target = /** @type {[number, number, number]} */ ([0.85, 0, 0.75]);
  const cam = orbitCamera(target, { azimuth_deg: 215, elevation_deg: 28, distance_m: 3.2 }, 640, 480);
  const c = project(cam, target);
  assert.ok(c);
  assert.ok(Math.abs(c[0] - 319.5) < 1e-9 && Math.abs(c[1] - 239.5) < 1e-9, `target at ${c}`);
  const up = project(cam, [target[0], target[1], target[2] + 0.2]);
  assert.ok(up && up[1] < c[1] - 10 && Math.abs(up[0] - c[0]) < 1e-6, `a point above the target at ${up}`);
  // The eye sits at the orbit's distance from the target.
  const eye = cam.X_WC.t;
  assert.ok(Math.abs(Math.hypot(eye[0] - target[0], eye[1] - target[1], eye[2] - target[2]) - 3.2) < 1e-9);
});
