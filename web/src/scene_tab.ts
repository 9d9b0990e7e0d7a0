// The Scene tab: the stored scenes (list, load, save, save as, delete), the scene on screen and its
// editor fields (target slot, start pose, the selected obstacle), adding, generating and deleting
// obstacles; and the moving objects fleet systems pushed, drawn on the map beside the scene.
import { $, type Context } from './context';
import { inFormControl } from './estop';
import { bodyCorners, boxCorners, deg, polygonsOverlap, rad, slotCorners, truckAxle, wrapAngle, zoneMargin } from './geometry';
import { OBSTACLE_TYPES } from './types';
import type { DynamicObstacle, ObstacleType, Scenario, ScenarioEntry, StaticObstacle, Vehicle } from './types';
import { checkFields, editorRules, SELECTION_FIELDS, START_FIELDS } from './validate';
import type { Selection } from './yard';

/** Default sizes [m] of a new obstacle of each type (length along its heading x width). */
const OBSTACLE_SIZE: Record<ObstacleType, [number, number]> = {
  pedestrian: [0.6, 0.6],
  bicycle: [1.8, 0.6],
  car: [4.5, 1.8],
  truck: [13.6, 2.55],
  generic: [3, 3],
};

export function newScene(): Scenario {
  return {
    format_version: 1,
    name: 'new scene',
    layout: 'docking',
    workspace: { x_min: 0, y_min: 0, x_max: 80, y_max: 60 },
    slots: [0, 1, 2].map((i) => ({
      id: `D${i + 1}`,
      pose: { x: 30 + 5 * i, y: 56.4, yaw: -Math.PI / 2 },
      width: 4,
      depth: 18,
      back_offset: 3.6,
    })),
    target_slot: 'D2',
    static_obstacles: [],
    dynamic_obstacles: [],
    initial: { beta: 0, delta: 0, x: 20, y: 20 },
  };
}

function polyCenter(p: { x: number; y: number }[]) {
  return { x: p.reduce((a, q) => a + q.x, 0) / p.length, y: p.reduce((a, q) => a + q.y, 0) / p.length };
}

/** A number field shows `v` rounded to cm, unless the operator is typing in it. */
function setField(id: string, v: number) {
  const el = $(id) as HTMLInputElement;
  if (document.activeElement !== el) el.value = String(Math.round(v * 100) / 100);
}

const num = (id: string) => parseFloat(($(id) as HTMLInputElement).value);

export class SceneTab {
  /** A run is being followed: its scene comes with it (autoload gives way). */
  following: () => boolean = () => false;
  /** The plan on screen is the active run's: an autoloaded scene keeps it. */
  keepsPlan: () => boolean = () => false;
  /** The scene on screen was replaced: the plan on screen no longer belongs to it. */
  clearPlan: () => void = () => {};

  scenes: ScenarioEntry[] = [];
  sceneId: string | null = null;
  scene: Scenario | null = null;
  sceneDirty = false;
  vehicle: Vehicle | null = null;

  constructor(private ctx: Context) {
    this.wire();
  }

  private get yard() {
    return this.ctx.yard;
  }

  /** The daemon's vehicle: the map draws it, the editor's hitch range comes from it. */
  async loadVehicle() {
    await this.ctx.guarded('scene-list-error', async () => {
      this.vehicle = await this.ctx.api!.get('/api/v1/vehicle');
      this.yard.baseVehicle = this.vehicle;
      this.yard.invalidate();
    });
  }

  /** The moving objects fleet systems pushed, converted to the scene's dynamic-obstacle shape. */
  async refreshDynamicObjects() {
    try {
      const r = await this.ctx.api!.get('/api/v1/dynamic-objects');
      this.yard.liveObjects = r.objects.map((o) => ({
        id: `${o.id} (live)`,
        type: o.type,
        box: { x: 0, y: 0, yaw: 0, length: o.length, width: o.width },
        pose: o.pose,
        prediction: (o.prediction ?? []).map((q: any) => ({ t: q.t, ...q.pose })),
      }));
      this.yard.invalidate();
    } catch {
      /* not essential: the next event retries */
    }
  }

  async refreshScenes(autoload = false) {
    await this.ctx.guarded('scene-list-error', async () => {
      const r = await this.ctx.api!.get('/api/v1/scenarios');
      this.scenes = r.scenarios.sort((a, b) => a.name.localeCompare(b.name, 'en') || a.id.localeCompare(b.id));
      const sel = $('scene-list') as HTMLSelectElement;
      sel.innerHTML = '';
      for (const s of this.scenes) sel.add(new Option(`${s.name}`, s.id, false, s.id === this.sceneId));
      if (!this.scenes.length) sel.add(new Option('(no stored scenes)', ''));
      // Not while a run is being followed: its scene comes with it (and loading another one here
      // would clear the plan the follower has just drawn).
      if (autoload && !this.scene && !this.following()) {
        if (this.scenes.length) await this.loadScene(this.scenes[0].id, { autoload: true });
        else this.setScene(newScene(), null);
      }
    });
  }

