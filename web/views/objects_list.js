// @ts-check
/**
 * @file What the robot perceived (GET /api/v1/world): the support it found, the objects it
 * fitted (model, position, fitness, the snapshot) and how much else it knows as occupancy. Never
 * the scene file: the robot knows only what its sensors told it. Reloaded after every snapshot
 * and every finished job; a wrong fit can be removed (×).
 */
import { byId, make, assign } from './dom.js';

/** @typedef {import('../state/update.js').AppState} AppState */
/** @typedef {import('../protocol/wire.js').PerceivedWorld} PerceivedWorld */

/**
 * @typedef {object} ObjectsListDeps
 * @property {() => Promise<PerceivedWorld>} load  GET /api/v1/world
 * @property {(id: number) => Promise<PerceivedWorld>} forget  DELETE /api/v1/world/objects/{id}
 * @property {(name: string, xyzM: number[]) => void} [onLook]  called when an object is clicked
 * @property {(err: unknown) => void} [onError]
 */

export class ObjectsList {
  /** @param {ObjectsListDeps} deps */
  constructor(deps) {
    this.deps = deps;
    this.list = byId('objects', HTMLUListElement);
    this.count = byId('objects-count', HTMLElement);
    /** @type {string | null} */
    this.key = null;
    this.loading = false;
  }

  /** @param {AppState} s */
  render(s) {
    if (!s.workstation) return;
    const finished = s.robot.jobs.filter((j) => ['done', 'failed', 'cancelled'].includes(j.state)).length;
    const key = `${s.snapshot?.id ?? ''}|${finished}`;
    if (key === this.key || this.loading) return;
    this.key = key;
    this.loading = true;
    this.deps.load().then((w) => this.show(w), (e) => this.deps.onError?.(e)).finally(() => {
      this.loading = false;
    });
  }

  /** @param {PerceivedWorld} w */
  show(w) {
    assign(this.count, 'textContent', `${w.objects.length} fitted`);
    const items = [];
    for (const sup of w.supports) {
      const li = make('li', 'support');
      li.append(make('span', 'swatch support-swatch'),
        make('span', '', sup.source === 'operator' ? 'support (your 3 points)' : 'table'),
        make('span', 'pos mono', `${sup.height_m.toFixed(2)} m high, ${sup.extent_m.map((v) => v.toFixed(2)).join(' × ')} m`));
      items.push(li);
    }
    for (const o of w.objects) {
      const li = make('li');
      const name = make('span', '', `${o.model.replaceAll('_', ' ')} #${o.id}`);
      const pos = make('span', 'pos mono', `${o.xyz_m.map((v) => v.toFixed(2)).join(', ')} m · fit ${o.fitness.toFixed(2)}`);
      const forget = make('button', 'icon forget', '×');
      assign(forget, 'title', `Forget this fit of the ${o.model.replaceAll('_', ' ')} (a wrong one)`);
      forget.setAttribute('aria-label', forget.title);
      forget.addEventListener('click', (e) => {
        e.stopPropagation();
        this.deps.forget(o.id).then((x) => this.show(x), (err) => this.deps.onError?.(err));
      });
      li.append(make('span', 'swatch fitted-swatch'), name, pos, forget);
      const look = this.deps.onLook;
      if (look) {
        li.tabIndex = 0;
        assign(li, 'title', `Point the head at the ${o.model.replaceAll('_', ' ')} (click or Enter)`);
        li.classList.add('clickable');
        li.addEventListener('click', () => look(o.model, o.xyz_m));
        li.addEventListener('keydown', (e) => {
          if (e.key === 'Enter') {
            e.preventDefault();
            e.stopPropagation();
            look(o.model, o.xyz_m);
          }
        });
      }
      items.push(li);
    }
    const rest = make('li', 'muted');
    assign(rest, 'textContent', w.snapshots === 0
      ? 'Nothing perceived yet: take a snapshot (Space).'
      : `${w.occupancy.occupied_voxels} occupied voxels (${(100 * w.occupancy.voxel_m).toFixed(1)} cm) from ${w.snapshots} snapshot${w.snapshots === 1 ? '' : 's'}; select an object to fit it.`);
    items.push(rest);
    this.list.replaceChildren(...items);
  }
}
