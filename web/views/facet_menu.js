// @ts-check
/**
 * @file The context menu of the facet view (paper 001, section 6: "the operator can choose
 * from a list of available actions by right-clicking on each facet"): the facet's grasp,
 * push and pull as the server's facet doc lists them, the infeasible ones disabled with their
 * reason, and "act here" on the clicked pixel for an object no facet covers (the paper's
 * lessons learned). Arrow keys / Tab move between items, Enter chooses; Esc (handled by the
 * page) closes it.
 */
import { containFit } from '../state/camera.js';
import { ACTION_KINDS, facetById, facetLine, facetMenuItems, setFor } from '../state/facets.js';
import { byId, make, assign } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../state/facets.js').FacetMenu} FacetMenu */
/** @typedef {import('../protocol/wire.js').CompliantActionKind} CompliantActionKind */

/**
 * @typedef {object} FacetMenuCallbacks
 * @property {(target: 'facet' | 'pixel', action: CompliantActionKind) => void} onChoose
 * @property {() => void} onClose
 */

/** @param {string} kind */
const title = (kind) => kind[0].toUpperCase() + kind.slice(1);

export class FacetMenuView {
  /** @param {FacetMenuCallbacks} cb */
  constructor(cb) {
    this.cb = cb;
    this.root = byId('facet-menu', HTMLElement);
    this.area = byId('snapshot-area', HTMLElement);
    this.canvas = byId('facet-canvas', HTMLCanvasElement);
    /** @type {unknown[]} */
    this.drawnFrom = [];
    this.root.addEventListener('keydown', (e) => this.onKey(e));
    this.root.addEventListener('contextmenu', (e) => e.preventDefault());
    // A press anywhere else closes it (the facet layer handles its own presses: it may open a new menu).
    document.addEventListener('pointerdown', (e) => {
      if (this.root.hidden) return;
      const t = e.target;
      if (t instanceof Node && (this.root.contains(t) || t === this.canvas)) return;
      cb.onClose();
    }, true);
  }

  /** Enabled items in order. */
  items() {
    return /** @type {HTMLButtonElement[]} */ ([...this.root.querySelectorAll('button[role="menuitem"]:not(:disabled)')]);
  }

  /** @param {KeyboardEvent} e */
  onKey(e) {
    // Pause and Esc reach the page's handler: Esc closes the menu there, or stops the robot
    // while it moves.
    if (e.key === 'Pause' || e.key === 'Escape') return;
    e.stopPropagation();
    const items = this.items();
    const i = items.indexOf(/** @type {HTMLButtonElement} */ (document.activeElement));
    /** @param {number} k */
    const focus = (k) => { if (items.length) items[(k + items.length) % items.length].focus(); };
    if (e.key === 'ArrowDown' || (e.key === 'Tab' && !e.shiftKey)) { e.preventDefault(); focus(i + 1); return; }
    if (e.key === 'ArrowUp' || (e.key === 'Tab' && e.shiftKey)) { e.preventDefault(); focus(i < 0 ? -1 : i - 1); return; }
    if (e.key === 'Home') { e.preventDefault(); focus(0); return; }
    if (e.key === 'End') { e.preventDefault(); focus(-1); }
    // Enter and Space click the focused item (the browser's own behaviour).
  }

  /** @param {AppState} s */
  render(s) {
    const m = s.facets.menu;
    const set = m ? setFor(s.facets, m.snapshotId) : null;
    const from = [m, set, s.facets.acting, s.robot.estop.engaged, s.snapshot];
    if (from.every((v, i) => v === this.drawnFrom[i])) return;
    const wasOpen = !this.root.hidden;
    this.drawnFrom = from;
    if (!m || !s.snapshot || s.snapshot.id !== m.snapshotId) {
      // Focus inside the closing menu goes back to the facet layer (the keys keep working).
      const hadFocus = wasOpen && this.root.contains(document.activeElement);
      assign(this.root, 'hidden', true);
      this.root.replaceChildren();
      assign(this.root.dataset, 'facet', '');
      if (hadFocus) this.canvas.focus();
      return;
    }
    const facet = set && set.id === m.facetsId ? facetById(set, m.facet) : null;
    const blocked = s.robot.estop.engaged ? 'the e-stop is engaged: release it first (Ctrl Shift E)'
      : !s.robot.available ? 'this server runs no robot jobs' : s.facets.acting ? 'a request is on its way' : '';
    const children = [];
    const u = Math.round(m.u), v = Math.round(m.v);
    if (facet) {
      children.push(make('div', 'menu-head', facetLine(facet)));
      for (const it of facetMenuItems(facet)) {
        // The doc's reason for what the facet does not offer; else why nothing runs now.
        const reason = it.feasible ? blocked : it.reason || 'not feasible';
        children.push(this.item('facet', it.kind, `${title(it.kind)} facet ${facet.id}`, reason, !it.feasible));
      }
    } else {
      children.push(make('div', 'menu-head', set ? 'No facet here' : 'No facets computed'));
    }
    children.push(make('div', 'menu-sep', `Act here · pixel ${u}, ${v}`));
    for (const kind of ACTION_KINDS) children.push(this.item('pixel', kind, `Act here: ${kind}`, blocked, false));
    this.root.replaceChildren(...children);
    assign(this.root.dataset, 'facet', facet ? String(facet.id) : '');
    assign(this.root.dataset, 'pixel', `${u},${v}`);
    assign(this.root, 'hidden', false);
    this.place(s, m);
    if (!wasOpen) {
      const first = this.items()[0];
      if (m.via === 'keyboard' && first) first.focus();
      else this.root.focus();
    }
  }

  /**
   * @param {'facet' | 'pixel'} target @param {CompliantActionKind} kind @param {string} label
   * @param {string} reason  Why it cannot be chosen ('' when it can).
   * @param {boolean} infeasible  The server's doc says so (shown as such, not just disabled).
   */
  item(target, kind, label, reason, infeasible) {
    const b = make('button', 'menu-item');
    b.type = 'button';
    b.setAttribute('role', 'menuitem');
    assign(b.dataset, 'target', target);
    assign(b.dataset, 'action', kind);
    assign(b.dataset, 'feasible', String(!infeasible));
    assign(b, 'disabled', reason !== '');
    b.append(make('span', 'menu-label', label));
    if (reason) {
      const why = make('span', 'menu-why', reason);
      b.append(why);
      assign(b.dataset, 'reason', reason);
      assign(b, 'title', reason);
    }
    b.addEventListener('click', () => this.cb.onChoose(target, kind));
    return b;
  }

  /** Puts the menu next to its pixel, inside the snapshot area. @param {AppState} s @param {FacetMenu} m */
  place(s, m) {
    const snap = s.snapshot;
    if (!snap) return;
    const area = this.area.getBoundingClientRect();
    const f = containFit(area.width, area.height, snap.width, snap.height);
    const x = f.x + (m.u + 0.5) * f.scale, y = f.y + (m.v + 0.5) * f.scale;
    const w = this.root.offsetWidth, h = this.root.offsetHeight;
    const left = x + 6 + w > area.width ? Math.max(0, x - 6 - w) : x + 6;
    const top = Math.max(0, Math.min(area.height - h, y + 6));
    assign(this.root.style, 'left', `${left}px`);
    assign(this.root.style, 'top', `${top}px`);
  }
}
