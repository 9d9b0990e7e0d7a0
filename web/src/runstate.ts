// The one explicit run state of the page (issue 15): derived from what the daemon reports (the
// run's status, the live telemetry phase, the e-stop latch) and what this page does (planning),
// shown as one badge with a colour per state. A reload derives the same state: the active run or,
// when none is active, the newest run of the history.
import type { EmergencyStopLatch, PlanView, Run, TelemetryState } from './types';

export type RunStateName =
  | 'idle'
  | 'planning'
  | 'ready'
  | 'running'
  | 'paused'
  | 'stopping'
  | 'parked'
  | 'missed'
  | 'stopped'
  | 'e-stopped'
  | 'fault';

export const RUN_STATE_WORDS: Record<RunStateName, string> = {
  idle: 'No plan',
  planning: 'Planning',
  ready: 'Ready to start',
  running: 'Running',
  paused: 'Paused',
  stopping: 'Stopping',
  parked: 'Parked',
  missed: 'Missed the slot',
  stopped: 'Stopped',
  'e-stopped': 'Emergency stop',
  fault: 'Fault',
};

export interface RunStateInputs {
  planning: boolean;
  plan: PlanView | null;
  run: Run | null;
  runActive: boolean;
  live: TelemetryState | null;
  estop: EmergencyStopLatch | null;
  /** the operator asked to stop (the daemon's 202): stopping until the run ends */
  stopRequested: boolean;
}

/** The state, in this order: a latched e-stop wins, then the active run's phase, then planning,
 *  then the ended run's outcome (until a new plan is made), then whether a plan is ready. */
export function deriveRunState(i: RunStateInputs): RunStateName {
  if (i.estop?.latched) return 'e-stopped';
  if (i.runActive) {
    const mine = i.live && i.live.run_id === i.run?.id ? i.live.state.state : null;
    if (mine === 'paused') return 'paused';
    if (mine === 'stopping' || i.stopRequested) return 'stopping';
    return 'running';
  }
  if (i.planning) return 'planning';
  const ended = i.run && i.run.status !== 'active' && (!i.plan || i.plan.id === i.run.plan_id) ? i.run : null;
  if (ended) return outcomeState(ended.status);
  if (i.plan?.status === 'succeeded') return 'ready';
  return 'idle';
}

export function outcomeState(status: Run['status']): RunStateName {
  switch (status) {
    case 'parked':
      return 'parked';
    case 'failed':
      return 'missed';
    case 'stopped':
      return 'stopped';
    case 'emergency_stopped':
      return 'e-stopped';
    case 'active':
      return 'running';
    default:
      // safety_stopped, contact_stopped, aborted
      return 'fault';
  }
}

/** Writes the state into the badge (text, data-state for the colour); returns it. */
export function showRunState(el: HTMLElement, s: RunStateName): RunStateName {
  if (el.dataset.state !== s) {
    el.dataset.state = s;
    el.textContent = RUN_STATE_WORDS[s];
  }
  return s;
}
