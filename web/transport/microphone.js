// @ts-check
/**
 * @file Push-to-talk recording: the microphone (getUserMedia) through an AudioContext at
 * 16 kHz, mono float samples collected until `stop()`. Chromium resamples the microphone to
 * the context's rate; where a browser will not make a 16 kHz context, the samples come at its
 * own rate and protocol/wav.js resamples them. A ScriptProcessorNode collects the samples: an
 * AudioWorklet would need a module of its own, and the page's script-src is 'self' only.
 */
import { VOICE_MAX_S, VOICE_SAMPLE_RATE } from '../protocol/wav.js';

/** Samples per callback: 64 ms at 16 kHz. */
const BUFFER = 1024;
/** After the release, the tail of the last word still arrives: recorded this long more. */
const TAIL_MS = 200;

/**
 * @typedef {object} MicrophoneOptions
 * @property {(rms: number) => void} [onLevel]  The loudness of the last ~100 ms, 0..1 (a level meter).
 * @property {() => void} [onLimit]  The recording reached VOICE_MAX_S (the caller stops it).
 */

/**
 * @typedef {object} Recording
 * @property {AudioContext} ctx
 * @property {MediaStream | null} stream
 * @property {MediaStreamAudioSourceNode | null} source
 * @property {ScriptProcessorNode | null} proc
 * @property {Float32Array[]} chunks
 * @property {number} length  Samples so far.
 * @property {boolean} cancelled  cancel() came first: nothing is kept.
 * @property {Promise<void>} started  Settles once the microphone records (or failed to).
 */

export class Microphone {
  /** @param {MicrophoneOptions} [options] */
  constructor(options = {}) {
    this.options = options;
    /** @type {Recording | null} */
    this.rec = null;
  }

  /** True from start() until stop() or cancel(). */
  get recording() {
    return this.rec !== null;
  }

  /**
   * Opens the microphone and records. Call it from the pointer or key event itself: the
   * AudioContext is made in the gesture, so the browser lets it run. Rejects (and records
   * nothing) when there is no microphone or the operator did not allow it.
   */
  async start() {
    if (this.rec) return this.rec.started;
    /** @type {AudioContext} */
    let ctx;
    try {
      ctx = new AudioContext({ sampleRate: VOICE_SAMPLE_RATE });
    } catch {
      ctx = new AudioContext();
    }
    /** @type {Recording} */
    const rec = { ctx, stream: null, source: null, proc: null, chunks: [], length: 0, cancelled: false, started: Promise.resolve() };
    this.rec = rec;
    rec.started = (async () => {
      try {
        if (!navigator.mediaDevices?.getUserMedia) throw new Error('this browser offers no microphone here (it needs https or localhost)');
        // No echo cancellation, noise suppression or gain control: the recognizer wants the voice as it is.
        const stream = await navigator.mediaDevices.getUserMedia({
          audio: { channelCount: 1, echoCancellation: false, noiseSuppression: false, autoGainControl: false },
        });
        rec.stream = stream;
        if (rec.cancelled) { release(rec); return; }
        /** @type {MediaStreamAudioSourceNode} */
        let source;
        try {
          source = rec.ctx.createMediaStreamSource(stream);
        } catch {
          // Firefox will not connect a microphone to a context of another rate: record at
          // the context's own rate (resampled before sending).
          void rec.ctx.close().catch(() => {});
          rec.ctx = new AudioContext();
          source = rec.ctx.createMediaStreamSource(stream);
        }
        const ctx = rec.ctx;
        await ctx.resume();
        const proc = ctx.createScriptProcessor(BUFFER, 1, 1);
        let levelSum = 0, levelN = 0;
        const levelEvery = Math.round(0.1 * ctx.sampleRate);
        proc.onaudioprocess = (e) => {
          const x = new Float32Array(e.inputBuffer.getChannelData(0));
          rec.chunks.push(x);
          rec.length += x.length;
          for (let i = 0; i < x.length; i++) levelSum += x[i] * x[i];
          levelN += x.length;
          if (levelN >= levelEvery) {
            this.options.onLevel?.(Math.sqrt(levelSum / levelN));
            levelSum = 0;
            levelN = 0;
          }
          if (rec.length >= VOICE_MAX_S * ctx.sampleRate) this.options.onLimit?.();
        };
        source.connect(proc);
        // A script processor runs only while connected to the output; it writes silence there.
        proc.connect(ctx.destination);
        rec.source = source;
        rec.proc = proc;
      } catch (e) {
        if (this.rec === rec) this.rec = null;
        release(rec);
        throw e;
      }
    })();
    return rec.started;
  }

  /**
   * Stops recording (after a short tail) and returns the mono samples and their rate; an
   * empty recording when the microphone never started.
   * @returns {Promise<{ samples: Float32Array, sampleRate: number }>}
   */
  async stop() {
    const rec = this.rec;
    if (!rec) return { samples: new Float32Array(0), sampleRate: VOICE_SAMPLE_RATE };
    // A new press may start the next recording while this one's tail is still coming in.
    this.rec = null;
    try {
      await rec.started;
    } catch {
      return { samples: new Float32Array(0), sampleRate: rec.ctx.sampleRate };
    }
    if (rec.proc) await new Promise((r) => setTimeout(r, TAIL_MS));
    release(rec);
    const max = Math.round(VOICE_MAX_S * rec.ctx.sampleRate);
    const samples = new Float32Array(Math.min(rec.length, max));
    let at = 0;
    for (const c of rec.chunks) {
      if (at >= samples.length) break;
      const part = c.subarray(0, samples.length - at);
      samples.set(part, at);
      at += part.length;
    }
    return { samples, sampleRate: rec.ctx.sampleRate };
  }

  /** Stops without keeping anything. */
  cancel() {
    const rec = this.rec;
    this.rec = null;
    if (!rec) return;
    rec.cancelled = true;
    release(rec);
  }
}

/** Disconnects the nodes, stops the microphone and closes the context. @param {Recording} rec */
function release(rec) {
  if (rec.proc) rec.proc.onaudioprocess = null;
  rec.source?.disconnect();
  rec.proc?.disconnect();
  for (const t of rec.stream?.getTracks() ?? []) t.stop();
  if (rec.ctx.state !== 'closed') void rec.ctx.close().catch(() => {});
}
