// @ts-check
/**
 * @file Push-to-talk (issue 14; paper 002, section 5.2): recording while the talk button or
 * key is held, the server's answer (the phrase heard, accepted or refused with its reason, the
 * command and what it selects on the table), and what Confirm would do with it
 * (`voiceIntent`). Pure functions, no DOM, no network.
 */
import { cleanWords, objectById, objectWords, objectsNamed, rowNamed } from './fetch.js';

/** @typedef {import('../protocol/wire.js').VoiceAnswer} VoiceAnswer */
/** @typedef {import('../protocol/wire.js').TableDoc} TableDoc */
/** @typedef {import('../protocol/wire.js').TableRowName} TableRowName */
/** @typedef {import('../protocol/wire.js').FetchStrategy} FetchStrategy */
/** @typedef {import('./fetch.js').NamedObject} NamedObject */

/**
 * `opening`: the microphone is being opened; `recording`: held down; `sending`: the server
 * decodes; `heard`: its answer waits for Confirm or Refuse; `failed`: why not.
 * @typedef {'idle' | 'opening' | 'recording' | 'sending' | 'heard' | 'failed'} VoicePhase
 */

/**
 * @typedef {object} VoiceState
 * @property {VoicePhase} phase
 * @property {number} level  Loudness of the last ~100 ms while recording, 0..1.
 * @property {number} seconds  Length of the recording sent.
 * @property {VoiceAnswer | null} answer  The last answer (kept while the next one records).
 * @property {string | null} error
 */

/** @type {VoiceState} */
export const INITIAL_VOICE = { phase: 'idle', level: 0, seconds: 0, answer: null, error: null };

/**
 * @typedef {{ type: 'voice/opening' }
 *   | { type: 'voice/recording' }
 *   | { type: 'voice/level', level: number }
 *   | { type: 'voice/sending', seconds: number }
 *   | { type: 'voice/heard', answer: VoiceAnswer }
 *   | { type: 'voice/failed', message: string }
 *   | { type: 'voice/dismiss' }} VoiceAction
 */

/** @param {VoiceState} s @param {VoiceAction} a @returns {VoiceState} */
export function reduceVoice(s, a) {
  switch (a.type) {
    case 'voice/opening': return { ...s, phase: 'opening', level: 0, error: null };
    case 'voice/recording': return s.phase === 'opening' ? { ...s, phase: 'recording' } : s;
    case 'voice/level': return s.phase === 'recording' || s.phase === 'opening' ? { ...s, phase: 'recording', level: a.level } : s;
    case 'voice/sending': return { ...s, phase: 'sending', seconds: a.seconds, level: 0 };
    case 'voice/heard': return { ...s, phase: 'heard', answer: a.answer, error: null };
    case 'voice/failed': return { ...s, phase: 'failed', level: 0, error: a.message };
    case 'voice/dismiss': return INITIAL_VOICE;
  }
}

/** True while the talk button or key holds the microphone. @param {VoiceState} s */
export const isTalking = (s) => s.phase === 'opening' || s.phase === 'recording';

/**
 * What Confirm does with an accepted answer, as data: select a row or an object, pick (select
 * and fetch), cancel the fetch, set the strategy; null for a refused phrase. Object ids come
 * from the answer's selection when it was made on the table shown; a name that no object of
 * it matches stays a named target (hidden: strategy 3 looks for it behind a front object).
 * @param {VoiceAnswer} answer @param {TableDoc | null} table
 * @returns {{ kind: 'select' | 'pick', row: TableRowName | null, target: NamedObject | null, behind: NamedObject | null, note: string | null }
 *   | { kind: 'cancel' } | { kind: 'strategy', strategy: FetchStrategy } | null}
 */
export function voiceIntent(answer, table) {
  const c = answer.command;
  if (!answer.accepted || !c) return null;
  if (c.kind === 'cancel') return { kind: 'cancel' };
  if (c.kind === 'strategy') return c.strategy >= 1 && c.strategy <= 3 ? { kind: 'strategy', strategy: /** @type {FetchStrategy} */ (c.strategy) } : null;
  const here = table !== null && table.snapshot === answer.snapshot ? table : null;
  const sel = answer.selection;
  const ids = here && sel ? sel.object_ids : objectsNamed(here, c.target).map((o) => o.id);
  const words = cleanWords(c.target);
  const row = sel?.row ?? rowNamed(words);
  if (!words) return { kind: c.kind, row: null, target: null, behind: null, note: 'the command names no object' };
  const onlyRow = words.split(' ').every((w) => w === 'front' || w === 'back');
  /** @type {NamedObject | null} */
  let target = null;
  let note = null;
  if (onlyRow) {
    note = null;
  } else if (ids.length === 1 && objectById(here, ids[0])) {
    const o = /** @type {import('../protocol/wire.js').TableObject} */ (objectById(here, ids[0]));
    target = { id: o.id, words: objectWords(o) };
  } else if (ids.length > 1) {
    note = `${ids.length} objects are ${words}: click the one to fetch`;
  } else {
    // Not in view: hidden behind a front object, or not there at all (the fetch will say).
    target = { id: null, words };
  }
  /** @type {NamedObject | null} */
  let behind = null;
  if (c.kind === 'pick' && c.behind) {
    const bs = sel?.behind_ids ?? [];
    const b = here && bs.length === 1 ? objectById(here, bs[0]) : null;
    behind = b ? { id: b.id, words: objectWords(b) } : { id: null, words: cleanWords(c.behind) };
  }
  return { kind: c.kind, row: target ? rowNamed(target.words) ?? row : row, target, behind, note };
}

/**
 * What the answer selected, in a line: "back yellow bottle → object 4", "front row → objects
 * 1, 2, 3", "strategy 2", "cancel the fetch"; for a refused phrase the server's reason.
 * @param {VoiceAnswer} answer @param {TableDoc | null} table
 */
export function heardLine(answer, table) {
  const c = answer.command;
  if (!answer.accepted || !c) return `not a command: ${answer.reason || 'outside the grammar'}`;
  if (c.kind === 'cancel') return 'cancel the running fetch';
  if (c.kind === 'strategy') return `strategy ${c.strategy}`;
  const sel = answer.selection;
  const words = cleanWords(c.target);
  const ids = sel?.object_ids ?? [];
  // The ids are of the answer's snapshot: say so when the table shown is another one's.
  const other = table !== null && table.snapshot !== answer.snapshot ? ` of ${answer.snapshot}` : '';
  const what = sel?.error ? sel.error : ids.length === 0 ? 'no object in view (hidden?)' : `${ids.length === 1 ? 'object' : 'objects'} ${ids.join(', ')}${other}`;
  const behind = c.kind === 'pick' && c.behind
    ? ` behind ${cleanWords(c.behind)}${sel?.behind_ids?.length ? ` (object ${sel.behind_ids.join(', ')})` : ''}` : '';
  return `${c.kind === 'pick' ? 'fetch ' : ''}${words} → ${what}${behind}`;
}
