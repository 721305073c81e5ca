// @ts-check
/**
 * @file Push-to-talk (issue 14; paper 002, section 5.2): while the talk button or the ` key
 * is held the microphone records at 16 kHz; on release the recording goes as 16-bit PCM mono
 * WAV to POST /api/v1/voice?snapshot=ID (the table's snapshot, else the one shown), and the
 * answer (the phrase, what it selects, or why it was refused) waits for Confirm or Refuse.
 * Confirm does what the command says: select sets the row or the target, pick sets the target
 * (and behind) and starts the fetch, cancel cancels the running fetch, strategy N sets it.
 */
import { Microphone } from '../transport/microphone.js';
import { VOICE_MIN_S, VOICE_SAMPLE_RATE, encodeWav, resample } from '../protocol/wav.js';
import { heardLine, isTalking, voiceIntent } from '../state/voice.js';
import { messageOf, refusal } from './context.js';

/** @typedef {import('./context.js').Context} Context */

/**
 * @param {Context} ctx
 * @param {ReturnType<typeof import('./fetch_actions.js').createFetchActions>} fetch
 */
export function createVoiceActions(ctx, fetch) {
  const { store, dispatch, api, log } = ctx;
  /** Level updates at most this often (each one renders every view). */
  const LEVEL_MS = 120;
  let lastLevel = 0;
  const mic = new Microphone({
    onLevel(rms) {
      const now = performance.now();
      if (now - lastLevel < LEVEL_MS) return;
      lastLevel = now;
      dispatch({ type: 'voice/level', level: Math.min(1, rms * 4) });
    },
    onLimit: () => void stopTalk(),
  });
  /** The snapshot the phrase is about: the segmented table's, else the one shown. */
  const snapshotId = () => store.get().fetch.table?.snapshot ?? store.get().snapshot?.id ?? null;
  /** @param {string} message */
  const fail = (message) => {
    dispatch({ type: 'voice/failed', message });
    log(`voice: ${message}`, 'warn');
  };

  /** Pointer down on Hold to talk, or the key down: the microphone records. */
  function startTalk() {
    const s = store.get();
    if (isTalking(s.voice) || s.voice.phase === 'sending') return;
    if (!snapshotId()) return fail('take a snapshot first (Space): the command names objects on its table');
    dispatch({ type: 'voice/opening' });
    mic.start().then(
      () => dispatch({ type: 'voice/recording' }),
      (e) => fail(`no microphone: ${messageOf(e)}`));
  }

  /** Pointer up or key up: the recording goes to the server. */
  async function stopTalk() {
    if (!isTalking(store.get().voice)) return;
    // No longer talking: a second release (the 30 s limit, key and pointer) does nothing.
    dispatch({ type: 'voice/sending', seconds: 0 });
    const { samples, sampleRate } = await mic.stop();
    // The microphone failed to open: that is already said.
    if (store.get().voice.phase === 'failed') return;
    const seconds = samples.length / sampleRate;
    if (seconds < VOICE_MIN_S) return fail(`too short (${seconds.toFixed(1)} s): hold the button, or \`, while you speak`);
    const id = snapshotId();
    if (!id) return fail('no snapshot');
    const wav = encodeWav(resample(samples, sampleRate, VOICE_SAMPLE_RATE), VOICE_SAMPLE_RATE);
    dispatch({ type: 'voice/sending', seconds });
    try {
      const answer = await api.voice(id, wav);
      dispatch({ type: 'voice/heard', answer });
      const line = heardLine(answer, store.get().fetch.table);
      log(`heard "${answer.phrase}" · ${line} · ${Math.round(answer.decode_ms)} ms`, answer.accepted ? 'info' : 'warn');
    } catch (e) {
      fail(refusal(e));
    }
  }

  /** Confirm: does what the heard command says. */
  async function confirm() {
    const s = store.get();
    const answer = s.voice.answer;
    if (s.voice.phase !== 'heard' || !answer) return;
    const intent = voiceIntent(answer, s.fetch.table);
    dispatch({ type: 'voice/dismiss' });
    if (!intent) return ctx.refuse(`voice: "${answer.phrase}" is not a command: ${answer.reason}`);
    log(`confirmed "${answer.phrase}"`, 'ok');
    switch (intent.kind) {
      case 'cancel': return fetch.cancelFetch();
      case 'strategy': return fetch.setStrategy(intent.strategy);
      case 'select': case 'pick': {
        if (intent.target) {
          dispatch({ type: 'fetch/target', target: intent.target, row: intent.row, note: intent.note });
          if (intent.behind) dispatch({ type: 'fetch/behind', behind: intent.behind });
        } else if (intent.row) {
          fetch.takeRow(intent.row);
          if (intent.note) dispatch({ type: 'fetch/target', target: null, row: intent.row, note: intent.note });
        }
        if (intent.kind === 'pick') {
          if (!intent.target) return ctx.refuse(`fetch: ${intent.note ?? 'the command names no single object'}`);
          return fetch.startFetch();
        }
        return undefined;
      }
    }
  }

  return {
    startTalk, stopTalk, confirm,
    /** Refuse: the phrase heard is not what the operator said; nothing happens. */
    refuse() {
      const a = store.get().voice.answer;
      dispatch({ type: 'voice/dismiss' });
      if (a) log(`refused "${a.phrase}"`, 'warn');
    },
  };
}
