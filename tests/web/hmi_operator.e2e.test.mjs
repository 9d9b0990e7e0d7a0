// End-to-end tests of the depot HMI for an operator on shift (issue 15, second half): the run
// state colours, the fixed e-stop with its shortcut and failure alarm, outcomes in words, plan
// from the truck, editing hazards, the charts and the tablet layout. Headless Debian chromium
// (playwright-core) against the real dockpilotd with the simulated truck at 5x real time; they
// assert what the user sees (visible elements, their text and colour, their boxes), screenshots in
// build/test-artifacts/hmi (or $DOCKPILOT_ARTIFACTS). No page error or console error is allowed.
import assert from 'node:assert/strict';
import { after, before, describe, test } from 'node:test';
import { api, ARTIFACTS, launchBrowser, OPERATOR, screenshot, signIn, startDaemon, state, waitState } from './harness.mjs';

const PLANNER = process.env.HMI_E2E_PLANNER ?? 'clrrt';

/** In front of door D3, lined up for one reverse (as hmi.e2e.test.mjs). */
async function lineUpStart(page) {
  await page.click('nav.tabs button[data-tab="scene"]');
  await page.fill('#start-x', '28');
  await page.fill('#start-y', '24');
  await page.fill('#start-heading', '-90');
  await page.fill('#start-hitch', '0');
}

const badge = (page) => page.evaluate(() => {
  const el = document.querySelector('#run-state');
  const cs = getComputedStyle(el);
  return { state: el.dataset.state, text: el.textContent, bg: cs.backgroundColor, visible: el.checkVisibility() };
});
/** Waits until the run-state badge shows `s`, polling every frame (short states: planning, stopping). */
const waitBadge = (page, s, timeout = 60000) =>
  page.waitForFunction((x) => document.querySelector('#run-state')?.dataset.state === x, s, { polling: 'raf', timeout });

