// @ts-check
/**
 * @file Fetch from the back row (issue 14; paper 002) as the page knows it: the segmented
 * table of a snapshot (objects in a front and a back row, eq. (1)'s strategy), and the
 * operator's choice the way the paper has it: first a row, then an object in that row (a click
 * on the table image, hit-tested on table_labels.png, or the object's button), named by its
 * words ("back yellow bottle"); the front object blocking a back-row target; for strategy 3
 * (a hidden target) the front object to look behind; the strategy (auto: eq. (1)). Pure
 * functions, no DOM, no network.
 */

/** @typedef {import('../protocol/wire.js').TableDoc} TableDoc */
/** @typedef {import('../protocol/wire.js').TableObject} TableObject */
/** @typedef {import('../protocol/wire.js').TableRowName} TableRowName */
/** @typedef {import('../protocol/wire.js').FetchStrategy} FetchStrategy */
/** @typedef {import('../protocol/wire.js').FetchJobRequest} FetchJobRequest */
/** @typedef {import('../protocol/wire.js').Job} Job */

/**
 * An object by its words; `id` when it is one of the table's objects, null when it is only
 * named (a hidden target, which strategy 3 looks for behind a front object).
 * @typedef {{ id: number | null, words: string }} NamedObject
 */

/**
 * @typedef {object} FetchState
 * @property {TableDoc | null} table  The newest segmented table.
 * @property {string | null} segmenting  The snapshot whose table is being segmented.
 * @property {string | null} error  The last failure (segmenting, a refused fetch), cleared by the next success.
 * @property {TableRowName | null} row  Step 1: the row chosen.
 * @property {NamedObject | null} target  Step 2: the object to fetch.
 * @property {NamedObject | null} behind  The front object a hidden target stands behind (strategy 3).
 * @property {FetchStrategy | null} strategy  Null: eq. (1) chooses on the table height.
 * @property {string | null} note  What the last click did not do, and why ("object 2 is in the front row…").
 * @property {number | null} hover  Object id under the pointer.
 * @property {boolean} submitting  A POST /jobs is in flight.
 */

/** @type {FetchState} */
export const INITIAL_FETCH = {
  table: null, segmenting: null, error: null, row: null, target: null, behind: null, strategy: null,
  note: null, hover: null, submitting: false,
};

/**
 * @typedef {{ type: 'fetch/segmenting', snapshotId: string }
 *   | { type: 'fetch/table', table: TableDoc }
 *   | { type: 'fetch/failed', message: string }
 *   | { type: 'fetch/row', row: TableRowName | null }
 *   | { type: 'fetch/click', id: number }
 *   | { type: 'fetch/target', target: NamedObject | null, row?: TableRowName | null, note?: string | null }
 *   | { type: 'fetch/behind', behind: NamedObject | null }
 *   | { type: 'fetch/strategy', strategy: FetchStrategy | null }
 *   | { type: 'fetch/hover', id: number | null }
 *   | { type: 'fetch/submitting' }
 *   | { type: 'fetch/submitted' }
 *   | { type: 'fetch/refused', message: string }} FetchAction
 */

/** "back yellow bottle". @param {TableObject} o */
export const objectWords = (o) => `${o.row} ${o.color} ${o.kind}`;

/** "Back row". @param {TableRowName} row */
export const rowTitle = (row) => `${row === 'front' ? 'Front' : 'Back'} row`;

/** @param {TableDoc | null} table @param {number | null | undefined} id @returns {TableObject | null} */
export function objectById(table, id) {
  if (!table || id === null || id === undefined) return null;
  return table.objects.find((o) => o.id === id) ?? null;
}

/** The table's objects of one row, left to right in the image. @param {TableDoc | null} table @param {TableRowName} row */
export function rowObjects(table, row) {
  return (table?.objects ?? []).filter((o) => o.row === row).sort((a, b) => a.bbox[0] - b.bbox[0]);
}

/**
 * Words as the server reads them: lower case, without "the", "row" and "object" ("the back
 * row yellow bottle" -> "back yellow bottle", "front row" -> "front").
 * @param {string} text
 */
export function cleanWords(text) {
  return text.toLowerCase().split(/[\s_-]+/).filter((w) => w && w !== 'the' && w !== 'row' && w !== 'object').join(' ');
}

/**
 * The table's objects that words name: each word a row, a color or a kind ("back bottle"
 * names every bottle of the back row), as the server's ParseObjectQuery matches them.
 * @param {TableDoc | null} table @param {string} words @returns {TableObject[]}
 */
export function objectsNamed(table, words) {
  const plain = { boxes: 'box', bottles: 'bottle', grey: 'gray' };
  const ws = cleanWords(words).split(' ').filter((w) => w)
    .map((w) => (w in plain ? plain[/** @type {keyof typeof plain} */ (w)] : w));
  if (!table || ws.length === 0) return [];
  return table.objects.filter((o) => ws.every((w) => w === o.row || w === o.color || w === o.kind));
}

/** The row words name, if they name one. @param {string} words @returns {TableRowName | null} */
export function rowNamed(words) {
  const ws = cleanWords(words).split(' ');
  return ws.includes('back') ? 'back' : ws.includes('front') ? 'front' : null;
}

