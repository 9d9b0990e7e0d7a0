// End-to-end tests of the depot HMI in headless Debian chromium (playwright-core) against the real
// dockpilotd with the simulated truck. They assert on the DOM and on the state the app exposes
// (window.__hmi.state), never on pixels; screenshots of the main screens are saved as artefacts
// (build/test-artifacts/hmi/*.png, or $DOCKPILOT_ARTIFACTS).
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { api, ARTIFACTS, eventually, ROOT, launchBrowser, OPERATOR, screenshot, signIn, startDaemon, state, VIEWER, waitState } from './harness.mjs';

// CL-RRT: available in every daemon build (the cascade falls back to it on this scene anyway).
const PLANNER = process.env.HMI_E2E_PLANNER ?? 'clrrt';

/** The start pose typed into the editor: in front of door D3, lined up for one reverse. */
async function lineUpStart(page) {
  await page.click('nav.tabs button[data-tab="scene"]');
  await page.fill('#start-x', '28');
  await page.fill('#start-y', '24');
  await page.fill('#start-heading', '-90');
  await page.fill('#start-hitch', '0');
}

// Convex polygon geometry for the generator's checks (separating axes).
const boxPoly = (b) => [[-1, -1], [1, -1], [1, 1], [-1, 1]].map(([a, c]) => ({
  x: b.x + Math.cos(b.yaw) * a * b.length / 2 - Math.sin(b.yaw) * c * b.width / 2,
  y: b.y + Math.sin(b.yaw) * a * b.length / 2 + Math.cos(b.yaw) * c * b.width / 2,
}));
const polyOf = (o) => (o.box ? boxPoly(o.box) : o.polygon);
const slotPoly = (sl) => {
  const back = sl.back_offset ?? 3.6, d = sl.depth / 2 - back;
  return boxPoly({ x: sl.pose.x + Math.cos(sl.pose.yaw) * d, y: sl.pose.y + Math.sin(sl.pose.yaw) * d, yaw: sl.pose.yaw, length: sl.depth, width: sl.width });
};
function overlap(a, b) {
  for (const poly of [a, b])
    for (let i = 0; i < poly.length; ++i) {
      const p = poly[i], q = poly[(i + 1) % poly.length], nx = q.y - p.y, ny = p.x - q.x;
      const pa = a.map((r) => nx * r.x + ny * r.y), pb = b.map((r) => nx * r.x + ny * r.y);
      if (Math.max(...pa) < Math.min(...pb) || Math.max(...pb) < Math.min(...pa)) return false;
    }
  return true;
}

