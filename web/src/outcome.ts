// A run's outcome in the words an operator uses (issue 15): parked; missed, naming the 5.1
// criterion and its value against the limit; stopped by whom; emergency stop by whom or why;
// safety stop with its reason. Figures (5.1 metrics) only for a run that drove to its end.
import type { Run, RunMetrics } from './types';

/** The limits of 5.1 when a stored run predates metrics.criteria (core ParkingSuccessCriteria). */
const DEFAULT_LIMITS = { ef_lat_m: 0.1, ef_beta_deg: 3, ef_delta_deg: 3, mo_lat_m: 0.4, mae_lat_m: 0.1 };

const CRITERIA: { key: keyof typeof DEFAULT_LIMITS; words: string; unit: string; digits: number }[] = [
  { key: 'ef_lat_m', words: 'final lateral offset', unit: 'm', digits: 3 },
  { key: 'ef_beta_deg', words: 'final truck heading error', unit: '°', digits: 2 },
  { key: 'ef_delta_deg', words: 'final trailer heading error', unit: '°', digits: 2 },
  { key: 'mo_lat_m', words: 'largest overshoot from the path', unit: 'm', digits: 3 },
  { key: 'mae_lat_m', words: 'mean distance from the path', unit: 'm', digits: 3 },
];

export interface CriterionCheck {
  key: string;
  words: string;
  value: number;
  limit: number;
  met: boolean;
  text: string;
}

const fmt = (v: number, digits: number, unit: string) => `${v.toFixed(digits)}${unit === '°' ? '°' : ` ${unit}`}`;

/** Every 5.1 criterion of the metrics, value against limit. */
export function criteriaChecks(m: RunMetrics & { criteria?: Record<string, number> }): CriterionCheck[] {
  const limits = { ...DEFAULT_LIMITS, ...(m.criteria ?? {}) };
  return CRITERIA.map((c) => {
    const value = Number((m as any)[c.key]);
    const limit = Number(limits[c.key]);
    const met = value < limit;
    return { key: c.key, words: c.words, value, limit, met, text: `${c.words} ${fmt(value, c.digits, c.unit)} (limit ${fmt(limit, c.digits, c.unit)})` };
  });
}

const cap = (s: string) => (s ? s[0].toUpperCase() + s.slice(1) : s);

export interface Outcome {
  /** parked | missed | stopped | e-stopped | fault */
  kind: string;
  title: string;
  detail: string;
  /** the 5.1 figures are shown (a run that drove to its end) */
  figures: boolean;
  good: boolean;
}

/** The outcome of an ended run. */
export function describeOutcome(r: Run): Outcome {
  const reason = (r.reason ?? '').trim();
  const m = r.metrics as (RunMetrics & { criteria?: Record<string, number>; execution_status?: string }) | null;
  switch (r.status) {
    case 'parked':
      return { kind: 'parked', title: 'Parked', detail: 'in the slot, every criterion of 5.1 met', figures: !!m, good: true };
    case 'failed': {
      const missed = m ? criteriaChecks(m).filter((c) => !c.met) : [];
      const how = m?.execution_status && m.execution_status !== 'completed' ? `the run ended early (${executionWords(m.execution_status)})` : '';
      const detail = missed.length ? `${missed.map((c) => c.text).join('; ')}` : how || 'outside the criteria of 5.1';
      return { kind: 'missed', title: 'Missed the slot', detail, figures: !!m, good: false };
    }
    case 'stopped': {
      const by = /^stopped by (.+)$/.exec(reason)?.[1];
      return { kind: 'stopped', title: by ? `Stopped by ${by}` : 'Stopped', detail: by ? '' : reason, figures: false, good: false };
    }
    case 'emergency_stopped': {
      const by = /^emergency stop by (.+)$/.exec(reason)?.[1];
      return { kind: 'e-stopped', title: by ? `Emergency stop by ${by}` : 'Emergency stop', detail: by ? '' : reason, figures: false, good: false };
    }
    case 'safety_stopped':
    case 'contact_stopped':
      return { kind: 'fault', title: 'Safety stop', detail: cap(reason.replace(/^safety:\s*/, '')) || 'no reason given', figures: false, good: false };
    case 'aborted':
      return { kind: 'fault', title: 'Run aborted', detail: cap(reason), figures: false, good: false };
    default:
      return { kind: 'running', title: 'Running', detail: '', figures: false, good: true };
  }
}

function executionWords(s: string) {
  return ({ jackknife: 'the hitch angle went beyond its limit', diverged: 'the truck left the path', timeout: 'a maneuver took too long', interrupted: 'interrupted' } as Record<string, string>)[s] ?? s;
}

/** The history table's outcome cell: one short phrase. */
export function outcomeShort(r: Run): string {
  if (r.status === 'active') return 'running';
  const o = describeOutcome(r);
  if (o.kind === 'missed') {
    const first = r.metrics ? criteriaChecks(r.metrics).find((c) => !c.met) : undefined;
    return first ? `missed: ${first.words}` : 'missed';
  }
  return o.title.replace(/^./, (c) => c.toLowerCase());
}

/** Words for the truck's phase (telemetry state) in the run status line. */
export const PHASE_WORDS: Record<string, string> = {
  idle: 'standing',
  driving: 'driving',
  braking: 'braking',
  steering_at_standstill: 'steering at standstill',
  stopping: 'stopping',
  done: 'done',
  paused: 'paused',
};
