// The yard view: a Canvas 2D map of the scene (workspace, occupancy grid, slots, obstacles with
// their safety zones), the plan (forward and reverse maneuvers, swept paths, search tree) and the
// truck and trailer to scale at their live pose; pan and zoom with mouse, wheel, touch and pinch;
// and the scene editor's direct manipulation (drag / rotate obstacles and the start pose, choose
// the slot). The static picture is cached in an offscreen layer and redrawn only when the scene,
// the plan or the view change; each frame draws that layer plus the moving truck.
import {
  bodyCorners,
  boxCorners,
  centroid,
  DEFAULT_VEHICLE,
  gridCells,
  pointInPolygon,
  sceneVehicle,
  slotCorners,
  truckAxle,
  wrapAngle,
  zoneMargin,
} from './geometry';
import type {
  DynamicObstacle,
  Maneuver,
  PlanDoc,
  Point,
  Sample,
  Scenario,
  StaticObstacle,
  TreeEdge,
  Vehicle,
} from './types';

export const COLORS = {
  forward: '#1f6feb',
  reverse: '#e8590c',
  forwardSwept: 'rgba(31,111,235,0.13)',
  reverseSwept: 'rgba(232,89,12,0.13)',
  treeForward: 'rgba(40,140,90,0.45)',
  treeReverse: 'rgba(150,80,170,0.45)',
  /** One colour per alternative plan (issue 15), by rank: the map and the table use the same. */
  alternatives: ['#0b7285', '#c2255c', '#5f3dc4', '#2b8a3e', '#e67700'],
  obstacle: {
    pedestrian: '#d6336c',
    bicycle: '#ae3ec9',
    car: '#1971c2',
    truck: '#495057',
    generic: '#868e96',
  } as Record<string, string>,
};

export type Selection =
  | { kind: 'static'; index: number }
  | { kind: 'dynamic'; index: number }
  | { kind: 'start' }
  | null;

type Drag =
  | { mode: 'pan'; sx: number; sy: number; cx: number; cy: number }
  | { mode: 'move'; sel: Selection; start: Point; orig: any }
  | { mode: 'rotate'; sel: Selection; center: Point; a0: number; orig: any }
  | { mode: 'truck-heading' }
  | { mode: 'rig-heading' };

const clone = <T>(x: T): T => JSON.parse(JSON.stringify(x));

export class Yard {
  readonly canvas: HTMLCanvasElement;
  private ctx: CanvasRenderingContext2D;
  private layer: HTMLCanvasElement;
  private lctx: CanvasRenderingContext2D;
  private grid: HTMLCanvasElement | null = null;

  scene: Scenario | null = null;
  baseVehicle: Vehicle = DEFAULT_VEHICLE;
  plan: PlanDoc | null = null;
  tree: TreeEdge[] | null = null;
  showTree = true;
  showSwept = true;
  editable = false;
  live: Sample | null = null;
  /** Moving objects pushed to the daemon (POST /api/v1/dynamic-objects), drawn, not editable. */
  liveObjects: DynamicObstacle[] = [];
  /** The scene's start is drawn as a ghost: it differs from the live truck (startDiffers). */
  startIsGhost = false;
  activeManeuver = -1;
  selection: Selection = null;
  /** Redraw everything on every frame (the responsiveness benchmark's worst case). */
  benchmark = false;

  onEdit: () => void = () => {};
  onSelect: (s: Selection) => void = () => {};
  onSlotClick: (id: string) => void = () => {};

  private cx = 0;
  private cy = 0;
  private scale = 8; // px per m
  private W = 0;
  private H = 0;
  private dpr = 1;
  private staticDirty = true;
  private frameDirty = true;
  private drag: Drag | null = null;
  private userMoved = false;
  private pointers = new Map<number, Point>();
  private pinch: { d0: number; s0: number } | null = null;
  private trail: Point[] = [];
  private planPaths: { swept: Path2D; truck: Path2D; trailer: Path2D; dir: string }[] = [];
  private treePath: { f: Path2D; r: Path2D } | null = null;
  private treeBitmap: { canvas: HTMLCanvasElement; ppm: number } | null = null;

  // Frame statistics for the FPS read-out and the benchmark.
  frames = 0;
  private fpsT0 = performance.now();
  private fpsN = 0;
  fps = 0;
  lastDrawMs = 0;

