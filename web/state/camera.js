// @ts-check
/**
 * @file Pinhole camera math shared by the overlays, mirroring backend/common/camera.h: frames
 * as ROS optical frames (x right, y down, z forward), pixel centers at integer (u, v), and the
 * orbit camera of GET /api/v1/view.jpg. Pure functions, no DOM.
 */

/** @typedef {import('../protocol/wire.js').Pose} Pose */
/** @typedef {[number, number, number]} Vec3 */

/**
 * Pinhole intrinsics in pixels.
 * @typedef {{ width: number, height: number, fx_px: number, fy_px: number, cx_px: number, cy_px: number }} Intrinsics
 */

/**
 * A rigid transform: row-major rotation R (9 numbers) and translation t.
 * @typedef {{ R: number[], t: Vec3 }} Rigid
 */

/** A camera: intrinsics and the pose X_WC of its optical frame. @typedef {{ K: Intrinsics, X_WC: Rigid }} Camera */

/** Horizontal field of view of the server's orbit view (Workstation::RenderViewJpeg). */
export const ORBIT_FOV_X_RAD = (55 * Math.PI) / 180;

/** @param {Vec3} a @param {Vec3} b @returns {Vec3} */
export const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
/** @param {Vec3} a @param {Vec3} b @returns {Vec3} */
export const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
/** @param {Vec3} a @param {number} s @returns {Vec3} */
export const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
/** @param {Vec3} a @param {Vec3} b @returns {Vec3} */
export const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
/** @param {Vec3} a */
export const norm = (a) => Math.hypot(a[0], a[1], a[2]);
/** @param {Vec3} a @returns {Vec3} */
export const normalize = (a) => scale(a, 1 / (norm(a) || 1));

/**
 * The wire pose as a rotation matrix and translation (the quaternion is normalised first).
 * @param {Pose} pose @returns {Rigid}
 */
export function rigidFromPose(pose) {
  const [qw0, qx0, qy0, qz0] = pose.quat_wxyz;
  const n = Math.hypot(qw0, qx0, qy0, qz0) || 1;
  const w = qw0 / n, x = qx0 / n, y = qy0 / n, z = qz0 / n;
  return {
    R: [
      1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
    ],
    t: [pose.xyz[0], pose.xyz[1], pose.xyz[2]],
  };
}

/** Column `i` of X's rotation: the direction of its i-th axis in the parent frame. @param {Rigid} X @param {0 | 1 | 2} i @returns {Vec3} */
export const axis = (X, i) => [X.R[i], X.R[3 + i], X.R[6 + i]];

/** p_A = X_AB * p_B. @param {Rigid} X @param {Vec3} p @returns {Vec3} */
export function apply(X, p) {
  const R = X.R;
  return [
    R[0] * p[0] + R[1] * p[1] + R[2] * p[2] + X.t[0],
    R[3] * p[0] + R[4] * p[1] + R[5] * p[2] + X.t[1],
    R[6] * p[0] + R[7] * p[1] + R[8] * p[2] + X.t[2],
  ];
}

/** p_B = X_AB⁻¹ * p_A. @param {Rigid} X @param {Vec3} p @returns {Vec3} */
export function applyInverse(X, p) {
  const R = X.R;
  const d = sub(p, X.t);
  return [
    R[0] * d[0] + R[3] * d[1] + R[6] * d[2],
    R[1] * d[0] + R[4] * d[1] + R[7] * d[2],
    R[2] * d[0] + R[5] * d[1] + R[8] * d[2],
  ];
}

/**
 * Pixel (u, v) of the world point p_W, or null when it lies behind `nearM` of the camera.
 * @param {Camera} cam @param {Vec3} p_W @param {number} [nearM] @returns {[number, number] | null}
 */
export function project(cam, p_W, nearM = 0.01) {
  const p = applyInverse(cam.X_WC, p_W);
  if (!(p[2] > nearM)) return null;
  return [cam.K.fx_px * (p[0] / p[2]) + cam.K.cx_px, cam.K.fy_px * (p[1] / p[2]) + cam.K.cy_px];
}

/**
 * The optical frame at `eye` looking at `target` with image up near +z (common/camera.cc LookAt).
 * @param {Vec3} eye @param {Vec3} target @returns {Rigid}
 */
export function lookAt(eye, target) {
  const z = normalize(sub(target, eye));
  const x = normalize(cross(z, [0, 0, 1]));
  const y = cross(z, x);
  return { R: [x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]], t: eye };
}

/**
 * The camera of one GET /api/v1/view.jpg image (common/camera.cc OrbitPose and
 * CameraIntrinsics::FromHorizontalFov).
 * @param {Vec3} target @param {{ azimuth_deg: number, elevation_deg: number, distance_m: number }} orbit
 * @param {number} width @param {number} height @returns {Camera}
 */
export function orbitCamera(target, orbit, width, height) {
  const az = (orbit.azimuth_deg * Math.PI) / 180;
  const el = (orbit.elevation_deg * Math.PI) / 180;
  const offset = /** @type {Vec3} */ ([Math.cos(el) * Math.cos(az), Math.cos(el) * Math.sin(az), Math.sin(el)]);
  const f = (0.5 * width) / Math.tan(0.5 * ORBIT_FOV_X_RAD);
  return {
    K: { width, height, fx_px: f, fy_px: f, cx_px: 0.5 * (width - 1), cy_px: 0.5 * (height - 1) },
    X_WC: lookAt(add(target, scale(offset, orbit.distance_m)), target),
  };
}

/**
 * Where an image of imageW x imageH lands in a box of boxW x boxH drawn with CSS
 * `object-fit: contain`: scale (box px per image px) and the offset of its top-left corner.
 * @param {number} boxW @param {number} boxH @param {number} imageW @param {number} imageH
 */
export function containFit(boxW, boxH, imageW, imageH) {
  const s = Math.min(boxW / imageW, boxH / imageH);
  return { scale: s, x: (boxW - imageW * s) / 2, y: (boxH - imageH * s) / 2 };
}

/**
 * The image pixel (centers at integers) under a point of a box that shows an image of
 * imageW x imageH with `object-fit: contain`, or null off the image.
 * @param {{ left: number, top: number, width: number, height: number }} box  the element's client rect
 * @param {number} clientX @param {number} clientY @param {number} imageW @param {number} imageH
 * @returns {[number, number] | null}
 */
export function pixelUnder(box, clientX, clientY, imageW, imageH) {
  const f = containFit(box.width, box.height, imageW, imageH);
  const u = (clientX - box.left - f.x) / f.scale - 0.5, v = (clientY - box.top - f.y) / f.scale - 0.5;
  if (u < -0.5 || v < -0.5 || u > imageW - 0.5 || v > imageH - 0.5) return null;
  return [u, v];
}
