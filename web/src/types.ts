// Shapes of the daemon's documents (api/schemas). SI units, radians, world ENU, yaw CCW from +x.

// The REST documents are the types generated from api/openapi.yaml and the schemas it references
// (src/generated/openapi.ts): a renamed or retyped field there fails `npm run build` here.
import type { components } from './generated/openapi';

type S = components['schemas'];

export type Scenario = S['Scenario'];
export type Slot = Scenario['slots'][number];
export type Pose = Slot['pose'];
export type StaticObstacle = NonNullable<Scenario['static_obstacles']>[number];
export type DynamicObstacle = NonNullable<Scenario['dynamic_obstacles']>[number];
export type Box = NonNullable<StaticObstacle['box']>;
export type Point = NonNullable<StaticObstacle['polygon']>[number];
export type ObstacleType = StaticObstacle['type'];
export const OBSTACLE_TYPES: ObstacleType[] = ['pedestrian', 'bicycle', 'car', 'truck', 'generic'];
/** P = [beta, delta, x, y]: truck yaw, trailer yaw [rad], trailer axle centre [m]. */
export type TrailerState = S['TrailerState'];
export type Vehicle = S['Vehicle'];
export type Footprint = Vehicle['truck'];
export type InlineGrid = Extract<NonNullable<Scenario['occupancy']>, { origin: unknown }>;
export type ScenarioEntry = S['ScenarioEntry'];
export type PlanView = S['PlanView'];
export type PlanAlternative = S['PlanAlternative'];
export type PlanDoc = NonNullable<PlanView['plan']>;
export type Maneuver = PlanDoc['maneuvers'][number];
export type PlanSample = Maneuver['samples'][number];
export type TreeEdge = NonNullable<PlanView['tree']>['edges'][number];
export type PlanRequest = S['PlanRequest'];
export type Run = S['Run'];
export type RunMetrics = NonNullable<Run['metrics']>;
/** telemetry_state.schema.json#/properties/state (also the stored samples of a run). */
export type Sample = S['TelemetrySample'];
/** The latching emergency stop: while latched the daemon refuses runs until an operator resets it. */
export type EmergencyStopLatch = S['EmergencyStop'];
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
