// End-to-end tests of the depot HMI (issue 15, last items): path select as a real choice between
// alternative plans of one request, the replay drawn from the stored run only with its controls in
// view, the history filter, and the layout leftovers (the simulated truck inside the yard at the
// first sign-in, lists inside the panel, map labels that do not overlap). Headless Debian chromium
// (playwright-core) against the real dockpilotd with the simulated truck at 5x real time; they
// assert what the user sees (visible elements, their boxes), screenshots 40-49 in
// build/test-artifacts/hmi (or $DOCKPILOT_ARTIFACTS). No page error or console error is allowed.
import assert from 'node:assert/strict';
import { after, before, describe, test } from 'node:test';
import { api, ARTIFACTS, launchBrowser, OPERATOR, screenshot, signIn, startDaemon, state, waitState } from './harness.mjs';

/** The element's box lies inside the viewport and it is visible. */
async function inView(page, sel, vw, vh) {
  const loc = page.locator(sel).first();
  assert.ok(await loc.isVisible(), `${sel} visible`);
  const b = await loc.boundingBox();
  assert.ok(b && b.x >= 0 && b.y >= 0 && b.x + b.width <= vw && b.y + b.height <= vh, `${sel} in view: ${JSON.stringify(b)}`);
  return b;
}

describe('depot HMI: alternatives, replay, layout', { concurrency: false }, () => {
  let daemon, browser, page, sceneId, scene;
  const errors = [];
  const W = 1400, H = 900;
  let chosen = null; // { group, second, runId }

  before(async () => {
    daemon = await startDaemon({ sim: { time_scale: 5 } });
    browser = await launchBrowser();
    const ctx = await browser.newContext({ viewport: { width: W, height: H } });
    page = await ctx.newPage();
    page.on('pageerror', (e) => { errors.push(`page error: ${e.message}`); console.error('[page error]', e.message); });
    page.on('console', (m) => { if (m.type() === 'error') { errors.push(`console: ${m.text()}`); console.error('[console error]', m.text()); } });
    const list = await api(daemon, 'GET', '/api/v1/scenarios');
    sceneId = list.json.scenarios.find((x) => /docking station \(default\)/i.test(x.name)).id;
    scene = (await api(daemon, 'GET', `/api/v1/scenarios/${sceneId}`)).json.scenario;
  });
  after(async () => {
    await browser?.close();
    if (daemon && process.exitCode) console.error(daemon.log().slice(-4000));
    await daemon?.stop();
    console.log(`screenshots in ${ARTIFACTS}`);
  });

  test('first sign-in: the simulated truck stands inside the yard at the scene start; lists inside the panel; map labels do not overlap', async () => {
    await signIn(page, daemon.url, OPERATOR);
    const s = await waitState(page, (x) => x.role === 'operator' && x.lastState && x.sceneId, 'signed in with telemetry');
    const t = s.lastState.state;
    const ws = scene.workspace;
    // Both axles well inside the workspace, at the default scene's start (no ghost).
    for (const [x, y] of [[t.x_trailer, t.y_trailer], [t.x_truck, t.y_truck]])
      assert.ok(x > ws.x_min + 2 && x < ws.x_max - 2 && y > ws.y_min + 2 && y < ws.y_max - 2, `truck inside the yard: ${x}, ${y}`);
    assert.ok(Math.hypot(t.x_trailer - scene.initial.x, t.y_trailer - scene.initial.y) < 0.5, 'at the scene start');
    assert.equal(s.startGhost, false, 'no scene-start ghost: the truck stands at the start');
    const truckOnScreen = await page.evaluate(({ x, y }) => window.__hmi.test.toScreen(x, y), { x: t.x_trailer, y: t.y_trailer });
    const map = await page.locator('#yard').boundingBox();
    assert.ok(truckOnScreen.x > 0 && truckOnScreen.x < map.width && truckOnScreen.y > 0 && truckOnScreen.y < map.height, 'the truck is on the visible map');
    await screenshot(page, '40-first-sign-in-truck-in-yard');

    // Every list on every tab inside the panel (none cut off at its edge).
    const panel = await page.locator('#panel').boundingBox();
    for (const tab of ['scene', 'run', 'history']) {
      await page.click(`nav.tabs button[data-tab="${tab}"]`);
      const boxes = await page.$$eval('#panel select', (els) => els.filter((e) => e.checkVisibility()).map((e) => { const r = e.getBoundingClientRect(); return { id: e.id, x: r.x, w: r.width }; }));
      assert.ok(boxes.length > 0, `lists on the ${tab} tab`);
      for (const b of boxes) assert.ok(b.x >= panel.x - 0.5 && b.x + b.w <= panel.x + panel.width + 0.5, `${b.id} inside the panel (${tab}): ${JSON.stringify(b)} panel ${JSON.stringify(panel)}`);
    }

    // Zoomed in, the obstacle names: none drawn over another label.
    await page.mouse.move(map.x + map.width / 2, map.y + map.height / 2);
    for (let i = 0; i < 6; ++i) await page.mouse.wheel(0, -300);
    await page.waitForTimeout(300);
    const labels = (await state(page)).obstacleLabels;
    assert.ok(labels.drawn > 0, `labels drawn: ${JSON.stringify(labels)}`);
    const bx = labels.boxes;
    for (let i = 0; i < bx.length; ++i)
      for (let j = i + 1; j < bx.length; ++j) {
        const a = bx[i], b = bx[j];
        assert.ok(!(a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1), `labels ${i} and ${j} overlap: ${JSON.stringify([a, b])}`);
      }
    await screenshot(page, '41-map-labels-zoomed');
    await page.click('#zoom-fit');
  });

  test('path select: several alternatives of one request side by side; choosing the second drives that one', async () => {
    await page.click('nav.tabs button[data-tab="run"]');
    await page.selectOption('#planner', 'clrrt');
    await page.fill('#budget', '20');
    await page.fill('#alternatives', '3');
    await page.click('#plan-btn');
    let s = await waitState(page, (x) => x.planStatus && !['queued', 'running'].includes(x.planStatus), 'plan finished', 60000);
    assert.equal(s.planStatus, 'succeeded', await page.textContent('#plan-result'));
    s = await waitState(page, (x) => x.alternatives.length >= 2 && x.alternativesDrawn.length === x.alternatives.length, 'alternatives drawn', 30000);
    const group = s.planId;
    assert.equal(s.alternatives[0], group, 'the first alternative is the plan itself');
    // The API: the group lists them, each a plan of its own pointing back to it.
    const view = (await api(daemon, 'GET', `/api/v1/plans/${group}`)).json;
    assert.deepEqual(view.alternatives.map((a) => a.id), s.alternatives);
    for (const a of view.alternatives) {
      for (const k of ['length_m', 'reverse_m', 'direction_changes', 'duration_s', 'cost']) assert.equal(typeof a[k], 'number', `${k} of ${a.id}`);
      assert.ok(a.clearance_m === null || a.clearance_m >= 0);
      if (a.id !== group) {
        const p = (await api(daemon, 'GET', `/api/v1/plans/${a.id}`)).json;
        assert.equal(p.status, 'succeeded');
        assert.equal(p.alternative_of, group);
        assert.ok(p.plan.maneuvers.length > 0);
      }
    }
    // The table: one visible row per alternative, its figures, the first chosen.
    await page.locator('#plan-alternatives').scrollIntoViewIfNeeded();
    assert.ok(await page.isVisible('#plan-alternatives'), 'the alternatives table is shown');
    const rows = await page.$$eval('#plan-alternatives tbody tr', (trs) => trs.map((tr) => ({ id: tr.dataset.planId, chosen: tr.getAttribute('aria-selected') === 'true', cells: [...tr.cells].map((c) => c.textContent.trim()), visible: tr.checkVisibility() })));
    assert.equal(rows.length, s.alternatives.length);
    assert.ok(rows.every((r) => r.visible && r.cells.length === 8 && /^\d+\.\d$/.test(r.cells[2])), JSON.stringify(rows));
    assert.deepEqual(rows.map((r) => r.chosen), rows.map((_, i) => i === 0));
    assert.equal(s.selectedAlternative, group, 'the first one bold on the map');
    // Every column in view: the table fits the panel (no sideways scrolling to read a figure).
    const fit = await page.$eval('#plan-alternatives', (t) => ({ table: t.scrollWidth, wrap: t.parentElement.clientWidth }));
    assert.ok(fit.table <= fit.wrap + 1, `the table fits the panel: ${JSON.stringify(fit)}`);
    await screenshot(page, '42-plan-alternatives');

    // Choose the second: it is the plan on the map and in the table.
    const second = s.alternatives[1];
    await page.check(`#plan-alternatives tr[data-plan-id="${second}"] input[type=radio]`);
    s = await waitState(page, (x) => x.planId === second && x.selectedAlternative === second, 'second chosen');
    assert.equal(await page.getAttribute(`#plan-alternatives tr[data-plan-id="${second}"]`, 'aria-selected'), 'true');
    assert.match(await page.textContent(`#plan-alternatives tr[data-plan-id="${second}"]`), /\(chosen\)/);
    assert.equal(s.alternativesDrawn.length, s.alternatives.length, 'all still drawn');
    const secondPlan = (await api(daemon, 'GET', `/api/v1/plans/${second}`)).json.plan;
    assert.equal(s.maneuversDrawn, secondPlan.maneuvers.length, 'the second plan drawn with its maneuvers');
    await screenshot(page, '43-second-alternative-chosen');

    // Picked again from the plans list, an alternative brings the whole choice back.
    await page.selectOption('#plan-list', s.alternatives[2] ?? group);
    s = await waitState(page, (x) => x.planId === (x.alternatives[2] ?? group) && x.alternativesDrawn.length === x.alternatives.length, 'picked from the list');
    assert.ok(s.alternatives.length >= 2, 'the choice is back');
    await page.check(`#plan-alternatives tr[data-plan-id="${second}"] input[type=radio]`);
    s = await waitState(page, (x) => x.planId === second && x.selectedAlternative === second, 'second chosen again');

    await page.click('#run-start');
    s = await waitState(page, (x) => x.runId, 'run started');
    const run = (await api(daemon, 'GET', `/api/v1/runs/${s.runId}`)).json;
    assert.equal(run.plan_id, second, 'the run drives the chosen alternative');
    assert.ok(await page.isHidden('#plan-alternatives') || (await page.$$eval('#plan-alternatives input[type=radio]', (r) => r.every((x) => x.disabled))), 'no choosing during the run');
    s = await waitState(page, (x) => !x.runActive && x.runStatus && x.runStatus !== 'active', 'run ended', 240000);
    assert.ok(['parked', 'failed'].includes(s.runStatus), `drove to its end: ${s.runStatus}`);
    chosen = { group, second, runId: s.runId };
  });

  test('replay: drawn from the stored run only, controls in view, the slider moves the drawn truck; history filterable', async () => {
    assert.ok(chosen, 'a run to replay');
    await page.click('nav.tabs button[data-tab="history"]');
    await page.click('#history-refresh');
    const row = `#runs tr[data-run="${chosen.runId}"]`;
    await page.waitForSelector(row);
    // The Replay button in view, not off to the right of the table.
    await inView(page, `${row} .replay-btn`, W, H);
    const panel = await page.locator('#panel').boundingBox();
    const btn = await page.locator(`${row} .replay-btn`).boundingBox();
    assert.ok(btn.x + btn.width <= panel.x + panel.width, 'the Replay button inside the panel');
    await page.click(`${row} .replay-btn`);
    let s = await waitState(page, (x) => x.replaySamples > 100 && x.replaying, 'replay loaded');
    for (const q of ['#replay-play', '#replay-pos', '#replay-close', '#replay-status']) await inView(page, q, W, H);

    const live = s.lastState.state;
    const at = async (t0) => {
      const t = Math.round(t0 * 20) / 20; // the slider's step, 0.05 s
      await page.fill('#replay-pos', String(t));
      await page.dispatchEvent('#replay-pos', 'input');
      return waitState(page, (x) => x.replayAt && Math.abs(x.replayAt.t - t) < 0.2, `replay at ${t}`);
    };
    const s1 = await at(1);
    assert.deepEqual([s1.drawnTruck.x, s1.drawnTruck.y], [s1.replayAt.x, s1.replayAt.y], 'the drawn truck is the replayed sample');
    assert.ok(Math.hypot(s1.drawnTruck.x - live.x_trailer, s1.drawnTruck.y - live.y_trailer) > 2, 'not the live truck (parked at the end)');
    await screenshot(page, '44-replay-at-1s');
    const tEnd = parseFloat(await page.getAttribute('#replay-pos', 'max'));
    const s2 = await at(tEnd / 2);
    assert.ok(Math.hypot(s2.drawnTruck.x - s1.drawnTruck.x, s2.drawnTruck.y - s1.drawnTruck.y) > 1, 'the slider moved the drawn truck');
    assert.ok(s2.trailPoints > s1.trailPoints, `the trace grows with the slider: ${s1.trailPoints} -> ${s2.trailPoints}`);
    // Paused: live telemetry keeps coming, the map still shows the slider's truck.
    const n0 = s2.telemetryCount;
    const s3 = await waitState(page, (x) => x.telemetryCount > n0 + 5, 'live telemetry meanwhile');
    assert.deepEqual(s3.drawnTruck, s2.drawnTruck, 'paused replay: the slider position, not the live truck');
    assert.equal(s3.liveObjectsDrawn, 0, 'nothing live drawn');
    assert.equal(await page.textContent('#legend-truck'), 'truck (replay)', 'the legend says the truck is the replay');
    await screenshot(page, '45-replay-paused-midway');
    // Back to the start of the run: the trace is the stored run's up to there, no stray rest.
    const s4 = await at(0.5);
    assert.ok(s4.trailPoints < s2.trailPoints, 'the trace shrinks back with the slider');
    // Play at 4x moves it.
    await page.click('#replay-play');
    const s5 = await waitState(page, (x) => x.replayAt && x.replayAt.t > 3, 'playing');
    assert.ok(Math.hypot(s5.drawnTruck.x - s4.drawnTruck.x, s5.drawnTruck.y - s4.drawnTruck.y) > 0.2);
    await page.click('#replay-play');
    // Back to live: the live truck, no replay trace left.
    await page.click('#replay-close');
    const s6 = await waitState(page, (x) => !x.replaying && x.drawnTruck && Math.hypot(x.drawnTruck.x - x.lastState.state.x_trailer, x.drawnTruck.y - x.lastState.state.y_trailer) < 0.05, 'live again');
    assert.ok(s6.trailPoints <= 1, `no stray trace: ${s6.trailPoints}`);
    assert.ok(await page.isHidden('#replay'));
    assert.equal(await page.textContent('#legend-truck'), 'truck (live)');
    await screenshot(page, '46-back-to-live');

    // The filter: only the runs of the chosen outcome.
    const statuses = await page.$$eval('#runs tbody tr', (trs) => trs.map((tr) => tr.dataset.status));
    await page.selectOption('#history-filter', statuses[0] === 'parked' ? 'parked' : 'missed');
    const shown = await page.$$eval('#runs tbody tr', (trs) => trs.filter((tr) => tr.checkVisibility()).map((tr) => tr.dataset.status));
    assert.ok(shown.length >= 1 && shown.every((x) => x === statuses[0]), JSON.stringify(shown));
    await page.selectOption('#history-filter', 'estop');
    assert.equal(await page.$$eval('#runs tbody tr', (trs) => trs.filter((tr) => tr.checkVisibility()).length), 0, 'no e-stopped run shown');
    assert.match(await page.textContent('#history-status'), /^0 of \d+ runs$/);
    await screenshot(page, '47-history-filtered');
    await page.selectOption('#history-filter', '');
    assert.equal(await page.$$eval('#runs tbody tr', (trs) => trs.filter((tr) => tr.checkVisibility()).length), statuses.length);
    assert.deepEqual(errors, [], 'no page or console errors');
  });
});
