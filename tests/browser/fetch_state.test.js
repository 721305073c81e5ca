// The page's fetch-from-the-back-row helpers (issue 14; paper 002) without a browser: the WAV
// the page posts to /api/v1/voice (header, samples, clipping; read back by wavInfo), the
// resampling to 16 kHz, hit-testing on the label image, the row-then-object choice (a click
// on the other row or on nothing says so), the request body of the fetch job, and what
// Confirm does with each kind of voice command.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { VOICE_SAMPLE_RATE, encodeWav, resample, wavInfo } from '../../web/protocol/wav.js';
import {
  INITIAL_FETCH, behindOffered, blockerOf, cleanWords, effectiveStrategy, fetchRequest, labelAt, latestFetchJob, objectInBox,
  objectsNamed, reduceFetch as reduce,
} from '../../web/state/fetch.js';
import { INITIAL_VOICE, heardLine, reduceVoice, voiceIntent } from '../../web/state/voice.js';
import { jobSucceeded, jobTitle, outcomeLine, progressText } from '../../web/state/robot.js';

/** The doro_rows table as GET .../table answers it (ids as the server numbers them). @returns {any} */
const table = () => ({
  snapshot: 'snap-0001', table_found: true, reason: '', table_height_m: 0.8, neck_angle_rad: 0.6, strategy: 2,
  table_inliers: 9000, row_split_m: 1.0, width: 8, height: 4,
  objects: [
    { id: 1, row: 'front', color: 'red', kind: 'box', bbox: [0, 2, 2, 2] },
    { id: 2, row: 'front', color: 'green', kind: 'bottle', bbox: [3, 2, 2, 2] },
    { id: 3, row: 'front', color: 'blue', kind: 'box', bbox: [6, 2, 2, 2] },
    { id: 4, row: 'back', color: 'yellow', kind: 'bottle', bbox: [0, 0, 2, 2] },
    { id: 5, row: 'back', color: 'orange', kind: 'box', bbox: [3, 0, 2, 2] },
    { id: 6, row: 'back', color: 'purple', kind: 'bottle', bbox: [6, 0, 2, 2] },
  ].map((o) => ({ ...o, centroid_m: [0, 0, 0], size_m: { height: 0.2, length: 0.05, width: 0.05 }, points: 100 })),
  blocking: { 4: 1, 5: 2, 6: 3 },
  grammar_words: [],
  urls: { overlay: '/api/v1/snapshots/snap-0001/table.png', labels: '/api/v1/snapshots/snap-0001/table_labels.png' },
  timing_ms: { total: 12 },
});

test('the WAV is 16-bit PCM mono with the samples clipped, and reads back', () => {
  const samples = new Float32Array([0, 0.5, -0.5, 1, -1, 2, -3]);
  const buf = encodeWav(samples, VOICE_SAMPLE_RATE);
  assert.equal(buf.byteLength, 44 + 2 * samples.length);
  const v = new DataView(buf);
  const tag = (/** @type {number} */ at) => String.fromCharCode(...new Uint8Array(buf, at, 4));
  assert.equal(tag(0), 'RIFF');
  assert.equal(v.getUint32(4, true), buf.byteLength - 8);
  assert.equal(tag(8), 'WAVE');
  assert.equal(v.getUint16(20, true), 1, 'PCM');
  const info = wavInfo(buf);
  assert.deepEqual(info, { sampleRate: 16000, channels: 1, bits: 16, dataOffset: 44, dataBytes: 14, seconds: 7 / 16000 });
  const pcm = Array.from({ length: samples.length }, (_, i) => v.getInt16(44 + 2 * i, true));
  assert.deepEqual(pcm, [0, 16384, -16384, 32767, -32768, 32767, -32768]);
  assert.equal(wavInfo(new ArrayBuffer(8)), null);
});

