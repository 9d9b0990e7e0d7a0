// The real dockpilotd answers as api/openapi.yaml says (docs/api.md): every operation the HMI
// uses, and the error answers, are called on a running daemon (simulated truck) and each body is
// validated against the schema the description gives for that operation and status. The HMI's
// TypeScript types are generated from the same description, so a type the page compiles against
// is checked here against what the daemon really sends.
//
// The description is dereferenced with the pinned Redocly CLI and validated with Ajv's 2020-12
// dialect (OpenAPI 3.1); the draft-07 schema files read the same there (tools/api_check.py).
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { api, eventually, OPERATOR, ROOT, startDaemon, VIEWER } from './harness.mjs';

const require = createRequire(path.join(ROOT, 'web/package.json'));
const Ajv2020 = require('ajv/dist/2020').default;

let d;
let spec;
const ajv = new Ajv2020({ strict: false, validateFormats: false, allErrors: true });

/** The description with every $ref resolved; `$schema` / `$id` of the draft-07 files dropped. */
function loadSpec(dir) {
  const out = path.join(dir, 'openapi.bundle.json');
  execFileSync(path.join(ROOT, 'web/node_modules/.bin/redocly'),
    ['bundle', path.join(ROOT, 'api/openapi.yaml'), '--dereferenced', '--ext', 'json', '-o', out],
    { stdio: 'pipe', cwd: ROOT }); // the bundler's notes only matter when it fails (then thrown)
  return JSON.parse(readFileSync(out, 'utf8'), (k, v) => (k === '$schema' || k === '$id' ? undefined : v));
}

/** Calls the daemon and checks status and body against the description's operation. */
async function conforms(method, template, { params = {}, query = '', body, token = OPERATOR, status } = {}) {
  const op = spec.paths[template]?.[method.toLowerCase()];
  assert.ok(op, `${method} ${template} is not in api/openapi.yaml`);
  const p = template.replace(/\{(\w+)\}/g, (_, n) => encodeURIComponent(params[n]));
  const r = await api(d, method, p + query, body, token);
  const where = `${method} ${p}${query} -> ${r.status} ${JSON.stringify(r.json)?.slice(0, 300)}`;
  if (status !== undefined) assert.equal(r.status, status, where);
  const resp = op.responses[String(r.status)];
  assert.ok(resp, `${where}: status ${r.status} is not described for ${op.operationId}`);
  const schema = resp.content?.['application/json']?.schema;
  if (schema) {
    const validate = ajv.compile(schema);
    assert.ok(validate(r.json), `${where}: ${op.operationId} ${r.status}: ${ajv.errorsText(validate.errors)}`);
  } else {
    assert.equal(r.json, null, `${where}: ${op.operationId} ${r.status} has no body in the description`);
  }
  return r.json;
}

before(async () => {
  d = await startDaemon();
  spec = loadSpec(d.dir);
});
after(async () => d && (await d.stop()));

test('read operations answer as described', async () => {
  await conforms('GET', '/api/v1/health', { token: '', status: 200 });
  await conforms('GET', '/api/v1/whoami', { status: 200 });
  await conforms('GET', '/api/v1/vehicle', { status: 200 });
  const list = await conforms('GET', '/api/v1/scenarios', { status: 200 });
  assert.ok(list.scenarios.length > 0);
  await conforms('GET', '/api/v1/scenarios/{id}', { params: { id: list.scenarios[0].id }, status: 200 });
  await conforms('GET', '/api/v1/plans', { status: 200 });
  await conforms('GET', '/api/v1/runs', { query: '?limit=100', status: 200 });
  await conforms('GET', '/api/v1/events', { status: 200 });
  await conforms('GET', '/api/v1/dynamic-objects', { status: 200 });
});

test('a plan request with alternatives answers as described (issue 15)', async () => {
  const { scenarios } = await conforms('GET', '/api/v1/scenarios', { status: 200 });
  const job = await conforms('POST', '/api/v1/plans', {
    body: { scenario_id: scenarios[0].id, planner: 'clrrt', alternatives: 3, budget_s: 20 }, status: 202 });
  let view;
  await eventually(async () => {
    view = await conforms('GET', '/api/v1/plans/{id}', { params: { id: job.id }, status: 200 });
    return Boolean(view.finished_at);
  }, 60000, 100);
  assert.equal(view.status, 'succeeded', JSON.stringify(view).slice(0, 300));
  assert.ok(view.alternatives.length >= 1 && view.alternatives[0].id === job.id, JSON.stringify(view.alternatives));
  for (const a of view.alternatives.slice(1)) {
    const alt = await conforms('GET', '/api/v1/plans/{id}', { params: { id: a.id }, status: 200 });
    assert.equal(alt.alternative_of, job.id);
  }
  await conforms('POST', '/api/v1/plans', { body: { scenario_id: scenarios[0].id, alternatives: 6 }, status: 422 });
});

