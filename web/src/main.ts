// DockPilot depot HMI: sign-in, scene editor, planning, runs with live telemetry, run history.
// Everything goes through dockpilotd's REST API and telemetry WebSocket on this origin. The
// app's state is exposed on window.__hmi for the end-to-end tests (they assert on it and on the
// DOM, never on pixels).
import './style.css';
import { Api, ApiError, type Role } from './api';
import { bodyCorners, boxCorners, deg, polygonsOverlap, rad, slotCorners, truckAxle, wrapAngle, zoneMargin } from './geometry';
import { EstopAlarm, inFormControl, installEstopShortcut } from './estop';
import { checkFields, editorRules, SELECTION_FIELDS, START_FIELDS } from './validate';
import { describeOutcome, criteriaChecks, outcomeShort, PHASE_WORDS } from './outcome';
import { Plots } from './plots';
import { deriveRunState, showRunState, type RunStateName } from './runstate';
import { Telemetry, type LinkState } from './telemetry';
import { OBSTACLE_TYPES } from './types';
import type {
  DynamicObstacle,
  EmergencyStopLatch,
  ObstacleType,
  PlanAlternative,
  PlanRequest,
  PlanView,
  Run,
  RunMetrics,
  Sample,
  Scenario,
  ScenarioEntry,
  StaticObstacle,
  TelemetryEvent,
  TelemetryState,
  TreeEdge,
  Vehicle,
} from './types';
import { startDiffers, Yard, type Selection } from './yard';

const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;
const TOKEN_KEY = 'dockpilot.token';
/** Telemetry older than this [ms] is stale: during a run, and when no run is active. */
const STALE_RUN_MS = 300;
const STALE_IDLE_MS = 1500;

/** Default sizes [m] of a new obstacle of each type (length along its heading x width). */
const OBSTACLE_SIZE: Record<ObstacleType, [number, number]> = {
  pedestrian: [0.6, 0.6],
  bicycle: [1.8, 0.6],
  car: [4.5, 1.8],
  truck: [13.6, 2.55],
  generic: [3, 3],
};

/** Why there is no plan, in words, by the planner's status word. */
const NO_PLAN_WORDS: Record<string, string> = {
  start_in_collision: 'The start pose collides with an obstacle, leaves the workspace or exceeds the hitch-angle bound.',
  goal_in_collision: 'The target slot is blocked: the parked truck and trailer would collide there.',
  no_escape: 'No collision-free way out of the target slot was found (the IAM planner plans its path from the slot outwards).',
  no_solution: 'No collision-free path into the slot was found.',
  no_path: 'No collision-free path into the slot was found within the iteration budget.',
  time_budget_spent: 'The time budget ran out before a path was found; a larger budget or CL-RRT may succeed.',
  cancelled: 'Planning was cancelled.',
  not_selected: 'The selector did not choose this planner for the scene.',
  planner_unavailable: 'This planner is not available in this daemon.',
  invalid_input: 'The scene or the request is invalid.',
  no_plan: 'The planner found no plan.',
};