  /** autoload: the first stored scene at sign-in. It gives way to a run's scene: when a follower
   *  started meanwhile or a scene is shown by the time the answer comes, it is dropped; and it
   *  keeps the active run's plan (a plan on an inline scene has no stored scene to show). */
  async loadScene(id: string, opts: { autoload?: boolean } = {}) {
    await this.ctx.guarded('scene-list-error', async () => {
      const e = await this.ctx.api!.get('/api/v1/scenarios/{id}', { path: { id } });
      if (opts.autoload && (this.scene || this.following())) return;
      this.setScene(e.scenario!, e.id);
      if (!(opts.autoload && this.keepsPlan())) this.clearPlan();
    });
  }

  setScene(s: Scenario, id: string | null) {
    this.scene = s;
    this.sceneId = id;
    this.sceneDirty = false;
    s.static_obstacles ??= [];
    s.dynamic_obstacles ??= [];
    this.yard.setScene(s);
    this.yard.select(null);
    ($('scene-name') as HTMLInputElement).value = s.name;
    ($('scene-list') as HTMLSelectElement).value = id ?? '';
    this.fillSceneFields();
    $('scene-status').textContent = id ? 'stored' : 'not stored yet';
    this.ctx.updateButtons();
  }

  markDirty() {
    this.sceneDirty = true;
    $('scene-status').textContent = this.sceneId ? 'unsaved changes' : 'not stored yet';
    this.fillSceneFields();
  }

  fillSceneFields() {
    const s = this.scene;
    if (!s) return;
    const slot = $('slot') as HTMLSelectElement;
    slot.innerHTML = '';
    for (const sl of s.slots) slot.add(new Option(sl.id, sl.id, false, sl.id === s.target_slot));
    setField('start-x', s.initial.x);
    setField('start-y', s.initial.y);
    setField('start-heading', deg(s.initial.beta));
    setField('start-hitch', deg(wrapAngle(s.initial.beta - s.initial.delta)));
    this.fillSelection(this.yard.selection);
  }

  selectedObstacle(): StaticObstacle | DynamicObstacle | null {
    const sel = this.yard.selection;
    if (!sel || sel.kind === 'start' || !this.scene) return null;
    return (sel.kind === 'static' ? this.scene.static_obstacles : this.scene.dynamic_obstacles)![sel.index] ?? null;
  }

  fillSelection(sel: Selection) {
    const box = $('obs-selected');
    const o = this.selectedObstacle();
    box.hidden = !o;
    if (!o) return;
    const dyn = sel?.kind === 'dynamic';
    const pose = dyn ? (o as DynamicObstacle).pose : o.box ?? { ...polyCenter(o.polygon!), yaw: 0 };
    ($('sel-type') as HTMLSelectElement).value = o.type;
    setField('sel-x', pose.x);
    setField('sel-y', pose.y);
    setField('sel-yaw', deg(pose.yaw));
    for (const el of box.querySelectorAll<HTMLElement>('.box-only')) el.hidden = !o.box;
    if (o.box) {
      setField('sel-length', o.box.length);
      setField('sel-width', o.box.width);
    }
    $('sel-id').textContent = `${dyn ? 'Moving' : 'Static'} obstacle "${o.id}"`;
  }

  /** The editor's field ranges for the scene and vehicle on screen (validate.ts). */
  rules() {
    return editorRules(this.scene?.workspace ?? null, this.yard.vehicle?.gamma_max ?? this.vehicle?.gamma_max ?? null);
  }

  applySelectionFields() {
    const o = this.selectedObstacle();
    if (!o) return;
    // A value out of range is not applied (width 0 used to keep the old width silently).
    if (!checkFields(SELECTION_FIELDS, this.rules(), $('sel-error'))) return;
    o.type = ($('sel-type') as HTMLSelectElement).value as ObstacleType;
    const x = num('sel-x'),
      y = num('sel-y'),
      yaw = rad(num('sel-yaw'));
    if (![x, y, yaw].every(Number.isFinite)) return;
    if (this.yard.selection?.kind === 'dynamic') {
      const d = o as DynamicObstacle;
      const dx = x - d.pose.x,
        dy = y - d.pose.y;
      d.pose = { x, y, yaw };
      for (const q of d.prediction ?? []) {
        q.x += dx;
        q.y += dy;
      }
      if (d.box) {
        d.box.length = num('sel-length') || d.box.length;
        d.box.width = num('sel-width') || d.box.width;
      }
    } else if (o.box) {
      o.box = { x, y, yaw, length: num('sel-length') || o.box.length, width: num('sel-width') || o.box.width };
    } else if (o.polygon) {
      const c = polyCenter(o.polygon);
      o.polygon = o.polygon.map((p) => ({ x: p.x + x - c.x, y: p.y + y - c.y }));
    }
    this.edited();
  }

