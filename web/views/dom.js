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
