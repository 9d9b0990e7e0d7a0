// Shapes of the daemon's documents (api/schemas). SI units, radians, world ENU, yaw CCW from +x.

export interface Pose {
  x: number;
  y: number;
  yaw: number;
}
export interface Point {
  x: number;
  y: number;
}
export interface Box extends Pose {
  length: number;
  width: number;
}
export type ObstacleType = 'pedestrian' | 'bicycle' | 'car' | 'truck' | 'generic';
export const OBSTACLE_TYPES: ObstacleType[] = ['pedestrian', 'bicycle', 'car', 'truck', 'generic'];

export interface StaticObstacle {
  id: string;
  type: ObstacleType;
  box?: Box;
  polygon?: Point[];
}
export interface DynamicObstacle extends StaticObstacle {
  pose: Pose;
  prediction?: { t: number; x: number; y: number; yaw: number }[];
}
export interface Slot {
  id: string;
  pose: Pose;
  width: number;
  depth: number;
  back_offset?: number;
  neighbours?: string[];
}
/** P = [beta, delta, x, y]: truck yaw, trailer yaw [rad], trailer axle centre [m]. */
export interface TrailerState {
  beta: number;
  delta: number;
  x: number;
  y: number;
}
export interface Footprint {
  length: number;
  width: number;
  rear_overhang: number;
}
export interface Vehicle {
  L1: number;
  L2: number;
  H: number;
  alpha_max: number;
  alpha_rate_max: number;
  gamma_max: number;
  truck: Footprint;
  trailer: Footprint;
}
export interface InlineGrid {
  origin: Point;
  resolution: number;
  width: number;
  height: number;
  cells?: number[];
  cells_rle?: number[];
}
export interface Scenario {
  format_version: 1;
  name: string;
  layout?: string;
  workspace: { x_min: number; y_min: number; x_max: number; y_max: number };
  vehicle?: Partial<Omit<Vehicle, 'truck' | 'trailer'>> & {
    truck?: Partial<Footprint>;
    trailer?: Partial<Footprint>;
  };
  safety_zones?: Partial<Record<ObstacleType | 'unpredicted_extra', number>>;
  occupancy?: InlineGrid | { image: string };
  static_obstacles?: StaticObstacle[];
  dynamic_obstacles?: DynamicObstacle[];
  slots: Slot[];
  target_slot: string;
  initial: TrailerState;
}
export interface ScenarioEntry {
  id: string;
  name: string;
  created_at: string;
  updated_at: string;
  scenario?: Scenario;
}
export interface PlanSample {
  s: number;
  t: number;
  x_truck: number;
  y_truck: number;
  x_trailer: number;
  y_trailer: number;
  beta: number;
  delta: number;
  curvature: number;
  steering: number;
  v: number;
}
export interface Maneuver {
  direction: 'forward' | 'reverse';
  samples: PlanSample[];
}
export interface PlanDoc {
  planner: string;
  status: string;
  stats: Record<string, any>;
  vehicle?: Vehicle;
  maneuvers: Maneuver[];
}
export interface TreeEdge {
  direction: 'forward' | 'reverse';
  truck: [number, number][];
}
export interface PlanView {
  id: string;
  status: 'queued' | 'running' | 'succeeded' | 'failed' | 'cancelled';
  planner: string | null;
  scenario_id: string | null;
  outcome: string | null;
  reason: string | null;
  stats: Record<string, any> | null;
  plan: PlanDoc | null;
  tree?: { nodes: number | unknown[]; edges: TreeEdge[] } | null;
  created_at: string;
  finished_at: string | null;
}
export interface RunMetrics {
  ef_lat_m: number;
  ef_beta_deg: number;
  ef_delta_deg: number;
  mo_lat_m: number;
  mae_lat_m: number;
  iae_lat: number;
  success: boolean;
}
export interface Run {
  id: string;
  plan_id: string;
  status: 'active' | 'parked' | 'failed' | 'stopped' | 'emergency_stopped' | 'safety_stopped' | 'contact_stopped' | 'aborted';
  reason: string | null;
  metrics: RunMetrics | null;
  started_at: string;
  ended_at: string | null;
}
/** telemetry_state.schema.json#/properties/state (also the stored samples of a run). */
export interface Sample {
  seq: number;
  t: number;
  x_truck: number;
  y_truck: number;
  x_trailer: number;
  y_trailer: number;
  beta: number;
  delta: number;
  gamma: number;
  steering: number;
  steering_cmd: number;
  v: number;
  v_cmd: number;
  maneuver: number;
  state: string;
  e_lat: number;
}
/** The latching emergency stop: while latched the daemon refuses runs until an operator resets it. */
export interface EmergencyStopLatch {
  latched: boolean;
  /** api, fault, bus or control_loop */
  source: string | null;
  reason: string | null;
  at: string | null;
  by: string | null;
}
export interface TelemetryState {
  type: 'telemetry';
  run_id: string | null;
  run_status: 'idle' | 'active';
  maneuvers: number;
  state: Sample;
  emergency_stop?: EmergencyStopLatch;
}
export interface TelemetryEvent {
  type: 'event';
  kind: string;
  run_id?: string;
  plan_id?: string;
  status?: string;
  message?: string;
  metrics?: RunMetrics;
  outcome?: string;
  /** replanning: smooth_stop, emergency_stop, switched, resumed or stale */
  action?: string;
  /** replanning: the moving object of the predicted collision */
  object?: string;
}