  applyStartFields() {
    const s = this.scene;
    if (!s) return;
    if (!checkFields(START_FIELDS, this.rules(), $('start-error'))) return;
    const x = num('start-x'),
      y = num('start-y'),
      h = rad(num('start-heading')),
      g = rad(num('start-hitch'));
    if (![x, y, h, g].every(Number.isFinite)) return;
    s.initial = { x, y, beta: h, delta: h - g };
    this.edited();
  }

  /** The scene on screen was changed: redrawn, and marked unsaved. */
  private edited() {
    this.yard.invalidate();
    this.markDirty();
  }

  addObstacle(moving: boolean) {
    const s = this.scene;
    if (!s) return;
    const type = ($('obs-type') as HTMLSelectElement).value as ObstacleType;
    const [length, width] = OBSTACLE_SIZE[type];
    const c = this.yard.viewCenter();
    const taken = new Set([...s.static_obstacles!, ...s.dynamic_obstacles!].map((o) => o.id));
    let n = 1;
    while (taken.has(`${type}_${n}`)) n++;
    const id = `${type}_${n}`;
    if (moving) {
      s.dynamic_obstacles!.push({ id, type, box: { x: 0, y: 0, yaw: 0, length, width }, pose: { x: c.x, y: c.y, yaw: 0 } });
      this.yard.select({ kind: 'dynamic', index: s.dynamic_obstacles!.length - 1 });
    } else {
      s.static_obstacles!.push({ id, type, box: { x: c.x, y: c.y, yaw: 0, length, width } });
      this.yard.select({ kind: 'static', index: s.static_obstacles!.length - 1 });
    }
    this.edited();
  }

  /** The case generation tool (Fig. 6.11): `count` static obstacles of random type, size-typed,
   *  placed uniformly in the workspace clear of the slots and the start pose (with each type's
   *  safety zone), from a seeded generator so a seed gives the same scene again. */
  randomObstacles() {
    const s = this.scene;
    if (!s) return;
    const seed = Math.max(0, Math.floor(parseFloat(($('gen-seed') as HTMLInputElement).value) || 0));
    const count = Math.min(30, Math.max(1, Math.floor(parseFloat(($('gen-count') as HTMLInputElement).value) || 6)));
    let state = (seed * 2654435761 + 1) >>> 0;
    const rnd = () => ((state = (Math.imul(state, 1664525) + 1013904223) >>> 0) / 4294967296);
    const v = this.yard.vehicle;
    const keepOut: { x: number; y: number }[][] = s.slots.map((sl) => slotCorners(sl));
    const a = truckAxle(s.initial, v);
    keepOut.push(bodyCorners(a.x, a.y, s.initial.beta, v.truck), bodyCorners(s.initial.x, s.initial.y, s.initial.delta, v.trailer));
    // Hand-placed obstacles stay and are kept clear of too (polygons by their bounding box, which
    // keeps the overlap test convex).
    const kept = s.static_obstacles!.filter((o) => !/_r\d+$/.test(o.id));
    for (const o of kept) {
      if (o.box) keepOut.push(boxCorners(o.box));
      else if (o.polygon?.length) {
        const xs = o.polygon.map((p) => p.x),
          ys = o.polygon.map((p) => p.y);
        const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
        keepOut.push([{ x: x0, y: y0 }, { x: x1, y: y0 }, { x: x1, y: y1 }, { x: x0, y: y1 }]);
      }
    }
    const ws = s.workspace;
    const out: StaticObstacle[] = [];
    for (let tries = 0; out.length < count && tries < 2000; ++tries) {
      const type = OBSTACLE_TYPES[Math.floor(rnd() * OBSTACLE_TYPES.length)];
      const [length, width] = OBSTACLE_SIZE[type];
      const b = { x: ws.x_min + rnd() * (ws.x_max - ws.x_min), y: ws.y_min + rnd() * (ws.y_max - ws.y_min), yaw: (rnd() - 0.5) * 2 * Math.PI, length, width };
      const margin = zoneMargin(s, type) + 1.0;
      const grown = boxCorners({ ...b, length: length + 2 * margin, width: width + 2 * margin });
      if (grown.some((p) => p.x < ws.x_min || p.x > ws.x_max || p.y < ws.y_min || p.y > ws.y_max)) continue;
      if (keepOut.some((k) => polygonsOverlap(k, grown))) continue;
      out.push({ id: `${type}_r${out.length + 1}`, type, box: b });
      keepOut.push(grown);
    }
    // Generated obstacles replace the previous generated ones; hand-placed ones stay.
    s.static_obstacles = [...kept, ...out];
    this.yard.select(null);
    this.edited();
  }