function newScene(): Scenario {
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

class App {
  api: Api | null = null;
  role: Role | null = null;
  estop: EmergencyStopLatch | null = null;
  name = '';
  yard = new Yard($('yard') as HTMLCanvasElement);
  plots = new Plots($('plots'));
  replayPlots: Plots | null = null;
  estopAlarm = new EstopAlarm($('estop-alarm'), $('estop-alarm-text'));
  telemetry: Telemetry | null = null;
  link: LinkState | { kind: 'idle' } = { kind: 'idle' };

  scenes: ScenarioEntry[] = [];
  sceneId: string | null = null;
  scene: Scenario | null = null;
  sceneDirty = false;

  plan: PlanView | null = null;
  /** The alternatives of the last request that asked for several (issue 15), rank order, each
   *  with its plan once fetched; `plan` is the chosen one (what Start run drives). */
  alternatives: { entry: PlanAlternative; view: PlanView | null }[] = [];
  planning = false;
  run: Run | null = null;
  runActive = false;
  private refreshing = false;
  /** The run being followed (followRun), while its run, plan and scene are fetched. */
  private following: { id: string; done: Promise<void> } | null = null;
  lastState: TelemetryState | null = null;
  /** The online replanner's latest decision for the followed run (telemetry `replanning` events). */
  replan: { action: string; message: string } | null = null;
  telemetryCount = 0;
  /** performance.now() of the last telemetry message (state or event), or of the socket's open. */
  lastMessageAt = 0;
  /** No message for longer than the stale limit while the socket is open (or the socket is down
   *  with values on screen): the badge says "stale" in red and the live values are greyed. */
  stale = false;
  telemetryAgeMs = 0;
  runTelemetry = 0;
  events: TelemetryEvent[] = [];
  history: Run[] = [];
  replay: { run: Run; samples: Sample[]; playing: boolean } | null = null;
  /** The sample the replay shows (the slider's position). */
  replayAt: Sample | null = null;
  /** The one explicit run state shown in the top bar (runstate.ts). */
  runState: RunStateName = 'idle';
  /** The operator's stop was accepted: the run is stopping until it ends. */
  stopRequested = false;
  vehicle: Vehicle | null = null;

  constructor() {
    this.wire();
    const saved = sessionStorage.getItem(TOKEN_KEY);
    if (saved) void this.signIn(saved, true);
    else $('token').focus();
    setInterval(() => ($('fps').textContent = `${this.yard.fps.toFixed(0)} fps`), 1000);
    setInterval(() => this.checkStale(), 100);
    setInterval(() => {
      this.updateRunState();
      $('legend-ghost').hidden = !this.yard.startIsGhost;
    }, 100);
  }

  // ---- helpers ---------------------------------------------------------------------------
  showError(id: string, e: unknown) {
    const el = $(id);
    el.textContent = e instanceof ApiError ? e.describe() : e ? String((e as Error).message ?? e) : '';
    el.hidden = !el.textContent;
  }
  /** The sign-in form's message: text AND visibility (clearError hides the element; setting only
   *  its text left a refused token's message in the DOM but hidden). */
  setLoginError(message: string) {
    const el = $('login-error');
    el.textContent = message;
    el.hidden = !message;
  }
  clearError(id: string) {
    this.showError(id, null);
  }
  async guarded(errorId: string, f: () => Promise<void>) {
    this.clearError(errorId);
    try {
      await f();
    } catch (e) {
      this.showError(errorId, e);
      this.selectPointer(e);
      if (e instanceof ApiError && e.status === 401) this.signOut('The token is no longer accepted; sign in again.');
    }
  }
  /** A 422 naming an obstacle (/static_obstacles/3/box/width, /scenario/dynamic_obstacles/0/...)
   *  selects it on the map, so the operator sees which one the message is about. */
  selectPointer(e: unknown) {
    if (!(e instanceof ApiError) || !e.pointer || !this.operator) return;
    const m = /^(?:\/scenario)?\/(static|dynamic)_obstacles\/(\d+)/.exec(e.pointer);
    if (m) this.yard.select({ kind: m[1] as 'static' | 'dynamic', index: parseInt(m[2], 10) });
    else if (/^(?:\/scenario)?\/initial|^\/start/.test(e.pointer)) this.yard.select({ kind: 'start' });
  }

  get operator() {
    return this.role === 'operator';
  }

  // ---- sign-in ---------------------------------------------------------------------------
  async signIn(token: string, silent = false) {
    const api = new Api(token.trim());
    this.clearError('login-error');
    try {
      const who = await api.whoami();
      this.api = api;
      this.role = who.role;
      this.name = who.name;
    } catch (e) {
      sessionStorage.removeItem(TOKEN_KEY);
      const msg = e instanceof ApiError && e.status === 401 ? `The daemon refused this token (${e.describe()}).` : e instanceof ApiError ? e.describe() : String(e);
      // A stale token from sessionStorage is dropped the same way, and said why.
      this.setLoginError(silent ? `Signed out: ${msg}` : msg);
      document.body.className = 'signed-out';
      return;
    }
    sessionStorage.setItem(TOKEN_KEY, token.trim());
    document.body.className = this.operator ? 'operator' : 'viewer';
    $('who').textContent = `${this.name} (${this.role})`;
    this.yard.editable = this.operator;
    // Viewers see the scene's values but cannot change them.
    for (const el of document.querySelectorAll<HTMLInputElement | HTMLSelectElement>('.op-edit')) el.disabled = !this.operator;
    this.telemetry?.close();
    this.telemetry = new Telemetry(token.trim());
    this.telemetry.onLink = (s) => this.onLink(s);
    this.telemetry.onState = (m) => this.onState(m);
    this.telemetry.onEvent = (m) => this.onEvent(m);
    this.telemetry.connect();
    await this.guarded('scene-list-error', async () => {
      this.vehicle = await this.api!.get('/api/v1/vehicle');
      this.yard.baseVehicle = this.vehicle;
      this.yard.invalidate();
    });
    // A run active at sign-in (a reload or a late sign-in): its scene and plan, not the first
    // stored scene (refreshScenes autoloads only when no scene is shown yet).
    try {
      const health = await this.api!.get('/api/v1/health');
      if (health.active_run) {
        await this.refreshScenes(false);
        await this.followRun(health.active_run);
      }
    } catch {
      /* the telemetry's run_id follows it too */
    }
    await this.refreshScenes(true);
    await this.refreshHistory();
    // No run active: the newest run's outcome, as before the reload.
    if (!this.run && this.history.length && this.history[0].status !== 'active') {
      this.run = this.history[0];
      this.renderRunResult();
      this.updateButtons();
    }
    await this.refreshPlans();
    await this.refreshDynamicObjects();
  }

  /** The moving objects fleet systems pushed, converted to the scene's dynamic-obstacle shape. */
  async refreshDynamicObjects() {
    try {
      const r = await this.api!.get('/api/v1/dynamic-objects');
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

  signOut(message = '') {
    sessionStorage.removeItem(TOKEN_KEY);
    this.telemetry?.close();
    this.telemetry = null;
    this.api = null;
    this.role = null;
    document.body.className = 'signed-out';
    this.setLoginError(message);
    ($('token') as HTMLInputElement).value = '';
    this.setLink({ kind: 'idle' });
  }

  // ---- telemetry -------------------------------------------------------------------------
  setLink(s: LinkState | { kind: 'idle' }) {
    this.link = s;
    const el = $('link');
    el.dataset.state = s.kind;
    el.title = '';
    el.textContent =
      s.kind === 'open'
        ? 'telemetry: live'
        : s.kind === 'connecting'
          ? s.attempt > 1
            ? `telemetry: reconnecting (attempt ${s.attempt})`
            : 'telemetry: connecting'
          : s.kind === 'lost'
            ? `telemetry lost: ${s.reason}; reconnecting in ${s.retryInS.toFixed(1)} s`
            : 'telemetry: not connected';
  }
  /** The telemetry age check, every 100 ms. The stream sends 20 Hz (50 ms) also when idle; the
   *  limit is STALE_RUN_MS during a run (the truck moves: 6 missed messages) and STALE_IDLE_MS
   *  when idle (nothing moves; a busy daemon or network must not flash the alarm). */
  checkStale() {
    const now = performance.now();
    const open = this.link.kind === 'open';
    this.telemetryAgeMs = this.lastMessageAt ? now - this.lastMessageAt : 0;
    const limit = this.runActive ? STALE_RUN_MS : STALE_IDLE_MS;
    const down = this.link.kind === 'connecting' || this.link.kind === 'lost';
    const stale = (open && this.lastMessageAt > 0 && this.telemetryAgeMs > limit) || (down && this.lastState !== null);
    // Every tick: a sign-in or sign-out rewrites the body's classes.
    document.body.classList.toggle('telemetry-stale', stale);
    if (stale !== this.stale) {
      this.stale = stale;
      if (!stale) this.setLink(this.link);
    }
    if (stale && open) {
      const el = $('link');
      el.dataset.state = 'stale';
      el.textContent = `telemetry: stale (${(this.telemetryAgeMs / 1000).toFixed(1)} s)`;
      el.title = `no telemetry message for ${(this.telemetryAgeMs / 1000).toFixed(1)} s (limit ${limit} ms${this.runActive ? ', run active' : ', idle'}): the values shown are old`;
    }
  }
  onLink(s: LinkState) {
    if (s.kind === 'open') this.lastMessageAt = performance.now();
    this.setLink(s);
    // The page may have missed a run's end while the socket was down.
    if (s.kind === 'open' && this.run) void this.refreshRun();
  }
  onState(m: TelemetryState) {
    this.lastMessageAt = performance.now();
    this.telemetryCount++;
    this.lastState = m;
    if (m.emergency_stop && m.emergency_stop.latched !== this.estop?.latched) this.setLatch(m.emergency_stop);
    const s = m.state;
    $('truck-state').textContent = `truck ${PHASE_WORDS[s.state] ?? s.state.replace(/_/g, ' ')} ${s.v.toFixed(2)} m/s`;
    const mine = m.run_id !== null && m.run_id === this.run?.id;
    // While a replay is open (playing or paused) the map shows the replayed truck only.
    if (!this.replay) this.yard.setLive(s, mine ? s.maneuver : -1);
    if (mine) {
      this.runTelemetry++;
      this.plots.push([s]);
      // Maneuvers counted from 1, as everywhere in the page.
      const dir = this.plan?.plan?.maneuvers[s.maneuver]?.direction;
      $('run-status').textContent = `maneuver ${Math.max(0, s.maneuver) + 1} of ${m.maneuvers}${dir ? ` (${dir})` : ''}: ${
        PHASE_WORDS[s.state] ?? s.state.replace(/_/g, ' ')
      }, ${s.t.toFixed(1)} s`;
    }
    if (this.runActive && this.run && m.run_status === 'idle' && !this.refreshing) {
      // The run ended but its event was missed (socket down at that moment): ask the store.
      this.refreshing = true;
      void this.refreshRun().finally(() => setTimeout(() => (this.refreshing = false), 500));
    }
    if (m.run_status === 'active' && !this.runActive && m.run_id) {
      // A run started elsewhere (another operator, the API): follow it.
      this.runActive = true;
      if (!this.run || this.run.id !== m.run_id) void this.followRun(m.run_id);
      this.updateButtons();
    }
  }
  onEvent(e: TelemetryEvent) {
    this.lastMessageAt = performance.now();
    this.events.push(e);
    if (this.events.length > 200) this.events.shift();
    if (e.kind === 'run_ended' && e.run_id && e.run_id === this.run?.id) {
      void this.refreshRun();
      void this.refreshHistory();
    }
    if (e.kind === 'dynamic_objects') void this.refreshDynamicObjects();
    if (e.kind === 'replanning' && e.run_id && e.run_id === this.run?.id) this.showReplan(e.action ?? '', e.message ?? '');
    if (e.kind === 'emergency_stop') $('estop-msg').textContent = 'Emergency stop active: the truck stops.';
  }

  // ---- scenes ----------------------------------------------------------------------------
  async refreshScenes(autoload = false) {
    await this.guarded('scene-list-error', async () => {
      const r = await this.api!.get('/api/v1/scenarios');
      this.scenes = r.scenarios.sort((a, b) => a.name.localeCompare(b.name, 'en') || a.id.localeCompare(b.id));
      const sel = $('scene-list') as HTMLSelectElement;
      sel.innerHTML = '';
      for (const s of this.scenes) sel.add(new Option(`${s.name}`, s.id, false, s.id === this.sceneId));
      if (!this.scenes.length) sel.add(new Option('(no stored scenes)', ''));
      // Not while a run is being followed: its scene comes with it (and loading another one here
      // would clear the plan the follower has just drawn).
      if (autoload && !this.scene && !this.following) {
        if (this.scenes.length) await this.loadScene(this.scenes[0].id, { autoload: true });
        else this.setScene(newScene(), null);
      }
    });
  }

  /** autoload: the first stored scene at sign-in. It gives way to a run's scene: when a follower
   *  started meanwhile or a scene is shown by the time the answer comes, it is dropped; and it
   *  keeps the active run's plan (a plan on an inline scene has no stored scene to show). */
  async loadScene(id: string, opts: { autoload?: boolean } = {}) {
    await this.guarded('scene-list-error', async () => {
      const e = await this.api!.get('/api/v1/scenarios/{id}', { path: { id } });
      if (opts.autoload && (this.scene || this.following)) return;
      this.setScene(e.scenario!, e.id);
      const runsPlan = this.runActive && !!this.plan && this.plan.id === this.run?.plan_id;
      if (!(opts.autoload && runsPlan)) this.setPlan(null);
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
    this.updateButtons();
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
    const setv = (id: string, v: number) => {
      const el = $(id) as HTMLInputElement;
      if (document.activeElement !== el) el.value = String(Math.round(v * 100) / 100);
    };
    setv('start-x', s.initial.x);
    setv('start-y', s.initial.y);
    setv('start-heading', deg(s.initial.beta));
    setv('start-hitch', deg(wrapAngle(s.initial.beta - s.initial.delta)));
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
    const setv = (id: string, v: number) => {
      const el = $(id) as HTMLInputElement;
      if (document.activeElement !== el) el.value = String(Math.round(v * 100) / 100);
    };
    ($('sel-type') as HTMLSelectElement).value = o.type;
    setv('sel-x', pose.x);
    setv('sel-y', pose.y);
    setv('sel-yaw', deg(pose.yaw));
    for (const el of box.querySelectorAll<HTMLElement>('.box-only')) el.hidden = !o.box;
    if (o.box) {
      setv('sel-length', o.box.length);
      setv('sel-width', o.box.width);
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
    const num = (id: string) => parseFloat(($(id) as HTMLInputElement).value);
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
    this.yard.invalidate();
    this.markDirty();
  }

  applyStartFields() {
    const s = this.scene;
    if (!s) return;
    if (!checkFields(START_FIELDS, this.rules(), $('start-error'))) return;
    const num = (id: string) => parseFloat(($(id) as HTMLInputElement).value);
    const x = num('start-x'),
      y = num('start-y'),
      h = rad(num('start-heading')),
      g = rad(num('start-hitch'));
    if (![x, y, h, g].every(Number.isFinite)) return;
    s.initial = { x, y, beta: h, delta: h - g };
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
    this.yard.invalidate();
    this.markDirty();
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
    this.yard.invalidate();
    this.markDirty();
  }

  deleteSelected() {
    const sel = this.yard.selection;
    const s = this.scene;
    if (!s || !sel || sel.kind === 'start') return;
    (sel.kind === 'static' ? s.static_obstacles! : s.dynamic_obstacles!).splice(sel.index, 1);
    this.yard.select(null);
    this.yard.invalidate();
    this.markDirty();
  }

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
      this.showError(errorId, new Error(`Not sent: ${msgs}`));
    }
    return ok;
  }

  async saveScene(asNew: boolean) {
    if (!this.fieldsValid('scene-error')) return;
    await this.guarded('scene-error', async () => {
      const doc = this.sceneDoc();
      const e =
        this.sceneId && !asNew
          ? await this.api!.put('/api/v1/scenarios/{id}', { path: { id: this.sceneId }, body: doc })
          : await this.api!.post('/api/v1/scenarios', { body: doc });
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
    await this.guarded('scene-error', async () => {
      await this.api!.del('/api/v1/scenarios/{id}', { path: { id } });
      if (id === this.sceneId) {
        this.sceneId = null;
        this.sceneDirty = true;
        $('scene-status').textContent = 'deleted from the store (still on screen)';
      }
      await this.refreshScenes();
    });
  }

  // ---- planning --------------------------------------------------------------------------
  setPlan(p: PlanView | null, tree: TreeEdge[] | null = null) {
    this.plan = p;
    this.yard.setPlan(p?.plan ?? null);
    this.yard.setTree(tree);
    // A plan with alternatives brings them (fetched below); any other plan ends the choice.
    this.alternatives = p?.alternatives && p.alternatives.length > 1 ? p.alternatives.map((entry) => ({ entry, view: entry.id === p.id ? p : null })) : [];
    this.yard.setAlternatives([], null);
    this.renderPlanResult();
    this.updateButtons();
    if (this.alternatives.length) void this.loadAlternatives(p!.id);
  }

  /** Fetches the plans of the alternatives (each a plan of its own) and draws them all. */
  async loadAlternatives(groupId: string) {
    await this.guarded('plan-error', async () => {
      for (const a of this.alternatives)
        if (!a.view) a.view = await this.api!.get('/api/v1/plans/{id}', { path: { id: a.entry.id } });
      if (!this.alternatives.some((a) => a.entry.id === groupId)) return;
      this.drawAlternatives();
      this.renderPlanResult();
    });
  }

  drawAlternatives() {
    const list = this.alternatives.filter((a) => a.view?.plan).map((a) => ({ id: a.entry.id, rank: a.entry.rank, plan: a.view!.plan! }));
    this.yard.setAlternatives(list, this.plan?.id ?? null);
  }

  /** The operator picks alternative `id`: it becomes the plan on the map and the one Start run drives. */
  chooseAlternative(id: string) {
    const a = this.alternatives.find((x) => x.entry.id === id);
    if (!a?.view || this.runActive || this.planning) return;
    this.plan = a.view;
    this.yard.setPlan(a.view.plan ?? null);
    // The search tree belongs to the first plan's search only.
    this.yard.setTree(null);
    this.drawAlternatives();
    this.renderPlanResult();
    this.updateButtons();
    $('plan-status').textContent = `Alternative ${a.entry.rank} chosen`;
  }

  async planNow(start?: { beta: number; delta: number; x: number; y: number }) {
    const s = this.scene;
    if (!s) return null;
    const budget = parseFloat(($('budget') as HTMLInputElement).value);
    const wantTree = ($('want-tree') as HTMLInputElement).checked;
    const body: PlanRequest = {
      planner: ($('planner') as HTMLSelectElement).value as PlanRequest['planner'],
      tree: wantTree,
    };
    if (Number.isFinite(budget)) body.budget_s = budget;
    const alternatives = parseInt(($('alternatives') as HTMLInputElement).value, 10);
    // Resume (an explicit start) drives on at once: the one plan, no choice to wait for.
    if (!start && Number.isFinite(alternatives) && alternatives > 1) body.alternatives = alternatives;
    // The stored scene when what is on screen is stored; else the scene on screen, inline.
    if (this.sceneId && !this.sceneDirty) body.scenario_id = this.sceneId;
    else body.scenario = this.sceneDoc();
    body.slot = s.target_slot;
    // From the truck's position: the daemon takes the truck's measured pose (409 with the reason
    // when it knows none); an explicit start (Resume) is that pose already.
    const fromTruck = !start && ($('plan-from-truck') as HTMLInputElement).checked;
    if (start) body.start = start;
    else if (fromTruck) body.from_truck = true;
    this.planning = true;
    this.updateButtons();
    const progress = $('plan-progress') as HTMLProgressElement;
    progress.hidden = false;
    progress.value = 0;
    $('plan-result').hidden = true;
    this.setPlan(null);
    const t0 = performance.now();
    try {
      const job = await this.api!.post('/api/v1/plans', { body });
      this.plan = { id: job.id, status: 'queued' } as PlanView;
      let view: PlanView;
      for (;;) {
        view = await this.api!.get('/api/v1/plans/{id}', { path: { id: job.id }, query: { tree: wantTree || undefined } });
        const el = (performance.now() - t0) / 1000;
        progress.value = Math.min(1, el / (Number.isFinite(budget) ? budget : 5));
        $('plan-status').textContent = `planning... ${el.toFixed(1)} s`;
        if (view.status !== 'queued' && view.status !== 'running') break;
        await sleep(150);
      }
      const edges = view.tree && Array.isArray(view.tree.edges) ? view.tree.edges : null;
      this.setPlan(view, edges);
      $('plan-status').textContent = planWords(view.status);
      void this.refreshPlans();
      return view;
    } finally {
      this.planning = false;
      progress.hidden = true;
      this.updateButtons();
    }
  }

  /** Recent plans (newest first), to pick one to show and drive (6.4: select a path). */
  async refreshPlans() {
    await this.guarded('plan-list-error', async () => {
      const r = await this.api!.get('/api/v1/plans');
      const sel = $('plan-list') as HTMLSelectElement;
      sel.innerHTML = '';
      sel.add(new Option(`(recent plans: ${r.plans.length})`, ''));
      for (const p of r.plans) {
        const scene = this.scenes.find((x) => x.id === p.scenario_id)?.name ?? (p.scenario_id ? 'a deleted scene' : 'an unsaved scene');
        sel.add(new Option(`${p.created_at.replace(/^.*T/, '').replace(/\..*$/, '')} ${plannerName(p.planner)}: ${planWords(p.status).toLowerCase()} - ${scene}`, p.id, false, p.id === this.plan?.id));
      }
    });
  }

  async selectPlan(id: string) {
    await this.guarded('plan-list-error', async () => {
      const view = await this.api!.get('/api/v1/plans/{id}', { path: { id }, query: { tree: true } });
      if (view.scenario_id && view.scenario_id !== this.sceneId && this.scenes.some((x) => x.id === view.scenario_id)) await this.loadScene(view.scenario_id);
      if (view.alternative_of) {
        // One of several alternatives: the whole choice again, this one chosen.
        const group = await this.api!.get('/api/v1/plans/{id}', { path: { id: view.alternative_of }, query: { tree: true } });
        this.setPlan(group, group.tree && Array.isArray(group.tree.edges) ? group.tree.edges : null);
        await this.loadAlternatives(group.id);
        this.chooseAlternative(view.id);
      } else {
        this.setPlan(view, view.tree && Array.isArray(view.tree.edges) ? view.tree.edges : null);
      }
      $('plan-status').textContent = `${planWords(view.status)} (from the list)`;
    });
  }

  async cancelPlan() {
    if (!this.plan) return;
    await this.guarded('plan-error', async () => {
      await this.api!.del('/api/v1/plans/{id}', { path: { id: this.plan!.id } });
    });
  }

  renderPlanResult() {
    const el = $('plan-result');
    const p = this.plan;
    if (!p || p.status === 'queued' || p.status === 'running') {
      el.hidden = true;
      return;
    }
    el.hidden = false;
    if (p.status !== 'succeeded' || !p.plan) {
      const words = NO_PLAN_WORDS[p.outcome ?? ''] ?? 'The planner found no plan.';
      el.className = 'result bad';
      el.innerHTML = '';
      el.append(h('strong', 'No plan. '), h('span', words));
      if (p.reason) el.append(h('p', `Planner: ${p.reason}`));
      el.dataset.outcome = p.outcome ?? p.status;
      return;
    }
    const plan = p.plan;
    const st = { ...(p.stats ?? {}), ...(plan.stats ?? {}) };
    const fwd = plan.maneuvers.filter((m) => m.direction === 'forward').length;
    const rev = plan.maneuvers.length - fwd;
    let length = 0;
    for (const m of plan.maneuvers) length += m.samples[m.samples.length - 1].s;
    // Wall time of the job as the daemon measured it; the plan's own figure as a fallback.
    const ms = p.stats?.elapsed_ms ?? plan.stats?.planning_ms;
    const used = plannerName(plan.planner) + (p.planner && p.planner !== plan.planner ? ` (chosen by the ${plannerName(p.planner)})` : '') + (st.iam_chosen !== undefined && p.planner === 'cascade' ? (st.iam_chosen ? ', selector chose IAM' : ', selector chose CL-RRT') : '');
    el.className = 'result good';
    el.dataset.outcome = 'solved';
    el.innerHTML = '';
    const dl = document.createElement('dl');
    const s0 = plan.maneuvers[0]?.samples[0];
    const fromTruck = !!this.lastState && !!s0 && !startDiffers({ x: s0.x_trailer, y: s0.y_trailer, beta: s0.beta, delta: s0.delta }, this.lastState.state);
    const rows: [string, string][] = [
      ['starts at', this.scene && s0 && !startDiffers(this.scene.initial, { x_trailer: s0.x_trailer, y_trailer: s0.y_trailer, beta: s0.beta, delta: s0.delta }) ? 'the scene start' : fromTruck ? "the truck's position" : 'another pose'],
      ['planner used', used],
      ['planning time', ms !== undefined ? `${Number(ms).toFixed(0)} ms` : '-'],
      ['cost', st.cost !== undefined ? Number(st.cost).toFixed(1) : '-'],
      ['maneuvers', `${plan.maneuvers.length} (${fwd} forward, ${rev} reverse)`],
      ['path length', `${length.toFixed(1)} m`],
    ];
    if (this.yard.tree) rows.push(['search tree', `${this.yard.tree.length} edges`]);
    for (const [k, v] of rows) dl.append(h('dt', k), h('dd', v));
    dl.querySelectorAll('dd')[0].id = 'plan-start';
    dl.querySelectorAll('dd')[4].id = 'plan-maneuvers';
    el.append(dl);
    if (this.alternatives.length) el.append(this.alternativesTable());
  }

  /** The alternatives side by side: their figures, the colour they have on the map, the chosen
   *  one marked; a click on a row (or its radio) chooses it. */
  alternativesTable() {
    const wrap = document.createElement('div');
    wrap.className = 'table-wrap';
    const t = document.createElement('table');
    t.id = 'plan-alternatives';
    t.setAttribute('aria-label', 'alternative plans');
    const head = document.createElement('tr');
    const cols: [string, string][] = [
      ['', 'choose the plan to drive'],
      ['plan', 'number on the map, planner'],
      ['length m', 'path length [m]'],
      ['reverse m', 'of it in reverse [m]'],
      ['changes', 'direction changes'],
      ['time s', 'planned duration [s]'],
      ['clear. m', "clearance to the nearest obstacle [m] (its shape, not its safety zone)"],
      ['cost', "the planner's path cost"],
    ];
    for (const [c, title] of cols) {
      const th = h('th', c);
      th.title = title;
      head.append(th);
    }
    const thead = document.createElement('thead');
    thead.append(head);
    t.append(thead);
    const body = document.createElement('tbody');
    const f = (x: number | null | undefined, d = 1) => (x === null || x === undefined ? '-' : Number(x).toFixed(d));
    for (const a of this.alternatives) {
      const e = a.entry;
      const tr = document.createElement('tr');
      const chosen = e.id === this.plan?.id;
      tr.dataset.planId = e.id;
      tr.dataset.rank = String(e.rank);
      tr.className = chosen ? 'chosen' : '';
      tr.setAttribute('aria-selected', String(chosen));
      const pick = document.createElement('td');
      const radio = document.createElement('input');
      radio.type = 'radio';
      radio.name = 'plan-alternative';
      radio.checked = chosen;
      radio.disabled = !a.view || this.runActive || this.planning || !this.operator;
      radio.setAttribute('aria-label', `drive alternative ${e.rank}`);
      radio.onchange = () => this.chooseAlternative(e.id);
      pick.append(radio);
      const name = document.createElement('td');
      const sw = document.createElement('span');
      sw.className = 'swatch';
      sw.style.background = this.yard.alternativeColor(e.rank);
      name.append(sw, document.createTextNode(` ${e.rank} ${plannerName(e.planner)}`));
      if (chosen) name.append(document.createElement('br'), h('small', '(chosen)'));
      tr.append(pick, name, h('td', f(e.length_m)), h('td', f(e.reverse_m)), h('td', String(e.direction_changes)), h('td', f(e.duration_s)), h('td', f(e.clearance_m, 2)), h('td', f(e.cost)));
      tr.onclick = (ev) => {
        if (ev.target !== radio && !radio.disabled) this.chooseAlternative(e.id);
      };
      body.append(tr);
    }
    t.append(body);
    wrap.append(t);
    return wrap;
  }

  // ---- runs ------------------------------------------------------------------------------
  /** Why the truck stands or drives on: the replanner's decision in words, beside the run status. */
  showReplan(action: string, message: string) {
    const words: Record<string, string> = {
      smooth_stop: 'Stopping for a moving object',
      emergency_stop: 'Emergency braking for a moving object',
      switched: 'Switched to another trajectory',
      resumed: 'Driving on',
      stale: 'Replanner late: stopping',
    };
    this.replan = action ? { action, message } : null;
    const el = $('run-replan');
    el.hidden = !this.replan;
    el.dataset.action = action;
    el.className = `msg ${action === 'resumed' || action === 'switched' ? '' : 'error'}`;
    el.textContent = this.replan ? `${words[action] ?? action.replace(/_/g, ' ')}: ${message.replace(/m\/s\^2/g, 'm/s²')}` : '';
  }

  async startRun(planId?: string) {
    const id = planId ?? this.plan?.id;
    if (!id) return;
    const run = await this.api!.post('/api/v1/runs', { body: { plan_id: id } });
    this.closeReplay();
    this.run = run;
    this.runActive = true;
    this.stopRequested = false;
    this.runTelemetry = 0;
    this.plots.clear();
    this.yard.clearTrail();
    $('run-result').hidden = true;
    $('estop-msg').textContent = '';
    this.showReplan('', '');
    $('run-status').textContent = 'Run started';
    this.updateButtons();
  }

  /** Follows a run this page did not start (a reload or a late sign-in during a run, or a run
   *  started elsewhere): the run, its plan and the plan's stored scene, drawn in that order (the
   *  scene first: loading a scene clears the plan). One follow per run at a time: the sign-in and
   *  the first telemetry message may both ask. */
  followRun(id: string): Promise<void> {
    if (this.following?.id === id) return this.following.done;
    const done = (async () => {
      try {
        const r = await this.api!.get('/api/v1/runs/{id}', { path: { id } });
        this.run = r;
        this.runActive = r.status === 'active';
        if (!this.plan || this.plan.id !== r.plan_id) {
          const p = await this.api!.get('/api/v1/plans/{id}', { path: { id: r.plan_id } });
          if (p.scenario_id && p.scenario_id !== this.sceneId) await this.loadScene(p.scenario_id);
          this.setPlan(p);
          $('plan-status').textContent = "the active run's plan";
        }
        this.plots.clear();
        this.yard.clearTrail();
        if (this.runActive) $('run-status').textContent = 'Following the active run';
        else this.renderRunResult();
        this.updateButtons();
      } catch {
        /* shown by the next refresh */
      } finally {
        if (this.following?.id === id) this.following = null;
      }
    })();
    this.following = { id, done };
    return done;
  }

  async refreshRun() {
    if (!this.run) return;
    const r = await this.api!.get('/api/v1/runs/{id}', { path: { id: this.run.id } });
    this.run = r;
    this.runActive = r.status === 'active';
    if (!this.runActive) {
      this.stopRequested = false;
      this.renderRunResult();
    }
    this.updateButtons();
  }

  /** The ended run's outcome in words (outcome.ts): the 5.1 figures only for a run that drove to
   *  its end (parked or missed), a missed criterion with its value and limit. The replanner's last
   *  message goes with the run. */
  renderRunResult() {
    const r = this.run!;
    const o = describeOutcome(r);
    const el = $('run-result');
    el.hidden = false;
    el.className = `result ${o.good ? 'good' : 'bad'}`;
    el.dataset.status = r.status;
    el.dataset.outcome = o.kind;
    el.innerHTML = '';
    const title = h('strong', o.title);
    title.className = 'outcome-title';
    el.append(title);
    if (o.detail) {
      const d = h('p', o.detail);
      d.className = 'outcome-detail';
      el.append(d);
    }
    if (o.figures && r.metrics) el.append(metricsList(r.metrics));
    $('run-status').textContent = `Run ended: ${o.title}`;
    this.showReplan('', '');
  }

  async stopRun() {
    if (!this.run) return;
    await this.api!.post('/api/v1/runs/{id}/stop', { path: { id: this.run.id } });
    this.stopRequested = true;
    $('run-status').textContent = 'Stopping';
  }

  /** Resume after a stop: plan again from where the truck stands, then drive that plan. */
  async resume() {
    const s = this.lastState?.state;
    if (!s) throw new Error('no telemetry yet: the truck pose is unknown');
    const view = await this.planNow({ beta: s.beta, delta: s.delta, x: s.x_trailer, y: s.y_trailer });
    if (!view || view.status !== 'succeeded') throw new Error('no plan from the current pose (see the plan result)');
    await this.startRun(view.id);
  }

  async emergencyStop() {
    if (!this.api) return;
    $('estop-msg').textContent = 'sending emergency stop...';
    try {
      const r = await this.api.post('/api/v1/emergency-stop');
      this.estopAlarm.clear();
      $('estop-msg').textContent = r.run_id ? 'Emergency stop: the truck stops' : 'Emergency stop sent (no run was active)';
      if (r.emergency_stop) this.setLatch(r.emergency_stop);
    } catch (e) {
      // An alarm, not a status line: the truck may still be moving.
      $('estop-msg').textContent = '';
      this.estopAlarm.raise(e instanceof ApiError ? (e.status ? e.message : 'the daemon is not reachable') : String(e));
    }
  }

  /** The latch as the daemon reports it (telemetry, or the reset's answer). */
  setLatch(l: EmergencyStopLatch) {
    this.estop = l;
    const badge = $('estop-latch');
    badge.hidden = !l.latched;
    badge.textContent = l.latched ? `E-STOP LATCHED (${latchSource(l)}): no run starts until reset` : '';
    badge.title = l.latched ? `${l.at}: ${l.reason}` : '';
    $('estop-reset').hidden = !l.latched;
    this.updateButtons();
  }

  async resetEstop() {
    const l = this.estop;
    // A deliberate act: the operator confirms that the cause is gone and the yard is clear.
    if (!window.confirm(`Reset the emergency stop?\n\nLatched ${l?.at ?? ''} (${l?.source ?? '?'}): ${l?.reason ?? ''}\n\n` +
                        'The truck does not start by itself; start the next run afterwards.')) return;
    try {
      const r = await this.api!.post('/api/v1/emergency-stop/reset');
      $('estop-msg').textContent = 'Emergency stop reset';
      this.setLatch(r.emergency_stop);
    } catch (e) {
      $('estop-msg').textContent = `Reset refused: ${e instanceof ApiError ? e.describe() : String(e)}`;
    }
  }

  /** The run-state badge from the current inputs (also every 100 ms: the telemetry phase). */
  updateRunState() {
    if (!this.role) return;
    document.body.classList.toggle('run-active', this.runActive);
    this.runState = showRunState($('run-state'), deriveRunState({
      planning: this.planning,
      plan: this.plan,
      run: this.run,
      runActive: this.runActive,
      live: this.lastState,
      estop: this.estop,
      stopRequested: this.stopRequested,
    }));
  }

  updateButtons() {
    this.updateRunState();
    const dis = (id: string, d: boolean) => (($(id) as HTMLButtonElement).disabled = d);
    const solved = this.plan?.status === 'succeeded';
    const latched = !!this.estop?.latched;
    dis('plan-btn', this.planning || !this.scene);
    dis('plan-cancel', !this.planning);
    dis('run-start', !solved || this.runActive || this.planning || latched);
    dis('run-stop', !this.runActive);
    const resumable = !this.runActive && !!this.run && ['stopped', 'emergency_stopped', 'safety_stopped', 'contact_stopped', 'failed', 'aborted'].includes(this.run.status);
    dis('run-resume', !resumable || this.planning || latched);
    dis('estop-reset', !latched || this.runActive);
  }

  // ---- history ---------------------------------------------------------------------------
  async refreshHistory() {
    await this.guarded('history-error', async () => {
      const r = await this.api!.get('/api/v1/runs', { query: { limit: 100 } });
      this.history = r.runs;
      const body = ($('runs') as HTMLTableElement).tBodies[0];
      body.innerHTML = '';
      for (const run of r.runs) {
        const tr = document.createElement('tr');
        tr.dataset.run = run.id;
        tr.dataset.status = run.status;
        // The 5.1 figures judge a run that drove to its end; a stopped one shows none.
        const m = ['parked', 'failed'].includes(run.status) ? run.metrics : null;
        const f = (v: number | undefined, d = 3) => (v === undefined || v === null ? '-' : Number(v).toFixed(d));
        const cells = [
          run.started_at.replace(/^.*T/, '').replace(/\..*$/, ''),
          // The 5.1 criteria judge a completed run; a stopped one only has its figures so far.
          outcomeShort(run) + (m && ['parked', 'failed'].includes(run.status) ? (m.success ? ' ✓' : ' ✗') : ''),
          f(m?.ef_lat_m),
          f(m?.ef_beta_deg, 2),
          f(m?.ef_delta_deg, 2),
          f(m?.mo_lat_m),
          f(m?.mae_lat_m),
          f(m?.iae_lat),
        ];
        for (const c of cells) tr.append(h('td', c));
        tr.cells[0].title = run.started_at;
        const td = document.createElement('td');
        const b = h('button', 'Replay') as HTMLButtonElement;
        b.className = 'small replay-btn';
        b.onclick = () => void this.guarded('history-error', () => this.startReplay(run));
        td.append(b);
        tr.append(td);
        body.append(tr);
      }
      this.filterHistory();
    });
  }

  async startReplay(run: Run) {
    $('replay-status').textContent = 'loading the run...';
    const samples: Sample[] = [];
    let from = 0;
    for (;;) {
      const page = await this.api!.get('/api/v1/runs/{id}/telemetry', { path: { id: run.id }, query: { from_seq: from, limit: 10000 } });
      samples.push(...page.samples);
      if (page.next_seq === null) break;
      from = page.next_seq;
    }
    const plan = await this.api!.get('/api/v1/plans/{id}', { path: { id: run.plan_id } });
    if (plan.scenario_id && plan.scenario_id !== this.sceneId) {
      try {
        await this.loadScene(plan.scenario_id);
      } catch {
        /* the scene may have been deleted: replay on the current map */
      }
    }
    this.closeReplay(false);
    this.setPlan(plan);
    $('replay').hidden = false;
    $('replay-play').textContent = 'Play';
    this.replayPlots ??= new Plots($('replay-plots'), 200000);
    this.replayPlots.set(samples);
    this.replay = { run, samples, playing: false };
    const pos = $('replay-pos') as HTMLInputElement;
    const tEnd = samples.length ? samples[samples.length - 1].t : 0;
    pos.max = String(tEnd);
    pos.step = '0.05';
    pos.value = '0';
    this.showReplayAt(0);
    $('legend-truck').textContent = 'truck (replay)';
    $('replay-status').textContent = `${outcomeShort(run)}, ${samples.length} samples, ${tEnd.toFixed(1)} s`;
    $('replay-title').textContent = `Replay of the run of ${run.started_at.replace('T', ' ').replace(/\..*$/, '')} UTC`;
    $('replay').scrollIntoView({ block: 'nearest' });
  }

  /** Ends the replay: the map shows the live truck again (its trace starts afresh). */
  closeReplay(showLive = true) {
    if (!this.replay) return;
    this.replay.playing = false;
    this.replay = null;
    $('replay').hidden = true;
    $('legend-truck').textContent = 'truck (live)';
    this.yard.setReplay(null);
    this.yard.clearTrail();
    if (showLive && this.lastState) {
      const mine = this.lastState.run_id !== null && this.lastState.run_id === this.run?.id;
      this.yard.setLive(this.lastState.state, mine ? this.lastState.state.maneuver : -1);
    }
  }

  /** The history rows the filter lets through (outcome), the rest hidden. */
  filterHistory() {
    const want = ($('history-filter') as HTMLSelectElement).value;
    const groups: Record<string, string[]> = {
      parked: ['parked'],
      missed: ['failed'],
      stopped: ['stopped'],
      estop: ['emergency_stopped'],
      fault: ['safety_stopped', 'contact_stopped', 'aborted'],
      active: ['active'],
    };
    let shown = 0;
    const rows = [...($('runs') as HTMLTableElement).tBodies[0].rows];
    for (const tr of rows) {
      const ok = !want || (groups[want] ?? []).includes(tr.dataset.status ?? '');
      tr.hidden = !ok;
      if (ok) shown++;
    }
    $('history-status').textContent = want ? `${shown} of ${rows.length} runs` : `${rows.length} runs`;
  }

  showReplayAt(t: number) {
    const r = this.replay;
    if (!r || !r.samples.length) return;
    // Binary search for the sample at t.
    let lo = 0,
      hi = r.samples.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (r.samples[mid].t <= t) lo = mid;
      else hi = mid - 1;
    }
    const s = r.samples[lo];
    // The trace the run drove up to this sample, from the stored samples only.
    const trail: { x: number; y: number }[] = [];
    for (let i = 0; i <= lo; i++) {
      const q = r.samples[i];
      const last = trail[trail.length - 1];
      if (!last || Math.hypot(last.x - q.x_trailer, last.y - q.y_trailer) > 0.1) trail.push({ x: q.x_trailer, y: q.y_trailer });
    }
    this.yard.setReplay(s, trail);
    this.replayAt = s;
    this.replayPlots?.mark(s.t);
  }

  playReplay() {
    const r = this.replay;
    if (!r) return;
    r.playing = !r.playing;
    $('replay-play').textContent = r.playing ? 'Pause' : 'Play';
    const pos = $('replay-pos') as HTMLInputElement;
    let last = performance.now();
    const step = (now: number) => {
      if (!r.playing || this.replay !== r) return;
      const t = Math.min(parseFloat(pos.max), parseFloat(pos.value) + ((now - last) / 1000) * 4);
      last = now;
      pos.value = String(t);
      this.showReplayAt(t);
      if (t >= parseFloat(pos.max)) {
        r.playing = false;
        $('replay-play').textContent = 'Play';
        return;
      }
      requestAnimationFrame(step);
    };
    if (r.playing) requestAnimationFrame(step);
  }

  // ---- wiring ----------------------------------------------------------------------------
  wire() {
    $('login-form').addEventListener('submit', (e) => {
      e.preventDefault();
      void this.signIn(($('token') as HTMLInputElement).value);
    });
    $('signout').onclick = () => this.signOut();
    $('estop').onclick = () => void this.emergencyStop();
    installEstopShortcut(() => !!this.api, () => void this.emergencyStop());
    $('estop-alarm-dismiss').onclick = () => this.estopAlarm.clear();
    $('estop-reset').onclick = () => void this.resetEstop();
    for (const b of document.querySelectorAll<HTMLButtonElement>('nav.tabs button'))
      b.onclick = () => {
        for (const x of document.querySelectorAll('nav.tabs button, .tab')) x.classList.remove('active');
        b.classList.add('active');
        $(`tab-${b.dataset.tab}`).classList.add('active');
        if (b.dataset.tab === 'history') void this.refreshHistory();
        window.dispatchEvent(new Event('resize'));
      };
    $('zoom-in').onclick = () => this.yard.zoom(1.25);
    $('zoom-out').onclick = () => this.yard.zoom(0.8);
    $('zoom-fit').onclick = () => this.yard.fit();
    $('show-tree').onchange = (e) => {
      this.yard.showTree = (e.target as HTMLInputElement).checked;
      this.yard.layersChanged();
    };
    $('show-swept').onchange = (e) => {
      this.yard.showSwept = (e.target as HTMLInputElement).checked;
      this.yard.layersChanged();
    };

    $('scene-load').onclick = () => {
      const id = ($('scene-list') as HTMLSelectElement).value;
      if (id) void this.loadScene(id);
    };
    $('scene-refresh').onclick = () => void this.refreshScenes();
    $('scene-new').onclick = () => {
      this.setScene(newScene(), null);
      this.setPlan(null);
    };
    $('scene-delete').onclick = () => void this.deleteScene();
    $('scene-save').onclick = () => void this.saveScene(false);
    $('scene-save-as').onclick = () => void this.saveScene(true);
    $('scene-name').oninput = () => this.scene && this.markDirty();
    $('slot').onchange = () => {
      if (!this.scene) return;
      this.scene.target_slot = ($('slot') as HTMLSelectElement).value;
      this.yard.invalidate();
      this.markDirty();
    };
    for (const id of ['start-x', 'start-y', 'start-heading', 'start-hitch']) $(id).oninput = () => this.applyStartFields();
    for (const id of ['sel-type', 'sel-x', 'sel-y', 'sel-yaw', 'sel-length', 'sel-width'])
      $(id).oninput = () => this.applySelectionFields();
    $('obs-add').onclick = () => this.addObstacle(false);
    $('obs-add-moving').onclick = () => this.addObstacle(true);
    $('obs-delete').onclick = () => this.deleteSelected();
    $('gen-random').onclick = () => this.randomObstacles();
    window.addEventListener('keydown', (e) => {
      // Never while a form control has the focus: Backspace in a list or a field is that control's.
      if (!this.operator || inFormControl(e.target) || inFormControl(document.activeElement)) return;
      if (e.key === 'Delete' || e.key === 'Backspace') this.deleteSelected();
    });
    this.yard.onEdit = () => this.markDirty();
    this.yard.onSelect = (s) => this.fillSelection(s);
    this.yard.onSlotClick = (id) => {
      if (!this.scene || !this.operator) return;
      this.scene.target_slot = id;
      this.yard.invalidate();
      this.markDirty();
    };

    $('plan-btn').onclick = () => {
      if (this.fieldsValid('plan-error', ['budget', 'alternatives'])) void this.guarded('plan-error', async () => void (await this.planNow()));
    };
    $('plan-cancel').onclick = () => void this.cancelPlan();
    $('plan-list-refresh').onclick = () => void this.refreshPlans();
    $('plan-list').onchange = () => {
      const id = ($('plan-list') as HTMLSelectElement).value;
      if (id) void this.selectPlan(id);
    };
    $('run-start').onclick = () => void this.guarded('run-error', () => this.startRun());
    $('run-stop').onclick = () => void this.guarded('run-error', () => this.stopRun());
    $('run-resume').onclick = () => void this.guarded('run-error', () => this.resume());
    $('history-refresh').onclick = () => void this.refreshHistory();
    $('replay-play').onclick = () => this.playReplay();
    $('replay-close').onclick = () => this.closeReplay();
    $('history-filter').onchange = () => this.filterHistory();
    $('replay-pos').oninput = () => this.showReplayAt(parseFloat(($('replay-pos') as HTMLInputElement).value));
  }
}

/** Who or what latched the e-stop, in words. */
function latchSource(l: EmergencyStopLatch) {
  if (l.source === 'api') return l.by ? `pressed by ${l.by}` : 'pressed';
  return ({ fault: 'truck feedback fault', bus: 'the truck reported a fault', control_loop: 'control fault' } as Record<string, string>)[l.source ?? ''] ?? 'fault';
}

function h(tag: string, text: string) {
  const e = document.createElement(tag);
  e.textContent = text;
  return e;
}
function polyCenter(p: { x: number; y: number }[]) {
  return { x: p.reduce((a, q) => a + q.x, 0) / p.length, y: p.reduce((a, q) => a + q.y, 0) / p.length };
}
/** The 5.1 figures of a run that drove to its end: each criterion's value against its limit
 *  (a missed one marked), and IAE_lat. */
function metricsList(m: RunMetrics) {
  const dl = document.createElement('dl');
  const symbols: Record<string, string> = { ef_lat_m: 'ef_lat', ef_beta_deg: 'ef_β', ef_delta_deg: 'ef_δ', mo_lat_m: 'MO_lat', mae_lat_m: 'MAE_lat' };
  for (const c of criteriaChecks(m)) {
    const dd = h('dd', `${c.text.slice(c.words.length + 1)}${c.met ? '' : ' - missed'}`);
    dd.dataset.criterion = c.key;
    dd.dataset.met = String(c.met);
    if (!c.met) dd.className = 'missed';
    dl.append(h('dt', `${c.words} (${symbols[c.key]})`), dd);
  }
  dl.append(h('dt', 'integral of the distance from the path (IAE_lat)'), h('dd', `${Number(m.iae_lat).toFixed(3)} m s`));
  return dl;
}
function planWords(status: string) {
  return ({ succeeded: 'Plan ready', failed: 'No plan', cancelled: 'Planning cancelled', queued: 'waiting for a planner', running: 'planning...' } as Record<string, string>)[status] ?? status;
}
const PLANNER_NAMES: Record<string, string> = { clrrt: 'CL-RRT', iam: 'IAM', cascade: 'cascade', direct: 'direct' };
function plannerName(p: string | null | undefined) {
  return p ? PLANNER_NAMES[p] ?? p : '-';
}
const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));

const app = new App();

// For the end-to-end tests and the responsiveness benchmark: state to assert on, and hooks that
// a test cannot reach through the UI (a synthetic search tree; dropping the socket).
(window as any).__hmi = {
  app,
  get state() {
    return {
      role: app.role,
      sceneId: app.sceneId,
      sceneDirty: app.sceneDirty,
      obstacles: (app.scene?.static_obstacles?.length ?? 0) + (app.scene?.dynamic_obstacles?.length ?? 0),
      liveObjects: app.yard.liveObjects.map((o) => o.id),
      initial: app.scene?.initial ?? null,
      targetSlot: app.scene?.target_slot ?? null,
      planId: app.plan?.id ?? null,
      planStatus: app.plan?.status ?? null,
      planOutcome: app.plan?.outcome ?? null,
      maneuversDrawn: app.yard.plan?.maneuvers.length ?? 0,
      alternatives: app.alternatives.map((a) => a.entry.id),
      alternativesDrawn: app.yard.alternatives.map((a) => a.id),
      selectedAlternative: app.yard.selectedAlternative,
      obstacleLabels: { drawn: app.yard.labelsDrawn, skipped: app.yard.labelsSkipped, boxes: app.yard.labelBoxes },
      startGhost: app.yard.startIsGhost,
      treeEdgesDrawn: app.yard.tree?.length ?? 0,
      runId: app.run?.id ?? null,
      runStatus: app.run?.status ?? null,
      runActive: app.runActive,
      runState: app.runState,
      estopLatched: !!app.estop?.latched,
      stale: app.stale,
      telemetryAgeMs: app.telemetryAgeMs,
      replanAction: app.replan?.action ?? null,
      telemetryCount: app.telemetryCount,
      runTelemetry: app.runTelemetry,
      plotted: app.plots.count,
      plotTicks: app.plots.ticks,
      lastState: app.lastState,
      link: app.link.kind,
      historyIds: app.history.map((r) => r.id),
      replaySamples: app.replay?.samples.length ?? 0,
      replaying: app.yard.replaying,
      replayAt: app.replay && app.replayAt ? { t: app.replayAt.t, x: app.replayAt.x_trailer, y: app.replayAt.y_trailer } : null,
      drawnTruck: app.yard.live ? { x: app.yard.live.x_trailer, y: app.yard.live.y_trailer, t: app.yard.live.t } : null,
      trailPoints: app.yard.trailLength,
      liveObjectsDrawn: app.yard.replaying ? 0 : app.yard.liveObjects.length,
      fps: app.yard.fps,
      frames: app.yard.frames,
      lastDrawMs: app.yard.lastDrawMs,
    };
  },
  test: {
    setTree: (edges: TreeEdge[]) => app.yard.setTree(edges),
    benchmark: (on: boolean) => (app.yard.benchmark = on),
    dropSocket: () => app.telemetry?.dropForTest(),
    view: () => app.yard.viewState(),
    toScreen: (x: number, y: number) => app.yard.toScreen({ x, y }),
  },
};
