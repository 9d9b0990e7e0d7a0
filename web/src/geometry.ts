// Vehicle and scene geometry of chapter 3, for drawing: footprints from P = [beta, delta, x, y].
import type { Box, Footprint, ObstacleType, Point, Scenario, Slot, TrailerState, Vehicle } from './types';

/** Table 5.1 vehicle (core/dockpilot/model/VehicleParams.hpp defaults). */
export const DEFAULT_VEHICLE: Vehicle = {
  L1: 9.0,
  L2: 3.6,
  H: 0.6,
  alpha_max: 0.68,
  alpha_rate_max: 0.5999,
  gamma_max: 0.7854,
  truck: { length: 6.0, width: 2.55, rear_overhang: 1.0 },
  trailer: { length: 13.6, width: 2.55, rear_overhang: 3.1 },
};

/** Safety-zone margins [m] (core/dockpilot/scene/Scenario.hpp SafetyZones defaults). */
export const DEFAULT_ZONES: Record<ObstacleType, number> = {
  pedestrian: 1.5,
  bicycle: 1.2,
  car: 0.8,
  truck: 0.5,
  generic: 0.3,
};

/** Scene vehicle = daemon vehicle with the scene's overrides. */
export function sceneVehicle(base: Vehicle, s: Scenario | null): Vehicle {
  const o = s?.vehicle;
  if (!o) return base;
  return {
    ...base,
    ...o,
    truck: { ...base.truck, ...(o.truck ?? {}) },
    trailer: { ...base.trailer, ...(o.trailer ?? {}) },
  } as Vehicle;
}

export function zoneMargin(s: Scenario | null, t: ObstacleType): number {
  return s?.safety_zones?.[t] ?? DEFAULT_ZONES[t];
}

/** Truck rear axle from the trailer axle: hitch = trailer axle + L1 e(delta); (3.1) H > 0 ahead. */
export function truckAxle(p: TrailerState, v: Vehicle): Point {
  const hx = p.x + v.L1 * Math.cos(p.delta);
  const hy = p.y + v.L1 * Math.sin(p.delta);
  return { x: hx - v.H * Math.cos(p.beta), y: hy - v.H * Math.sin(p.beta) };
}

/** Body rectangle corners (CCW) of a footprint whose rear axle is at (x, y) with heading yaw. */
export function bodyCorners(x: number, y: number, yaw: number, f: Footprint): Point[] {
  const c = Math.cos(yaw),
    s = Math.sin(yaw);
  const r = -f.rear_overhang,
    fr = f.length - f.rear_overhang,
    w = f.width / 2;
  return [
    [r, -w],
    [fr, -w],
    [fr, w],
    [r, w],
  ].map(([a, b]) => ({ x: x + c * a - s * b, y: y + s * a + c * b }));
}

export function boxCorners(b: Box): Point[] {
  const c = Math.cos(b.yaw),
    s = Math.sin(b.yaw);
  const l = b.length / 2,
    w = b.width / 2;
  return [
    [-l, -w],
    [l, -w],
    [l, w],
    [-l, w],
  ].map(([a, d]) => ({ x: b.x + c * a - s * d, y: b.y + s * a + c * d }));
}

/** Slot rectangle: width across, depth along the heading, closed edge back_offset behind. */
export function slotCorners(sl: Slot): Point[] {
  const back = sl.back_offset ?? 3.6;
  const len = sl.depth;
  const cx = sl.pose.x + Math.cos(sl.pose.yaw) * (len / 2 - back);
  const cy = sl.pose.y + Math.sin(sl.pose.yaw) * (len / 2 - back);
  return boxCorners({ x: cx, y: cy, yaw: sl.pose.yaw, length: len, width: sl.width });
}

export function centroid(pts: Point[]): Point {
  let x = 0,
    y = 0;
  for (const p of pts) {
    x += p.x;
    y += p.y;
  }
  return { x: x / pts.length, y: y / pts.length };
}

export function pointInPolygon(p: Point, poly: Point[]): boolean {
  let inside = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const a = poly[i],
      b = poly[j];
    if (a.y > p.y !== b.y > p.y && p.x < ((b.x - a.x) * (p.y - a.y)) / (b.y - a.y) + a.x)
      inside = !inside;
  }
  return inside;
}

export function wrapAngle(a: number): number {
  while (a > Math.PI) a -= 2 * Math.PI;
  while (a < -Math.PI) a += 2 * Math.PI;
  return a;
}

export const deg = (r: number) => (r * 180) / Math.PI;
export const rad = (d: number) => (d * Math.PI) / 180;

/** Occupancy cells (row 0 = lowest y), decoding cells_rle when needed; null without a grid. */
export function gridCells(s: Scenario): Uint8Array | null {
  const g = s.occupancy as any;
  if (!g || !('width' in g)) return null;
  const n = g.width * g.height;
  const out = new Uint8Array(n);
  if (Array.isArray(g.cells)) {
    for (let i = 0; i < n && i < g.cells.length; ++i) out[i] = g.cells[i] ? 1 : 0;
  } else if (Array.isArray(g.cells_rle)) {
    let k = 0,
      occ = 0;
    for (const run of g.cells_rle) {
      if (occ) out.fill(1, k, Math.min(n, k + run));
      k += run;
      occ ^= 1;
    }
  }
  return out;
}

/** Separating-axis test of two convex polygons (boxes, footprints). */
export function polygonsOverlap(a: Point[], b: Point[]): boolean {
  for (const poly of [a, b]) {
    for (let i = 0; i < poly.length; ++i) {
      const p = poly[i],
        q = poly[(i + 1) % poly.length];
      const nx = q.y - p.y,
        ny = p.x - q.x;
      let amin = Infinity,
        amax = -Infinity,
        bmin = Infinity,
        bmax = -Infinity;
      for (const r of a) {
        const d = nx * r.x + ny * r.y;
        amin = Math.min(amin, d);
        amax = Math.max(amax, d);
      }
      for (const r of b) {
        const d = nx * r.x + ny * r.y;
        bmin = Math.min(bmin, d);
        bmax = Math.max(bmax, d);
      }
      if (amax < bmin || bmax < amin) return false;
    }
  }
  return true;
}