  deleteSelected() {
    const sel = this.yard.selection;
    const s = this.scene;
    if (!s || !sel || sel.kind === 'start') return;
    (sel.kind === 'static' ? s.static_obstacles! : s.dynamic_obstacles!).splice(sel.index, 1);
    this.yard.select(null);
    this.edited();
  }

  /** The scene on screen as a document to send (with the name field's name). */
  sceneDoc(): Scenario {
    const s = JSON.parse(JSON.stringify(this.scene)) as Scenario;
    s.name = ($('scene-name') as HTMLInputElement).value.trim() || s.name;
    return s;
  }

  /** Every editor field in use within its range; else the message names the field and nothing is sent. */
  fieldsValid(errorId: string, extra: string[] = []) {
    const rules = this.rules();
    const ok = [checkFields(START_FIELDS, rules, $('start-error')), checkFields(SELECTION_FIELDS, rules, $('sel-error')), checkFields(extra, rules, $(errorId))].every(Boolean);
    if (!ok) {
      const msgs = [$('start-error').textContent, $('sel-error').textContent, extra.length ? $(errorId).textContent : ''].filter(Boolean).join('\n');
      this.ctx.showError(errorId, new Error(`Not sent: ${msgs}`));
    }
    return ok;
  }

  async saveScene(asNew: boolean) {
    if (!this.fieldsValid('scene-error')) return;
    await this.ctx.guarded('scene-error', async () => {
      const doc = this.sceneDoc();
      const api = this.ctx.api!;
      const e =
        this.sceneId && !asNew
          ? await api.put('/api/v1/scenarios/{id}', { path: { id: this.sceneId }, body: doc })
          : await api.post('/api/v1/scenarios', { body: doc });
      this.scene!.name = doc.name;
      this.sceneId = e.id;
      this.sceneDirty = false;
      $('scene-status').textContent = 'saved';
      await this.refreshScenes();
    });
  }

  async deleteScene() {
    const id = ($('scene-list') as HTMLSelectElement).value;
    if (!id) return;
    const name = this.scenes.find((x) => x.id === id)?.name ?? 'this scene';
    if (!window.confirm(`Delete the stored scene "${name}"?\n\nIt is removed from the store for every operator; this cannot be undone.`)) return;
    await this.ctx.guarded('scene-error', async () => {
      await this.ctx.api!.del('/api/v1/scenarios/{id}', { path: { id } });
      if (id === this.sceneId) {
        this.sceneId = null;
        this.sceneDirty = true;
        $('scene-status').textContent = 'deleted from the store (still on screen)';
      }
      await this.refreshScenes();
    });
  }

  /** A click on a slot (map) or the slot list makes it the target. */
  private setTarget(id: string) {
    if (!this.scene) return;
    this.scene.target_slot = id;
    this.edited();
  }

  private wire() {
    $('scene-load').onclick = () => {
      const id = ($('scene-list') as HTMLSelectElement).value;
      if (id) void this.loadScene(id);
    };
    $('scene-refresh').onclick = () => void this.refreshScenes();
    $('scene-new').onclick = () => {
      this.setScene(newScene(), null);
      this.clearPlan();
    };
    $('scene-delete').onclick = () => void this.deleteScene();
    $('scene-save').onclick = () => void this.saveScene(false);
    $('scene-save-as').onclick = () => void this.saveScene(true);
    $('scene-name').oninput = () => this.scene && this.markDirty();
    $('slot').onchange = () => this.setTarget(($('slot') as HTMLSelectElement).value);
    for (const id of START_FIELDS) $(id).oninput = () => this.applyStartFields();
    for (const id of ['sel-type', ...SELECTION_FIELDS]) $(id).oninput = () => this.applySelectionFields();
    $('obs-add').onclick = () => this.addObstacle(false);
    $('obs-add-moving').onclick = () => this.addObstacle(true);
    $('obs-delete').onclick = () => this.deleteSelected();
    $('gen-random').onclick = () => this.randomObstacles();
    window.addEventListener('keydown', (e) => {
      // Never while a form control has the focus: Backspace in a list or a field is that control's.
      if (!this.ctx.operator || inFormControl(e.target) || inFormControl(document.activeElement)) return;
      if (e.key === 'Delete' || e.key === 'Backspace') this.deleteSelected();
    });
    this.yard.onEdit = () => this.markDirty();
    this.yard.onSelect = (s) => this.fillSelection(s);
    this.yard.onSlotClick = (id) => {
      if (this.ctx.operator) this.setTarget(id);
    };
  }
}