test('resampling to 16 kHz keeps the length in seconds and a tone\'s level', () => {
  const from = 48000;
  const tone = new Float32Array(from).map((_, i) => 0.5 * Math.sin((2 * Math.PI * 440 * i) / from));
  const out = resample(tone, from, 16000);
  assert.equal(out.length, 16000);
  const rms = (/** @type {Float32Array} */ x) => Math.sqrt(x.reduce((t, y) => t + y * y, 0) / x.length);
  assert.ok(Math.abs(rms(out) - rms(tone)) < 0.02, `rms ${rms(out)} vs ${rms(tone)}`);
  const up = resample(new Float32Array([0, 1]), 8000, 16000);
  assert.deepEqual(Array.from(up), [0, 0.5, 1, 1]);
  assert.equal(resample(tone, from, from), tone);
});

test('hit-testing: the label image\'s id under a pixel, else the smallest bounding box', () => {
  const labels = new Uint8Array([0, 4, 4, 0, 5, 5, 0, 6]);
  assert.equal(labelAt(labels, 4, 2, 1, 0), 4);
  assert.equal(labelAt(labels, 4, 2, 0.6, 0.4), 4, 'pixel centers at integers');
  assert.equal(labelAt(labels, 4, 2, 0, 1), 5);
  assert.equal(labelAt(labels, 4, 2, -1, 0), 0);
  assert.equal(labelAt(labels, 4, 2, 4, 0), 0);
  assert.equal(labelAt(null, 4, 2, 1, 0), 0);
  assert.equal(objectInBox(table(), 3.5, 2.5), 2);
  assert.equal(objectInBox(table(), 2.5, 1), 0);
});

test('first a row, then an object of that row; the other row or nothing is said and changes nothing', () => {
  let s = reduce(INITIAL_FETCH, { type: 'fetch/table', table: table() });
  // Nothing there.
  s = reduce(s, { type: 'fetch/click', id: 0 });
  assert.equal(s.row, null);
  assert.match(s.note ?? '', /nothing there/);
  // A click on an object with no row takes its row only.
  s = reduce(s, { type: 'fetch/click', id: 4 });
  assert.equal(s.row, 'back');
  assert.equal(s.target, null);
  // An object of the other row: said, nothing chosen.
  s = reduce(s, { type: 'fetch/click', id: 2 });
  assert.equal(s.target, null);
  assert.match(s.note ?? '', /object 2 \(front green bottle\) is in the front row, not the back row/);
  s = reduce(s, { type: 'fetch/click', id: 4 });
  assert.deepEqual(s.target, { id: 4, words: 'back yellow bottle' });
  assert.equal(s.note, null);
  assert.equal(blockerOf(s)?.id, 1, 'the front red box stands in front of it');
  assert.deepEqual(fetchRequest(s), { target: 'back yellow bottle' });
  // The other row drops the target; the row button chooses it.
  s = reduce(s, { type: 'fetch/row', row: 'front' });
  assert.equal(s.target, null);
  s = reduce(s, { type: 'fetch/click', id: 2 });
  assert.deepEqual(s.target, { id: 2, words: 'front green bottle' });
  assert.equal(blockerOf(s), null);
});

test('strategy 3 sends the object to look behind; auto is eq. (1)', () => {
  let s = reduce(INITIAL_FETCH, { type: 'fetch/table', table: table() });
  assert.equal(effectiveStrategy(s), 2);
  // A target in view: strategy 2 finds its blocker by itself.
  s = reduce(s, { type: 'fetch/target', target: { id: 6, words: 'back purple bottle' } });
  s = reduce(s, { type: 'fetch/behind', behind: { id: 3, words: 'front blue box' } });
  assert.equal(behindOffered(s), false);
  assert.deepEqual(fetchRequest(s), { target: 'back purple bottle' }, 'strategy 2 sees its target: no behind');
  s = reduce(s, { type: 'fetch/strategy', strategy: 3 });
  s = reduce(s, { type: 'fetch/behind', behind: { id: 3, words: 'front blue box' } });
  assert.deepEqual(fetchRequest(s), { target: 'back purple bottle', behind: 'front blue box', strategy: 3 });
  // A target only named (hidden): the behind goes with it, whatever eq. (1) says.
  s = reduce(s, { type: 'fetch/strategy', strategy: null });
  s = reduce(s, { type: 'fetch/target', target: { id: null, words: 'back red bottle' } });
  assert.equal(s.row, 'back', 'the words name the row');
  s = reduce(s, { type: 'fetch/behind', behind: { id: 2, words: 'front green bottle' } });
  assert.ok(behindOffered(s));
  assert.deepEqual(fetchRequest(s), { target: 'back red bottle', behind: 'front green bottle' });
  s = reduce(s, { type: 'fetch/strategy', strategy: 3 });
  // A new table is a new choice.
  s = reduce(s, { type: 'fetch/table', table: table() });
  assert.equal(s.target, null);
  assert.equal(fetchRequest(s), null);
  assert.equal(s.strategy, 3, 'the strategy setting stays');
});

