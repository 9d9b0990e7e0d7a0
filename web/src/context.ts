// What the HMI's tabs share (main.ts builds it and hands it to each): the signed-in API client and
// role, the yard map, the latest telemetry message, the error line helpers, and two hooks the
// composition root binds (the buttons and run-state badge after a change; sign-out on a refused
// token). Each tab owns its own state; what one tab needs of another it is given explicitly.
import { ApiError, type Api, type Role } from './api';
import type { TelemetryState } from './types';
import type { Yard } from './yard';

export const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;

/** An element with a text. */
export function h(tag: string, text: string) {
  const e = document.createElement(tag);
  e.textContent = text;
  return e;
}

export class Context {
  api: Api | null = null;
  role: Role | null = null;
  /** The latest telemetry state message (session.ts sets it). */
  lastState: TelemetryState | null = null;
  /** Something the buttons or the run-state badge depend on changed. */
  updateButtons: () => void = () => {};
  /** The daemon no longer accepts the token (a 401 inside guarded()). */
  onUnauthorized: (message: string) => void = () => {};

  constructor(readonly yard: Yard) {}

  get operator() {
    return this.role === 'operator';
  }

  showError(id: string, e: unknown) {
    const el = $(id);
    el.textContent = e instanceof ApiError ? e.describe() : e ? String((e as Error).message ?? e) : '';
    el.hidden = !el.textContent;
  }
  clearError(id: string) {
    this.showError(id, null);
  }
  /** Runs `f` with the error line `errorId` cleared, and shows what it throws there. */
  async guarded(errorId: string, f: () => Promise<void>) {
    this.clearError(errorId);
    try {
      await f();
    } catch (e) {
      this.showError(errorId, e);
      this.selectPointer(e);
      if (e instanceof ApiError && e.status === 401) this.onUnauthorized('The token is no longer accepted; sign in again.');
    }
  }
  /** A 422 naming an obstacle (/static_obstacles/3/box/width, /scenario/dynamic_obstacles/0/...)
   *  selects it on the map, so the operator sees which one the message is about. */
  selectPointer(e: unknown) {
    if (!(e instanceof ApiError) || !e.pointer || !this.operator) return;
    const m = /^(?:\/scenario)?\/(static|dynamic)_obstacles\/(\d+)/.exec(e.pointer);
    if (m) this.yard.select({ kind: m[1] as 'static' | 'dynamic', index: parseInt(m[2], 10) });
    else if (/^(?:\/scenario)?\/initial|^\/start/.test(e.pointer)) this.yard.select({ kind: 'start' });
  }
}
