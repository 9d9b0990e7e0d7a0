// The Run tab: starting the chosen plan, stop and resume, the emergency stop (button, key, failure
// alarm) and its latch with the reset, the live run from telemetry (status line, plots, the
// replanner's decisions), a run this page did not start (followed), the ended run's outcome, and
// the one run state in the top bar (runstate.ts).
import { ApiError } from './api';
import { $, h, type Context } from './context';
import { EstopAlarm, installEstopShortcut } from './estop';
import type { HistoryTab } from './history_tab';
import { criteriaChecks, describeOutcome, PHASE_WORDS } from './outcome';
import type { PlanTab } from './plan_tab';
import { Plots } from './plots';
import { deriveRunState, showRunState, type RunStateName } from './runstate';
import type { SceneTab } from './scene_tab';
import type { EmergencyStopLatch, Run, RunMetrics, TelemetryEvent, TelemetryState } from './types';

/** Who or what latched the e-stop, in words. */
function latchSource(l: EmergencyStopLatch) {
  if (l.source === 'api') return l.by ? `pressed by ${l.by}` : 'pressed';
  return ({ fault: 'truck feedback fault', bus: 'the truck reported a fault', control_loop: 'control fault' } as Record<string, string>)[l.source ?? ''] ?? 'fault';
}

/** The 5.1 figures of a run that drove to its end: each criterion's value against its limit
 *  (a missed one marked), and IAE_lat. */
function metricsList(m: RunMetrics) {
  const dl = document.createElement('dl');
  const symbols: Record<string, string> = { ef_lat_m: 'ef_lat', ef_beta_deg: 'ef_β', ef_delta_deg: 'ef_δ', mo_lat_m: 'MO_lat', mae_lat_m: 'MAE_lat' };
  for (const c of criteriaChecks(m)) {
    const dd = h('dd', `${c.text.slice(c.words.length + 1)}${c.met ? '' : ' - missed'}`);
    dd.dataset.criterion = c.key;
    dd.dataset.met = String(c.met);
    if (!c.met) dd.className = 'missed';
    dl.append(h('dt', `${c.words} (${symbols[c.key]})`), dd);
  }
  dl.append(h('dt', 'integral of the distance from the path (IAE_lat)'), h('dd', `${Number(m.iae_lat).toFixed(3)} m s`));
  return dl;
}

const phaseWords = (state: string) => PHASE_WORDS[state] ?? state.replace(/_/g, ' ');

/** The run statuses after which Resume plans again from where the truck stands. */
const RESUMABLE = ['stopped', 'emergency_stopped', 'safety_stopped', 'contact_stopped', 'failed', 'aborted'];

export class RunTab {
  run: Run | null = null;
  runActive = false;
  estop: EmergencyStopLatch | null = null;
  plots = new Plots($('plots'));
  estopAlarm = new EstopAlarm($('estop-alarm'), $('estop-alarm-text'));
  /** The online replanner's latest decision for the followed run (telemetry `replanning` events). */
  replan: { action: string; message: string } | null = null;
  runTelemetry = 0;
  /** The one explicit run state shown in the top bar (runstate.ts). */
  runState: RunStateName = 'idle';
  /** The operator's stop was accepted: the run is stopping until it ends. */
  stopRequested = false;
  private refreshing = false;
  /** The run being followed (followRun), while its run, plan and scene are fetched. */
  private following: { id: string; done: Promise<void> } | null = null;

  constructor(
    private ctx: Context,
    private sceneTab: SceneTab,
    private planTab: PlanTab,
    private historyTab: HistoryTab,
  ) {
    this.wire();
  }

  private get yard() {
    return this.ctx.yard;
  }

  /** A run is being followed: its run, plan and scene are being fetched. */
  get followingRun() {
    return !!this.following;
  }

  /** The plan on screen is the one the active run drives. */
  drivesShownPlan() {
    const plan = this.planTab.plan;
    return this.runActive && !!plan && plan.id === this.run?.plan_id;
  }

  /** The latest telemetry's truck on the map (its maneuver highlighted when it drives our run). */
  drawLive() {
    const m = this.ctx.lastState;
    if (!m) return;
    const mine = m.run_id !== null && m.run_id === this.run?.id;
    this.yard.setLive(m.state, mine ? m.state.maneuver : -1);
  }

