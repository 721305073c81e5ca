// @ts-check
/**
 * @file Reads the binary PCD files the server writes (GET /snapshots/{id}/cloud.pcd: fields
 * x y z rgb, 4-byte floats, organized, NaN where there is no depth) into a subsample of valid
 * points: every k-th pixel so that at most `maxPoints` remain. Pure, no DOM.
 */

/**
 * @param {ArrayBuffer} buf  The whole file.
 * @param {number} maxPoints
 * @returns {{ xyz: Float32Array, rgb: Uint8Array, n: number }}  Points in the file's frame (the camera's).
 */
export function parsePcd(buf, maxPoints) {
  const bytes = new Uint8Array(buf);
  // The header is ASCII lines up to and including "DATA ...".
  let end = 0, header = '';
  for (;;) {
    const nl = bytes.indexOf(10, end);
    if (nl < 0) throw new Error('PCD: no DATA line');
    const line = new TextDecoder().decode(bytes.subarray(end, nl)).trim();
    end = nl + 1;
    header += `${line}\n`;
    if (line.startsWith('DATA')) break;
  }
  /** @param {string} key */
  const field = (key) => (header.match(new RegExp(`^${key} (.*)$`, 'm'))?.[1] ?? '').trim().split(/\s+/);
  const names = field('FIELDS');
  const sizes = field('SIZE').map(Number);
  const points = Number(field('POINTS')[0]);
  if (field('DATA')[0] !== 'binary') throw new Error(`PCD: DATA ${field('DATA')[0]} (only binary is read)`);
  const stride = sizes.reduce((a, b) => a + b, 0);
  /** @param {string} n */
  const offset = (n) => {
    const i = names.indexOf(n);
    if (i < 0) throw new Error(`PCD: no field ${n}`);
    return sizes.slice(0, i).reduce((a, b) => a + b, 0);
  };
  const ox = offset('x'), oy = offset('y'), oz = offset('z');
  const orgb = names.includes('rgb') ? offset('rgb') : -1;
  if (end + points * stride > bytes.length) throw new Error('PCD: file shorter than its POINTS');
  const view = new DataView(buf, end);
  let valid = 0;
  for (let i = 0; i < points; i++) if (Number.isFinite(view.getFloat32(i * stride + oz, true))) valid++;
  const step = Math.max(1, Math.ceil(valid / Math.max(1, maxPoints)));
  const n = Math.ceil(valid / step);
  const xyz = new Float32Array(3 * n), rgb = new Uint8Array(3 * n);
  let k = 0, seen = 0;
  for (let i = 0; i < points && k < n; i++) {
    const b = i * stride;
    const z = view.getFloat32(b + oz, true);
    if (!Number.isFinite(z)) continue;
    if (seen++ % step !== 0) continue;
    xyz[3 * k] = view.getFloat32(b + ox, true);
    xyz[3 * k + 1] = view.getFloat32(b + oy, true);
    xyz[3 * k + 2] = z;
    if (orgb >= 0) {
      // PCL packs rgb as the bytes of a float: b, g, r, (a) little-endian.
      rgb[3 * k] = view.getUint8(b + orgb + 2);
      rgb[3 * k + 1] = view.getUint8(b + orgb + 1);
      rgb[3 * k + 2] = view.getUint8(b + orgb);
    }
    k++;
  }
  return { xyz: xyz.subarray(0, 3 * k), rgb: rgb.subarray(0, 3 * k), n: k };
}
