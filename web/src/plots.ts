// Live and replayed plots against time (uPlot): lateral error, steering angle (measured and
// commanded), hitch angle and speed (measured and commanded).
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { Sample } from './types';

const R2D = 180 / Math.PI;

interface Series {
  title: string;
  unit: string;
  lines: { label: string; color: string; get: (s: Sample) => number; dash?: number[] }[];
}

const SERIES: Series[] = [
  { title: 'Lateral error', unit: 'm', lines: [{ label: 'e_lat', color: '#c92a2a', get: (s) => s.e_lat }] },
  {
    title: 'Steering angle',
    unit: 'deg',
    lines: [
      { label: 'measured', color: '#1f6feb', get: (s) => s.steering * R2D },
      { label: 'command', color: '#868e96', get: (s) => s.steering_cmd * R2D, dash: [4, 4] },
    ],
  },
  { title: 'Hitch angle', unit: 'deg', lines: [{ label: 'gamma', color: '#7048e8', get: (s) => s.gamma * R2D }] },
  {
    title: 'Speed',
    unit: 'm/s',
    lines: [
      { label: 'v', color: '#2f9e44', get: (s) => s.v },
      { label: 'command', color: '#868e96', get: (s) => s.v_cmd, dash: [4, 4] },
    ],
  },
];

export class Plots {
  private plots: uPlot[] = [];
  private data: number[][][] = [];
  private pending = false;
  private lastT = -Infinity;
  count = 0;

  constructor(private host: HTMLElement, private maxPoints = 6000) {
    for (const s of SERIES) {
      const box = document.createElement('div');
      box.className = 'plot';
      box.dataset.plot = s.title;
      host.appendChild(box);
      const d: number[][] = [[], ...s.lines.map(() => [])];
      this.data.push(d);
      const opts: uPlot.Options = {
        title: `${s.title} [${s.unit}]`,
        width: 300,
        height: 150,
        legend: { show: true, live: false },
        cursor: { y: false, drag: { x: true, y: false } },
        scales: { x: { time: false } },
        axes: [{ label: 't [s]', size: 30 }, { size: 48 }],
        series: [{ label: 't' }, ...s.lines.map((l) => ({ label: l.label, stroke: l.color, width: 1.5, dash: l.dash }))],
      };
      this.plots.push(new uPlot(opts, d as uPlot.AlignedData, box));
    }
    new ResizeObserver(() => this.resize()).observe(host);
  }

  private resize() {
    const w = Math.max(200, this.host.clientWidth / (this.host.clientWidth > 700 ? 2 : 1) - 12);
    for (const p of this.plots) p.setSize({ width: w, height: 150 });
  }

  clear() {
    for (const d of this.data) for (const col of d) col.length = 0;
    this.lastT = -Infinity;
    this.count = 0;
    this.flush();
  }

  /** Appends samples (t increasing); the charts refresh at most once per animation frame. */
  push(samples: Sample[]) {
    for (const s of samples) {
      if (s.t <= this.lastT) continue;
      this.lastT = s.t;
      SERIES.forEach((ser, i) => {
        const d = this.data[i];
        d[0].push(s.t);
        ser.lines.forEach((l, k) => d[k + 1].push(l.get(s)));
        if (d[0].length > this.maxPoints) for (const col of d) col.splice(0, col.length - this.maxPoints);
      });
      this.count++;
    }
    if (!this.pending) {
      this.pending = true;
      requestAnimationFrame(() => this.flush());
    }
  }

  /** Replaces the data (a stored run) in one go. */
  set(samples: Sample[]) {
    this.clear();
    const saved = this.maxPoints;
    this.maxPoints = Math.max(saved, samples.length);
    this.push(samples);
    this.maxPoints = saved;
  }

  /** Vertical marker at time t (replay position). */
  mark(t: number | null) {
    for (const p of this.plots) {
      if (t === null) p.setCursor({ left: -10, top: -10 });
      else p.setCursor({ left: p.valToPos(t, 'x'), top: 10 });
    }
  }

  private flush() {
    this.pending = false;
    this.plots.forEach((p, i) => p.setData(this.data[i] as uPlot.AlignedData));
  }
}
