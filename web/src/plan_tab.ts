// The Plan tab: a planning request for the scene on screen (planner, budget, search tree,
// alternatives, from the truck's position), its progress and cancel, the plan result in words,
// the alternatives side by side to choose the one to drive (issue 15), and the recent plans.
import { $, h, type Context } from './context';
import type { SceneTab } from './scene_tab';
import type { PlanAlternative, PlanRequest, PlanView, TreeEdge } from './types';
import { startDiffers } from './yard';

/** Why there is no plan, in words, by the planner's status word. */
const NO_PLAN_WORDS: Record<string, string> = {
  start_in_collision: 'The start pose collides with an obstacle, leaves the workspace or exceeds the hitch-angle bound.',
  goal_in_collision: 'The target slot is blocked: the parked truck and trailer would collide there.',
  no_escape: 'No collision-free way out of the target slot was found (the IAM planner plans its path from the slot outwards).',
  no_solution: 'No collision-free path into the slot was found.',
  no_path: 'No collision-free path into the slot was found within the iteration budget.',
  time_budget_spent: 'The time budget ran out before a path was found; a larger budget or CL-RRT may succeed.',
  cancelled: 'Planning was cancelled.',
  not_selected: 'The selector did not choose this planner for the scene.',
  planner_unavailable: 'This planner is not available in this daemon.',
  invalid_input: 'The scene or the request is invalid.',
  no_plan: 'The planner found no plan.',
};

function planWords(status: string) {
  return ({ succeeded: 'Plan ready', failed: 'No plan', cancelled: 'Planning cancelled', queued: 'waiting for a planner', running: 'planning...' } as Record<string, string>)[status] ?? status;
}
const PLANNER_NAMES: Record<string, string> = { clrrt: 'CL-RRT', iam: 'IAM', cascade: 'cascade', direct: 'direct' };
function plannerName(p: string | null | undefined) {
  return p ? PLANNER_NAMES[p] ?? p : '-';
}
/** The search tree a plan was fetched with, if any. */
function treeOf(view: PlanView): TreeEdge[] | null {
  return view.tree && Array.isArray(view.tree.edges) ? view.tree.edges : null;
}
const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));

export class PlanTab {
  /** A run is active: no other alternative can be chosen meanwhile. */
  runActive: () => boolean = () => false;

  plan: PlanView | null = null;
  /** The alternatives of the last request that asked for several (issue 15), rank order, each
   *  with its plan once fetched; `plan` is the chosen one (what Start run drives). */
  alternatives: { entry: PlanAlternative; view: PlanView | null }[] = [];
  planning = false;

  constructor(
    private ctx: Context,
    private sceneTab: SceneTab,
  ) {
    this.wire();
  }

  private get yard() {
    return this.ctx.yard;
  }

  setPlan(p: PlanView | null, tree: TreeEdge[] | null = null) {
    this.plan = p;
    this.yard.setPlan(p?.plan ?? null);
    this.yard.setTree(tree);
    // A plan with alternatives brings them (fetched below); any other plan ends the choice.
    this.alternatives = p?.alternatives && p.alternatives.length > 1 ? p.alternatives.map((entry) => ({ entry, view: entry.id === p.id ? p : null })) : [];
    this.yard.setAlternatives([], null);
    this.renderPlanResult();
    this.ctx.updateButtons();
    if (this.alternatives.length) void this.loadAlternatives(p!.id);
  }

  /** Fetches the plans of the alternatives (each a plan of its own) and draws them all. */
  async loadAlternatives(groupId: string) {
    await this.ctx.guarded('plan-error', async () => {
      for (const a of this.alternatives)
        if (!a.view) a.view = await this.ctx.api!.get('/api/v1/plans/{id}', { path: { id: a.entry.id } });
      if (!this.alternatives.some((a) => a.entry.id === groupId)) return;
      this.drawAlternatives();
      this.renderPlanResult();
    });
  }

  drawAlternatives() {
    const list = this.alternatives.filter((a) => a.view?.plan).map((a) => ({ id: a.entry.id, rank: a.entry.rank, plan: a.view!.plan! }));
    this.yard.setAlternatives(list, this.plan?.id ?? null);
  }

