// A small PNG reader for the tests: non-interlaced grayscale, 8 or 16 bits (the server's
// mask.png and labels16.png). Browsers turn 16-bit PNGs into 8 bits, so label ids are read
// here, in node.
import { inflateSync } from 'node:zlib';

/**
 * @param {Buffer} png
 * @returns {{ width: number, height: number, data: Uint16Array }}  One value per pixel.
 */
export function decodeGrayPng(png) {
  if (png.readUInt32BE(0) !== 0x89504e47) throw new Error('not a PNG');
  let pos = 8;
  let width = 0, height = 0, depth = 0, color = -1, interlace = 0;
  const idat = [];
  while (pos < png.length) {
    const len = png.readUInt32BE(pos);
    const type = png.toString('latin1', pos + 4, pos + 8);
    const body = png.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      depth = body[8];
      color = body[9];
      interlace = body[12];
    } else if (type === 'IDAT') {
      idat.push(body);
    } else if (type === 'IEND') {
      break;
    }
    pos += 12 + len;
  }
  if (color !== 0 || (depth !== 8 && depth !== 16) || interlace !== 0) {
    throw new Error(`unsupported PNG: color type ${color}, depth ${depth}, interlace ${interlace}`);
  }
  const raw = inflateSync(Buffer.concat(idat));
  const bpp = depth / 8;
  const stride = width * bpp;
  const rows = Buffer.alloc(stride * height);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const out = rows.subarray(y * stride, (y + 1) * stride);
    const up = y > 0 ? rows.subarray((y - 1) * stride, y * stride) : null;
    for (let i = 0; i < stride; i++) {
      const a = i >= bpp ? out[i - bpp] : 0;
      const b = up ? up[i] : 0;
      const c = up && i >= bpp ? up[i - bpp] : 0;
      let pred = 0;
      if (filter === 1) pred = a;
      else if (filter === 2) pred = b;
      else if (filter === 3) pred = (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      } else if (filter !== 0) throw new Error(`bad PNG filter ${filter} in row ${y}`);
      out[i] = (src[i] + pred) & 0xff;
    }
  }
  const data = new Uint16Array(width * height);
  for (let i = 0; i < data.length; i++) data[i] = depth === 16 ? rows.readUInt16BE(2 * i) : rows[i];
  return { width, height, data };
}

/**
 * Per label id (> 0): pixel count and bounding box {x, y, width, height}.
 * @param {{ width: number, height: number, data: Uint16Array }} img
 */
export function labelBoxes(img) {
  /** @type {Map<number, { area: number, x0: number, y0: number, x1: number, y1: number }>} */
  const boxes = new Map();
  for (let v = 0; v < img.height; v++) {
    for (let u = 0; u < img.width; u++) {
      const id = img.data[v * img.width + u];
      if (!id) continue;
      const b = boxes.get(id) ?? { area: 0, x0: u, y0: v, x1: u, y1: v };
      b.area++;
      b.x0 = Math.min(b.x0, u); b.x1 = Math.max(b.x1, u);
      b.y0 = Math.min(b.y0, v); b.y1 = Math.max(b.y1, v);
      boxes.set(id, b);
    }
  }
  return new Map([...boxes].map(([id, b]) => [id, { area: b.area, x: b.x0, y: b.y0, width: b.x1 - b.x0 + 1, height: b.y1 - b.y0 + 1 }]));
}
