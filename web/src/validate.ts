// Client-side checks of the editor's number fields (issue 15), with the ranges of the schemas
// (api/schemas: box length and width exclusiveMinimum 0, the start inside the workspace, the
// hitch angle within the vehicle's gamma_max, the budget within (0, max]) - before anything is
// applied or sent. A field out of range is marked (aria-invalid, red) and its message names it.

export interface FieldRule {
  /** the field as the operator reads it: "hitch angle" */
  name: string;
  unit: string;
  /** the range; exclusive ends for "greater than" */
  min?: number;
  max?: number;
  minExclusive?: boolean;
  integer?: boolean;
}

/** The message for a value against its rule, or null when it is valid. */
export function checkValue(rule: FieldRule, raw: string): string | null {
  const u = rule.unit === '°' ? '°' : rule.unit ? ` ${rule.unit}` : '';
  const v = raw.trim() === '' ? NaN : Number(raw);
  const range =
    rule.min !== undefined && rule.max !== undefined
      ? `between ${rule.min}${u} and ${rule.max}${u}`
      : rule.min !== undefined
        ? `${rule.minExclusive ? 'greater than' : 'at least'} ${rule.min}${u}`
        : rule.max !== undefined
          ? `at most ${rule.max}${u}`
          : 'a number';
  const name = rule.name[0].toUpperCase() + rule.name.slice(1);
  if (!Number.isFinite(v)) return `${name}: enter a number (${range})`;
  if (rule.integer && !Number.isInteger(v)) return `${name} must be a whole number (${range})`;
  const low = rule.min !== undefined && (rule.minExclusive ? v <= rule.min : v < rule.min);
  const high = rule.max !== undefined && v > rule.max;
  if (low || high) return `${name} must be ${range} (not ${raw.trim()}${u})`;
  return null;
}

/** The rules of the form's fields, from the scene and vehicle on screen (they change with them). */
export type Rules = Record<string, FieldRule>;

/** Checks one field against its rule, marks it and returns its message (null: valid). */
export function checkField(el: HTMLInputElement, rule: FieldRule | undefined): string | null {
  const msg = rule ? checkValue(rule, el.value) : null;
  el.toggleAttribute('aria-invalid', !!msg);
  el.classList.toggle('invalid', !!msg);
  el.title = msg ?? '';
  return msg;
}

/** Checks the fields `ids` (those in use); shows the messages in `errorEl`; true when all are valid. */
export function checkFields(ids: string[], rules: Rules, errorEl: HTMLElement): boolean {
  const msgs: string[] = [];
  for (const id of ids) {
    const el = document.getElementById(id) as HTMLInputElement | null;
    // A field of a hidden part (no obstacle selected, a polygon's box fields) is not in use.
    if (!el || el.closest('[hidden]')) continue;
    const m = checkField(el, rules[id]);
    if (m) msgs.push(m);
  }
  errorEl.textContent = msgs.join('\n');
  errorEl.hidden = !msgs.length;
  return !msgs.length;
}

const round = (v: number, d = 1) => Math.round(v * 10 ** d) / 10 ** d;

/** The rules for the scene's workspace, the vehicle's hitch bound [rad] and the daemon's budget limit. */
export function editorRules(ws: { x_min: number; y_min: number; x_max: number; y_max: number } | null, gammaMax: number | null, maxBudget = 60): Rules {
  const g = gammaMax ? round((gammaMax * 180) / Math.PI, 1) : 180;
  return {
    'start-x': { name: 'start x', unit: 'm', ...(ws ? { min: ws.x_min, max: ws.x_max } : {}) },
    'start-y': { name: 'start y', unit: 'm', ...(ws ? { min: ws.y_min, max: ws.y_max } : {}) },
    'start-heading': { name: 'truck heading', unit: '°', min: -360, max: 360 },
    'start-hitch': { name: 'hitch angle', unit: '°', min: -g, max: g },
    'sel-x': { name: 'obstacle x', unit: 'm' },
    'sel-y': { name: 'obstacle y', unit: 'm' },
    'sel-yaw': { name: 'obstacle yaw', unit: '°', min: -360, max: 360 },
    'sel-length': { name: 'obstacle length', unit: 'm', min: 0, minExclusive: true },
    'sel-width': { name: 'obstacle width', unit: 'm', min: 0, minExclusive: true },
    budget: { name: 'planning budget', unit: 's', min: 0, max: maxBudget, minExclusive: true },
    // plan_request.schema.json: alternatives 1..5.
    alternatives: { name: 'alternatives', unit: '', min: 1, max: 5, integer: true },
    'gen-seed': { name: 'seed', unit: '', min: 0, integer: true },
    'gen-count': { name: 'count', unit: '', min: 1, max: 30, integer: true },
  };
}

export const START_FIELDS = ['start-x', 'start-y', 'start-heading', 'start-hitch'];
export const SELECTION_FIELDS = ['sel-x', 'sel-y', 'sel-yaw', 'sel-length', 'sel-width'];