  /** The operator picks alternative `id`: it becomes the plan on the map and the one Start run drives. */
  chooseAlternative(id: string) {
    const a = this.alternatives.find((x) => x.entry.id === id);
    if (!a?.view || this.runActive() || this.planning) return;
    this.plan = a.view;
    this.yard.setPlan(a.view.plan ?? null);
    // The search tree belongs to the first plan's search only.
    this.yard.setTree(null);
    this.drawAlternatives();
    this.renderPlanResult();
    this.ctx.updateButtons();
    $('plan-status').textContent = `Alternative ${a.entry.rank} chosen`;
  }

  async planNow(start?: { beta: number; delta: number; x: number; y: number }) {
    const editor = this.sceneTab;
    const s = editor.scene;
    if (!s) return null;
    const budget = parseFloat(($('budget') as HTMLInputElement).value);
    const wantTree = ($('want-tree') as HTMLInputElement).checked;
    const body: PlanRequest = {
      planner: ($('planner') as HTMLSelectElement).value as PlanRequest['planner'],
      tree: wantTree,
    };
    if (Number.isFinite(budget)) body.budget_s = budget;
    const alternatives = parseInt(($('alternatives') as HTMLInputElement).value, 10);
    // Resume (an explicit start) drives on at once: the one plan, no choice to wait for.
    if (!start && Number.isFinite(alternatives) && alternatives > 1) body.alternatives = alternatives;
    // The stored scene when what is on screen is stored; else the scene on screen, inline.
    if (editor.sceneId && !editor.sceneDirty) body.scenario_id = editor.sceneId;
    else body.scenario = editor.sceneDoc();
    body.slot = s.target_slot;
    // From the truck's position: the daemon takes the truck's measured pose (409 with the reason
    // when it knows none); an explicit start (Resume) is that pose already.
    const fromTruck = !start && ($('plan-from-truck') as HTMLInputElement).checked;
    if (start) body.start = start;
    else if (fromTruck) body.from_truck = true;
    this.planning = true;
    this.ctx.updateButtons();
    const progress = $('plan-progress') as HTMLProgressElement;
    progress.hidden = false;
    progress.value = 0;
    $('plan-result').hidden = true;
    this.setPlan(null);
    const t0 = performance.now();
    try {
      const api = this.ctx.api!;
      const job = await api.post('/api/v1/plans', { body });
      this.plan = { id: job.id, status: 'queued' } as PlanView;
      let view: PlanView;
      for (;;) {
        view = await api.get('/api/v1/plans/{id}', { path: { id: job.id }, query: { tree: wantTree || undefined } });
        const el = (performance.now() - t0) / 1000;
        progress.value = Math.min(1, el / (Number.isFinite(budget) ? budget : 5));
        $('plan-status').textContent = `planning... ${el.toFixed(1)} s`;
        if (view.status !== 'queued' && view.status !== 'running') break;
        await sleep(150);
      }
      this.setPlan(view, treeOf(view));
      $('plan-status').textContent = planWords(view.status);
      void this.refreshPlans();
      return view;
    } finally {
      this.planning = false;
      progress.hidden = true;
      this.ctx.updateButtons();
    }
  }

  /** Recent plans (newest first), to pick one to show and drive (6.4: select a path). */
  async refreshPlans() {
    await this.ctx.guarded('plan-list-error', async () => {
      const r = await this.ctx.api!.get('/api/v1/plans');
      const sel = $('plan-list') as HTMLSelectElement;
      sel.innerHTML = '';
      sel.add(new Option(`(recent plans: ${r.plans.length})`, ''));
      for (const p of r.plans) {
        const scene = this.sceneTab.scenes.find((x) => x.id === p.scenario_id)?.name ?? (p.scenario_id ? 'a deleted scene' : 'an unsaved scene');
        sel.add(new Option(`${p.created_at.replace(/^.*T/, '').replace(/\..*$/, '')} ${plannerName(p.planner)}: ${planWords(p.status).toLowerCase()} - ${scene}`, p.id, false, p.id === this.plan?.id));
      }
    });
  }

