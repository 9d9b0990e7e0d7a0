// The session: sign-in with a token (kept in sessionStorage for a reload), sign-out, the telemetry
// socket of the signed-in token and its link badge in the top bar, and the staleness check (no
// message for too long: the badge says "stale" and the live values are greyed). What a sign-in
// loads and what a telemetry message means for the tabs are the composition root's hooks.
import { Api, ApiError } from './api';
import { $, type Context } from './context';
import { Telemetry, type LinkState } from './telemetry';
import type { TelemetryEvent, TelemetryState } from './types';

const TOKEN_KEY = 'dockpilot.token';
/** Telemetry older than this [ms] is stale: during a run, and when no run is active. */
const STALE_RUN_MS = 300;
const STALE_IDLE_MS = 1500;

export class Session {
  /** Signed in: load what the tabs show. */
  onSignedIn: () => Promise<void> = async () => {};
  /** The socket is open (again): the page may have missed a run's end while it was down. */
  onOpen: () => void = () => {};
  onState: (m: TelemetryState) => void = () => {};
  onEvent: (e: TelemetryEvent) => void = () => {};
  /** A run is active (the stricter stale limit). */
  runActive: () => boolean = () => false;

  name = '';
  telemetry: Telemetry | null = null;
  link: LinkState | { kind: 'idle' } = { kind: 'idle' };
  telemetryCount = 0;
  /** performance.now() of the last telemetry message (state or event), or of the socket's open. */
  lastMessageAt = 0;
  /** No message for longer than the stale limit while the socket is open (or the socket is down
   *  with values on screen): the badge says "stale" in red and the live values are greyed. */
  stale = false;
  telemetryAgeMs = 0;
  events: TelemetryEvent[] = [];

  constructor(private ctx: Context) {
    $('login-form').addEventListener('submit', (e) => {
      e.preventDefault();
      void this.signIn(($('token') as HTMLInputElement).value);
    });
    $('signout').onclick = () => this.signOut();
  }

  /** Signs in with the saved token of this tab, if any; starts the stale check. */
  start() {
    const saved = sessionStorage.getItem(TOKEN_KEY);
    if (saved) void this.signIn(saved, true);
    else $('token').focus();
    setInterval(() => this.checkStale(), 100);
  }

  /** The sign-in form's message: text AND visibility (clearError hides the element; setting only
   *  its text left a refused token's message in the DOM but hidden). */
  setLoginError(message: string) {
    const el = $('login-error');
    el.textContent = message;
    el.hidden = !message;
  }

  async signIn(token: string, silent = false) {
    const ctx = this.ctx;
    const api = new Api(token.trim());
    ctx.clearError('login-error');
    try {
      const who = await api.whoami();
      ctx.api = api;
      ctx.role = who.role;
      this.name = who.name;
    } catch (e) {
      sessionStorage.removeItem(TOKEN_KEY);
      const msg = e instanceof ApiError && e.status === 401 ? `The daemon refused this token (${e.describe()}).` : e instanceof ApiError ? e.describe() : String(e);
      // A stale token from sessionStorage is dropped the same way, and said why.
      this.setLoginError(silent ? `Signed out: ${msg}` : msg);
      document.body.className = 'signed-out';
      return;
    }
    sessionStorage.setItem(TOKEN_KEY, token.trim());
    document.body.className = ctx.operator ? 'operator' : 'viewer';
    $('who').textContent = `${this.name} (${ctx.role})`;
    ctx.yard.editable = ctx.operator;
    // Viewers see the scene's values but cannot change them.
    for (const el of document.querySelectorAll<HTMLInputElement | HTMLSelectElement>('.op-edit')) el.disabled = !ctx.operator;
    this.telemetry?.close();
    this.telemetry = new Telemetry(token.trim());
    this.telemetry.onLink = (s) => this.linkChanged(s);
    this.telemetry.onState = (m) => this.stateReceived(m);
    this.telemetry.onEvent = (m) => this.eventReceived(m);
    this.telemetry.connect();
    await this.onSignedIn();
  }

  signOut(message = '') {
    sessionStorage.removeItem(TOKEN_KEY);
    this.telemetry?.close();
    this.telemetry = null;
    this.ctx.api = null;
    this.ctx.role = null;
    document.body.className = 'signed-out';
    this.setLoginError(message);
    ($('token') as HTMLInputElement).value = '';
    this.setLink({ kind: 'idle' });
  }

  setLink(s: LinkState | { kind: 'idle' }) {
    this.link = s;
    const el = $('link');
    el.dataset.state = s.kind;
    el.title = '';
    el.textContent =
      s.kind === 'open'
        ? 'telemetry: live'
        : s.kind === 'connecting'
          ? s.attempt > 1
            ? `telemetry: reconnecting (attempt ${s.attempt})`
            : 'telemetry: connecting'
          : s.kind === 'lost'
            ? `telemetry lost: ${s.reason}; reconnecting in ${s.retryInS.toFixed(1)} s`
            : 'telemetry: not connected';
  }

  /** The telemetry age check, every 100 ms. The stream sends 20 Hz (50 ms) also when idle; the
   *  limit is STALE_RUN_MS during a run (the truck moves: 6 missed messages) and STALE_IDLE_MS
   *  when idle (nothing moves; a busy daemon or network must not flash the alarm). */
  checkStale() {
    const now = performance.now();
    const open = this.link.kind === 'open';
    const runActive = this.runActive();
    this.telemetryAgeMs = this.lastMessageAt ? now - this.lastMessageAt : 0;
    const limit = runActive ? STALE_RUN_MS : STALE_IDLE_MS;
    const down = this.link.kind === 'connecting' || this.link.kind === 'lost';
    const stale = (open && this.lastMessageAt > 0 && this.telemetryAgeMs > limit) || (down && this.ctx.lastState !== null);
    // Every tick: a sign-in or sign-out rewrites the body's classes.
    document.body.classList.toggle('telemetry-stale', stale);
    if (stale !== this.stale) {
      this.stale = stale;
      if (!stale) this.setLink(this.link);
    }
    if (stale && open) {
      const el = $('link');
      el.dataset.state = 'stale';
      el.textContent = `telemetry: stale (${(this.telemetryAgeMs / 1000).toFixed(1)} s)`;
      el.title = `no telemetry message for ${(this.telemetryAgeMs / 1000).toFixed(1)} s (limit ${limit} ms${runActive ? ', run active' : ', idle'}): the values shown are old`;
    }
  }

  private linkChanged(s: LinkState) {
    if (s.kind === 'open') this.lastMessageAt = performance.now();
    this.setLink(s);
    if (s.kind === 'open') this.onOpen();
  }
  private stateReceived(m: TelemetryState) {
    this.lastMessageAt = performance.now();
    this.telemetryCount++;
    this.ctx.lastState = m;
    this.onState(m);
  }
  private eventReceived(e: TelemetryEvent) {
    this.lastMessageAt = performance.now();
    this.events.push(e);
    if (this.events.length > 200) this.events.shift();
    this.onEvent(e);
  }
}