describe('depot HMI', { concurrency: false }, () => {
  let daemon, browser, page, firstPlanId;

  before(async () => {
    daemon = await startDaemon();
    browser = await launchBrowser();
    const ctx = await browser.newContext({ viewport: { width: 1400, height: 900 } });
    page = await ctx.newPage();
    page.on('pageerror', (e) => console.error('[page error]', e.message));
  });
  after(async () => {
    await browser?.close();
    if (daemon && process.exitCode) console.error(daemon.log().slice(-4000));
    await daemon?.stop();
    console.log(`screenshots in ${ARTIFACTS}`);
  });

  test('the daemon serves the HMI; an invalid token is refused with a readable error', async () => {
    await signIn(page, daemon.url, 'not-a-valid-token-at-all');
    // Shown, not only in the DOM (issue 15 item 4: the text was there but its element hidden).
    await page.waitForSelector('#login-error', { state: 'visible', timeout: 10000 });
    assert.ok(await page.isVisible('#login-error'), 'the refusal is visible');
    const msg = await page.textContent('#login-error');
    assert.match(msg, /refused/);
    assert.match(msg, /401/);
    assert.equal((await state(page)).role, null);
    assert.ok(await page.isVisible('#login'), 'the sign-in form stays');
    await screenshot(page, '00-invalid-token');

    // A stale token kept in sessionStorage (revoked since): the silent sign-in on load is refused
    // and says so, visibly.
    await page.evaluate(() => sessionStorage.setItem('dockpilot.token', 'revoked-token-of-yesterday'));
    await page.reload();
    await page.waitForSelector('#login-error', { state: 'visible', timeout: 10000 });
    assert.match(await page.textContent('#login-error'), /Signed out: .*refused.*401/);
    assert.ok(await page.isVisible('#login'));
    assert.equal(await page.evaluate(() => sessionStorage.getItem('dockpilot.token')), null, 'the stale token is dropped');
    await screenshot(page, '00b-stale-token');
  });

  test('operator: load the scene, plan, drive it to parked, see it in the history', async () => {
    await signIn(page, daemon.url, OPERATOR);
    await waitState(page, (s) => s.role === 'operator' && s.sceneId, 'sign-in and the seeded scene');
    assert.ok(!(await page.isVisible('#login')));
    // The token is kept for the session: a reload signs in again without asking.
    await page.reload();
    await waitState(page, (s) => s.role === 'operator' && s.sceneId, 'sign-in from sessionStorage');
    await waitState(page, (s) => s.link === 'open', 'telemetry connected');

    const options = await page.$$eval('#scene-list option', (o) => o.map((x) => ({ v: x.value, t: x.textContent })));
    const seeded = options.find((o) => /docking station \(default\)/i.test(o.t));
    assert.ok(options.some((o) => /from the yard entrance/.test(o.t)), 'both seed scenes stored');
    assert.ok(seeded, `seeded scene listed: ${JSON.stringify(options)}`);
    await page.selectOption('#scene-list', seeded.v);
    await page.click('#scene-load');
    let s = await waitState(page, (x) => x.sceneId === seeded.v, 'scene loaded');
    assert.equal(s.targetSlot, 'D3');
    assert.ok(s.obstacles >= 5);
    assert.equal(await page.inputValue('#slot'), 'D3');
    await screenshot(page, '01-scene');

    await lineUpStart(page);
    await page.click('nav.tabs button[data-tab="run"]');
    await page.selectOption('#planner', PLANNER);
    await page.fill('#budget', '20');
    await page.check('#want-tree');
    await page.click('#plan-btn');
    s = await waitState(page, (x) => x.planStatus && !['queued', 'running'].includes(x.planStatus), 'plan finished', 60000);
    assert.equal(s.planStatus, 'succeeded', `plan: ${await page.textContent('#plan-result')} ${await page.textContent('#plan-error')}`);
    assert.ok(s.maneuversDrawn >= 1, 'the path is drawn');
    firstPlanId = s.planId;
    assert.ok(await page.isVisible('#plan-result'));
    assert.match(await page.textContent('#plan-result'), /planner used/);
    assert.match(await page.textContent('#plan-maneuvers'), /\d+ \(\d+ forward, \d+ reverse\)/);
    await screenshot(page, '02-plan');

    assert.ok(await page.isEnabled('#run-start'));
    await page.click('#run-start');
    s = await waitState(page, (x) => x.runId && x.runTelemetry > 20 && x.plotted > 20, 'telemetry of the run', 20000);
    assert.ok(await page.isEnabled('#run-stop'));
    assert.match(await page.textContent('#run-status'), /maneuver \d+ of \d+/);
    await screenshot(page, '03-run-live');
    const runId = s.runId;

    s = await waitState(page, (x) => x.runStatus && x.runStatus !== 'active', 'run end', 240000);
    assert.equal(s.runStatus, 'parked', await page.textContent('#run-result'));
    assert.equal(await page.getAttribute('#run-result', 'data-status'), 'parked');
    assert.match(await page.textContent('#run-result'), /MAE_lat/);
    await screenshot(page, '04-run-parked');

    await page.click('nav.tabs button[data-tab="history"]');
    await page.waitForSelector(`#runs tr[data-run="${runId}"]`);
    assert.equal(await page.getAttribute(`#runs tr[data-run="${runId}"]`, 'data-status'), 'parked');
    await page.click(`#runs tr[data-run="${runId}"] .replay-btn`);
    s = await waitState(page, (x) => x.replaySamples > 100, 'replay loaded');
    const stored = await api(daemon, 'GET', `/api/v1/runs/${runId}`);
    assert.equal(s.replaySamples, stored.json.telemetry_samples, 'replay shows every stored sample');
    await page.fill('#replay-pos', '5');
    await page.dispatchEvent('#replay-pos', 'input');
    await screenshot(page, '05-history-replay');
  });

  test('scene editor: add, move and delete obstacles, drag the start pose, save through the API', async () => {
    await page.click('nav.tabs button[data-tab="scene"]');
    const before = await state(page);
    await page.selectOption('#obs-type', 'car');
    await page.click('#obs-add');
    let s = await waitState(page, (x) => x.obstacles === before.obstacles + 1, 'obstacle added');
    await page.fill('#sel-x', '50');
    await page.fill('#sel-y', '12');
    await page.fill('#sel-yaw', '30');
    s = await state(page);
    assert.ok(s.sceneDirty);

    // Drag the trailer (at its axle) 60 px to the right on the map.
    const box = await page.locator('#yard').boundingBox();
    const p0 = await page.evaluate(({ x, y }) => window.__hmi.test.toScreen(x, y), before.initial);
    await page.mouse.move(box.x + p0.x, box.y + p0.y);
    await page.mouse.down();
    await page.mouse.move(box.x + p0.x + 30, box.y + p0.y, { steps: 3 });
    await page.mouse.move(box.x + p0.x + 60, box.y + p0.y, { steps: 3 });
    await page.mouse.up();
    s = await state(page);
    assert.ok(s.initial.x > before.initial.x + 1, `start x moved: ${before.initial.x} -> ${s.initial.x}`);
    assert.ok(Math.abs(s.initial.y - before.initial.y) < 0.5);
    // Hitch angle from the form: beta - delta.
    await page.fill('#start-hitch', '10');
    s = await state(page);
    assert.ok(Math.abs(s.initial.beta - s.initial.delta - (10 * Math.PI) / 180) < 1e-6);
    await page.fill('#start-hitch', '0');

    await page.fill('#scene-name', 'edited by the e2e test');
    await page.click('#scene-save-as');
    s = await waitState(page, (x) => !x.sceneDirty && x.sceneId && x.sceneId !== before.sceneId, 'saved as new');
    const stored = await api(daemon, 'GET', `/api/v1/scenarios/${s.sceneId}`);
    assert.equal(stored.status, 200);
    assert.equal(stored.json.scenario.name, 'edited by the e2e test');
    const car = stored.json.scenario.static_obstacles.find((o) => o.type === 'car' && Math.abs(o.box.x - 50) < 1e-9);
    assert.ok(car, 'the new car is stored where the form put it');
    assert.ok(Math.abs(car.box.yaw - Math.PI / 6) < 1e-6);
    assert.ok(Math.abs(stored.json.scenario.initial.x - s.initial.x) < 1e-9);
    await screenshot(page, '06-scene-editor');

    // Select the car again by clicking it on the map (the drag selected the truck).
    const pc = await page.evaluate(() => window.__hmi.test.toScreen(50, 12));
    await page.mouse.click(box.x + pc.x, box.y + pc.y);
    await page.waitForSelector('#obs-selected:not([hidden])');
    assert.equal(await page.inputValue('#sel-type'), 'car');
    // A bad value from the form is refused in the page, the field named, nothing sent (issue 15).
    await page.fill('#sel-width', '-3');
    await page.click('#scene-save');
    await page.waitForFunction(() => document.querySelector('#scene-error').textContent.length > 0);
    assert.equal(await page.textContent('#scene-error'), 'Not sent: Obstacle width must be greater than 0 m (not -3 m)');
    assert.ok(await page.isVisible('#sel-error'));
    // One the page cannot see (set in the scene behind the form): the daemon's error appears
    // next to the save button.
    await page.fill('#sel-width', '2');
    await page.evaluate(() => {
      const app = window.__hmi.app;
      app.selectedObstacle().box.width = -3;
      app.markDirty();
    });
    await page.click('#scene-save');
    await page.waitForFunction(() => /422/.test(document.querySelector('#scene-error').textContent));
    assert.match(await page.textContent('#scene-error'), /422.*static_obstacles\/\d+\/box\/width/);
    // The obstacle the error names is the one selected.
    const named = /static_obstacles\/(\d+)/.exec(await page.textContent('#scene-error'))[1];
    assert.equal(await page.evaluate(() => JSON.stringify(window.__hmi.app.yard.selection)), JSON.stringify({ kind: 'static', index: +named }));
    assert.match(await page.textContent('#sel-id'), /car_/);
    await page.click('#obs-delete');
    s = await state(page);
    assert.equal(s.obstacles, before.obstacles);
    await page.click('#scene-save');
    await waitState(page, (x) => !x.sceneDirty, 'saved after deleting');
    assert.equal(await page.textContent('#scene-error'), '');

    // The case generation tool: seeded random obstacles of every type, clear of slots and start.
    await page.fill('#gen-seed', '3');
    await page.fill('#gen-count', '6');
    await page.click('#gen-random');
    s = await state(page);
    assert.equal(s.obstacles, before.obstacles + 6);
    const first = await page.evaluate(() => JSON.stringify(window.__hmi.app.scene.static_obstacles));
    await page.click('#gen-random');
    assert.equal(await page.evaluate(() => JSON.stringify(window.__hmi.app.scene.static_obstacles)), first, 'same seed, same scene');
    await page.fill('#gen-seed', '4');
    await page.click('#gen-random');
    assert.notEqual(await page.evaluate(() => JSON.stringify(window.__hmi.app.scene.static_obstacles)), first);
    assert.equal((await state(page)).obstacles, before.obstacles + 6, 'generated ones replace generated ones');
    // None of them touches a slot, the start pose or a hand-placed obstacle.
    const scene = await page.evaluate(() => window.__hmi.app.scene);
    const gen = scene.static_obstacles.filter((o) => /_r\d+$/.test(o.id));
    const kept = scene.static_obstacles.filter((o) => !/_r\d+$/.test(o.id));
    assert.equal(new Set(gen.map((o) => o.type)).size > 1, true, 'several types');
    for (const g of gen)
      for (const k of [...kept.map(polyOf), ...scene.slots.map(slotPoly)])
        assert.ok(!overlap(boxPoly(g.box), k), `${g.id} overlaps ${JSON.stringify(k)}`);
    await screenshot(page, '06b-random-obstacles');
  });

  test('no plan: the reason is said in words', async () => {
    await page.click('nav.tabs button[data-tab="scene"]');
    // Start pose inside the container stack.
    await page.fill('#start-x', '64');
    await page.fill('#start-y', '15');
    await page.click('nav.tabs button[data-tab="run"]');
    await page.selectOption('#planner', 'clrrt');
    await page.fill('#budget', '2');
    await page.click('#plan-btn');
    const s = await waitState(page, (x) => x.planStatus && !['queued', 'running'].includes(x.planStatus), 'plan finished', 30000);
    assert.equal(s.planStatus, 'failed');
    assert.equal(s.maneuversDrawn, 0);
    const text = await page.textContent('#plan-result');
    assert.match(text, /No plan\./);
    assert.match(text, /collides|blocked|No collision-free/);
    assert.ok(!(await page.isEnabled('#run-start')));
    await screenshot(page, '07-no-plan');

    // Select an earlier plan from the list instead (6.4): drawn again, ready to drive.
    await page.waitForSelector(`#plan-list option[value="${firstPlanId}"]`, { state: 'attached' });
    await page.selectOption('#plan-list', firstPlanId);
    const picked = await waitState(page, (x) => x.planId === firstPlanId && x.maneuversDrawn > 0, 'earlier plan selected');
    assert.equal(picked.planStatus, 'succeeded');
    assert.ok(await page.isEnabled('#run-start'));
  });

  test('the emergency stop stops the truck', async () => {
    const list = await api(daemon, 'GET', '/api/v1/scenarios');
    const seeded = list.json.scenarios.find((x) => /docking station \(default\)/i.test(x.name));
    await page.click('nav.tabs button[data-tab="scene"]');
    await page.selectOption('#scene-list', seeded.id);
    await page.click('#scene-load');
    await waitState(page, (x) => x.sceneId === seeded.id && !x.sceneDirty, 'scene reloaded');
    await lineUpStart(page);
    await page.click('nav.tabs button[data-tab="run"]');
    await page.selectOption('#planner', PLANNER);
    await page.fill('#budget', '20');
    await page.click('#plan-btn');
    await waitState(page, (x) => x.planStatus === 'succeeded', 'plan', 60000);
    await page.click('#run-start');
    // Moving, and 2 m away from the start (so the resumed plan's start tells the two apart).
    await waitState(page, (x) => x.runActive && Math.abs(x.lastState?.state.v ?? 0) > 0.3 &&
                                 Math.hypot(x.lastState.state.x_trailer - 28, x.lastState.state.y_trailer - 24) > 2,
                    'truck moving', 30000);
    assert.ok(await page.isVisible('#estop'));
    await page.click('#estop');
    let s = await waitState(page, (x) => x.runStatus === 'emergency_stopped', 'run emergency-stopped', 20000);
    s = await waitState(page, (x) => Math.abs(x.lastState.state.v) < 1e-3, 'truck standing', 10000);
    // It stays put.
    const p = s.lastState.state;
    await new Promise((r) => setTimeout(r, 1000));  // under test: it stays put for 1 s
    s = await state(page);
    assert.ok(Math.hypot(s.lastState.state.x_truck - p.x_truck, s.lastState.state.y_truck - p.y_truck) < 1e-3);
    assert.match(await page.textContent('#estop-msg'), /Emergency stop/);
    const run = await api(daemon, 'GET', `/api/v1/runs/${s.runId}`);
    assert.equal(run.json.status, 'emergency_stopped');
    // The stop latches: no resume, no new run, until an operator resets it (after a confirm).
    s = await waitState(page, (x) => x.estopLatched, 'e-stop latched', 5000);
    assert.ok(await page.isVisible('#estop-latch'));
    assert.ok(await page.isDisabled('#run-resume'), 'resume refused while latched');
    assert.ok(await page.isDisabled('#run-start'), 'start refused while latched');
    const refused = await api(daemon, 'POST', '/api/v1/runs', { plan_id: s.planId });
    assert.equal(refused.status, 409);
    assert.equal(refused.json.error, 'emergency_stop_latched');
    await screenshot(page, '08-emergency-stop');
    const dialog = new Promise((resolve) => page.once('dialog', (d) => { resolve(d.message()); void d.accept(); }));
    await page.click('#estop-reset');
    assert.match(await dialog, /Reset the emergency stop/);
    s = await waitState(page, (x) => !x.estopLatched, 'e-stop reset', 10000);
    assert.equal((await api(daemon, 'GET', '/api/v1/health')).json.emergency_stop.latched, false);
    assert.equal(s.runActive, false, 'the reset does not start the truck');
    assert.ok(await page.isEnabled('#run-resume'), 'resume offered after the reset');

    // Resume: a new plan from where the truck stands, driven to the slot.
    const stoppedRun = s.runId;
    await page.click('#run-resume');
    s = await waitState(page, (x) => x.runId && x.runId !== stoppedRun, 'resumed run', 60000);
    const plan = await api(daemon, 'GET', `/api/v1/plans/${s.planId}`);
    const first = plan.json.plan.maneuvers[0].samples[0];
    assert.ok(Math.hypot(first.x_trailer - 28, first.y_trailer - 24) > 1.5, 'not from the scene start');
    assert.ok(Math.hypot(first.x_trailer - p.x_trailer, first.y_trailer - p.y_trailer) < 0.5, `the new plan starts at the stopped pose: plan ${JSON.stringify(first)} stopped ${JSON.stringify(p)}`);
    s = await waitState(page, (x) => x.runStatus && x.runStatus !== 'active', 'resumed run end', 120000);
    assert.equal(s.runStatus, 'parked', await page.textContent('#run-result'));
  });

  test('a lost WebSocket reconnects and says so', async () => {
    await page.evaluate(() => window.__hmi.test.dropSocket());
    await page.waitForFunction(() => /lost|reconnecting/.test(document.querySelector('#link').textContent));
    const before = (await state(page)).telemetryCount;
    await waitState(page, (x) => x.link === 'open' && x.telemetryCount > before + 5, 'reconnected', 15000);
  });

  test('moving objects pushed by a fleet system appear on the map', async () => {
    const push = await api(daemon, 'POST', '/api/v1/dynamic-objects', {
      objects: [{ id: 'walker', type: 'pedestrian', length: 0.6, width: 0.6, pose: { x: 40, y: 20, yaw: 0 },
                  prediction: [{ t: 0, pose: { x: 40, y: 20, yaw: 0 } }, { t: 5, pose: { x: 45, y: 20, yaw: 0 } }] }],
    });
    assert.equal(push.status, 202);
    await waitState(page, (x) => x.liveObjects.includes('walker (live)'), 'live object drawn', 10000);
  });

  test('an object in the way pauses the run; the HMI says why, and the run parks once it is gone', async () => {
    await page.click('nav.tabs button[data-tab="run"]');
    await page.selectOption('#planner', PLANNER);
    await page.fill('#budget', '20');
    await page.click('#plan-btn');
    await waitState(page, (x) => x.planStatus === 'succeeded', 'plan', 60000);
    // A crate standing on the planned path, half way along its last maneuver (this push replaces
    // the walker of the test before).
    const maneuvers = await page.evaluate(() => window.__hmi.app.plan.plan.maneuvers);
    const last = maneuvers[maneuvers.length - 1].samples;
    const at = last[Math.floor(last.length / 2)];
    const push = await api(daemon, 'POST', '/api/v1/dynamic-objects', {
      objects: [{ id: 'crate', type: 'generic', length: 1, width: 1, pose: { x: at.x_trailer, y: at.y_trailer, yaw: 0 } }],
    });
    assert.equal(push.status, 202);
    await page.click('#run-start');
    const s = await waitState(page, (x) => x.runActive && x.lastState?.state.state === 'paused' &&
                                           ['smooth_stop', 'emergency_stop'].includes(x.replanAction), 'run paused', 40000);
    assert.ok(await page.isVisible('#run-replan'));
    assert.match(await page.textContent('#run-replan'), /(Stopping|Emergency braking) for a moving object: .*crate/);
    const run = await api(daemon, 'GET', `/api/v1/runs/${s.runId}`);
    assert.equal(run.json.live.state, 'paused');
    assert.match(run.json.live.paused, /crate/);
    await screenshot(page, '08b-paused-for-object');
    assert.equal((await api(daemon, 'DELETE', '/api/v1/dynamic-objects/crate')).status, 204);
    await waitState(page, (x) => x.replanAction === 'resumed', 'resumed', 30000);
    assert.match(await page.textContent('#run-replan'), /Driving on/);
    const end = await waitState(page, (x) => x.runStatus && x.runStatus !== 'active', 'run end', 120000);
    assert.equal(end.runStatus, 'parked', await page.textContent('#run-result'));
  });

  test('a viewer token hides the operator controls', async () => {
    await page.click('#signout');
    await signIn(page, daemon.url, VIEWER);
    await waitState(page, (x) => x.role === 'viewer', 'viewer sign-in');
    for (const sel of ['#plan-btn', '#run-start', '#run-stop', '#scene-save', '#obs-add', '#scene-new'])
      assert.ok(!(await page.isVisible(sel)), `${sel} hidden for a viewer`);
    assert.ok(await page.isVisible('#estop'), 'the emergency stop stays');
    await page.click('nav.tabs button[data-tab="scene"]');
    for (const sel of ['#start-x', '#start-hitch', '#slot', '#scene-name'])
      assert.ok(await page.isDisabled(sel), `${sel} read-only for a viewer`);
    assert.equal((await state(page)).role, 'viewer');
    assert.ok(await page.isVisible('#yard'));
    assert.match(await page.textContent('#who'), /viewer/);
    await page.click('nav.tabs button[data-tab="history"]');
    await page.waitForSelector('#runs tbody tr');
    await screenshot(page, '09-viewer');

    // Tablet, portrait: map above the panel, the emergency stop still in view.
    await page.setViewportSize({ width: 820, height: 1180 });
    await page.click('nav.tabs button[data-tab="run"]');
    assert.ok(await page.isVisible('#estop'));
    const estop = await page.locator('#estop').boundingBox();
    assert.ok(estop.y >= 0 && estop.y + estop.height <= 1180 && estop.width >= 120, JSON.stringify(estop));
    // The map refits to the new window (the user had not panned or zoomed in this session); the
    // refit shows in nothing the test can poll before it compares positions: 300 ms for it.
    await page.waitForTimeout(300);
    const yb = await page.locator('#yard').boundingBox();
    for (const [x, y] of [[0, 0], [70, 50]]) {
      const p = await page.evaluate(([x, y]) => window.__hmi.test.toScreen(x, y), [x, y]);
      assert.ok(p.x >= -1 && p.x <= yb.width + 1 && p.y >= -1 && p.y <= yb.height + 1, `workspace corner (${x}, ${y}) in view: ${JSON.stringify(p)} of ${JSON.stringify(yb)}`);
    }
    await screenshot(page, '10-tablet-viewer');
  });
});

