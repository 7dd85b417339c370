// The episode's one set of colour scales: the 3D view and the 2D top view's layers both use
// these, so a path, a view or a grasp has the same colour in both. Each takes t in [0, 1] (clamped); unitScale() maps one step's values
// onto [0, 1] the same way everywhere.

type Rgb = [number, number, number];  // components in [0, 1]

// Viridis at five stops (dark blue = low utility, yellow = high): ordered by lightness, so it
// reads in grey too and stays distinct from the scene's muted greys and the target's orange.
const UTILITY_STOPS: Rgb[] = [
  [0.267, 0.005, 0.329], [0.231, 0.322, 0.545], [0.129, 0.569, 0.549], [0.369, 0.788, 0.384],
  [0.993, 0.906, 0.144],
];
// Information gain: grey-blue (nothing to learn) to magenta (much).
const IG_STOPS: Rgb[] = [[0.55, 0.6, 0.68], [0.42, 0.36, 0.85], [0.93, 0.16, 0.62]];
// Grasp quality: red (poor) through amber to green (good).
const QUALITY_STOPS: Rgb[] = [[0.84, 0.19, 0.15], [0.99, 0.68, 0.2], [0.1, 0.65, 0.32]];

const clamp01 = (t: number): number => (Number.isFinite(t) ? Math.min(1, Math.max(0, t)) : 0);

// Linear interpolation between evenly spaced stops, written into `out` (no allocation).
export function rampRgb(stops: readonly Rgb[], t: number, out: Rgb = [0, 0, 0]): Rgb {
  const x = clamp01(t) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(x));
  const f = x - i;
  const a = stops[i]!;
  const b = stops[i + 1]!;
  for (let k = 0; k < 3; k++) out[k] = a[k]! + (b[k]! - a[k]!) * f;
  return out;
}

const hex = (rgb: Rgb): string =>
  '#' + rgb.map((c) => Math.round(c * 255).toString(16).padStart(2, '0')).join('');

export const utilityRgb = (t: number, out?: Rgb): Rgb => rampRgb(UTILITY_STOPS, t, out);
export const igRgb = (t: number, out?: Rgb): Rgb => rampRgb(IG_STOPS, t, out);
export const qualityRgb = (t: number, out?: Rgb): Rgb => rampRgb(QUALITY_STOPS, t, out);

// CSS colours for canvas 2D and legends.
export const utilityColor = (t: number): string => hex(utilityRgb(t));
export const igColor = (t: number): string => hex(igRgb(t));
export const qualityColor = (t: number): string => hex(qualityRgb(t));

// The same ramps as CSS gradients, left = 0, for the legends.
const gradientCss = (stops: readonly Rgb[]): string =>
  `linear-gradient(to right, ${stops.map((c, i) => `${hex(c)} ${(100 * i) / (stops.length - 1)}%`).join(', ')})`;
export const utilityGradientCss = (): string => gradientCss(UTILITY_STOPS);
export const igGradientCss = (): string => gradientCss(IG_STOPS);
export const qualityGradientCss = (): string => gradientCss(QUALITY_STOPS);

// The colour of tau* (the chosen path) in both views: it has to stand out of the utility ramp.
export const CHOSEN_PATH_COLOR = '#ff3b30';
export const CHOSEN_PATH_RGB: Rgb = [1, 0.231, 0.188];

// Min-max over one step's values: v -> (v - min) / (max - min); all equal (or one value) -> 1,
// so a single candidate shows as the best one rather than the worst.
export function unitScale(values: Iterable<number>): (v: number) => number {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (!Number.isFinite(v)) continue;
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  }
  const span = hi - lo;
  if (!(span > 0)) return () => 1;
  return (v) => clamp01((v - lo) / span);
}
