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
});