test('a plan, its run and their telemetry answer as described', async () => {
  const { scenarios } = await conforms('GET', '/api/v1/scenarios', { status: 200 });
  const job = await conforms('POST', '/api/v1/plans', {
    body: { scenario_id: scenarios[0].id, planner: 'cascade', tree: true }, status: 202 });
  await conforms('GET', '/api/v1/plans/{id}', { params: { id: job.id }, status: 200 });
  let view;
  await eventually(async () => {
    view = await conforms('GET', '/api/v1/plans/{id}', { params: { id: job.id }, query: '?tree=true', status: 200 });
    return Boolean(view.finished_at);
  }, 60000, 100);
  assert.equal(view.status, 'succeeded', JSON.stringify(view).slice(0, 300));
  assert.ok(!('alternatives' in view) && !('alternative_of' in view), 'no alternatives unless asked for');
  assert.ok(!('figures' in view.stats), 'the stats of a plain request as before');
  await conforms('GET', '/api/v1/plans', { status: 200 });
  await conforms('DELETE', '/api/v1/plans/{id}', { params: { id: job.id }, status: 409 });
  const run = await conforms('POST', '/api/v1/runs', { body: { plan_id: job.id }, status: 201 });
  await conforms('GET', '/api/v1/runs/{id}', { params: { id: run.id }, status: 200 });
  await conforms('POST', '/api/v1/runs', { body: { plan_id: job.id }, status: 409 });
  await conforms('POST', '/api/v1/runs/{id}/stop', { params: { id: run.id }, body: {}, status: 202 });
  let r;
  await eventually(async () => {
    r = await conforms('GET', '/api/v1/runs/{id}', { params: { id: run.id }, status: 200 });
    return r.status !== 'active';
  }, 30000, 100);
  assert.notEqual(r.status, 'active');
  await conforms('GET', '/api/v1/runs/{id}/telemetry', { params: { id: run.id }, query: '?from_seq=0&limit=50', status: 200 });
  await conforms('GET', '/api/v1/runs', { query: '?limit=100', status: 200 });
  await conforms('GET', '/api/v1/events', { query: '?limit=50', status: 200 });
  const audit = await conforms('GET', '/api/v1/audit', { query: '?limit=50', status: 200 });
  assert.ok(audit.entries.length > 0);
});

test('the emergency stop and its reset answer as described', async () => {
  await conforms('POST', '/api/v1/emergency-stop', { body: {}, token: VIEWER, status: 202 });
  await conforms('POST', '/api/v1/emergency-stop/reset', { body: {}, token: VIEWER, status: 403 });
  let reset;
  await eventually(async () => {
    reset = await api(d, 'POST', '/api/v1/emergency-stop/reset', {});
    return reset.status !== 409;
  }, 10000, 100);
  assert.equal(reset.status, 200, JSON.stringify(reset.json));
  await conforms('POST', '/api/v1/emergency-stop/reset', { body: {}, status: 409 });
});

test('error answers carry the described error body', async () => {
  await conforms('GET', '/api/v1/whoami', { token: '', status: 401 });
  await conforms('GET', '/api/v1/audit', { token: VIEWER, status: 403 });
  await conforms('GET', '/api/v1/scenarios/{id}', { params: { id: 'no-such-scenario' }, status: 404 });
  await conforms('POST', '/api/v1/scenarios', { body: { name: 'x' }, token: VIEWER, status: 403 });
  await conforms('POST', '/api/v1/scenarios', { body: { name: 'x' }, status: 422 });
  await conforms('GET', '/api/v1/runs', { query: '?limit=0', status: 422 });
  await conforms('GET', '/api/v1/plans/{id}', { params: { id: 'p' }, query: '?tree=maybe', status: 422 });
  await conforms('DELETE', '/api/v1/dynamic-objects/{id}', { params: { id: 'nobody' }, status: 404 });
  await conforms('POST', '/api/v1/dynamic-objects', { body: { objects: [] }, status: 202 });
  await conforms('GET', '/api/v1/runs/{id}/candump', { params: { id: 'no-such-run' }, status: 404 });
});