  constructor(canvas: HTMLCanvasElement) {
    this.canvas = canvas;
    // Two stacked canvases: the static picture (opaque, redrawn only on change) under a
    // transparent one for the moving parts. The compositor overlays them, so a frame never copies
    // the static picture (a canvas-to-canvas drawImage costs tens of ms in software rendering).
    this.ctx = canvas.getContext('2d')!;
    this.layer = document.createElement('canvas');
    this.layer.className = 'yard-static';
    this.layer.setAttribute('aria-hidden', 'true');
    canvas.parentElement!.insertBefore(this.layer, canvas);
    this.lctx = this.layer.getContext('2d', { alpha: false })!;
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
    canvas.addEventListener('pointerdown', (e) => this.pointerDown(e));
    canvas.addEventListener('pointermove', (e) => this.pointerMove(e));
    canvas.addEventListener('pointerup', (e) => this.pointerUp(e));
    canvas.addEventListener('pointercancel', (e) => this.pointerUp(e));
    canvas.addEventListener('wheel', (e) => this.wheel(e), { passive: false });
    const loop = () => {
      this.frame();
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  get vehicle(): Vehicle {
    return sceneVehicle(this.plan?.vehicle ?? this.baseVehicle, this.scene);
  }

  /** After showTree / showSwept changed. */
  layersChanged() {
    this.treeBitmap = null;
    this.invalidate();
  }

  invalidate() {
    this.staticDirty = true;
    this.frameDirty = true;
  }

  setScene(s: Scenario | null, fit = true) {
    this.scene = s;
    this.grid = null;
    this.treeBitmap = null;
    if (s) this.buildGrid(s);
    if (fit) this.fit();
    this.invalidate();
  }
  /** The alternatives of one request (issue 15), each in its colour; the selected one bold, the
   *  others thin. The selected one is also the plan (setPlan) with its maneuvers and swept area. */
  alternatives: { id: string; rank: number; plan: PlanDoc; path: Path2D; mid: Point }[] = [];
  selectedAlternative: string | null = null;
  /** Obstacle labels drawn / left out for overlapping another label (the e2e test reads them). */
  labelsDrawn = 0;
  labelsSkipped = 0;
  labelBoxes: { x0: number; x1: number; y0: number; y1: number }[] = [];
  setAlternatives(list: { id: string; rank: number; plan: PlanDoc }[], selected: string | null) {
    const placed: Point[] = [];
    this.alternatives = list.map((a) => {
      const path = new Path2D();
      let first = true;
      const pts: Point[] = [];
      for (const m of a.plan.maneuvers)
        for (const q of m.samples) {
          first ? path.moveTo(q.x_truck, q.y_truck) : path.lineTo(q.x_truck, q.y_truck);
          first = false;
          pts.push({ x: q.x_truck, y: q.y_truck });
        }
      // The number where this path is farthest from the others' paths, and at least 3 m from
      // the numbers already placed (similar paths share most of their way), away from both ends.
      let mid = pts[Math.floor(pts.length / 2)] ?? { x: 0, y: 0 };
      let best = -Infinity;
      // Not where the truck stands at the start nor in the slot: from 35 % to 90 % of the way.
      for (let i = Math.floor(pts.length * 0.35); i < Math.floor(pts.length * 0.9); i += Math.max(1, Math.floor(pts.length / 60))) {
        let d = 1e9;
        for (const b of list)
          if (b.id !== a.id)
            for (const m of b.plan.maneuvers)
              for (let k = 0; k < m.samples.length; k += 4) d = Math.min(d, Math.hypot(m.samples[k].x_truck - pts[i].x, m.samples[k].y_truck - pts[i].y));
        const free = Math.min(3, ...placed.map((q) => Math.hypot(q.x - pts[i].x, q.y - pts[i].y)));
        const score = free * 100 + Math.min(d, 5);
        if (score > best) {
          best = score;
          mid = pts[i];
        }
      }
      placed.push(mid);
      return { id: a.id, rank: a.rank, plan: a.plan, path, mid };
    });
    this.selectedAlternative = selected;
    this.invalidate();
  }
  alternativeColor(rank: number) {
    return COLORS.alternatives[(rank - 1) % COLORS.alternatives.length];
  }

  setPlan(p: PlanDoc | null) {
    this.plan = p;
    this.treeBitmap = null;
    this.buildPlanPaths();
    this.invalidate();
  }
  setTree(edges: TreeEdge[] | null) {
    this.tree = edges;
    this.treePath = null;
    this.treeBitmap = null;
    if (edges) {
      const f = new Path2D(),
        r = new Path2D();
      for (const e of edges) {
        const p = e.direction === 'reverse' ? r : f;
        e.truck.forEach(([x, y], i) => (i ? p.lineTo(x, y) : p.moveTo(x, y)));
      }
      this.treePath = { f, r };
    }
    this.invalidate();
  }
  setLive(s: Sample | null, maneuver = -1) {
    this.live = s;
    this.activeManeuver = maneuver;
    if (s) {
      const last = this.trail[this.trail.length - 1];
      if (!last || Math.hypot(last.x - s.x_trailer, last.y - s.y_trailer) > 0.1)
        this.trail.push({ x: s.x_trailer, y: s.y_trailer });
      if (this.trail.length > 5000) this.trail.splice(0, 1000);
    }
    this.frameDirty = true;
  }
  get trailLength() {
    return this.trail.length;
  }
  clearTrail() {
    if (this.replaying) return; // the replay's trace is the stored run's, set by setReplay
    this.trail = [];
    this.frameDirty = true;
  }
  /** Replay (issue 15): the truck at the slider's sample and the trace the stored run drove up to
   *  it, nothing live (no live truck, no pushed moving objects). null ends the replay; the live
   *  truck comes back with the next telemetry message. */
  replaying = false;
  setReplay(s: Sample | null, trail: Point[] = []) {
    const was = this.replaying;
    this.replaying = !!s;
    this.live = s;
    this.activeManeuver = s ? s.maneuver : -1;
    this.trail = trail;
    if (was !== this.replaying) this.invalidate();
    this.frameDirty = true;
  }

  fit() {
    const ws = this.scene?.workspace;
    if (!ws || !this.W) return;
    this.userMoved = false;
    this.cx = (ws.x_min + ws.x_max) / 2;
    this.cy = (ws.y_min + ws.y_max) / 2;
    const sx = this.W / (ws.x_max - ws.x_min + 4),
      sy = this.H / (ws.y_max - ws.y_min + 4);
    this.scale = Math.max(0.5, Math.min(sx, sy));
    this.invalidate();
  }
  /** Centre of the visible area [m], where new obstacles are placed. */
  viewCenter(): Point {
    return { x: this.cx, y: this.cy };
  }
  toScreen(p: Point): Point {
    return { x: (p.x - this.cx) * this.scale + this.W / 2, y: this.H / 2 - (p.y - this.cy) * this.scale };
  }
  toWorld(sx: number, sy: number): Point {
    return { x: (sx - this.W / 2) / this.scale + this.cx, y: (this.H / 2 - sy) / this.scale + this.cy };
  }
  viewState() {
    return { cx: this.cx, cy: this.cy, scale: this.scale };
  }

  private resize() {
    const r = this.canvas.getBoundingClientRect();
    this.dpr = window.devicePixelRatio || 1;
    this.W = Math.max(1, r.width);
    this.H = Math.max(1, r.height);
    for (const c of [this.canvas, this.layer]) {
      c.width = Math.round(this.W * this.dpr);
      c.height = Math.round(this.H * this.dpr);
    }
    // Until the user pans or zooms, the workspace stays fitted to the window (rotating a tablet).
    if (this.scene && !this.userMoved) this.fit();
    this.invalidate();
  }

  private buildGrid(s: Scenario) {
    const g = s.occupancy as any;
    const cells = gridCells(s);
    if (!cells) return;
    const c = document.createElement('canvas');
    c.width = g.width;
    c.height = g.height;
    const cx = c.getContext('2d')!;
    const img = cx.createImageData(g.width, g.height);
    for (let i = 0; i < cells.length; ++i) {
      if (!cells[i]) continue;
      img.data[i * 4] = 73;
      img.data[i * 4 + 1] = 80;
      img.data[i * 4 + 2] = 87;
      img.data[i * 4 + 3] = 210;
    }
    cx.putImageData(img, 0, 0);
    this.grid = c;
  }

  private buildPlanPaths() {
    this.planPaths = [];
    if (!this.plan) return;
    const v = this.vehicle;
    for (const m of this.plan.maneuvers) {
      const swept = new Path2D(),
        truck = new Path2D(),
        trailer = new Path2D();
      let lastS = -1e9;
      m.samples.forEach((q, i) => {
        i ? truck.lineTo(q.x_truck, q.y_truck) : truck.moveTo(q.x_truck, q.y_truck);
        i ? trailer.lineTo(q.x_trailer, q.y_trailer) : trailer.moveTo(q.x_trailer, q.y_trailer);
        if (q.s - lastS >= 0.4 || i === m.samples.length - 1) {
          lastS = q.s;
          for (const poly of [
            bodyCorners(q.x_truck, q.y_truck, q.beta, v.truck),
            bodyCorners(q.x_trailer, q.y_trailer, q.delta, v.trailer),
          ])
            addPoly(swept, poly);
        }
      });
      this.planPaths.push({ swept, truck, trailer, dir: m.direction });
    }
  }

  // ---- drawing ----------------------------------------------------------------------------

  private worldTransform(c: CanvasRenderingContext2D) {
    const k = this.scale * this.dpr;
    c.setTransform(k, 0, 0, -k, (this.W / 2 - this.cx * this.scale) * this.dpr, (this.H / 2 + this.cy * this.scale) * this.dpr);
  }
  private screenTransform(c: CanvasRenderingContext2D) {
    c.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
  }
  private px(n: number) {
    return n / this.scale;
  }

  private frame() {
    const now = performance.now();
    this.fpsN++;
    if (now - this.fpsT0 >= 1000) {
      this.fps = (this.fpsN * 1000) / (now - this.fpsT0);
      this.fpsN = 0;
      this.fpsT0 = now;
    }
    if (this.benchmark) this.invalidate();
    if (!this.frameDirty) return;
    const t0 = performance.now();
    if (this.staticDirty) {
      this.drawStatic(this.lctx);
      this.staticDirty = false;
    }
    const c = this.ctx;
    c.setTransform(1, 0, 0, 1, 0, 0);
    c.clearRect(0, 0, this.canvas.width, this.canvas.height);
    this.drawDynamic(c);
    this.frameDirty = false;
    this.frames++;
    this.lastDrawMs = performance.now() - t0;
  }

  private drawStatic(c: CanvasRenderingContext2D) {
    c.setTransform(1, 0, 0, 1, 0, 0);
    c.fillStyle = '#eef1f4';
    c.fillRect(0, 0, this.layer.width, this.layer.height);
    const s = this.scene;
    if (!s) return;
    this.worldTransform(c);
    const ws = s.workspace;
    c.fillStyle = '#ffffff';
    c.fillRect(ws.x_min, ws.y_min, ws.x_max - ws.x_min, ws.y_max - ws.y_min);
    this.drawGridLines(c);
    if (this.grid) {
      const g = s.occupancy as any;
      c.imageSmoothingEnabled = false;
      c.drawImage(this.grid, g.origin.x, g.origin.y, g.width * g.resolution, g.height * g.resolution);
    }
    c.strokeStyle = '#343a40';
    c.lineWidth = this.px(2);
    c.strokeRect(ws.x_min, ws.y_min, ws.x_max - ws.x_min, ws.y_max - ws.y_min);

    for (const sl of s.slots) {
      const target = sl.id === s.target_slot;
      const poly = slotCorners(sl);
      c.beginPath();
      polyPath(c, poly);
      c.fillStyle = target ? 'rgba(47,158,68,0.18)' : 'rgba(134,142,150,0.08)';
      c.fill();
      c.setLineDash(target ? [] : [this.px(6), this.px(4)]);
      c.strokeStyle = target ? '#2f9e44' : '#868e96';
      c.lineWidth = this.px(target ? 2.5 : 1.2);
      c.stroke();
      c.setLineDash([]);
      // Closed (dock) edge drawn thick.
      c.beginPath();
      c.moveTo(poly[0].x, poly[0].y);
      c.lineTo(poly[3].x, poly[3].y);
      c.lineWidth = this.px(4);
      c.stroke();
    }

    const obstacles: { o: StaticObstacle; poly: Point[]; dyn: boolean }[] = [];
    (s.static_obstacles ?? []).forEach((o) => obstacles.push({ o, poly: obstaclePoly(o), dyn: false }));
    (s.dynamic_obstacles ?? []).forEach((o) => obstacles.push({ o, poly: dynamicPoly(o), dyn: true }));
    if (!this.replaying) this.liveObjects.forEach((o) => obstacles.push({ o, poly: dynamicPoly(o), dyn: true }));
    // Safety zones: the obstacle grown by its margin = the shape stroked with a round pen of
    // twice the margin (a Minkowski sum with a disc).
    for (const { o, poly, dyn } of obstacles) {
      const m = zoneMargin(s, o.type) + (dyn && !(o as DynamicObstacle).prediction?.length ? s.safety_zones?.unpredicted_extra ?? 1.0 : 0);
      c.beginPath();
      polyPath(c, poly);
      c.lineJoin = 'round';
      c.lineWidth = 2 * m;
      c.strokeStyle = hexAlpha(COLORS.obstacle[o.type], 0.16);
      c.stroke();
      c.fillStyle = hexAlpha(COLORS.obstacle[o.type], 0.16);
      c.fill();
    }
    for (const { o, poly, dyn } of obstacles) {
      c.beginPath();
      polyPath(c, poly);
      c.fillStyle = hexAlpha(COLORS.obstacle[o.type], dyn ? 0.55 : 0.8);
      c.fill();
      c.lineWidth = this.px(1);
      c.strokeStyle = '#212529';
      c.stroke();
      if (dyn) {
        const d = o as DynamicObstacle;
        if (d.prediction?.length) {
          c.beginPath();
          d.prediction.forEach((q, i) => (i ? c.lineTo(q.x, q.y) : c.moveTo(q.x, q.y)));
          c.setLineDash([this.px(4), this.px(4)]);
          c.strokeStyle = COLORS.obstacle[o.type];
          c.lineWidth = this.px(1.5);
          c.stroke();
          c.setLineDash([]);
        }
      }
    }

    if ((this.showTree && this.treePath) || (this.showSwept && this.planPaths.length)) this.drawBitmapLayer(c);
    c.lineCap = 'round';
    // Alternatives: the others thin in their colours, the selected one bold under its maneuvers.
    for (const a of this.alternatives) {
      const sel = a.id === this.selectedAlternative;
      c.strokeStyle = this.alternativeColor(a.rank);
      c.globalAlpha = sel ? 0.55 : 0.9;
      c.lineWidth = this.px(sel ? 9 : 2);
      c.stroke(a.path);
    }
    c.globalAlpha = 1;
    for (const p of this.planPaths) {
      const col = p.dir === 'reverse' ? COLORS.reverse : COLORS.forward;
      c.strokeStyle = col;
      c.lineWidth = this.px(2.5);
      c.stroke(p.truck);
      c.setLineDash([this.px(5), this.px(4)]);
      c.lineWidth = this.px(1.5);
      c.stroke(p.trailer);
      c.setLineDash([]);
    }

    // Labels in screen space (text must not be mirrored by the world transform).
    this.screenTransform(c);
    c.font = '12px system-ui, sans-serif';
    c.fillStyle = '#212529';
    c.textAlign = 'center';
    for (const sl of s.slots) {
      const p = this.toScreen(sl.pose);
      c.fillText(sl.id + (sl.id === s.target_slot ? ' (target)' : ''), p.x, p.y);
    }
    // Obstacle names where they fit: a label that would overlap one already drawn (a slot's, or
    // another obstacle's) is left out rather than written over it.
    if (this.scale > 4) {
      const taken: { x0: number; x1: number; y0: number; y1: number }[] = s.slots.map((sl) => {
        const p = this.toScreen(sl.pose);
        const w = c.measureText(sl.id + (sl.id === s.target_slot ? ' (target)' : '')).width;
        return { x0: p.x - w / 2, x1: p.x + w / 2, y0: p.y - 12, y1: p.y + 3 };
      });
      this.labelsDrawn = 0;
      this.labelsSkipped = 0;
      this.labelBoxes = taken;
      for (const { o, poly } of obstacles) {
        const p = this.toScreen(centroid(poly));
        // The id in words ("parked trailer D2", not "parked_trailer_D2").
        const name = o.id.replace(/_/g, ' ');
        const w = c.measureText(name).width;
        const r = { x0: p.x - w / 2 - 2, x1: p.x + w / 2 + 2, y0: p.y - 17, y1: p.y - 1 };
        if (taken.some((t) => r.x0 < t.x1 && t.x0 < r.x1 && r.y0 < t.y1 && t.y0 < r.y1)) {
          this.labelsSkipped++;
          continue;
        }
        taken.push(r);
        this.labelsDrawn++;
        c.fillText(name, p.x, p.y - 4);
      }
    }

    this.drawScaleBar(c);
  }

  /** The swept areas and the search tree from a bitmap of the workspace, rasterised again only
   *  when their content changes or the zoom moved by more than 1.5x from the bitmap's resolution:
   *  thousands of antialiased tree edges and hundreds of overlapping footprints cost far more to
   *  rasterise than one image to place, and panning does not change the zoom. */
  private drawBitmapLayer(c: CanvasRenderingContext2D) {
    const ws = this.scene!.workspace;
    const w = ws.x_max - ws.x_min,
      h = ws.y_max - ws.y_min;
    const want = Math.min(this.scale * this.dpr, 4096 / w, 4096 / h);
    let b = this.treeBitmap;
    if (!b || b.ppm < want / 1.5 || b.ppm > want * 1.5) {
      const canvas = b?.canvas ?? document.createElement('canvas');
      canvas.width = Math.ceil(w * want);
      canvas.height = Math.ceil(h * want);
      const t = canvas.getContext('2d')!;
      t.setTransform(want, 0, 0, -want, -ws.x_min * want, ws.y_max * want);
      t.clearRect(ws.x_min, ws.y_min, w, h);
      if (this.showSwept)
        for (const p of this.planPaths) {
          t.fillStyle = p.dir === 'reverse' ? COLORS.reverseSwept : COLORS.forwardSwept;
          t.fill(p.swept, 'nonzero');
        }
      if (this.showTree && this.treePath) {
        t.lineWidth = 1 / want;
        t.strokeStyle = COLORS.treeForward;
        t.stroke(this.treePath.f);
        t.strokeStyle = COLORS.treeReverse;
        t.stroke(this.treePath.r);
      }
      b = this.treeBitmap = { canvas, ppm: want };
    }
    const tl = this.toScreen({ x: ws.x_min, y: ws.y_max });
    c.save();
    this.screenTransform(c);
    c.imageSmoothingEnabled = true;
    c.drawImage(b.canvas, tl.x, tl.y, w * this.scale, h * this.scale);
    c.restore();
  }

  private drawGridLines(c: CanvasRenderingContext2D) {
    const ws = this.scene!.workspace;
    const step = this.scale > 6 ? 5 : this.scale > 2 ? 10 : 50;
    c.beginPath();
    for (let x = Math.ceil(ws.x_min / step) * step; x <= ws.x_max; x += step) {
      c.moveTo(x, ws.y_min);
      c.lineTo(x, ws.y_max);
    }
    for (let y = Math.ceil(ws.y_min / step) * step; y <= ws.y_max; y += step) {
      c.moveTo(ws.x_min, y);
      c.lineTo(ws.x_max, y);
    }
    c.strokeStyle = '#e9ecef';
    c.lineWidth = this.px(1);
    c.stroke();
  }

  private drawScaleBar(c: CanvasRenderingContext2D) {
    const m = [1, 2, 5, 10, 20, 50, 100].find((v) => v * this.scale > 60) ?? 100;
    const x = 12,
      y = this.H - 14;
    c.strokeStyle = '#212529';
    c.lineWidth = 2;
    c.beginPath();
    c.moveTo(x, y);
    c.lineTo(x + m * this.scale, y);
    c.stroke();
    c.textAlign = 'left';
    c.fillText(`${m} m`, x, y - 5);
  }

  private drawRig(c: CanvasRenderingContext2D, xt: number, yt: number, beta: number, xr: number, yr: number, delta: number, style: 'live' | 'start' | 'ghost') {
    const v = this.vehicle;
    const truck = bodyCorners(xt, yt, beta, v.truck);
    const trailer = bodyCorners(xr, yr, delta, v.trailer);
    const fill = style === 'live' ? 'rgba(250,176,5,0.85)' : style === 'start' ? 'rgba(255,212,59,0.45)' : 'rgba(173,181,189,0.3)';
    for (const poly of [trailer, truck]) {
      c.beginPath();
      polyPath(c, poly);
      c.fillStyle = fill;
      c.fill();
      c.strokeStyle = '#212529';
      c.lineWidth = this.px(style === 'live' ? 1.5 : 1);
      c.setLineDash(style === 'start' ? [this.px(4), this.px(3)] : []);
      c.stroke();
    }
    c.setLineDash([]);
    // Cab marker (front of the truck) and the hitch.
    const hx = xr + v.L1 * Math.cos(delta),
      hy = yr + v.L1 * Math.sin(delta);
    c.beginPath();
    c.moveTo(xr, yr);
    c.lineTo(hx, hy);
    c.lineTo(xt, yt);
    c.strokeStyle = '#212529';
    c.lineWidth = this.px(1.2);
    c.stroke();
    const fr = truck[1],
      fl = truck[2];
    c.beginPath();
    c.moveTo(fr.x, fr.y);
    c.lineTo(fl.x, fl.y);
    c.lineWidth = this.px(4);
    c.strokeStyle = '#c92a2a';
    c.stroke();
  }

  private drawDynamic(c: CanvasRenderingContext2D) {
    const s = this.scene;
    this.worldTransform(c);
    // Active maneuver highlighted over the drawn plan.
    if (this.activeManeuver >= 0 && this.plan?.maneuvers[this.activeManeuver]) {
      const m: Maneuver = this.plan.maneuvers[this.activeManeuver];
      c.beginPath();
      m.samples.forEach((q, i) => (i ? c.lineTo(q.x_truck, q.y_truck) : c.moveTo(q.x_truck, q.y_truck)));
      c.strokeStyle = m.direction === 'reverse' ? COLORS.reverse : COLORS.forward;
      c.globalAlpha = 0.45;
      c.lineWidth = this.px(9);
      c.stroke();
      c.globalAlpha = 1;
    }
    if (this.trail.length > 1) {
      c.beginPath();
      this.trail.forEach((p, i) => (i ? c.lineTo(p.x, p.y) : c.moveTo(p.x, p.y)));
      c.strokeStyle = '#212529';
      c.lineWidth = this.px(1.5);
      c.stroke();
    }
    // The scene's start where the live truck is not (issue 15): a grey ghost labelled "scene
    // start", so the two are never read as two trucks; where they match, the dashed start.
    this.startIsGhost = !!s && !!this.live && startDiffers(s.initial, this.live);
    if (s && (!this.live || this.editable || this.startIsGhost)) {
      const a = truckAxle(s.initial, this.vehicle);
      this.drawRig(c, a.x, a.y, s.initial.beta, s.initial.x, s.initial.y, s.initial.delta, this.startIsGhost ? 'ghost' : 'start');
      if (this.startIsGhost) {
        c.save();
        this.screenTransform(c);
        const p = this.toScreen({ x: s.initial.x, y: s.initial.y });
        c.font = '600 12px system-ui, sans-serif';
        c.textAlign = 'center';
        c.fillStyle = '#495057';
        c.fillText('scene start', p.x, p.y - 6);
        c.restore();
      }
    }
    if (this.live) {
      const q = this.live;
      this.drawRig(c, q.x_truck, q.y_truck, q.beta, q.x_trailer, q.y_trailer, q.delta, 'live');
    }
    if (this.editable && s) this.drawHandles(c);
    // The alternatives' numbers above everything (the truck stands on their common start).
    if (this.alternatives.length) {
      c.save();
      this.screenTransform(c);
      c.textAlign = 'center';
      c.textBaseline = 'middle';
      for (const a of this.alternatives) {
        const p = this.toScreen(a.mid);
        const sel = a.id === this.selectedAlternative;
        c.beginPath();
        c.arc(p.x, p.y, sel ? 11 : 9, 0, 2 * Math.PI);
        c.fillStyle = this.alternativeColor(a.rank);
        c.fill();
        c.strokeStyle = '#fff';
        c.lineWidth = 1.5;
        c.stroke();
        c.fillStyle = '#fff';
        c.font = `${sel ? 'bold ' : ''}12px system-ui, sans-serif`;
        c.fillText(String(a.rank), p.x, p.y);
      }
      c.restore();
    }
  }

  // ---- editor ------------------------------------------------------------------------------

  private handles(): { kind: 'rotate' | 'truck-heading' | 'rig-heading'; p: Point }[] {
    const s = this.scene;
    if (!s) return [];
    const out: { kind: 'rotate' | 'truck-heading' | 'rig-heading'; p: Point }[] = [];
    const v = this.vehicle;
    const sel = this.selection;
    if (sel?.kind === 'start') {
      const a = truckAxle(s.initial, v);
      const front = v.truck.length - v.truck.rear_overhang + this.px(18);
      out.push({ kind: 'truck-heading', p: { x: a.x + front * Math.cos(s.initial.beta), y: a.y + front * Math.sin(s.initial.beta) } });
      const back = v.trailer.rear_overhang + this.px(18);
      out.push({ kind: 'rig-heading', p: { x: s.initial.x - back * Math.cos(s.initial.delta), y: s.initial.y - back * Math.sin(s.initial.delta) } });
    } else if (sel) {
      const poly = this.selectedPoly();
      if (poly) {
        const c = centroid(poly);
        const yaw = this.selectedYaw();
        const r = Math.max(...poly.map((p) => Math.hypot(p.x - c.x, p.y - c.y))) + this.px(20);
        out.push({ kind: 'rotate', p: { x: c.x + r * Math.cos(yaw), y: c.y + r * Math.sin(yaw) } });
      }
    }
    return out;
  }

  private drawHandles(c: CanvasRenderingContext2D) {
    const poly = this.selection?.kind === 'start' ? null : this.selectedPoly();
    if (poly) {
      c.beginPath();
      polyPath(c, poly);
      c.strokeStyle = '#f03e3e';
      c.lineWidth = this.px(2.5);
      c.stroke();
    }
    for (const h of this.handles()) {
      c.beginPath();
      c.arc(h.p.x, h.p.y, this.px(7), 0, 2 * Math.PI);
      c.fillStyle = h.kind === 'truck-heading' ? '#c92a2a' : h.kind === 'rig-heading' ? '#1c7ed6' : '#f03e3e';
      c.fill();
      c.strokeStyle = '#fff';
      c.lineWidth = this.px(2);
      c.stroke();
    }
  }

  private selectedObstacle(): StaticObstacle | DynamicObstacle | null {
    const s = this.scene,
      sel = this.selection;
    if (!s || !sel || sel.kind === 'start') return null;
    return (sel.kind === 'static' ? s.static_obstacles : s.dynamic_obstacles)?.[sel.index] ?? null;
  }
  private selectedPoly(): Point[] | null {
    const o = this.selectedObstacle();
    if (!o) return null;
    return this.selection?.kind === 'dynamic' ? dynamicPoly(o as DynamicObstacle) : obstaclePoly(o);
  }
  private selectedYaw(): number {
    const o = this.selectedObstacle();
    if (!o) return 0;
    if (this.selection?.kind === 'dynamic') return (o as DynamicObstacle).pose.yaw + (o.box?.yaw ?? 0);
    return o.box?.yaw ?? 0;
  }

  select(sel: Selection) {
    this.selection = sel;
    this.frameDirty = true;
    this.onSelect(sel);
  }

  private hit(p: Point): Drag | 'slot' | null {
    const s = this.scene;
    if (!s) return null;
    if (this.editable) {
      for (const h of this.handles()) {
        if (Math.hypot(h.p.x - p.x, h.p.y - p.y) < this.px(12)) {
          if (h.kind === 'truck-heading') return { mode: 'truck-heading' };
          if (h.kind === 'rig-heading') return { mode: 'rig-heading' };
          const poly = this.selectedPoly()!;
          const c = centroid(poly);
          return { mode: 'rotate', sel: this.selection, center: c, a0: Math.atan2(p.y - c.y, p.x - c.x), orig: clone(this.selectedObstacle()) };
        }
      }
      const v = this.vehicle;
      const a = truckAxle(s.initial, v);
      if (pointInPolygon(p, bodyCorners(a.x, a.y, s.initial.beta, v.truck)) || pointInPolygon(p, bodyCorners(s.initial.x, s.initial.y, s.initial.delta, v.trailer))) {
        this.select({ kind: 'start' });
        return { mode: 'move', sel: { kind: 'start' }, start: p, orig: clone(s.initial) };
      }
      const dyn = s.dynamic_obstacles ?? [];
      for (let i = dyn.length - 1; i >= 0; --i)
        if (pointInPolygon(p, dynamicPoly(dyn[i]))) {
          this.select({ kind: 'dynamic', index: i });
          return { mode: 'move', sel: this.selection, start: p, orig: clone(dyn[i]) };
        }
      const st = s.static_obstacles ?? [];
      for (let i = st.length - 1; i >= 0; --i)
        if (pointInPolygon(p, obstaclePoly(st[i]))) {
          this.select({ kind: 'static', index: i });
          return { mode: 'move', sel: this.selection, start: p, orig: clone(st[i]) };
        }
      for (const sl of s.slots)
        if (pointInPolygon(p, slotCorners(sl))) {
          this.onSlotClick(sl.id);
          return 'slot';
        }
    }
    return null;
  }

  private pointerDown(e: PointerEvent) {
    this.canvas.setPointerCapture(e.pointerId);
    this.pointers.set(e.pointerId, { x: e.offsetX, y: e.offsetY });
    if (this.pointers.size === 2) {
      const [a, b] = [...this.pointers.values()];
      this.pinch = { d0: Math.hypot(a.x - b.x, a.y - b.y), s0: this.scale };
      this.drag = null;
      return;
    }
    const w = this.toWorld(e.offsetX, e.offsetY);
    const h = this.hit(w);
    if (h === 'slot') return;
    if (h) {
      this.drag = h;
      return;
    }
    if (this.editable && this.selection) this.select(null);
    this.drag = { mode: 'pan', sx: e.offsetX, sy: e.offsetY, cx: this.cx, cy: this.cy };
  }

  private pointerMove(e: PointerEvent) {
    if (!this.pointers.has(e.pointerId)) return;
    this.pointers.set(e.pointerId, { x: e.offsetX, y: e.offsetY });
    if (this.pinch && this.pointers.size === 2) {
      const [a, b] = [...this.pointers.values()];
      this.userMoved = true;
      this.scale = clampScale((this.pinch.s0 * Math.hypot(a.x - b.x, a.y - b.y)) / Math.max(1, this.pinch.d0));
      this.invalidate();
      return;
    }
    const d = this.drag;
    if (!d) return;
    const w = this.toWorld(e.offsetX, e.offsetY);
    const s = this.scene!;
    if (d.mode === 'pan') {
      this.userMoved = true;
      this.cx = d.cx - (e.offsetX - d.sx) / this.scale;
      this.cy = d.cy + (e.offsetY - d.sy) / this.scale;
      this.invalidate();
      return;
    }
    if (d.mode === 'truck-heading') {
      // The truck turns about the hitch; the trailer stays (hitch angle within its bound).
      const v = this.vehicle,
        p = s.initial;
      const hx = p.x + v.L1 * Math.cos(p.delta),
        hy = p.y + v.L1 * Math.sin(p.delta);
      const gamma = wrapAngle(Math.atan2(w.y - hy, w.x - hx) - p.delta);
      const g = Math.max(-v.gamma_max, Math.min(v.gamma_max, gamma));
      p.beta = p.delta + g;
    } else if (d.mode === 'rig-heading') {
      // The whole rig turns about the trailer axle; the hitch angle stays.
      const p = s.initial;
      const gamma = p.beta - p.delta;
      p.delta = Math.atan2(p.y - w.y, p.x - w.x);
      p.beta = p.delta + gamma;
    } else if (d.mode === 'move') {
      const dx = w.x - d.start.x,
        dy = w.y - d.start.y;
      if (d.sel?.kind === 'start') {
        s.initial.x = d.orig.x + dx;
        s.initial.y = d.orig.y + dy;
      } else {
        const o = this.selectedObstacle()!;
        Object.assign(o, translated(d.orig, dx, dy, d.sel?.kind === 'dynamic'));
      }
    } else if (d.mode === 'rotate') {
      const da = Math.atan2(w.y - d.center.y, w.x - d.center.x) - d.a0;
      const o = this.selectedObstacle()!;
      Object.assign(o, rotated(d.orig, d.center, da, d.sel?.kind === 'dynamic'));
    }
    this.invalidate();
    this.onEdit();
  }

  private pointerUp(e: PointerEvent) {
    this.pointers.delete(e.pointerId);
    if (this.pointers.size < 2) this.pinch = null;
    if (this.drag && this.drag.mode !== 'pan') this.onSelect(this.selection);
    this.drag = null;
  }

  private wheel(e: WheelEvent) {
    e.preventDefault();
    this.userMoved = true;
    const before = this.toWorld(e.offsetX, e.offsetY);
    this.scale = clampScale(this.scale * Math.exp(-e.deltaY * 0.0015));
    const after = this.toWorld(e.offsetX, e.offsetY);
    this.cx += before.x - after.x;
    this.cy += before.y - after.y;
    this.invalidate();
  }

  zoom(factor: number) {
    this.userMoved = true;
    this.scale = clampScale(this.scale * factor);
    this.invalidate();
  }
}

function clampScale(s: number) {
  return Math.max(0.3, Math.min(200, s));
}

function polyPath(c: CanvasRenderingContext2D, poly: Point[]) {
  poly.forEach((p, i) => (i ? c.lineTo(p.x, p.y) : c.moveTo(p.x, p.y)));
  c.closePath();
}
function addPoly(path: Path2D, poly: Point[]) {
  poly.forEach((p, i) => (i ? path.lineTo(p.x, p.y) : path.moveTo(p.x, p.y)));
  path.closePath();
}
function hexAlpha(hex: string, a: number) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${(n >> 16) & 255},${(n >> 8) & 255},${n & 255},${a})`;
}

export function obstaclePoly(o: StaticObstacle): Point[] {
  if (o.box) return boxCorners(o.box);
  return o.polygon ?? [];
}
/** A moving object's shape (given in its own frame) placed at its current pose. */
export function dynamicPoly(o: DynamicObstacle): Point[] {
  const local = obstaclePoly(o);
  const c = Math.cos(o.pose.yaw),
    s = Math.sin(o.pose.yaw);
  return local.map((p) => ({ x: o.pose.x + c * p.x - s * p.y, y: o.pose.y + s * p.x + c * p.y }));
}

function translated(o: any, dx: number, dy: number, dynamic: boolean) {
  const n = clone(o);
  if (dynamic) {
    n.pose.x += dx;
    n.pose.y += dy;
    for (const q of n.prediction ?? []) {
      q.x += dx;
      q.y += dy;
    }
  } else if (n.box) {
    n.box.x += dx;
    n.box.y += dy;
  } else {
    for (const p of n.polygon) {
      p.x += dx;
      p.y += dy;
    }
  }
  return n;
}

function rotated(o: any, c: Point, da: number, dynamic: boolean) {
  const n = clone(o);
  if (dynamic) {
    n.pose.yaw = wrapAngle(n.pose.yaw + da);
  } else if (n.box) {
    n.box.yaw = wrapAngle(n.box.yaw + da);
  } else {
    const cs = Math.cos(da),
      sn = Math.sin(da);
    n.polygon = n.polygon.map((p: Point) => ({
      x: c.x + cs * (p.x - c.x) - sn * (p.y - c.y),
      y: c.y + sn * (p.x - c.x) + cs * (p.y - c.y),
    }));
  }
  return n;
}

/** The scene's start and the live truck differ by more than 0.5 m or 3 degrees (trailer axle,
 *  headings): two places, not one truck. */
export function startDiffers(initial: { x: number; y: number; beta: number; delta: number }, live: { x_trailer: number; y_trailer: number; beta: number; delta: number }) {
  const d = Math.hypot(initial.x - live.x_trailer, initial.y - live.y_trailer);
  const da = Math.max(Math.abs(wrapAngle(initial.beta - live.beta)), Math.abs(wrapAngle(initial.delta - live.delta)));
  return d > 0.5 || da > (3 * Math.PI) / 180;
}
