// The History tab: the stored runs with their 5.1 figures, filtered by outcome, and the replay of
// one (its stored telemetry samples on the map and in plots, with a slider and play / pause, the
// run's plan and, when still stored, its scene).
import { $, h, type Context } from './context';
import { outcomeShort } from './outcome';
import type { PlanTab } from './plan_tab';
import { Plots } from './plots';
import type { SceneTab } from './scene_tab';
import type { Run, Sample } from './types';

/** The history filter's groups of run statuses. */
const FILTER_GROUPS: Record<string, string[]> = {
  parked: ['parked'],
  missed: ['failed'],
  stopped: ['stopped'],
  estop: ['emergency_stopped'],
  fault: ['safety_stopped', 'contact_stopped', 'aborted'],
  active: ['active'],
};

export class HistoryTab {
  /** The replay was closed: the map shows the live truck again. */
  showLive: () => void = () => {};

  history: Run[] = [];
  replay: { run: Run; samples: Sample[]; playing: boolean } | null = null;
  /** The sample the replay shows (the slider's position). */
  replayAt: Sample | null = null;
  replayPlots: Plots | null = null;

  constructor(
    private ctx: Context,
    private sceneTab: SceneTab,
    private planTab: PlanTab,
  ) {
    this.wire();
  }

  private get yard() {
    return this.ctx.yard;
  }

  async refreshHistory() {
    await this.ctx.guarded('history-error', async () => {
      const r = await this.ctx.api!.get('/api/v1/runs', { query: { limit: 100 } });
      this.history = r.runs;
      const body = ($('runs') as HTMLTableElement).tBodies[0];
      body.innerHTML = '';
      for (const run of r.runs) {
        const tr = document.createElement('tr');
        tr.dataset.run = run.id;
        tr.dataset.status = run.status;
        // The 5.1 figures judge a run that drove to its end; a stopped one shows none.
        const m = ['parked', 'failed'].includes(run.status) ? run.metrics : null;
        const f = (v: number | undefined, d = 3) => (v === undefined || v === null ? '-' : Number(v).toFixed(d));
        const cells = [
          run.started_at.replace(/^.*T/, '').replace(/\..*$/, ''),
          // The 5.1 criteria judge a completed run; a stopped one only has its figures so far.
          outcomeShort(run) + (m && ['parked', 'failed'].includes(run.status) ? (m.success ? ' ✓' : ' ✗') : ''),
          f(m?.ef_lat_m),
          f(m?.ef_beta_deg, 2),
          f(m?.ef_delta_deg, 2),
          f(m?.mo_lat_m),
          f(m?.mae_lat_m),
          f(m?.iae_lat),
        ];
        for (const c of cells) tr.append(h('td', c));
        tr.cells[0].title = run.started_at;
        const td = document.createElement('td');
        const b = h('button', 'Replay') as HTMLButtonElement;
        b.className = 'small replay-btn';
        b.onclick = () => void this.ctx.guarded('history-error', () => this.startReplay(run));
        td.append(b);
        tr.append(td);
        body.append(tr);
      }
      this.filterHistory();
    });
  }