// Issue 15: live state that cannot lie. A daemon of its own: these tests freeze it (SIGSTOP) and
// leave a run behind, which must not touch the tests above.
describe('depot HMI: live state after a reload and a stalled stream', { concurrency: false }, () => {
  let daemon, browser, page, sceneId, planId, runId;
  const errors = [];

  before(async () => {
    daemon = await startDaemon();
    browser = await launchBrowser();
    const ctx = await browser.newContext({ viewport: { width: 1366, height: 768 } });
    page = await ctx.newPage();
    page.on('pageerror', (e) => { errors.push(e.message); console.error('[page error]', e.message); });
  });
  after(async () => {
    if (daemon) { try { process.kill(daemon.pid, 'SIGCONT'); } catch { /* gone */ } }
    await browser?.close();
    if (daemon && process.exitCode) console.error(daemon.log().slice(-4000));
    await daemon?.stop();
  });

  test('a page opened or reloaded during a run shows the run\'s scene and plan', async () => {
    // A stored scene that is NOT the first of the list (the page used to show the first one): the
    // default scene under a name sorting last, planned and driven through the API.
    const doc = JSON.parse(readFileSync(path.join(ROOT, 'data/scenes/docking_station.json'), 'utf8'));
    doc.name = 'zz e2e run scene (reload)';
    const created = await api(daemon, 'POST', '/api/v1/scenarios', doc);
    assert.equal(created.status, 201, JSON.stringify(created.json));
    sceneId = created.json.id;
    const job = await api(daemon, 'POST', '/api/v1/plans', { planner: PLANNER, scenario_id: sceneId, slot: doc.target_slot, budget_s: 20 });
    assert.equal(job.status, 202, JSON.stringify(job.json));
    planId = job.json.id;
    let plan;
    await eventually(async () => {
      plan = await api(daemon, 'GET', `/api/v1/plans/${planId}`);
      return !['queued', 'running'].includes(plan.json.status);
    }, 60000, 200);
    assert.equal(plan.json.status, 'succeeded', JSON.stringify(plan.json));
    const run = await api(daemon, 'POST', '/api/v1/runs', { plan_id: planId });
    assert.equal(run.status, 201, JSON.stringify(run.json));
    runId = run.json.id;

    // A late sign-in (viewer), then reloads: each time the run's scene and its plan, drawn.
    await signIn(page, daemon.url, VIEWER);
    for (let i = 0; i < 3; ++i) {
      if (i) await page.reload();
      const s = await waitState(page, (x) => x.role === 'viewer' && x.runId === runId && x.sceneId === sceneId && x.planId === planId && x.maneuversDrawn > 0 && x.runTelemetry > 3,
                                `the run's scene and plan (page load ${i + 1})`, 20000);
      assert.equal(s.runActive, true);
      assert.equal(s.maneuversDrawn, plan.json.plan.maneuvers.length, 'every maneuver of the run\'s plan drawn');
      // What the user sees: the scene's name in the form and the stored scene selected.
      await page.click('nav.tabs button[data-tab="scene"]');
      assert.ok(await page.isVisible('#scene-name'));
      assert.equal(await page.inputValue('#scene-name'), doc.name);
      assert.equal(await page.inputValue('#scene-list'), sceneId);
      // Still the run's plan a moment later (the first scene's late load used to clear it).
      const later = await waitState(page, (x) => x.runTelemetry > s.runTelemetry + 10, 'more telemetry of the run', 10000);
      assert.equal(later.planId, planId);
      assert.equal(later.sceneId, sceneId);
      assert.equal(later.maneuversDrawn, plan.json.plan.maneuvers.length);
      await page.click('nav.tabs button[data-tab="run"]');
      assert.match(await page.textContent('#run-status'), /maneuver \d+ of \d+/);
    }
    await screenshot(page, '11-reload-mid-run');
  });

  test('a frozen daemon turns the live badge red "stale" and greys the live values; live again after', async () => {
    let s = await state(page);
    assert.equal(s.runActive, true, 'still during the run');
    assert.match(await page.textContent('#link'), /telemetry: live/);
    assert.equal(await page.getAttribute('#link', 'data-state'), 'open');
    const grey = () => page.evaluate(() => getComputedStyle(document.querySelector('#truck-state')).color);
    const liveColour = await grey();
    process.kill(daemon.pid, 'SIGSTOP');
    try {
      await page.waitForFunction(() => document.querySelector('#link').dataset.state === 'stale', null, { timeout: 5000 });
      assert.ok(await page.isVisible('#link'), 'the badge is shown');
      // The age counts up while frozen.
      await page.waitForFunction(() => /stale \((\d+\.\d) s\)/.test(document.querySelector('#link').textContent) &&
                                       parseFloat(/stale \((\d+\.\d) s\)/.exec(document.querySelector('#link').textContent)[1]) >= 1.0,
                                 null, { timeout: 5000 });
      assert.match(await page.textContent('#link'), /^telemetry: stale \(\d+\.\d s\)$/);
      const badge = await page.evaluate(() => getComputedStyle(document.querySelector('#link')).backgroundColor);
      assert.equal(badge, 'rgb(224, 49, 49)', 'red');
      assert.ok(await page.isVisible('#truck-state'), 'the last values stay shown');
      assert.notEqual(await grey(), liveColour, 'greyed');
      assert.equal(await grey(), 'rgb(173, 181, 189)');
      s = await state(page);
      assert.equal(s.stale, true);
      await screenshot(page, '12-stale-telemetry');
    } finally {
      process.kill(daemon.pid, 'SIGCONT');
    }
    await page.waitForFunction(() => document.querySelector('#link').dataset.state === 'open', null, { timeout: 10000 });
    assert.match(await page.textContent('#link'), /telemetry: live/);
    await page.waitForFunction((c) => getComputedStyle(document.querySelector('#truck-state')).color === c, liveColour, { timeout: 5000 });
    const before = (await state(page)).telemetryCount;
    s = await waitState(page, (x) => !x.stale && x.telemetryCount > before + 5, 'telemetry flowing again', 10000);
    assert.ok(s.telemetryAgeMs < 300, `age ${s.telemetryAgeMs} ms`);
    assert.deepEqual(errors, [], 'no page errors');
  });
});
