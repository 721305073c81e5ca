// @ts-check
/**
 * @file A minimal store: one state value, changed only by dispatching actions through a pure
 * reducer, observed by subscribers (the views). No framework.
 */

/**
 * @template S, A
 * @typedef {object} Store
 * @property {() => S} get
 * @property {(action: A) => void} dispatch
 * @property {(listener: (state: S, previous: S) => void) => () => void} subscribe  Returns an unsubscribe function.
 */

/**
 * @template S, A
 * @param {S} initial
 * @param {(state: S, action: A) => S} reducer
 * @returns {Store<S, A>}
 */
export function createStore(initial, reducer) {
  let state = initial;
  /** @type {Set<(state: S, previous: S) => void>} */
  const listeners = new Set();
  return {
    get: () => state,
    dispatch(action) {
      const previous = state;
      state = reducer(state, action);
      if (state !== previous) for (const l of listeners) l(state, previous);
    },
    subscribe(listener) {
      listeners.add(listener);
      return () => listeners.delete(listener);
    },
  };
}
