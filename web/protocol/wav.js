// @ts-check
/**
 * @file The body of POST /api/v1/voice: 16-bit PCM mono WAV at 16 kHz, encoded here from the
 * microphone's float samples (transport/microphone.js), resampled first when the browser
 * recorded at another rate. Pure functions, no DOM.
 */

/** The rate the speech model expects, Hz. */
export const VOICE_SAMPLE_RATE = 16000;
/** The server refuses bodies over 1 MiB (413): 32 s at 16 kHz; the page stops recording before. */
export const VOICE_MAX_S = 30;
/** Shorter than this is a slip of the finger, not a command. */
export const VOICE_MIN_S = 0.3;

/**
 * 16-bit PCM mono WAV of `samples` (-1..1, clipped).
 * @param {Float32Array} samples @param {number} sampleRate  Hz (an integer).
 * @returns {ArrayBuffer}
 */
export function encodeWav(samples, sampleRate) {
  const bytes = 2 * samples.length;
  const buf = new ArrayBuffer(44 + bytes);
  const v = new DataView(buf);
  const ascii = (/** @type {number} */ at, /** @type {string} */ s) => {
    for (let i = 0; i < s.length; i++) v.setUint8(at + i, s.charCodeAt(i));
  };
  ascii(0, 'RIFF');
  v.setUint32(4, 36 + bytes, true);
  ascii(8, 'WAVE');
  ascii(12, 'fmt ');
  v.setUint32(16, 16, true);          // fmt chunk size
  v.setUint16(20, 1, true);           // PCM
  v.setUint16(22, 1, true);           // mono
  v.setUint32(24, sampleRate, true);
  v.setUint32(28, 2 * sampleRate, true); // bytes per second
  v.setUint16(32, 2, true);           // block align
  v.setUint16(34, 16, true);          // bits per sample
  ascii(36, 'data');
  v.setUint32(40, bytes, true);
  for (let i = 0; i < samples.length; i++) {
    const x = Math.max(-1, Math.min(1, samples[i] || 0));
    v.setInt16(44 + 2 * i, Math.round(x < 0 ? x * 0x8000 : x * 0x7fff), true);
  }
  return buf;
}

/**
 * `samples` recorded at `from` Hz as `to` Hz: each output sample is the mean of the input over
 * its interval when downsampling (a box low-pass, enough for speech), linear interpolation when
 * upsampling. The same array when the rates agree.
 * @param {Float32Array} samples @param {number} from @param {number} to @returns {Float32Array}
 */
export function resample(samples, from, to) {
  if (from === to || samples.length === 0) return samples;
  const n = Math.max(1, Math.round((samples.length * to) / from));
  const out = new Float32Array(n);
  const step = from / to;
  if (step > 1) {
    for (let i = 0; i < n; i++) {
      const a = Math.floor(i * step), b = Math.min(samples.length, Math.max(a + 1, Math.floor((i + 1) * step)));
      let sum = 0;
      for (let k = a; k < b; k++) sum += samples[k];
      out[i] = sum / (b - a);
    }
    return out;
  }
  for (let i = 0; i < n; i++) {
    const x = i * step, k = Math.floor(x), f = x - k;
    const a = samples[Math.min(k, samples.length - 1)], b = samples[Math.min(k + 1, samples.length - 1)];
    out[i] = a + f * (b - a);
  }
  return out;
}

/**
 * The header of a PCM WAV: what the server checks (rate, channels, bits) and how long it is.
 * Null when it is not a RIFF/WAVE file with a fmt and a data chunk.
 * @param {ArrayBuffer} buf
 * @returns {{ sampleRate: number, channels: number, bits: number, dataOffset: number, dataBytes: number, seconds: number } | null}
 */
export function wavInfo(buf) {
  const v = new DataView(buf);
  const tag = (/** @type {number} */ at) => String.fromCharCode(v.getUint8(at), v.getUint8(at + 1), v.getUint8(at + 2), v.getUint8(at + 3));
  if (buf.byteLength < 12 || tag(0) !== 'RIFF' || tag(8) !== 'WAVE') return null;
  let at = 12, sampleRate = 0, channels = 0, bits = 0;
  while (at + 8 <= buf.byteLength) {
    const id = tag(at), size = v.getUint32(at + 4, true);
    if (id === 'fmt ') {
      channels = v.getUint16(at + 10, true);
      sampleRate = v.getUint32(at + 12, true);
      bits = v.getUint16(at + 22, true);
    } else if (id === 'data') {
      if (!sampleRate) return null;
      const dataBytes = Math.min(size, buf.byteLength - at - 8);
      return { sampleRate, channels, bits, dataOffset: at + 8, dataBytes, seconds: dataBytes / (sampleRate * channels * (bits / 8)) };
    }
    at += 8 + size + (size & 1);
  }
  return null;
}
