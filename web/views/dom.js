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

/** Client sizes kept by one ResizeObserver (created before any view's, so it runs first). */
/** @type {WeakMap<Element, { width: number, height: number }>} */
const sizes = new WeakMap();
const sizeObserver = new ResizeObserver((entries) => {
  // Layout is clean inside the callback: these reads cost nothing.
  for (const e of entries) sizes.set(e.target, { width: e.target.clientWidth, height: e.target.clientHeight });
});

/**
 * An element's clientWidth and clientHeight, CSS px, without forcing a layout: only the first
 * call measures, a ResizeObserver keeps it current after that. Views draw after other views
 * have written to the DOM, where reading clientWidth would lay the page out again (about
 * 1-4 ms each, several times per stroke).
 * @param {Element} el
 */
export function clientSize(el) {
  let s = sizes.get(el);
  if (!s) {
    s = { width: el.clientWidth, height: el.clientHeight };
    sizes.set(el, s);
    sizeObserver.observe(el);
  }
  return s;
}

/**
 * Sizes an overlay canvas to its box at the device pixel ratio (at most 2), resets its
 * transform and clears it. Returns null when it has no 2D context.
 * @param {HTMLCanvasElement} c
 * @returns {{ctx: CanvasRenderingContext2D, w: number, h: number, dpr: number} | null}
 */
export function clearOverlay(c) {
  const dpr = Math.min(2, window.devicePixelRatio || 1);
  const box = clientSize(c);
  const w = Math.round(box.width * dpr), h = Math.round(box.height * dpr);
  if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
  const ctx = c.getContext('2d');
  if (!ctx) return null;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, w, h);
  return { ctx, w, h, dpr };
}

/**
 * `target[key] = value`, only when it differs. Chromium invalidates style (and, for text,
 * layout) on every write, even of the value already there, and every view renders on every
 * state change: a render that changes nothing must leave the DOM untouched, or each one costs
 * the next frame a full style recalculation and layout.
 * @template {object} T @template {keyof T} K
 * @param {T} target @param {K} key @param {T[K]} value
 */
export function assign(target, key, value) {
  if (target[key] !== value) target[key] = value;
}

/** `el.setAttribute(name, value)`, only when it differs (see `assign`). @param {Element} el @param {string} name @param {string} value */
export function setAttr(el, name, value) {
  if (el.getAttribute(name) !== value) el.setAttribute(name, value);
}
