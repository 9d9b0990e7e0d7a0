// DockPilot depot HMI: sign-in, scene editor, planning, runs with live telemetry, run history.
// Everything goes through dockpilotd's REST API and telemetry WebSocket on this origin. This is
// the composition root: it builds the shared context (context.ts), the session (session.ts) and
// one object per tab (scene_tab.ts, plan_tab.ts, run_tab.ts, history_tab.ts), hands each the
// others it needs, binds their hooks, and wires the map's controls and the tab bar. The page's
// state is exposed on window.__hmi for the end-to-end tests (they assert on it and on the DOM,
// never on pixels).
import './style.css';
import { $, Context } from './context';
import { HistoryTab } from './history_tab';
import { PlanTab } from './plan_tab';
import { RunTab } from './run_tab';
import { SceneTab } from './scene_tab';
import { Session } from './session';
import type { TreeEdge } from './types';
import { Yard } from './yard';

const yard = new Yard($('yard') as HTMLCanvasElement);
const ctx = new Context(yard);
const session = new Session(ctx);
const scene = new SceneTab(ctx);
const plan = new PlanTab(ctx, scene);
const history = new HistoryTab(ctx, scene, plan);
const run = new RunTab(ctx, scene, plan, history);

ctx.updateButtons = () => {
  run.updateButtons();
  plan.updateButtons();
};
ctx.onUnauthorized = (message) => session.signOut(message);
scene.following = () => run.followingRun;
scene.keepsPlan = () => run.drivesShownPlan();
scene.clearPlan = () => plan.setPlan(null);
plan.runActive = () => run.runActive;
history.showLive = () => run.drawLive();
session.runActive = () => run.runActive;
session.onOpen = () => {
  // The page may have missed a run's end while the socket was down.
  if (run.run) void run.refreshRun();
};
session.onState = (m) => run.onState(m);
session.onEvent = (e) => {
  run.onEvent(e);
  if (e.kind === 'dynamic_objects') void scene.refreshDynamicObjects();
};
session.onSignedIn = async () => {
  await scene.loadVehicle();
  // A run active at sign-in (a reload or a late sign-in): its scene and plan, not the first
  // stored scene (refreshScenes autoloads only when no scene is shown yet).
  try {
    const health = await ctx.api!.get('/api/v1/health');
    if (health.active_run) {
      await scene.refreshScenes(false);
      await run.followRun(health.active_run);
    }
  } catch {
    /* the telemetry's run_id follows it too */
  }
  await scene.refreshScenes(true);
  await history.refreshHistory();
  // No run active: the newest run's outcome, as before the reload.
  run.showNewest(history.history[0]);
  await plan.refreshPlans();
  await scene.refreshDynamicObjects();
};

for (const b of document.querySelectorAll<HTMLButtonElement>('nav.tabs button'))
  b.onclick = () => {
    for (const x of document.querySelectorAll('nav.tabs button, .tab')) x.classList.remove('active');
    b.classList.add('active');
    $(`tab-${b.dataset.tab}`).classList.add('active');
    if (b.dataset.tab === 'history') void history.refreshHistory();
    window.dispatchEvent(new Event('resize'));
  };
$('zoom-in').onclick = () => yard.zoom(1.25);
$('zoom-out').onclick = () => yard.zoom(0.8);
$('zoom-fit').onclick = () => yard.fit();
$('show-tree').onchange = (e) => {
  yard.showTree = (e.target as HTMLInputElement).checked;
  yard.layersChanged();
};
$('show-swept').onchange = (e) => {
  yard.showSwept = (e.target as HTMLInputElement).checked;
  yard.layersChanged();
};

session.start();
setInterval(() => ($('fps').textContent = `${yard.fps.toFixed(0)} fps`), 1000);
setInterval(() => {
  run.updateRunState();
  $('legend-ghost').hidden = !yard.startIsGhost;
}, 100);

// For the end-to-end tests and the responsiveness benchmark: state to assert on, and hooks that
// a test cannot reach through the UI (a synthetic search tree; dropping the socket). `app` keeps
// the names the tests reach into (the scene and plan on screen, the map, the editor's selection).
(window as any).__hmi = {
  app: {
    ctx,
    session,
    sceneTab: scene,
    planTab: plan,
    runTab: run,
    historyTab: history,
    yard,
    get scene() {
      return scene.scene;
    },
    get plan() {
      return plan.plan;
    },
    selectedObstacle: () => scene.selectedObstacle(),
    markDirty: () => scene.markDirty(),
  },
  get state() {
    return {
      role: ctx.role,
      sceneId: scene.sceneId,
      sceneDirty: scene.sceneDirty,
      obstacles: (scene.scene?.static_obstacles?.length ?? 0) + (scene.scene?.dynamic_obstacles?.length ?? 0),
      liveObjects: yard.liveObjects.map((o) => o.id),
      initial: scene.scene?.initial ?? null,
      targetSlot: scene.scene?.target_slot ?? null,
      planId: plan.plan?.id ?? null,
      planStatus: plan.plan?.status ?? null,
      planOutcome: plan.plan?.outcome ?? null,
      maneuversDrawn: yard.plan?.maneuvers.length ?? 0,
      alternatives: plan.alternatives.map((a) => a.entry.id),
      alternativesDrawn: yard.alternatives.map((a) => a.id),
      selectedAlternative: yard.selectedAlternative,
      obstacleLabels: { drawn: yard.labelsDrawn, skipped: yard.labelsSkipped, boxes: yard.labelBoxes },
      startGhost: yard.startIsGhost,
      treeEdgesDrawn: yard.tree?.length ?? 0,
      runId: run.run?.id ?? null,
      runStatus: run.run?.status ?? null,
      runActive: run.runActive,
      runState: run.runState,
      estopLatched: !!run.estop?.latched,
      stale: session.stale,
      telemetryAgeMs: session.telemetryAgeMs,
      replanAction: run.replan?.action ?? null,
      telemetryCount: session.telemetryCount,
      runTelemetry: run.runTelemetry,
      plotted: run.plots.count,
      plotTicks: run.plots.ticks,
      lastState: ctx.lastState,
      link: session.link.kind,
      historyIds: history.history.map((r) => r.id),
      replaySamples: history.replay?.samples.length ?? 0,
      replaying: yard.replaying,
      replayAt: history.replay && history.replayAt ? { t: history.replayAt.t, x: history.replayAt.x_trailer, y: history.replayAt.y_trailer } : null,
      drawnTruck: yard.live ? { x: yard.live.x_trailer, y: yard.live.y_trailer, t: yard.live.t } : null,
      trailPoints: yard.trailLength,
      liveObjectsDrawn: yard.replaying ? 0 : yard.liveObjects.length,
      fps: yard.fps,
      frames: yard.frames,
      lastDrawMs: yard.lastDrawMs,
    };
  },
  test: {
    setTree: (edges: TreeEdge[]) => yard.setTree(edges),
    benchmark: (on: boolean) => (yard.benchmark = on),
    dropSocket: () => session.telemetry?.dropForTest(),
    view: () => yard.viewState(),
    toScreen: (x: number, y: number) => yard.toScreen({ x, y }),
  },
};