  onState(m: TelemetryState) {
    if (m.emergency_stop && m.emergency_stop.latched !== this.estop?.latched) this.setLatch(m.emergency_stop);
    const s = m.state;
    $('truck-state').textContent = `truck ${phaseWords(s.state)} ${s.v.toFixed(2)} m/s`;
    const mine = m.run_id !== null && m.run_id === this.run?.id;
    // While a replay is open (playing or paused) the map shows the replayed truck only.
    if (!this.historyTab.replay) this.drawLive();
    if (mine) {
      this.runTelemetry++;
      this.plots.push([s]);
      // Maneuvers counted from 1, as everywhere in the page.
      const dir = this.planTab.plan?.plan?.maneuvers[s.maneuver]?.direction;
      $('run-status').textContent = `maneuver ${Math.max(0, s.maneuver) + 1} of ${m.maneuvers}${dir ? ` (${dir})` : ''}: ${phaseWords(s.state)}, ${s.t.toFixed(1)} s`;
    }
    if (this.runActive && this.run && m.run_status === 'idle' && !this.refreshing) {
      // The run ended but its event was missed (socket down at that moment): ask the store.
      this.refreshing = true;
      void this.refreshRun().finally(() => setTimeout(() => (this.refreshing = false), 500));
    }
    if (m.run_status === 'active' && !this.runActive && m.run_id) {
      // A run started elsewhere (another operator, the API): follow it.
      this.runActive = true;
      if (!this.run || this.run.id !== m.run_id) void this.followRun(m.run_id);
      this.ctx.updateButtons();
    }
  }

  onEvent(e: TelemetryEvent) {
    const mine = !!e.run_id && e.run_id === this.run?.id;
    if (e.kind === 'run_ended' && mine) {
      void this.refreshRun();
      void this.historyTab.refreshHistory();
    }
    if (e.kind === 'replanning' && mine) this.showReplan(e.action ?? '', e.message ?? '');
    if (e.kind === 'emergency_stop') $('estop-msg').textContent = 'Emergency stop active: the truck stops.';
  }

  /** Why the truck stands or drives on: the replanner's decision in words, beside the run status. */
  showReplan(action: string, message: string) {
    const words: Record<string, string> = {
      smooth_stop: 'Stopping for a moving object',
      emergency_stop: 'Emergency braking for a moving object',
      switched: 'Switched to another trajectory',
      resumed: 'Driving on',
      stale: 'Replanner late: stopping',
    };
    this.replan = action ? { action, message } : null;
    const el = $('run-replan');
    el.hidden = !this.replan;
    el.dataset.action = action;
    el.className = `msg ${action === 'resumed' || action === 'switched' ? '' : 'error'}`;
    el.textContent = this.replan ? `${words[action] ?? action.replace(/_/g, ' ')}: ${message.replace(/m\/s\^2/g, 'm/s²')}` : '';
  }

  async startRun(planId?: string) {
    const id = planId ?? this.planTab.plan?.id;
    if (!id) return;
    const run = await this.ctx.api!.post('/api/v1/runs', { body: { plan_id: id } });
    this.historyTab.closeReplay();
    this.run = run;
    this.runActive = true;
    this.stopRequested = false;
    this.runTelemetry = 0;
    this.plots.clear();
    this.yard.clearTrail();
    $('run-result').hidden = true;
    $('estop-msg').textContent = '';
    this.showReplan('', '');
    $('run-status').textContent = 'Run started';
    this.ctx.updateButtons();
  }

  /** Follows a run this page did not start (a reload or a late sign-in during a run, or a run
   *  started elsewhere): the run, its plan and the plan's stored scene, drawn in that order (the
   *  scene first: loading a scene clears the plan). One follow per run at a time: the sign-in and
   *  the first telemetry message may both ask. */
  followRun(id: string): Promise<void> {
    if (this.following?.id === id) return this.following.done;
    const done = (async () => {
      try {
        const api = this.ctx.api!;
        const r = await api.get('/api/v1/runs/{id}', { path: { id } });
        this.run = r;
        this.runActive = r.status === 'active';
        if (!this.planTab.plan || this.planTab.plan.id !== r.plan_id) {
          const p = await api.get('/api/v1/plans/{id}', { path: { id: r.plan_id } });
          if (p.scenario_id && p.scenario_id !== this.sceneTab.sceneId) await this.sceneTab.loadScene(p.scenario_id);
          this.planTab.setPlan(p);
          $('plan-status').textContent = "the active run's plan";
        }
        this.plots.clear();
        this.yard.clearTrail();
        if (this.runActive) $('run-status').textContent = 'Following the active run';
        else this.renderRunResult();
        this.ctx.updateButtons();
      } catch {
        /* shown by the next refresh */
      } finally {
        if (this.following?.id === id) this.following = null;
      }
    })();
    this.following = { id, done };
    return done;
  }

  async refreshRun() {
    if (!this.run) return;
    const r = await this.ctx.api!.get('/api/v1/runs/{id}', { path: { id: this.run.id } });
    this.run = r;
    this.runActive = r.status === 'active';
    if (!this.runActive) {
      this.stopRequested = false;
      this.renderRunResult();
    }
    this.ctx.updateButtons();
  }

  /** No run followed (sign-in, no run active): the newest run's outcome, as before the reload. */
  showNewest(r: Run | undefined) {
    if (this.run || !r || r.status === 'active') return;
    this.run = r;
    this.renderRunResult();
    this.ctx.updateButtons();
  }