test('words: "the" and "row" dropped, objects named by row, color and kind', () => {
  assert.equal(cleanWords('the Back row Yellow bottle'), 'back yellow bottle');
  assert.deepEqual(objectsNamed(table(), 'back row bottle').map((o) => o.id), [4, 6]);
  assert.deepEqual(objectsNamed(table(), 'yellow bottle').map((o) => o.id), [4]);
  assert.deepEqual(objectsNamed(table(), 'front row boxes').map((o) => o.id), [1, 3]);
  assert.deepEqual(objectsNamed(table(), ''), []);
});

test('the newest fetch job is the one the panel shows', () => {
  const j = (/** @type {string} */ id, /** @type {string} */ kind) => /** @type {any} */ ({ id, kind });
  assert.equal(latestFetchJob([j('job-1', 'fetch'), j('job-2', 'pick'), j('job-3', 'fetch'), j('job-4', 'motion')])?.id, 'job-3');
  assert.equal(latestFetchJob([j('job-2', 'pick')]), null);
});

/** An answer of POST /api/v1/voice. @param {object} fields @returns {any} */
const answer = (fields) => ({
  snapshot: 'snap-0001', phrase: '', accepted: true, reason: '', words: [], open_gap_per_frame: 0,
  unexplained_fraction: 0, audio_s: 2, decode_ms: 300, command: null, selection: null, ...fields,
});

test('what Confirm does with each command', () => {
  const t = table();
  const pick = answer({
    phrase: 'pick the back row yellow bottle',
    command: { kind: 'pick', target: 'back row yellow bottle', behind: '', strategy: 0 },
    selection: { query: 'back yellow bottle', object_ids: [4], behind_ids: [], row: 'back' },
  });
  assert.deepEqual(voiceIntent(pick, t), { kind: 'pick', row: 'back', target: { id: 4, words: 'back yellow bottle' }, behind: null, note: null });
  assert.equal(heardLine(pick, t), 'fetch back yellow bottle → object 4');
  const row = answer({ phrase: 'front row', command: { kind: 'select', target: 'front row', behind: '', strategy: 0 },
    selection: { query: 'front object', object_ids: [1, 2, 3], behind_ids: [], row: 'front' } });
  assert.deepEqual(voiceIntent(row, t), { kind: 'select', row: 'front', target: null, behind: null, note: null });
  assert.equal(heardLine(row, t), 'front → objects 1, 2, 3');
  const two = answer({ command: { kind: 'select', target: 'back bottle', behind: '', strategy: 0 },
    selection: { query: 'back bottle', object_ids: [4, 6], behind_ids: [], row: 'back' } });
  const i2 = voiceIntent(two, t);
  assert.equal(i2?.kind === 'select' && i2.target, null, 'two bottles: none chosen');
  assert.match(i2?.kind === 'select' ? i2.note ?? '' : '', /2 objects/);
  const hidden = answer({ command: { kind: 'pick', target: 'back row red bottle', behind: 'front row green bottle', strategy: 0 },
    selection: { query: 'back red bottle', object_ids: [], behind_ids: [2], row: 'back' } });
  assert.deepEqual(voiceIntent(hidden, t), { kind: 'pick', row: 'back', target: { id: null, words: 'back red bottle' }, behind: { id: 2, words: 'front green bottle' }, note: null });
  assert.deepEqual(voiceIntent(answer({ command: { kind: 'cancel', target: '', behind: '', strategy: 0 } }), t), { kind: 'cancel' });
  assert.deepEqual(voiceIntent(answer({ command: { kind: 'strategy', target: '', behind: '', strategy: 3 } }), t), { kind: 'strategy', strategy: 3 });
  const refused = answer({ phrase: 'fetch me a coffee', accepted: false, reason: "'coffee' is not in the grammar" });
  assert.equal(voiceIntent(refused, t), null);
  assert.equal(heardLine(refused, t), "not a command: 'coffee' is not in the grammar");
  // An answer about another snapshot's table: its ids say nothing about the one shown.
  const other = { ...pick, snapshot: 'snap-0009' };
  const io = voiceIntent(other, t);
  assert.deepEqual(io?.kind === 'pick' && io.target, { id: null, words: 'back yellow bottle' });
});

