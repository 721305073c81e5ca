// @ts-check
/**
 * @file The live head camera: an <img> on the MJPEG stream. The browser decodes the stream
 * itself; the view reports its first frame and its failure, and the connection actions
 * (actions/connection_actions.js) open it again: with a backoff after a failure, at once on
 * every reconnect.
 */
import { byId, formatDeg, assign } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */

/**
 * @typedef {object} LiveViewCallbacks
 * @property {() => void} onFrame  The stream shows a frame (after open()).
 * @property {() => void} onError  The stream failed.
 */

export class LiveView {
  /**
   * @param {string} url  MJPEG stream URL.
   * @param {LiveViewCallbacks} cb
   */
  constructor(url, cb) {
    this.url = url;
    this.cb = cb;
    this.img = byId('live-img', HTMLImageElement);
    this.msg = byId('live-msg', HTMLElement);
    this.badge = byId('live-badge', HTMLElement);
    this.meta = byId('live-meta', HTMLElement);
    this.foot = byId('live-foot', HTMLElement);
    /** @type {ReturnType<typeof setInterval> | null} */
    this.watch = null;
    this.img.addEventListener('load', () => this.onFrame());
    this.img.addEventListener('error', () => cb.onError());
  }

  /** (Re)opens the stream now. */
  open() {
    // A fresh URL makes the browser open a new connection instead of reusing a dead one.
    assign(this.img, 'src', `${this.url}?t=${Date.now()}`);
    // Not every browser fires 'load' for a multipart stream: also watch for the first frame.
    if (this.watch) clearInterval(this.watch);
    this.watch = setInterval(() => { if (this.img.naturalWidth > 0) this.onFrame(); }, 250);
  }

  onFrame() {
    if (this.watch) clearInterval(this.watch);
    this.watch = null;
    assign(this.meta, 'textContent', `${this.img.naturalWidth}×${this.img.naturalHeight} · MJPEG`);
    this.cb.onFrame();
  }

  /** @param {AppState} s */
  render(s) {
    assign(this.badge.dataset, 'state', s.live);
    assign(this.badge, 'textContent', s.live === 'lost' ? 'NO SIGNAL' : 'LIVE');
    assign(this.msg, 'hidden', s.live === 'live');
    assign(this.msg, 'textContent', s.live === 'lost' ? 'Camera stream lost · retrying…' : 'Connecting to the camera…');
    const c = s.workstation?.camera;
    const h = s.head;
    if (c && h) {
      assign(this.foot, 'textContent', `pan ${formatDeg(h.pan_rad)} · tilt ${formatDeg(h.tilt_rad)} · ` +
        `f ${c.fx_px.toFixed(0)} px · c ${c.cx_px.toFixed(0)}, ${c.cy_px.toFixed(0)} px`);
    }
  }
}