  /** The ended run's outcome in words (outcome.ts): the 5.1 figures only for a run that drove to
   *  its end (parked or missed), a missed criterion with its value and limit. The replanner's last
   *  message goes with the run. */
  renderRunResult() {
    const r = this.run!;
    const o = describeOutcome(r);
    const el = $('run-result');
    el.hidden = false;
    el.className = `result ${o.good ? 'good' : 'bad'}`;
    el.dataset.status = r.status;
    el.dataset.outcome = o.kind;
    el.innerHTML = '';
    const title = h('strong', o.title);
    title.className = 'outcome-title';
    el.append(title);
    if (o.detail) {
      const d = h('p', o.detail);
      d.className = 'outcome-detail';
      el.append(d);
    }
    if (o.figures && r.metrics) el.append(metricsList(r.metrics));
    $('run-status').textContent = `Run ended: ${o.title}`;
    this.showReplan('', '');
  }

  async stopRun() {
    if (!this.run) return;
    await this.ctx.api!.post('/api/v1/runs/{id}/stop', { path: { id: this.run.id } });
    this.stopRequested = true;
    $('run-status').textContent = 'Stopping';
  }

  /** Resume after a stop: plan again from where the truck stands, then drive that plan. */
  async resume() {
    const s = this.ctx.lastState?.state;
    if (!s) throw new Error('no telemetry yet: the truck pose is unknown');
    const view = await this.planTab.planNow({ beta: s.beta, delta: s.delta, x: s.x_trailer, y: s.y_trailer });
    if (!view || view.status !== 'succeeded') throw new Error('no plan from the current pose (see the plan result)');
    await this.startRun(view.id);
  }

  async emergencyStop() {
    const api = this.ctx.api;
    if (!api) return;
    $('estop-msg').textContent = 'sending emergency stop...';
    try {
      const r = await api.post('/api/v1/emergency-stop');
      this.estopAlarm.clear();
      $('estop-msg').textContent = r.run_id ? 'Emergency stop: the truck stops' : 'Emergency stop sent (no run was active)';
      if (r.emergency_stop) this.setLatch(r.emergency_stop);
    } catch (e) {
      // An alarm, not a status line: the truck may still be moving.
      $('estop-msg').textContent = '';
      this.estopAlarm.raise(e instanceof ApiError ? (e.status ? e.message : 'the daemon is not reachable') : String(e));
    }
  }

  /** The latch as the daemon reports it (telemetry, or the reset's answer). */
  setLatch(l: EmergencyStopLatch) {
    this.estop = l;
    const badge = $('estop-latch');
    badge.hidden = !l.latched;
    badge.textContent = l.latched ? `E-STOP LATCHED (${latchSource(l)}): no run starts until reset` : '';
    badge.title = l.latched ? `${l.at}: ${l.reason}` : '';
    $('estop-reset').hidden = !l.latched;
    this.ctx.updateButtons();
  }

  async resetEstop() {
    const l = this.estop;
    // A deliberate act: the operator confirms that the cause is gone and the yard is clear.
    if (!window.confirm(`Reset the emergency stop?\n\nLatched ${l?.at ?? ''} (${l?.source ?? '?'}): ${l?.reason ?? ''}\n\n` +
                        'The truck does not start by itself; start the next run afterwards.')) return;
    try {
      const r = await this.ctx.api!.post('/api/v1/emergency-stop/reset');
      $('estop-msg').textContent = 'Emergency stop reset';
      this.setLatch(r.emergency_stop);
    } catch (e) {
      $('estop-msg').textContent = `Reset refused: ${e instanceof ApiError ? e.describe() : String(e)}`;
    }
  }

  /** The run-state badge from the current inputs (also every 100 ms: the telemetry phase). */
  updateRunState() {
    if (!this.ctx.role) return;
    document.body.classList.toggle('run-active', this.runActive);
    this.runState = showRunState($('run-state'), deriveRunState({
      planning: this.planTab.planning,
      plan: this.planTab.plan,
      run: this.run,
      runActive: this.runActive,
      live: this.ctx.lastState,
      estop: this.estop,
      stopRequested: this.stopRequested,
    }));
  }

  /** The run-state badge and the run and e-stop buttons (the planning buttons are the plan tab's). */
  updateButtons() {
    this.updateRunState();
    const dis = (id: string, d: boolean) => (($(id) as HTMLButtonElement).disabled = d);
    const planning = this.planTab.planning;
    const solved = this.planTab.plan?.status === 'succeeded';
    const latched = !!this.estop?.latched;
    dis('run-start', !solved || this.runActive || planning || latched);
    dis('run-stop', !this.runActive);
    const resumable = !this.runActive && !!this.run && RESUMABLE.includes(this.run.status);
    dis('run-resume', !resumable || planning || latched);
    dis('estop-reset', !latched || this.runActive);
  }

  private wire() {
    $('estop').onclick = () => void this.emergencyStop();
    installEstopShortcut(() => !!this.ctx.api, () => void this.emergencyStop());
    $('estop-alarm-dismiss').onclick = () => this.estopAlarm.clear();
    $('estop-reset').onclick = () => void this.resetEstop();
    $('run-start').onclick = () => void this.ctx.guarded('run-error', () => this.startRun());
    $('run-stop').onclick = () => void this.ctx.guarded('run-error', () => this.stopRun());
    $('run-resume').onclick = () => void this.ctx.guarded('run-error', () => this.resume());
  }
}
