// @ts-check
/**
 * @file Push-to-talk in the Fetch panel (issue 14; paper 002, section 5.2): "Hold to talk"
 * records while the pointer (mouse, pen, finger) or Space / Enter on it is held down, a level
 * meter shows the microphone hears; then the phrase the server heard and what it selects
 * ("back yellow bottle → object 4"), or why the phrase was refused, with Confirm and Refuse.
 * Draws from AppState and reports input; never calls the API or the microphone.
 */
import { heardLine, isTalking } from '../state/voice.js';
import { byId, assign, setAttr } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */

/**
 * @typedef {object} VoicePanelCallbacks
 * @property {() => void} onTalk  Held down.
 * @property {() => void} onRelease  Let go.
 * @property {() => void} onConfirm
 * @property {() => void} onRefuse
 */

/** @type {Record<import('../state/voice.js').VoicePhase, string>} */
const PHASE_TEXT = {
  idle: 'say: "pick the back row yellow bottle", "front row", "cancel", "strategy two"',
  opening: 'opening the microphone…',
  recording: 'listening… release to send',
  sending: 'recognising…',
  heard: '',
  failed: '',
};

export class VoicePanel {
  /** @param {VoicePanelCallbacks} cb */
  constructor(cb) {
    this.root = byId('voice-box', HTMLElement);
    this.talk = byId('talk-btn', HTMLButtonElement);
    this.level = byId('voice-level', HTMLElement);
    this.status = byId('voice-status', HTMLElement);
    this.heard = byId('voice-heard', HTMLElement);
    this.phrase = byId('voice-phrase', HTMLElement);
    this.selection = byId('voice-selection', HTMLElement);
    this.confirm = byId('voice-confirm', HTMLButtonElement);
    this.refuse = byId('voice-refuse', HTMLButtonElement);
    /** The pointer holding the button, if one does. @type {number | null} */
    this.pointer = null;
    /** Space or Enter holding the focused button. @type {string | null} */
    this.key = null;
    const b = this.talk;
    b.addEventListener('pointerdown', (e) => {
      if (e.button !== 0 || this.pointer !== null) return;
      e.preventDefault();
      this.pointer = e.pointerId;
      b.setPointerCapture(e.pointerId);
      cb.onTalk();
    });
    const up = (/** @type {PointerEvent} */ e) => {
      if (e.pointerId !== this.pointer) return;
      this.pointer = null;
      cb.onRelease();
    };
    b.addEventListener('pointerup', up);
    b.addEventListener('pointercancel', up);
    b.addEventListener('lostpointercapture', up);
    // The button's own keys: taken here so that Space does not also take a snapshot.
    b.addEventListener('keydown', (e) => {
      if (e.key !== ' ' && e.key !== 'Enter') return;
      e.preventDefault();
      e.stopPropagation();
      if (e.repeat || this.key) return;
      this.key = e.key;
      cb.onTalk();
    });
    b.addEventListener('keyup', (e) => {
      if (e.key !== this.key) return;
      e.preventDefault();
      e.stopPropagation();
      this.key = null;
      cb.onRelease();
    });
    b.addEventListener('blur', () => {
      if (!this.key) return;
      this.key = null;
      cb.onRelease();
    });
    // A long touch would otherwise open the browser's menu or select text.
    b.addEventListener('contextmenu', (e) => e.preventDefault());
    this.confirm.addEventListener('click', () => cb.onConfirm());
    this.refuse.addEventListener('click', () => cb.onRefuse());
  }

  /** @param {AppState} s */
  render(s) {
    const v = s.voice;
    const talking = isTalking(v);
    assign(this.root.dataset, 'phase', v.phase);
    setAttr(this.talk, 'aria-pressed', String(talking));
    assign(this.talk, 'disabled', !s.snapshot && !talking);
    assign(this.talk, 'title', s.snapshot ? 'Hold while you speak a fetch command, release to send (or hold `)' : 'Take a snapshot first (Space)');
    assign(this.level.style, 'width', `${Math.round(100 * (talking ? v.level : 0))}%`);
    assign(this.status.dataset, 'tone', v.phase === 'failed' ? 'bad' : '');
    assign(this.status, 'textContent', v.phase === 'failed' ? v.error ?? 'failed'
      : v.phase === 'sending' && v.seconds > 0 ? `recognising ${v.seconds.toFixed(1)} s…` : PHASE_TEXT[v.phase]);
    const a = v.phase === 'heard' ? v.answer : null;
    assign(this.heard, 'hidden', !a);
    assign(this.heard.dataset, 'accepted', String(a?.accepted ?? ''));
    assign(this.phrase, 'textContent', a ? (a.phrase || '(nothing heard)') : '');
    assign(this.selection, 'textContent', a ? heardLine(a, s.fetch.table) : '');
    assign(this.confirm, 'hidden', !a || !a.accepted);
    assign(this.confirm, 'title', a?.command?.kind === 'pick' ? 'Set the target and start the fetch' : 'Do what the phrase says');
    assign(this.refuse, 'textContent', a && !a.accepted ? 'Dismiss' : 'Refuse');
  }
}