  async selectPlan(id: string) {
    await this.ctx.guarded('plan-list-error', async () => {
      const api = this.ctx.api!;
      const editor = this.sceneTab;
      const view = await api.get('/api/v1/plans/{id}', { path: { id }, query: { tree: true } });
      if (view.scenario_id && view.scenario_id !== editor.sceneId && editor.scenes.some((x) => x.id === view.scenario_id)) await editor.loadScene(view.scenario_id);
      if (view.alternative_of) {
        // One of several alternatives: the whole choice again, this one chosen.
        const group = await api.get('/api/v1/plans/{id}', { path: { id: view.alternative_of }, query: { tree: true } });
        this.setPlan(group, treeOf(group));
        await this.loadAlternatives(group.id);
        this.chooseAlternative(view.id);
      } else {
        this.setPlan(view, treeOf(view));
      }
      $('plan-status').textContent = `${planWords(view.status)} (from the list)`;
    });
  }

  async cancelPlan() {
    if (!this.plan) return;
    await this.ctx.guarded('plan-error', async () => {
      await this.ctx.api!.del('/api/v1/plans/{id}', { path: { id: this.plan!.id } });
    });
  }

  renderPlanResult() {
    const el = $('plan-result');
    const p = this.plan;
    if (!p || p.status === 'queued' || p.status === 'running') {
      el.hidden = true;
      return;
    }
    el.hidden = false;
    if (p.status !== 'succeeded' || !p.plan) {
      const words = NO_PLAN_WORDS[p.outcome ?? ''] ?? 'The planner found no plan.';
      el.className = 'result bad';
      el.innerHTML = '';
      el.append(h('strong', 'No plan. '), h('span', words));
      if (p.reason) el.append(h('p', `Planner: ${p.reason}`));
      el.dataset.outcome = p.outcome ?? p.status;
      return;
    }
    const plan = p.plan;
    const st = { ...(p.stats ?? {}), ...(plan.stats ?? {}) };
    const fwd = plan.maneuvers.filter((m) => m.direction === 'forward').length;
    const rev = plan.maneuvers.length - fwd;
    let length = 0;
    for (const m of plan.maneuvers) length += m.samples[m.samples.length - 1].s;
    // Wall time of the job as the daemon measured it; the plan's own figure as a fallback.
    const ms = p.stats?.elapsed_ms ?? plan.stats?.planning_ms;
    const used = plannerName(plan.planner) + (p.planner && p.planner !== plan.planner ? ` (chosen by the ${plannerName(p.planner)})` : '') + (st.iam_chosen !== undefined && p.planner === 'cascade' ? (st.iam_chosen ? ', selector chose IAM' : ', selector chose CL-RRT') : '');
    el.className = 'result good';
    el.dataset.outcome = 'solved';
    el.innerHTML = '';
    const dl = document.createElement('dl');
    const s0 = plan.maneuvers[0]?.samples[0];
    const live = this.ctx.lastState;
    const scene = this.sceneTab.scene;
    const fromTruck = !!live && !!s0 && !startDiffers({ x: s0.x_trailer, y: s0.y_trailer, beta: s0.beta, delta: s0.delta }, live.state);
    const rows: [string, string][] = [
      ['starts at', scene && s0 && !startDiffers(scene.initial, { x_trailer: s0.x_trailer, y_trailer: s0.y_trailer, beta: s0.beta, delta: s0.delta }) ? 'the scene start' : fromTruck ? "the truck's position" : 'another pose'],
      ['planner used', used],
      ['planning time', ms !== undefined ? `${Number(ms).toFixed(0)} ms` : '-'],
      ['cost', st.cost !== undefined ? Number(st.cost).toFixed(1) : '-'],
      ['maneuvers', `${plan.maneuvers.length} (${fwd} forward, ${rev} reverse)`],
      ['path length', `${length.toFixed(1)} m`],
    ];
    if (this.yard.tree) rows.push(['search tree', `${this.yard.tree.length} edges`]);
    for (const [k, v] of rows) dl.append(h('dt', k), h('dd', v));
    dl.querySelectorAll('dd')[0].id = 'plan-start';
    dl.querySelectorAll('dd')[4].id = 'plan-maneuvers';
    el.append(dl);
    if (this.alternatives.length) el.append(this.alternativesTable());
  }