describe('depot HMI: an operator on shift', { concurrency: false }, () => {
  let daemon, browser, page, sceneId;
  const errors = [];
  const seen = new Map(); // run state -> { text, bg }

  before(async () => {
    daemon = await startDaemon({ sim: { time_scale: 5 } });
    browser = await launchBrowser();
    const ctx = await browser.newContext({ viewport: { width: 1366, height: 768 } });
    page = await ctx.newPage();
    page.on('pageerror', (e) => { errors.push(`page error: ${e.message}`); console.error('[page error]', e.message); });
    page.on('console', (m) => { if (m.type() === 'error') { errors.push(`console: ${m.text()}`); console.error('[console error]', m.text()); } });
    const list = await api(daemon, 'GET', '/api/v1/scenarios');
    sceneId = list.json.scenarios.find((x) => /docking station \(default\)/i.test(x.name)).id;
  });
  after(async () => {
    await browser?.close();
    if (daemon && process.exitCode) console.error(daemon.log().slice(-4000));
    await daemon?.stop();
    console.log(`screenshots in ${ARTIFACTS}`);
  });

  async function record(s) {
    const b = await badge(page);
    assert.equal(b.state, s);
    assert.ok(b.visible, `the run state "${s}" is visible`);
    seen.set(s, { text: b.text, bg: b.bg });
    return b;
  }

  async function loadDefaultScene() {
    await page.click('nav.tabs button[data-tab="scene"]');
    await page.selectOption('#scene-list', sceneId);
    await page.click('#scene-load');
    await waitState(page, (x) => x.sceneId === sceneId && !x.sceneDirty, 'scene loaded');
  }

  async function planHere() {
    await page.click('nav.tabs button[data-tab="run"]');
    await page.selectOption('#planner', PLANNER);
    await page.fill('#budget', '20');
    const planning = waitBadge(page, 'planning');
    await page.click('#plan-btn');
    await planning;
    const s = await waitState(page, (x) => x.planStatus && !['queued', 'running'].includes(x.planStatus), 'plan finished', 60000);
    assert.equal(s.planStatus, 'succeeded', await page.textContent('#plan-result'));
    return s;
  }

  test('one run state with a colour per state, the same after a reload', async () => {
    await signIn(page, daemon.url, OPERATOR);
    await waitState(page, (s) => s.role === 'operator' && s.sceneId && s.link === 'open', 'sign-in');
    await waitBadge(page, 'idle');
    assert.equal((await record('idle')).text, 'No plan');
    await loadDefaultScene();
    await lineUpStart(page);
    await page.click('nav.tabs button[data-tab="run"]');
    await page.selectOption('#planner', PLANNER);
    await page.fill('#budget', '20');
    const planning = waitBadge(page, 'planning');
    await page.click('#plan-btn');
    await planning;
    await record('planning');
    await screenshot(page, '20-state-planning');
    await waitBadge(page, 'ready');
    assert.equal((await record('ready')).text, 'Ready to start');

    await page.click('#run-start');
    await waitBadge(page, 'running', 10000);
    await waitState(page, (x) => x.runTelemetry > 10 && Math.abs(x.lastState?.state.v ?? 0) > 0.3, 'truck moving', 30000);
    await record('running');
    await screenshot(page, '21-state-running');
    const stopping = waitBadge(page, 'stopping', 10000);
    await page.click('#run-stop');
    await stopping;
    await record('stopping');
    await waitBadge(page, 'stopped', 30000);
    assert.equal((await record('stopped')).text, 'Stopped');
    // A reload shows the same state (the newest run's outcome).
    await page.reload();
    await waitState(page, (s) => s.role === 'operator', 'signed in again');
    await waitBadge(page, 'stopped', 10000);
    assert.ok((await badge(page)).visible);
    await screenshot(page, '22-state-stopped-after-reload');

    // The e-stop latches: "Emergency stop" until the reset.
    await page.click('#estop');
    await waitBadge(page, 'e-stopped', 10000);
    assert.equal((await record('e-stopped')).text, 'Emergency stop');
    await page.reload();
    await waitState(page, (s) => s.role === 'operator' && s.estopLatched, 'signed in, latched');
    await waitBadge(page, 'e-stopped', 10000);
    assert.equal((await api(daemon, 'POST', '/api/v1/emergency-stop/reset')).status, 200);
    await waitBadge(page, 'stopped', 10000);

    // Drive the plan to the slot: parked, and parked after a reload.
    await page.click('nav.tabs button[data-tab="run"]');
    await waitState(page, (x) => !x.estopLatched, 'latch released in the page');
    await planHere();
    await page.click('#run-start');
    await waitBadge(page, 'running', 10000);
    await waitBadge(page, 'parked', 240000);
    assert.equal((await record('parked')).text, 'Parked');
    await page.reload();
    await waitState(page, (s) => s.role === 'operator' && s.runStatus === 'parked', 'signed in again');
    await waitBadge(page, 'parked', 10000);
    await screenshot(page, '23-state-parked-after-reload');

    // Every state has its own colour (those not driven here: the stylesheet's colour for them).
    const all = await page.evaluate(() => {
      const el = document.createElement('span');
      el.className = 'run-state';
      document.querySelector('header#top').append(el);
      const out = {};
      for (const s of ['idle', 'planning', 'ready', 'running', 'paused', 'stopping', 'parked', 'missed', 'stopped', 'e-stopped', 'fault']) {
        el.dataset.state = s;
        out[s] = getComputedStyle(el).backgroundColor;
      }
      el.remove();
      return out;
    });
    assert.equal(new Set(Object.values(all)).size, 11, `distinct colours: ${JSON.stringify(all)}`);
    for (const [s, v] of seen) assert.equal(v.bg, all[s], `${s} shown in its colour`);
    assert.deepEqual(errors, [], 'no page or console errors');
  });

  test('the e-stop: fixed place and size, Esc outside form controls, a failure is a red alarm, latched until a confirmed reset', async () => {
    const box = () => page.locator('#estop').boundingBox();
    const b0 = await box();
    assert.ok(await page.isVisible('#estop'));
    assert.ok(b0.width >= 180 && b0.height >= 50, JSON.stringify(b0));
    assert.ok(Math.abs(b0.x + b0.width - (1366 - 8)) <= 1 && b0.y <= 8, `top right: ${JSON.stringify(b0)}`);
    // The header's contents change and wrap; the e-stop does not move.
    await page.evaluate(() => {
      document.querySelector('#estop-msg').textContent = 'a very long status message '.repeat(8);
      document.querySelector('#who').textContent = 'operator with a very long name for a header badge '.repeat(2);
    });
    assert.deepEqual(await box(), b0, 'same place and size with a wrapping header');
    await page.setViewportSize({ width: 900, height: 700 });
    const b1 = await box();
    assert.equal(b1.width, b0.width);
    assert.equal(b1.height, b0.height);
    assert.ok(Math.abs(b1.x + b1.width - (900 - 8)) <= 1 && b1.y === b0.y, JSON.stringify(b1));
    // Nothing of the header lies under it.
    const overlaps = await page.evaluate(() => {
      const e = document.querySelector('#estop').getBoundingClientRect();
      return [...document.querySelectorAll('header#top > *')].filter((x) => x.checkVisibility()).map((x) => [x.id || x.className, x.getBoundingClientRect()])
        .filter(([, r]) => r.right > e.left && r.left < e.right && r.bottom > e.top && r.top < e.bottom).map(([n]) => n);
    });
    assert.deepEqual(overlaps, [], 'no header element under the e-stop');
    await page.setViewportSize({ width: 1366, height: 768 });
    await page.evaluate(() => { document.querySelector('#estop-msg').textContent = ''; });
    await screenshot(page, '24-estop-fixed');

    // Esc in a form control is that control's key: no e-stop.
    await page.click('nav.tabs button[data-tab="scene"]');
    await page.focus('#start-x');
    await page.keyboard.press('Escape');
    await page.focus('#slot');
    await page.keyboard.press('Escape');
    await page.click('nav.tabs button[data-tab="run"]');
    await page.focus('#planner');
    await page.keyboard.press('Escape');
    await page.focus('#budget');
    await page.keyboard.press('Escape');
    assert.equal((await api(daemon, 'GET', '/api/v1/health')).json.emergency_stop.latched, false, 'no e-stop from a form control');

    // During a run, Esc (focus on the page) stops the truck: the run ends emergency-stopped.
    await planHere();
    await page.click('#run-start');
    await waitState(page, (x) => x.runActive && x.runTelemetry > 5 && Math.abs(x.lastState?.state.v ?? 0) > 0.3, 'truck moving', 30000);
    await page.evaluate(() => document.activeElement?.blur());
    await page.keyboard.press('Escape');
    let s = await waitState(page, (x) => x.runStatus === 'emergency_stopped' && x.estopLatched, 'emergency-stopped by the key', 20000);
    await waitBadge(page, 'e-stopped');
    assert.ok(await page.isVisible('#estop-latch'));
    assert.ok(await page.isDisabled('#run-start'), 'Start disabled while latched');
    assert.ok(await page.isDisabled('#run-resume'), 'Resume disabled while latched');
    assert.ok(!(await page.isVisible('#estop-alarm')), 'no alarm: the stop was sent');
    await screenshot(page, '25-estop-by-key-latched');

    // The e-stop request fails: a red alarm banner (role=alert), not grey text.
    await page.route('**/api/v1/emergency-stop', (r) => r.abort('connectionrefused'));
    await page.click('#estop');
    await page.waitForSelector('#estop-alarm', { state: 'visible', timeout: 5000 });
    assert.equal(await page.getAttribute('#estop-alarm', 'role'), 'alert');
    assert.match(await page.textContent('#estop-alarm'), /Emergency stop FAILED/);
    const alarm = await page.evaluate(() => {
      const r = document.querySelector('#estop-alarm').getBoundingClientRect();
      return { bg: getComputedStyle(document.querySelector('#estop-alarm')).backgroundColor, top: r.top, height: r.height, width: r.width };
    });
    assert.equal(alarm.bg, 'rgb(201, 42, 42)', 'red');
    assert.ok(alarm.top >= 0 && alarm.top < 200 && alarm.height >= 30 && alarm.width > 1000, `a banner at the top: ${JSON.stringify(alarm)}`);
    await screenshot(page, '26-estop-failed-alarm');
    await page.unroute('**/api/v1/emergency-stop');
    // The next press that gets through clears it.
    await page.click('#estop');
    await page.waitForSelector('#estop-alarm', { state: 'hidden', timeout: 5000 });
    // The console error of the refused request is chromium's own (net::ERR_...), not the page's.
    for (let i = errors.length - 1; i >= 0; --i) if (/ERR_CONNECTION_REFUSED|Failed to load resource/.test(errors[i])) errors.splice(i, 1);

    // Reset: a confirmation dialog first; dismissed, nothing changes.
    let dialog = new Promise((resolve) => page.once('dialog', (d) => { resolve(d.message()); void d.dismiss(); }));
    await page.click('#estop-reset');
    assert.match(await dialog, /Reset the emergency stop\?/);
    assert.equal((await api(daemon, 'GET', '/api/v1/health')).json.emergency_stop.latched, true, 'cancelled: still latched');
    assert.ok(await page.isDisabled('#run-start'));
    dialog = new Promise((resolve) => page.once('dialog', (d) => { resolve(d.message()); void d.accept(); }));
    await page.click('#estop-reset');
    await dialog;
    s = await waitState(page, (x) => !x.estopLatched, 'reset', 10000);
    assert.ok(!(await page.isVisible('#estop-latch')));
    assert.ok(await page.isEnabled('#run-resume'), 'Resume offered after the reset');
    assert.deepEqual(errors, [], 'no page or console errors');
  });

  /** No raw ids and no developer words in what the operator reads. */
  async function assertOperatorWords(where) {
    const texts = await page.evaluate(() => ['#run-status', '#plan-status', '#scene-status', '#run-result', '#run-replan', '#estop-latch', '#estop-msg', '#truck-state', '#run-state', '#runs tbody', '#replay-status', '#sel-id']
      .map((q) => [q, document.querySelector(q)?.textContent ?? '']));
    for (const [q, t] of texts) {
      assert.doesNotMatch(t, /\b(run|pl|sc)-[0-9a-f]{8,}/, `${where}: no raw id in ${q}: ${t}`);
      assert.doesNotMatch(t, /succeeded|emergency_stopped|safety_stopped|contact_stopped|steering_at_standstill|clrrt|inline scene|criteria not met|not met\b/, `${where}: no developer words in ${q}: ${t}`);
      assert.doesNotMatch(t, /maneuver 0 /, `${where}: maneuvers counted from 1 in ${q}`);
    }
  }

  test('outcomes in words: stopped by whom, emergency stop by whom, parked, missed with the criterion against its limit', async () => {
    // The run of the test before: emergency-stopped by the key.
    await page.click('nav.tabs button[data-tab="run"]');
    assert.ok(await page.isVisible('#run-result'));
    assert.equal(await page.getAttribute('#run-result', 'data-outcome'), 'e-stopped');
    assert.equal(await page.textContent('#run-result .outcome-title'), 'Emergency stop by e2e-operator');
    assert.equal(await page.locator('#run-result dl').count(), 0, 'no 5.1 figures for an e-stopped run');
    assert.doesNotMatch(await page.textContent('#run-result'), /criteria|not met|MAE/);
    await assertOperatorWords('after the e-stop');

    // The history says it the same way; stopped runs without figures.
    await page.click('nav.tabs button[data-tab="history"]');
    await page.waitForSelector('#runs tbody tr');
    const rows = await page.$$eval('#runs tbody tr', (trs) => trs.map((tr) => ({ status: tr.dataset.status, cells: [...tr.cells].map((c) => c.textContent) })));
    const by = (st) => rows.find((r) => r.status === st);
    assert.equal(by('emergency_stopped').cells[1], 'emergency stop by e2e-operator');
    assert.equal(by('stopped').cells[1], 'stopped by e2e-operator');
    assert.equal(by('parked').cells[1], 'parked ✓');
    for (const st of ['emergency_stopped', 'stopped']) assert.deepEqual(by(st).cells.slice(2, 8), ['-', '-', '-', '-', '-', '-'], `${st}: no figures`);
    assert.ok(await page.isVisible('#runs tbody tr[data-status="stopped"] td:nth-child(2)'));
    await assertOperatorWords('history');
    await screenshot(page, '27-history-outcomes');

    // An object on the path: paused with the reason, maneuvers counted from 1; parked once it is
    // gone, and the replanner's message goes with the run.
    await page.click('nav.tabs button[data-tab="run"]');
    await planHere();
    const maneuvers = await page.evaluate(() => window.__hmi.app.plan.plan.maneuvers);
    const last = maneuvers[maneuvers.length - 1].samples;
    const at = last[Math.floor(last.length / 2)];
    assert.equal((await api(daemon, 'POST', '/api/v1/dynamic-objects', {
      objects: [{ id: 'crate', type: 'generic', length: 1, width: 1, pose: { x: at.x_trailer, y: at.y_trailer, yaw: 0 } }],
    })).status, 202);
    await page.click('#run-start');
    await waitState(page, (x) => x.runActive && x.runTelemetry > 3, 'run telemetry', 20000);
    assert.match(await page.textContent('#run-status'), /^maneuver [1-9]\d* of \d+/);
    await waitBadge(page, 'paused', 60000);
    await record('paused');
    assert.ok(await page.isVisible('#run-replan'));
    assert.match(await page.textContent('#run-replan'), /for a moving object: .*crate/);
    await assertOperatorWords('paused');
    await screenshot(page, '28-paused');
    assert.equal((await api(daemon, 'DELETE', '/api/v1/dynamic-objects/crate')).status, 204);
    await waitState(page, (x) => x.replanAction === 'resumed', 'resumed', 30000);
    assert.match(await page.textContent('#run-replan'), /Driving on: .*resuming at maneuver [1-9]/);
    const end = await waitState(page, (x) => x.runStatus && x.runStatus !== 'active', 'run end', 240000);
    assert.equal(end.runStatus, 'parked', await page.textContent('#run-result'));
    await page.waitForSelector('#run-replan', { state: 'hidden', timeout: 5000 });
    assert.equal(await page.textContent('#run-replan'), '', 'the last replanning message is cleared');
    assert.equal(await page.textContent('#run-result .outcome-title'), 'Parked');
    assert.ok(await page.isVisible('#run-result dl'), 'the figures of a parked run');
    assert.match(await page.textContent('#run-result dl'), /final lateral offset \(ef_lat\)\d\.\d{3} m \(limit 0\.100 m\)/);
    await assertOperatorWords('parked');

    // A missed run (the daemon's run, its figures changed: MO_lat beyond its limit), after a
    // reload: the criterion, its value and the limit, and the state "missed".
    const real = (await api(daemon, 'GET', `/api/v1/runs/${end.runId}`)).json;
    const missed = { ...real, status: 'failed', reason: 'plan completed outside the success criteria of 5.1',
                     metrics: { ...real.metrics, mo_lat_m: 0.62, success: false } };
    await page.route('**/api/v1/runs?limit=100', async (r) => {
      const res = await r.fetch();
      const j = await res.json();
      j.runs = j.runs.map((x) => (x.id === real.id ? missed : x));
      await r.fulfill({ response: res, json: j });
    });
    await page.route(`**/api/v1/runs/${real.id}`, (r) => r.fulfill({ json: missed }));
    await page.reload();
    await waitState(page, (x) => x.role === 'operator' && x.runStatus === 'failed', 'the missed run shown');
    await waitBadge(page, 'missed', 10000);
    await record('missed');
    await page.click('nav.tabs button[data-tab="run"]');
    assert.ok(await page.isVisible('#run-result'));
    assert.equal(await page.textContent('#run-result .outcome-title'), 'Missed the slot');
    assert.equal(await page.textContent('#run-result .outcome-detail'), 'largest overshoot from the path 0.620 m (limit 0.400 m)');
    assert.ok(await page.isVisible('#run-result dd[data-criterion="mo_lat_m"][data-met="false"]'));
    assert.match(await page.textContent('#run-result dd[data-criterion="mo_lat_m"]'), /0\.620 m \(limit 0\.400 m\) - missed/);
    await assertOperatorWords('missed');
    await screenshot(page, '29-missed');
    await page.click('nav.tabs button[data-tab="history"]');
    await page.waitForSelector(`#runs tr[data-run="${real.id}"]`);
    assert.equal(await page.textContent(`#runs tr[data-run="${real.id}"] td:nth-child(2)`), 'missed: largest overshoot from the path ✗');
    await page.unroute('**/api/v1/runs?limit=100');
    await page.unroute(`**/api/v1/runs/${real.id}`);
    await page.reload();
    await waitState(page, (x) => x.role === 'operator' && x.runStatus === 'parked', 'the real run again');
    assert.deepEqual(errors, [], 'no page or console errors');
  });

  test('plan from the truck\'s position: the scene start as a ghost, the plan starts at the truck, the run does not move it', async () => {
    await loadDefaultScene();
    await lineUpStart(page);
    await planHere();
    await page.click('#run-start');
    // The run's own telemetry (run_id), 3 m along its plan.
    await waitState(page, (x) => x.runActive && x.lastState?.run_id === x.runId && x.runTelemetry > 10 &&
                                 Math.abs(x.lastState.state.v) > 0.3 &&
                                 Math.hypot(x.lastState.state.x_trailer - 28, x.lastState.state.y_trailer - 24) > 3, 'truck 3 m along', 60000);
    // While it drives there is no position to plan from: the daemon says so.
    await page.check('#plan-from-truck');
    await page.click('#plan-btn');
    await page.waitForSelector('#plan-error', { state: 'visible', timeout: 10000 });
    assert.match(await page.textContent('#plan-error'), /moving/);
    for (let i = errors.length - 1; i >= 0; --i) if (/status of 409/.test(errors[i])) errors.splice(i, 1);
    await page.click('#run-stop');
    let s = await waitState(page, (x) => x.runStatus === 'stopped' && Math.abs(x.lastState?.state.v ?? 1) < 1e-3, 'stopped, standing', 30000);
    // The scene's start is elsewhere: drawn as a ghost, with its legend.
    s = await waitState(page, (x) => x.startGhost, 'the scene start drawn as a ghost', 5000);
    await page.waitForSelector('#legend-ghost', { state: 'visible', timeout: 5000 });
    const stand = s.lastState.state;
    const stoppedRun = s.runId;

    assert.ok(await page.isChecked('#plan-from-truck'));
    await page.click('#plan-btn');
    s = await waitState(page, (x) => x.planStatus && !['queued', 'running'].includes(x.planStatus), 'plan from the truck', 60000);
    assert.equal(s.planStatus, 'succeeded', await page.textContent('#plan-result'));
    assert.ok(await page.isVisible('#plan-start'));
    assert.equal(await page.textContent('#plan-start'), "the truck's position");
    const plan = (await api(daemon, 'GET', `/api/v1/plans/${s.planId}`)).json;
    const first = plan.plan.maneuvers[0].samples[0];
    assert.ok(Math.hypot(first.x_trailer - stand.x_trailer, first.y_trailer - stand.y_trailer) < 0.1, `the plan starts at the truck: ${JSON.stringify(first)} vs ${JSON.stringify(stand)}`);
    assert.ok(Math.hypot(first.x_trailer - 28, first.y_trailer - 24) > 2, 'not at the scene start');
    await screenshot(page, '30-plan-from-truck-ghost');

    // The run starts where the truck stands: no jump.
    await page.click('#run-start');
    s = await waitState(page, (x) => x.runActive && x.runId !== stoppedRun && x.runTelemetry > 0, 'run of the plan from the truck', 10000);
    const jump = Math.hypot(s.lastState.state.x_trailer - stand.x_trailer, s.lastState.state.y_trailer - stand.y_trailer);
    assert.ok(jump < 0.3, `not teleported: ${jump.toFixed(3)} m`);
    const samples = (await api(daemon, 'GET', `/api/v1/runs/${s.runId}/telemetry?limit=3`)).json.samples;
    assert.ok(Math.hypot(samples[0].x_trailer - stand.x_trailer, samples[0].y_trailer - stand.y_trailer) < 0.1, 'the run\'s first sample is where the truck stood');
    const end = await waitState(page, (x) => x.runStatus && x.runStatus !== 'active', 'run end', 240000);
    assert.equal(end.runStatus, 'parked', await page.textContent('#run-result'));
    await page.uncheck('#plan-from-truck');
    assert.deepEqual(errors, [], 'no page or console errors');
  });

  test('editing hazards: Backspace/Delete in a form control never deletes the obstacle; a delete asks first; ranges checked before sending', async () => {
    await loadDefaultScene();
    const sent = [];
    const onRequest = (r) => { if (['POST', 'PUT', 'DELETE'].includes(r.method())) sent.push(`${r.method()} ${new URL(r.url()).pathname}`); };
    page.on('request', onRequest);
    const n0 = (await state(page)).obstacles;
    await page.selectOption('#obs-type', 'car');
    await page.click('#obs-add');
    await waitState(page, (x) => x.obstacles === n0 + 1, 'obstacle added');
    assert.ok(await page.isVisible('#obs-selected'));
    for (const sel of ['#sel-type', '#obs-type', '#slot', '#sel-x', '#scene-name']) {
      await page.focus(sel);
      await page.keyboard.press('Backspace');
      await page.keyboard.press('Delete');
      assert.equal((await state(page)).obstacles, n0 + 1, `Backspace/Delete in ${sel} leaves the obstacle`);
    }
    assert.ok(await page.isVisible('#obs-selected'), 'still selected');
    // Outside a form control the Delete key deletes the selected obstacle.
    await page.evaluate(() => document.activeElement?.blur());
    await page.keyboard.press('Delete');
    await waitState(page, (x) => x.obstacles === n0, 'deleted by the key outside form controls', 5000);

    // Ranges: the hitch angle within the vehicle's bound, named before anything is sent.
    const before = (await state(page)).initial;
    await page.fill('#start-hitch', '120');
    await page.waitForSelector('#start-error', { state: 'visible', timeout: 5000 });
    assert.equal(await page.textContent('#start-error'), 'Hitch angle must be between -45° and 45° (not 120°)');
    assert.equal(await page.getAttribute('#start-hitch', 'aria-invalid'), '');
    assert.deepEqual((await state(page)).initial, before, 'not applied');
    await page.click('#scene-save');
    await page.waitForSelector('#scene-error', { state: 'visible', timeout: 5000 });
    assert.match(await page.textContent('#scene-error'), /^Not sent: Hitch angle must be between -45° and 45°/);
    await screenshot(page, '31-hitch-out-of-range');
    await page.fill('#start-hitch', '10');
    await page.waitForSelector('#start-error', { state: 'hidden', timeout: 5000 });
    assert.equal(await page.getAttribute('#start-hitch', 'aria-invalid'), null);
    assert.ok(Math.abs((await state(page)).initial.beta - (await state(page)).initial.delta - (10 * Math.PI) / 180) < 1e-6, 'applied once valid');

    // An obstacle's width must be > 0 (0 used to keep the old width silently).
    await page.click('#obs-add');
    await waitState(page, (x) => x.obstacles === n0 + 1, 'obstacle added');
    const w0 = await page.evaluate(() => window.__hmi.app.scene.static_obstacles.at(-1).box.width);
    await page.fill('#sel-width', '0');
    await page.waitForSelector('#sel-error', { state: 'visible', timeout: 5000 });
    assert.equal(await page.textContent('#sel-error'), 'Obstacle width must be greater than 0 m (not 0 m)');
    assert.equal(await page.evaluate(() => window.__hmi.app.scene.static_obstacles.at(-1).box.width), w0);
    await page.fill('#sel-width', '2.5');
    await page.waitForSelector('#sel-error', { state: 'hidden', timeout: 5000 });
    assert.equal(await page.evaluate(() => window.__hmi.app.scene.static_obstacles.at(-1).box.width), 2.5);

    // The planning budget: (0, 60] s.
    await page.click('nav.tabs button[data-tab="run"]');
    await page.fill('#budget', '0');
    await page.click('#plan-btn');
    await page.waitForSelector('#plan-error', { state: 'visible', timeout: 5000 });
    assert.match(await page.textContent('#plan-error'), /Planning budget must be between 0 s and 60 s \(not 0 s\)/);
    await page.fill('#budget', '20');
    assert.deepEqual(sent, [], `nothing sent while a field is out of range: ${sent}`);

    // Deleting a stored scene asks first; cancelled, it stays.
    const created = await api(daemon, 'POST', '/api/v1/scenarios', { ...(await api(daemon, 'GET', `/api/v1/scenarios/${sceneId}`)).json.scenario, name: 'zz scene to delete' });
    assert.equal(created.status, 201);
    await page.click('nav.tabs button[data-tab="scene"]');
    await page.click('#scene-refresh');
    await page.waitForSelector(`#scene-list option[value="${created.json.id}"]`, { state: 'attached' });
    await page.selectOption('#scene-list', created.json.id);
    let dialog = new Promise((resolve) => page.once('dialog', (d) => { resolve(d.message()); void d.dismiss(); }));
    await page.click('#scene-delete');
    assert.match(await dialog, /^Delete the stored scene "zz scene to delete"\?/);
    assert.equal((await api(daemon, 'GET', `/api/v1/scenarios/${created.json.id}`)).status, 200, 'cancelled: still stored');
    dialog = new Promise((resolve) => page.once('dialog', (d) => { resolve(d.message()); void d.accept(); }));
    await page.click('#scene-delete');
    await dialog;
    await page.waitForSelector(`#scene-list option[value="${created.json.id}"]`, { state: 'detached', timeout: 5000 });
    assert.equal((await api(daemon, 'GET', `/api/v1/scenarios/${created.json.id}`)).status, 404, 'deleted once confirmed');
    page.off('request', onRequest);
    assert.deepEqual(errors, [], 'no page or console errors');
  });

  test('charts: clean ticks, all four in view during a run at 1366x768 (2x2); run controls and e-stop above the fold on a 768x1024 tablet', async () => {
    await loadDefaultScene();
    await lineUpStart(page);
    await planHere();
    await page.click('#run-start');
    let s = await waitState(page, (x) => x.runActive && x.lastState?.run_id === x.runId && x.plotted > 80, 'four seconds of the run plotted', 30000);
    const plots = await page.evaluate(() => [...document.querySelectorAll('#plots .plot')].map((e) => {
      const r = e.getBoundingClientRect();
      return { title: e.dataset.plot, x: r.x, y: r.y, w: r.width, h: r.height, visible: e.checkVisibility() };
    }));
    assert.equal(plots.length, 4);
    for (const p of plots) assert.ok(p.visible && p.y >= 0 && p.y + p.h <= 768 && p.x >= 0 && p.x + p.w <= 1366 && p.h > 100, `${p.title} in view: ${JSON.stringify(p)}`);
    // A 2x2 grid: two columns, two rows.
    assert.equal(new Set(plots.map((p) => Math.round(p.x))).size, 2, JSON.stringify(plots));
    assert.equal(new Set(plots.map((p) => Math.round(p.y))).size, 2, JSON.stringify(plots));
    assert.ok(await page.isVisible('#run-stop') && await page.isVisible('#estop'), 'controls in view with the charts');
    await screenshot(page, '32-run-charts-2x2');
    s = await state(page);
    for (const [i, axes] of s.plotTicks.entries()) {
      for (const [a, labels] of axes.entries()) {
        assert.ok(labels.length >= (a === 1 ? 2 : 1), `chart ${i} axis ${a}: enough ticks ${JSON.stringify(labels)}`);
        assert.equal(new Set(labels).size, labels.length, `chart ${i} axis ${a}: no repeated tick label ${JSON.stringify(labels)}`);
        for (const l of labels) assert.doesNotMatch(l, /^[-\u2212]0(\.0+)?$/, `chart ${i} axis ${a}: no "-0" in ${JSON.stringify(labels)}`);
      }
    }

    // Tablet, portrait: the run controls and the e-stop above the fold.
    await page.setViewportSize({ width: 768, height: 1024 });
    await page.waitForTimeout(300);  // the relayout: nothing to poll before the boxes are read
    for (const q of ['#run-start', '#run-stop', '#run-resume', '#estop', '#run-state']) {
      const b = await page.locator(q).boundingBox();
      assert.ok(b && b.y >= 0 && b.y + b.height <= 1024 && b.x >= 0 && b.x + b.width <= 768, `${q} above the fold: ${JSON.stringify(b)}`);
      assert.ok(await page.isVisible(q), `${q} visible`);
    }
    await screenshot(page, '33-tablet-run-controls');
    if ((await state(page)).runActive) await page.click('#run-stop');
    await waitState(page, (x) => !x.runActive, 'run ended', 60000);
    await page.setViewportSize({ width: 1366, height: 768 });
    assert.deepEqual(errors, [], 'no page or console errors');
  });
});
