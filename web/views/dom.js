// @ts-check
/** @file Small typed DOM helpers shared by the views. */

/**
 * The element with `id`, checked to be an instance of `type`.
 * @template {Element} T
 * @param {string} id @param {new (...args: any[]) => T} type @returns {T}
 */
export function byId(id, type) {
  const el = document.getElementById(id);
  if (!(el instanceof type)) throw new Error(`#${id} is missing or not a ${type.name}`);
  return el;
}

/**
 * A new element with text and class.
 * @template {keyof HTMLElementTagNameMap} K
 * @param {K} tag @param {string} [className] @param {string} [text]
 * @returns {HTMLElementTagNameMap[K]}
 */
export function make(tag, className, text) {
  const el = document.createElement(tag);
  if (className) el.className = className;
  if (text !== undefined) el.textContent = text;
  return el;
}

/** Radians to a signed degree string, e.g. "+12.5°". @param {number} rad */
export function formatDeg(rad) {
  const d = (rad * 180) / Math.PI;
  return `${d >= 0 ? '+' : '−'}${Math.abs(d).toFixed(1)}°`;
}

/**
 * Sizes an overlay canvas to its box at the device pixel ratio (at most 2), resets its
 * transform and clears it. Returns null when it has no 2D context.
 * @param {HTMLCanvasElement} c
 * @returns {{ctx: CanvasRenderingContext2D, w: number, h: number, dpr: number} | null}
 */
export function clearOverlay(c) {
  const dpr = Math.min(2, window.devicePixelRatio || 1);
  const w = Math.round(c.clientWidth * dpr), h = Math.round(c.clientHeight * dpr);
  if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
  const ctx = c.getContext('2d');
  if (!ctx) return null;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, w, h);
  return { ctx, w, h, dpr };
}