/**
 * The object id at image pixel (u, v) (pixel centers at integers) of a label image (one id per
 * pixel, 0 = none), or 0 off the image.
 * @param {Uint8Array | Uint8ClampedArray | Uint16Array | null} labels @param {number} width @param {number} height
 * @param {number} u @param {number} v
 */
export function labelAt(labels, width, height, u, v) {
  const x = Math.round(u), y = Math.round(v);
  if (!labels || x < 0 || y < 0 || x >= width || y >= height) return 0;
  return labels[y * width + x] ?? 0;
}

/**
 * Without the label image: the object whose bounding box holds (u, v), the smallest first
 * (a box inside another's box is the nearer one).
 * @param {TableDoc | null} table @param {number} u @param {number} v
 */
export function objectInBox(table, u, v) {
  const hits = (table?.objects ?? []).filter((o) => u >= o.bbox[0] && v >= o.bbox[1] && u < o.bbox[0] + o.bbox[2] && v < o.bbox[1] + o.bbox[3]);
  hits.sort((a, b) => a.bbox[2] * a.bbox[3] - b.bbox[2] * b.bbox[3]);
  return hits[0]?.id ?? 0;
}

/** The front object in front of a back-row target (from the table's `blocking`). @param {FetchState} s @returns {TableObject | null} */
export function blockerOf(s) {
  const t = s.target;
  if (!s.table || !t || t.id === null) return null;
  const front = s.table.blocking[String(t.id)];
  return front === undefined ? null : objectById(s.table, front);
}

/** The strategy the fetch runs: the operator's, else eq. (1)'s. @param {FetchState} s @returns {FetchStrategy | null} */
export const effectiveStrategy = (s) => s.strategy ?? s.table?.strategy ?? null;

/**
 * Whether the front object to look behind means something: with strategy 3, or for a target
 * only named (not in view). The panel offers the choice then, and the job gets it.
 * @param {FetchState} s
 */
export const behindOffered = (s) => s.target !== null && (effectiveStrategy(s) === 3 || s.target.id === null);

/**
 * The POST /api/v1/jobs `fetch` body for the choice, or null without a target. The behind
 * object goes where it is offered (`behindOffered`; the server finds the blocker of a target
 * it sees by itself).
 * @param {FetchState} s @returns {FetchJobRequest | null}
 */
export function fetchRequest(s) {
  if (!s.target) return null;
  /** @type {FetchJobRequest} */
  const r = { target: s.target.words };
  if (s.behind && behindOffered(s)) r.behind = s.behind.words;
  if (s.strategy !== null) r.strategy = s.strategy;
  return r;
}

/** The newest fetch job (started here, by voice or by another page). @param {Job[]} jobs @returns {Job | null} */
export function latestFetchJob(jobs) {
  for (let i = jobs.length - 1; i >= 0; i--) if (jobs[i].kind === 'fetch') return jobs[i];
  return null;
}

/**
 * A click on the table image (id 0: on no object). Without a row, a click on an object takes
 * its row (the paper's first step); with one, a click on an object of that row makes it the
 * target, and a click on an object of the other row or on nothing says so and changes nothing.
 * @param {FetchState} s @param {number} id @returns {FetchState}
 */
function click(s, id) {
  const o = objectById(s.table, id);
  if (!s.table) return s;
  if (!o) {
    return { ...s, note: s.row ? `nothing there: click an object of the ${s.row} row` : 'nothing there: choose a row, or click an object to take its row' };
  }
  const what = `object ${o.id} (${objectWords(o)})`;
  if (!s.row) return { ...s, row: o.row, note: `${rowTitle(o.row)}: now click the object to fetch` };
  if (o.row !== s.row) {
    return { ...s, note: `${what} is in the ${o.row} row, not the ${s.row} row: choose ${rowTitle(o.row)} first` };
  }
  return { ...s, target: { id: o.id, words: objectWords(o) }, behind: null, note: null };
}

/** @param {FetchState} s @param {FetchAction} a @returns {FetchState} */
export function reduceFetch(s, a) {
  switch (a.type) {
    case 'fetch/segmenting': return { ...s, segmenting: a.snapshotId, error: null };
    // A new table: its objects are new, and so is the choice.
    case 'fetch/table':
      return { ...s, table: a.table, segmenting: null, error: null, row: null, target: null, behind: null, note: null, hover: null };
    case 'fetch/failed': return { ...s, segmenting: null, error: a.message };
    case 'fetch/row': {
      const t = s.target;
      const keep = t && a.row !== null && (t.id === null ? rowNamed(t.words) === a.row : objectById(s.table, t.id)?.row === a.row);
      return { ...s, row: a.row, target: keep ? t : null, behind: keep ? s.behind : null, note: null };
    }
    case 'fetch/click': return click(s, a.id);
    case 'fetch/target': {
      const row = a.row !== undefined ? a.row : a.target ? rowNamed(a.target.words) ?? s.row : s.row;
      return { ...s, target: a.target, row, behind: null, note: a.note ?? null };
    }
    case 'fetch/behind': return { ...s, behind: a.behind };
    case 'fetch/strategy': return { ...s, strategy: a.strategy };
    case 'fetch/hover': return s.hover === a.id ? s : { ...s, hover: a.id };
    case 'fetch/submitting': return { ...s, submitting: true, error: null };
    case 'fetch/submitted': return { ...s, submitting: false, error: null };
    case 'fetch/refused': return { ...s, submitting: false, error: a.message };
  }
}