  /** The alternatives side by side: their figures, the colour they have on the map, the chosen
   *  one marked; a click on a row (or its radio) chooses it. */
  alternativesTable() {
    const wrap = document.createElement('div');
    wrap.className = 'table-wrap';
    const t = document.createElement('table');
    t.id = 'plan-alternatives';
    t.setAttribute('aria-label', 'alternative plans');
    const head = document.createElement('tr');
    const cols: [string, string][] = [
      ['', 'choose the plan to drive'],
      ['plan', 'number on the map, planner'],
      ['length m', 'path length [m]'],
      ['reverse m', 'of it in reverse [m]'],
      ['changes', 'direction changes'],
      ['time s', 'planned duration [s]'],
      ['clear. m', "clearance to the nearest obstacle [m] (its shape, not its safety zone)"],
      ['cost', "the planner's path cost"],
    ];
    for (const [c, title] of cols) {
      const th = h('th', c);
      th.title = title;
      head.append(th);
    }
    const thead = document.createElement('thead');
    thead.append(head);
    t.append(thead);
    const body = document.createElement('tbody');
    const f = (x: number | null | undefined, d = 1) => (x === null || x === undefined ? '-' : Number(x).toFixed(d));
    for (const a of this.alternatives) {
      const e = a.entry;
      const tr = document.createElement('tr');
      const chosen = e.id === this.plan?.id;
      tr.dataset.planId = e.id;
      tr.dataset.rank = String(e.rank);
      tr.className = chosen ? 'chosen' : '';
      tr.setAttribute('aria-selected', String(chosen));
      const pick = document.createElement('td');
      const radio = document.createElement('input');
      radio.type = 'radio';
      radio.name = 'plan-alternative';
      radio.checked = chosen;
      radio.disabled = !a.view || this.runActive() || this.planning || !this.ctx.operator;
      radio.setAttribute('aria-label', `drive alternative ${e.rank}`);
      radio.onchange = () => this.chooseAlternative(e.id);
      pick.append(radio);
      const name = document.createElement('td');
      const sw = document.createElement('span');
      sw.className = 'swatch';
      sw.style.background = this.yard.alternativeColor(e.rank);
      name.append(sw, document.createTextNode(` ${e.rank} ${plannerName(e.planner)}`));
      if (chosen) name.append(document.createElement('br'), h('small', '(chosen)'));
      tr.append(pick, name, h('td', f(e.length_m)), h('td', f(e.reverse_m)), h('td', String(e.direction_changes)), h('td', f(e.duration_s)), h('td', f(e.clearance_m, 2)), h('td', f(e.cost)));
      tr.onclick = (ev) => {
        if (ev.target !== radio && !radio.disabled) this.chooseAlternative(e.id);
      };
      body.append(tr);
    }
    t.append(body);
    wrap.append(t);
    return wrap;
  }

  /** The planning buttons (the run buttons are the run tab's). */
  updateButtons() {
    ($('plan-btn') as HTMLButtonElement).disabled = this.planning || !this.sceneTab.scene;
    ($('plan-cancel') as HTMLButtonElement).disabled = !this.planning;
  }

  private wire() {
    $('plan-btn').onclick = () => {
      if (this.sceneTab.fieldsValid('plan-error', ['budget', 'alternatives'])) void this.ctx.guarded('plan-error', async () => void (await this.planNow()));
    };
    $('plan-cancel').onclick = () => void this.cancelPlan();
    $('plan-list-refresh').onclick = () => void this.refreshPlans();
    $('plan-list').onchange = () => {
      const id = ($('plan-list') as HTMLSelectElement).value;
      if (id) void this.selectPlan(id);
    };
  }
}
