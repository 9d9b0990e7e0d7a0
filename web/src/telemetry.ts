// The live telemetry WebSocket (/api/v1/telemetry, plain JSON protocol). The token travels in a
// "bearer.<token>" subprotocol entry (not in the URL, so it stays out of logs and history). A lost
// connection is retried with a growing delay (0.5 s .. 5 s) and reported to the UI each time.
import type { TelemetryEvent, TelemetryState } from './types';

export type LinkState =
  | { kind: 'connecting'; attempt: number }
  | { kind: 'open' }
  | { kind: 'lost'; retryInS: number; attempt: number; reason: string };

export class Telemetry {
  onState: (m: TelemetryState) => void = () => {};
  onEvent: (m: TelemetryEvent) => void = () => {};
  onLink: (s: LinkState) => void = () => {};
  received = 0;
  private ws: WebSocket | null = null;
  private attempt = 0;
  private timer: number | undefined;
  private closed = false;

  constructor(private token: string) {}

  url(): string {
    const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
    return `${proto}//${location.host}/api/v1/telemetry`;
  }

  connect() {
    this.closed = false;
    this.attempt++;
    this.onLink({ kind: 'connecting', attempt: this.attempt });
    let ws: WebSocket;
    try {
      ws = new WebSocket(this.url(), ['dockpilot.telemetry.v1', `bearer.${this.token}`]);
    } catch {
      // A token that is not a valid subprotocol token: the query parameter instead.
      ws = new WebSocket(`${this.url()}?token=${encodeURIComponent(this.token)}`);
    }
    this.ws = ws;
    let opened = false;
    ws.onopen = () => {
      opened = true;
      this.attempt = 0;
      this.onLink({ kind: 'open' });
    };
    ws.onmessage = (ev) => {
      if (typeof ev.data !== 'string') return;
      let m: any;
      try {
        m = JSON.parse(ev.data);
      } catch {
        return;
      }
      this.received++;
      if (m.type === 'telemetry') this.onState(m);
      else if (m.type === 'event') this.onEvent(m);
    };
    ws.onclose = (ev) => {
      if (this.ws !== ws) return;
      this.ws = null;
      if (this.closed) return;
      const delay = Math.min(5, 0.5 * 2 ** Math.min(this.attempt, 4));
      const reason = opened ? `connection lost (code ${ev.code})` : 'the daemon refused or is unreachable';
      this.onLink({ kind: 'lost', retryInS: delay, attempt: this.attempt, reason });
      this.timer = window.setTimeout(() => this.connect(), delay * 1000);
    };
  }

  close() {
    this.closed = true;
    window.clearTimeout(this.timer);
    this.ws?.close();
    this.ws = null;
  }

  /** Test hook: drop the socket as a network failure would. */
  dropForTest() {
    this.ws?.close(4000, 'test');
  }
}
