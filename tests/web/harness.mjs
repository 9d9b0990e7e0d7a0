// Shared by the HMI end-to-end tests and the FPS benchmark: starts the REAL dockpilotd (simulated
// truck, temporary SQLite database, test tokens, the default docking-station scene as seed, the
// built HMI from web/dist) on a free loopback port, and Debian's headless chromium through
// playwright-core (never a downloaded browser).
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync, existsSync, rmSync, mkdirSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const require = createRequire(path.join(ROOT, 'web/package.json'));
export const { chromium } = require('playwright-core');

export const OPERATOR = 'e2e-operator-token-000000001';
export const VIEWER = 'e2e-viewer-token-0000000001';
export const CHROMIUM = process.env.DOCKPILOT_CHROMIUM ?? '/usr/bin/chromium';
export const ARTIFACTS = process.env.DOCKPILOT_ARTIFACTS ?? path.join(ROOT, 'build/test-artifacts/hmi');

export function daemonBinary() {
  const bin = process.env.DOCKPILOTD ?? path.join(ROOT, 'build/server/daemon/dockpilotd');
  if (!existsSync(bin)) throw new Error(`dockpilotd not found at ${bin} (set DOCKPILOTD)`);
  if (!existsSync(path.join(ROOT, 'web/dist/index.html')))
    throw new Error('web/dist/index.html missing: build the HMI (./tools/build.sh)');
  return bin;
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/**
 * The tests' one way to wait for what the daemon or the page does (as tests/support/Eventually.hpp
 * for the C++ tests): calls pred() (may be async) every intervalMs until it returns true or
 * timeoutMs has passed; resolves to its last result (called once more at the deadline).
 */
export async function eventually(pred, timeoutMs, intervalMs = 50) {
  const t0 = Date.now();
  while (Date.now() - t0 < timeoutMs) {
    if (await pred()) return true;
    await sleep(intervalMs);
  }
  return Boolean(await pred());
}

/** Starts dockpilotd; resolves {url, port, dir, log(), stop()}. */
export async function startDaemon(overrides = {}) {
  const dir = mkdtempSync(path.join(tmpdir(), 'dockpilot-hmi-'));
  const config = {
    db: path.join(dir, 'hmi.db'),
    log_level: 'info',
    paths: {
      schemas: path.join(ROOT, 'api/schemas'),
      migrations: path.join(ROOT, 'migrations'),
      web: path.join(ROOT, 'web/dist'),
    },
    seed_scenarios: [path.join(ROOT, 'data/scenes/docking_station.json'), path.join(ROOT, 'data/scenes/docking_station_yard_entrance.json')],
    telemetry: { rate_hz: 20, store_flush_interval_s: 0.1 },
    planner: { threads: 2, default_budget_s: 5, max_budget_s: 60 },
    control: { period_s: 0.01, forward_speed: 2.0, reverse_speed: 1.0, decel: 0.8 },
    vehicle: JSON.parse(readFileSync(path.join(ROOT, 'config/dockpilotd.example.json'), 'utf8')).vehicle,
    tokens: [
      { name: 'e2e-operator', role: 'operator', token: OPERATOR },
      { name: 'e2e-viewer', role: 'viewer', token: VIEWER },
    ],
    can: { transport: 'sim' },
    ...overrides,
  };
  const cfgPath = path.join(dir, 'config.json');
  writeFileSync(cfgPath, JSON.stringify(config, null, 2));
  const portFile = path.join(dir, 'port');
  let log = '';
  const child = spawn(daemonBinary(), ['--config', cfgPath, '--listen', '127.0.0.1:0', '--port-file', portFile], {
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  child.stdout.on('data', (d) => (log += d));
  child.stderr.on('data', (d) => (log += d));
  let exited = null;
  child.on('exit', (code, sig) => (exited = code ?? sig));
  child.on('error', (e) => (exited = e.message));
  // Never leave a daemon behind, even when the test process is killed (ctest timeout, Ctrl-C).
  process.on('exit', () => exited === null && child.kill('SIGKILL'));
  for (const sig of ['SIGTERM', 'SIGINT']) process.once(sig, () => process.exit(130));
  await eventually(() => {
    if (exited !== null) throw new Error(`dockpilotd exited (${exited}):\n${log}`);
    return existsSync(portFile);
  }, 15000);
  const port = parseInt(readFileSync(portFile, 'utf8'), 10);
  if (!port) throw new Error(`dockpilotd did not report a port:\n${log}`);
  const url = `http://127.0.0.1:${port}`;
  return {
    url,
    port,
    dir,
    /** The daemon's pid (the stale-telemetry test freezes it with SIGSTOP / SIGCONT). */
    pid: child.pid,
    log: () => log,
    async stop() {
      if (exited === null) {
        child.kill('SIGTERM');
        await eventually(() => exited !== null, 10000);
        if (exited === null) child.kill('SIGKILL');
      }
      rmSync(dir, { recursive: true, force: true });
    },
  };
}

export async function launchBrowser() {
  if (!existsSync(CHROMIUM)) throw new Error(`${CHROMIUM} missing: run ./tools/bootstrap.sh (Debian chromium)`);
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--no-sandbox', '--disable-dev-shm-usage', '--disable-gpu'],
  });
}

export async function screenshot(page, name) {
  mkdirSync(ARTIFACTS, { recursive: true });
  const file = path.join(ARTIFACTS, `${name}.png`);
  await page.screenshot({ path: file });
  return file;
}

/** REST call to the daemon from the test itself. */
export async function api(d, method, p, body, token = OPERATOR) {
  const res = await fetch(d.url + p, {
    method,
    headers: { Authorization: `Bearer ${token}`, ...(body ? { 'Content-Type': 'application/json' } : {}) },
    body: body ? JSON.stringify(body) : undefined,
  });
  const text = await res.text();
  return { status: res.status, json: text ? JSON.parse(text) : null };
}

export async function signIn(page, url, token) {
  await page.goto(url);
  await page.fill('#token', token);
  await page.click('#login-btn');
}

export const state = (page) => page.evaluate(() => window.__hmi.state);

/** Polls the app state until pred(state) holds; fails with the last state. */
export async function waitState(page, pred, what, timeoutMs = 30000) {
  let s;
  if (await eventually(async () => pred((s = await state(page))), timeoutMs, 100)) return s;
  const { lastState, ...rest } = s ?? {};
  throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}; state ${JSON.stringify(rest)} last telemetry ${JSON.stringify(lastState?.state ?? null)}`);
}
