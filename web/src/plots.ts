// Live and replayed plots against time (uPlot): lateral error, steering angle (measured and
// commanded), hitch angle and speed (measured and commanded).
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { Sample } from './types';

const R2D = 180 / Math.PI;

interface Series {
  title: string;
  unit: string;
  /** the smallest span of the y axis: a flat line (0, or a constant) still gets clean ticks */
  minSpan: number;
  lines: { label: string; color: string; get: (s: Sample) => number; dash?: number[] }[];
}

const SERIES: Series[] = [
  { title: 'Lateral error', unit: 'm', minSpan: 0.1, lines: [{ label: 'e_lat', color: '#c92a2a', get: (s) => s.e_lat }] },
  {
    title: 'Steering angle',
    unit: 'deg',
    minSpan: 4,
    lines: [
      { label: 'measured', color: '#1f6feb', get: (s) => s.steering * R2D },
      { label: 'command', color: '#868e96', get: (s) => s.steering_cmd * R2D, dash: [4, 4] },
    ],
  },
  { title: 'Hitch angle', unit: 'deg', minSpan: 4, lines: [{ label: 'gamma', color: '#7048e8', get: (s) => s.gamma * R2D }] },
  {
    title: 'Speed',
    unit: 'm/s',
    minSpan: 0.5,
    lines: [
      { label: 'v', color: '#2f9e44', get: (s) => s.v },
      { label: 'command', color: '#868e96', get: (s) => s.v_cmd, dash: [4, 4] },
    ],
  },
];

/** Decimals that tell ticks `incr` apart (0.05 -> 2, 2.5 -> 1, 20 -> 0). */
function decimalsFor(incr: number) {
  if (!(incr > 0) || !Number.isFinite(incr)) return 0;
  let d = Math.max(0, -Math.floor(Math.log10(incr) + 1e-9));
  while (d < 6 && Math.abs(Math.round(incr * 10 ** d) - incr * 10 ** d) > 1e-6 * 10 ** d) d++;
  return d;
}

/** Tick labels: as many decimals as the tick spacing needs (no "0.001" twice, no "0 0 0"), a
 *  true minus sign, and never "-0". */
export function tickLabels(splits: number[], incr: number): string[] {
  const d = decimalsFor(incr);
  return splits.map((v) => {
    if (v === null || v === undefined) return '';
    let t = Number(v).toFixed(d);
    if (Number(t) === 0) t = (0).toFixed(d);
    return t.replace('-', '\u2212');
  });
}

/** The y range: the data's, padded to at least `minSpan` about its middle and by 5 %. */
export function paddedRange(min: number, max: number, minSpan: number): [number, number] {
  if (!Number.isFinite(min) || !Number.isFinite(max)) return [-minSpan / 2, minSpan / 2];
  let lo = min,
    hi = max;
  const span = hi - lo;
  if (span < minSpan) {
    const mid = (lo + hi) / 2;
    lo = mid - minSpan / 2;
    hi = mid + minSpan / 2;
  } else {
    lo -= span * 0.05;
    hi += span * 0.05;
  }
  return [lo, hi];
}

export class Plots {
  private plots: uPlot[] = [];
  private data: number[][][] = [];
  private pending = false;
  private lastT = -Infinity;
  count = 0;
  /** The tick labels last drawn, per chart and axis (x, y): for the tests. */
  ticks: string[][][] = [];

  constructor(private host: HTMLElement, private maxPoints = 6000, private height = 118) {
    SERIES.forEach((s, i) => {
      this.ticks.push([[], []]);
      const box = document.createElement('div');
      box.className = 'plot';
      box.dataset.plot = s.title;
      host.appendChild(box);
      const d: number[][] = [[], ...s.lines.map(() => [])];
      this.data.push(d);
      const opts: uPlot.Options = {
        title: `${s.title} [${s.unit}]`,
        width: 300,
        height: this.height,
        legend: { show: true, live: false },
        cursor: { y: false, drag: { x: true, y: false } },
        scales: {
          // At least 10 s of time axis (a run's first seconds: no crowded, repeated ticks).
          x: { time: false, range: (_u, lo, hi) => (hi - lo < 10 ? [lo, lo + 10] : [lo, hi]) },
          y: { range: (_u, lo, hi) => paddedRange(lo, hi, s.minSpan) },
        },
        axes: [0, 1].map((axis) => ({
          ...(axis === 0 ? { label: 't [s]', size: 30, space: 40 } : { size: 56, space: 16 }),
          values: (_u: uPlot, splits: number[], _a: number, _s: number, incr: number) => (this.ticks[i][axis] = tickLabels(splits, incr)),
        })),
        series: [{ label: 't' }, ...s.lines.map((l) => ({ label: l.label, stroke: l.color, width: 1.5, dash: l.dash }))],
      };
      this.plots.push(new uPlot(opts, d as uPlot.AlignedData, box));
    });
    new ResizeObserver(() => this.resize()).observe(host);
  }

  /** Two columns (a 2x2 grid) from 380 px of width on, else one; short enough that the four fit
   *  beside the run controls at 1366x768. */
  private resize() {
    const cw = this.host.clientWidth;
    const w = Math.max(160, Math.floor(cw >= 380 ? cw / 2 - 4 : cw));
    for (const p of this.plots) p.setSize({ width: w, height: this.height });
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