test('the voice phases: recording, sending, heard, failed, dismissed', () => {
  let v = reduceVoice(INITIAL_VOICE, { type: 'voice/opening' });
  assert.equal(v.phase, 'opening');
  v = reduceVoice(v, { type: 'voice/level', level: 0.3 });
  assert.equal(v.phase, 'recording');
  assert.equal(v.level, 0.3);
  v = reduceVoice(v, { type: 'voice/sending', seconds: 2.5 });
  assert.equal(v.phase, 'sending');
  assert.equal(reduceVoice(v, { type: 'voice/level', level: 0.9 }), v, 'a late level changes nothing');
  v = reduceVoice(v, { type: 'voice/heard', answer: answer({ phrase: 'front row' }) });
  assert.equal(v.phase, 'heard');
  v = reduceVoice(v, { type: 'voice/dismiss' });
  assert.deepEqual(v, INITIAL_VOICE);
  v = reduceVoice(v, { type: 'voice/failed', message: 'no microphone' });
  assert.equal(v.error, 'no microphone');
});

test('a fetch job in the Robot panel: its title, stages and outcome', () => {
  /** @type {any} */
  const j = {
    id: 'job-0002', kind: 'fetch', state: 'running', stage: 'remove', stages: ['search', 'neck', 'select', 'remove', 'pick'],
    progress: 0.64, message: '', object: '', fetch: { target: 'back yellow bottle', behind: null, strategy: null }, outcome: null,
  };
  assert.equal(jobTitle(j), 'fetch back yellow bottle');
  assert.equal(progressText(j), 'remove 4/5 · 64%');
  const outcome = {
    status: 'success', success: true, reason: '', table_height_m: 0.8, strategy: 2, strategy_auto: true, lifted: true, placed: false,
    object: 'back_yellow_bottle', collisions: { minor: 1, major: 0, total: 1 }, stages: [], sim_time_s: 60, wall_s: 70,
  };
  const done = { ...j, state: 'done', progress: 1, outcome };
  assert.equal(outcomeLine(done), 'strategy 2 (eq. 1) · back yellow bottle · lifted yes · collisions 1 minor / 0 major');
  assert.ok(jobSucceeded(done));
  // Stopped before eq. (1) chose: no strategy to name, the reason instead.
  const stopped = { ...j, state: 'cancelled', stage: 'neck', outcome: { ...outcome, status: 'cancelled', success: false, strategy: 0, strategy_auto: false, lifted: false, object: '', collisions: { minor: 0, major: 0, total: 0 }, reason: 'cancelled while the head turned' } };
  assert.equal(outcomeLine(stopped), 'lifted no · collisions 0 minor / 0 major · cancelled while the head turned');
  assert.equal(progressText(stopped), 'cancelled at neck 2/5');
  assert.ok(!jobSucceeded(stopped));
});