  async startReplay(run: Run) {
    const api = this.ctx.api!;
    $('replay-status').textContent = 'loading the run...';
    const samples: Sample[] = [];
    let from = 0;
    for (;;) {
      const page = await api.get('/api/v1/runs/{id}/telemetry', { path: { id: run.id }, query: { from_seq: from, limit: 10000 } });
      samples.push(...page.samples);
      if (page.next_seq === null) break;
      from = page.next_seq;
    }
    const plan = await api.get('/api/v1/plans/{id}', { path: { id: run.plan_id } });
    if (plan.scenario_id && plan.scenario_id !== this.sceneTab.sceneId) {
      try {
        await this.sceneTab.loadScene(plan.scenario_id);
      } catch {
        /* the scene may have been deleted: replay on the current map */
      }
    }
    this.closeReplay(false);
    this.planTab.setPlan(plan);
    $('replay').hidden = false;
    $('replay-play').textContent = 'Play';
    this.replayPlots ??= new Plots($('replay-plots'), 200000);
    this.replayPlots.set(samples);
    this.replay = { run, samples, playing: false };
    const pos = $('replay-pos') as HTMLInputElement;
    const tEnd = samples.length ? samples[samples.length - 1].t : 0;
    pos.max = String(tEnd);
    pos.step = '0.05';
    pos.value = '0';
    this.showReplayAt(0);
    $('legend-truck').textContent = 'truck (replay)';
    $('replay-status').textContent = `${outcomeShort(run)}, ${samples.length} samples, ${tEnd.toFixed(1)} s`;
    $('replay-title').textContent = `Replay of the run of ${run.started_at.replace('T', ' ').replace(/\..*$/, '')} UTC`;
    $('replay').scrollIntoView({ block: 'nearest' });
  }

  /** Ends the replay: the map shows the live truck again (its trace starts afresh). */
  closeReplay(showLive = true) {
    if (!this.replay) return;
    this.replay.playing = false;
    this.replay = null;
    $('replay').hidden = true;
    $('legend-truck').textContent = 'truck (live)';
    this.yard.setReplay(null);
    this.yard.clearTrail();
    if (showLive) this.showLive();
  }

  /** The history rows the filter lets through (outcome), the rest hidden. */
  filterHistory() {
    const want = ($('history-filter') as HTMLSelectElement).value;
    let shown = 0;
    const rows = [...($('runs') as HTMLTableElement).tBodies[0].rows];
    for (const tr of rows) {
      const ok = !want || (FILTER_GROUPS[want] ?? []).includes(tr.dataset.status ?? '');
      tr.hidden = !ok;
      if (ok) shown++;
    }
    $('history-status').textContent = want ? `${shown} of ${rows.length} runs` : `${rows.length} runs`;
  }

  showReplayAt(t: number) {
    const r = this.replay;
    if (!r || !r.samples.length) return;
    // Binary search for the sample at t.
    let lo = 0,
      hi = r.samples.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (r.samples[mid].t <= t) lo = mid;
      else hi = mid - 1;
    }
    const s = r.samples[lo];
    // The trace the run drove up to this sample, from the stored samples only.
    const trail: { x: number; y: number }[] = [];
    for (let i = 0; i <= lo; i++) {
      const q = r.samples[i];
      const last = trail[trail.length - 1];
      if (!last || Math.hypot(last.x - q.x_trailer, last.y - q.y_trailer) > 0.1) trail.push({ x: q.x_trailer, y: q.y_trailer });
    }
    this.yard.setReplay(s, trail);
    this.replayAt = s;
    this.replayPlots?.mark(s.t);
  }

  playReplay() {
    const r = this.replay;
    if (!r) return;
    r.playing = !r.playing;
    $('replay-play').textContent = r.playing ? 'Pause' : 'Play';
    const pos = $('replay-pos') as HTMLInputElement;
    let last = performance.now();
    const step = (now: number) => {
      if (!r.playing || this.replay !== r) return;
      const t = Math.min(parseFloat(pos.max), parseFloat(pos.value) + ((now - last) / 1000) * 4);
      last = now;
      pos.value = String(t);
      this.showReplayAt(t);
      if (t >= parseFloat(pos.max)) {
        r.playing = false;
        $('replay-play').textContent = 'Play';
        return;
      }
      requestAnimationFrame(step);
    };
    if (r.playing) requestAnimationFrame(step);
  }

  private wire() {
    $('history-refresh').onclick = () => void this.refreshHistory();
    $('replay-play').onclick = () => this.playReplay();
    $('replay-close').onclick = () => this.closeReplay();
    $('history-filter').onchange = () => this.filterHistory();
    $('replay-pos').oninput = () => this.showReplayAt(parseFloat(($('replay-pos') as HTMLInputElement).value));
  }
}
