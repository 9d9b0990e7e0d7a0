// Responsiveness benchmark of the HMI map: a 2000-node search tree, the plan with its swept paths
// and the live truck driven by the real daemon's 20 Hz telemetry, with the whole map (static layer
// included) redrawn on every animation frame - the worst case, as while panning. Counts
// requestAnimationFrame callbacks in headless Debian chromium and PRINTS frames per second.
// Target > 30 FPS; exits non-zero only below a loose floor (--floor, default 10 FPS), since the
// figure depends on the machine's load.
//   node tests/web/hmi_fps.mjs [--seconds 5] [--floor 10] [--nodes 2000]
import { api, launchBrowser, OPERATOR, screenshot, signIn, startDaemon, waitState } from './harness.mjs';

const arg = (name, def) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? parseFloat(process.argv[i + 1]) : def;
};
const SECONDS = arg('seconds', 5);
const FLOOR = arg('floor', 10);
const NODES = arg('nodes', 2000);

/** A deterministic CL-RRT-like tree: each node hangs off an earlier one by a short curved edge. */
function syntheticTree(n, ws) {
  let seed = 12345;
  const rnd = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  const nodes = [{ x: (ws.x_min + ws.x_max) / 2, y: (ws.y_min + ws.y_max) / 3, yaw: 0 }];
  const edges = [];
  while (nodes.length < n) {
    const from = nodes[Math.floor(rnd() * nodes.length)];
    const dir = rnd() < 0.5 ? 1 : -1;
    const k = (rnd() - 0.5) * 0.3;
    let { x, y, yaw } = from;
    const pts = [[x, y]];
    for (let i = 0; i < 10; ++i) {
      yaw += k * 0.8 * dir;
      x = Math.min(ws.x_max, Math.max(ws.x_min, x + dir * 0.8 * Math.cos(yaw)));
      y = Math.min(ws.y_max, Math.max(ws.y_min, y + dir * 0.8 * Math.sin(yaw)));
      pts.push([x, y]);
    }
    nodes.push({ x, y, yaw });
    edges.push({ direction: dir > 0 ? 'forward' : 'reverse', truck: pts });
  }
  return edges;
}

const daemon = await startDaemon();
const browser = await launchBrowser();
let code = 0;
try {
  const page = await (await browser.newContext({ viewport: { width: 1400, height: 900 } })).newPage();
  await signIn(page, daemon.url, OPERATOR);
  await waitState(page, (s) => s.role === 'operator' && s.sceneId && s.link === 'open', 'sign-in');
  // The multi-maneuver scene: a forward and a reverse maneuver with their swept areas on the map.
  const entry = (await api(daemon, 'GET', '/api/v1/scenarios')).json.scenarios.find((x) => /yard entrance/.test(x.name));
  await page.selectOption('#scene-list', entry.id);
  await page.click('#scene-load');
  await waitState(page, (s) => s.sceneId === entry.id, 'scene loaded');
  const scene = (await api(daemon, 'GET', `/api/v1/scenarios/${entry.id}`)).json.scenario;
  await page.click('nav.tabs button[data-tab="run"]');
  await page.selectOption('#planner', 'clrrt');
  await page.fill('#budget', '20');
  await page.click('#plan-btn');
  const planned = await waitState(page, (s) => s.planStatus && !['queued', 'running'].includes(s.planStatus), 'plan', 60000);
  if (planned.planStatus !== 'succeeded') throw new Error(`no plan: ${planned.planOutcome}`);
  await page.evaluate((edges) => window.__hmi.test.setTree(edges), syntheticTree(NODES + 1, scene.workspace));
  await page.click('#run-start');
  await waitState(page, (s) => s.runTelemetry > 5, 'run telemetry', 20000);

  const measure = (full) =>
    page.evaluate(
      async ({ seconds, full }) => {
        window.__hmi.test.benchmark(full);
        const s0 = window.__hmi.state;
        const t0 = performance.now();
        let frames = 0;
        await new Promise((done) => {
          const tick = (now) => {
            frames++;
            if (now - t0 < seconds * 1000) requestAnimationFrame(tick);
            else done();
          };
          requestAnimationFrame(tick);
        });
        const dt = (performance.now() - t0) / 1000;
        const s1 = window.__hmi.state;
        window.__hmi.test.benchmark(false);
        return {
          fps: frames / dt,
          seconds: dt,
          drawn: s1.frames - s0.frames,
          telemetryHz: (s1.telemetryCount - s0.telemetryCount) / dt,
          lastDrawMs: s1.lastDrawMs,
          treeEdges: s1.treeEdgesDrawn,
        };
      },
      { seconds: SECONDS, full }
    );
  const full = await measure(true);
  const normal = await measure(false);
  await screenshot(page, '11-fps-2000-node-tree');
  await api(daemon, 'POST', '/api/v1/emergency-stop');
  const line = (name, r) =>
    `${name}: ${r.fps.toFixed(1)} FPS (${r.drawn} map redraws in ${r.seconds.toFixed(1)} s, last draw ${r.lastDrawMs.toFixed(1)} ms), telemetry ${r.telemetryHz.toFixed(1)} Hz`;
  console.log(`HMI map benchmark: ${full.treeEdges} tree edges + plan + live truck, viewport 1400x900, headless chromium`);
  console.log(line('  full redraw every frame', full));
  console.log(line('  normal (redraw on change)', normal));
  console.log(`  target > 30 FPS: ${full.fps > 30 ? 'met' : 'NOT met'}`);
  if (full.treeEdges < NODES) throw new Error(`tree not drawn (${full.treeEdges} edges)`);
  if (full.fps < FLOOR) {
    console.error(`below the floor of ${FLOOR} FPS`);
    code = 1;
  }
} catch (e) {
  console.error(e);
  console.error(daemon.log().slice(-3000));
  code = 1;
} finally {
  await browser.close();
  await daemon.stop();
}
process.exit(code);
