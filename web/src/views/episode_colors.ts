// The colour scale the episode's panels share (a viridis-like ramp, dark blue = low, yellow =
// high), as a function for canvases and as a CSS gradient for its legend.
const STOPS: [number, number, number][] = [
  [68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37],
];

// t in [0, 1] (clamped) to an rgb() colour.
export function rampColor(t: number): string {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (STOPS.length - 1);
  const i = Math.min(STOPS.length - 2, Math.floor(x));
  const f = x - i;
  const [a, b] = [STOPS[i], STOPS[i + 1]];
  const c = a.map((v, k) => Math.round(v + (b[k] - v) * f));
  return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
}

export const rampGradientCss = (): string =>
  `linear-gradient(to right, ${STOPS.map((c, i) => `rgb(${c.join(',')}) ${(100 * i) / (STOPS.length - 1)}%`).join(', ')})`;

// Where value sits in [lo, hi]; the middle when the range is empty (one path, equal utilities).
export const normalized = (value: number, lo: number, hi: number): number =>
  hi > lo ? (value - lo) / (hi - lo) : 0.5;

export function rangeOf(values: number[]): [number, number] {
  if (values.length === 0) return [0, 0];
  return [Math.min(...values), Math.max(...values)];
}
