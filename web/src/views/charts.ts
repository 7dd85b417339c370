// Grouped bar charts in plain SVG: one group per category (a scene kind), one bar per series (a
// policy) with an interval whisker (a 95% interval or ± one std), y axis with ticks and its label,
// a legend. Each bar carries data-group, data-series, data-value and a <title> tooltip.
import './charts.css';

export interface BarValue {
  value: number;
  lo?: number;    // the whisker's ends, in the value's unit; none: no whisker
  hi?: number;
  note?: string;  // added to the tooltip (e.g. "n=20")
}

export interface BarChartSpec {
  title: string;
  yLabel: string;
  groups: string[];                        // along x
  series: { name: string; color: string }[];  // bars inside each group
  value: (group: string, series: string) => BarValue | null;
  yMax?: number;                           // a fixed top (100 for percentages); else from the data
  format?: (v: number) => string;          // the axis' tick numbers
  valueFormat?: (v: number) => string;     // the tooltips' numbers (default: 2 decimals)
  testid?: string;
}

interface Layout { width: number; plotTop: number; plotBottom: number; left: number; right: number }

const SVG = 'http://www.w3.org/2000/svg';
const WIDTH = 420;
const PLOT_HEIGHT = 170;
const LEFT = 56;
const RIGHT = 12;
const TOP = 30;
const LEGEND_ROW = 18;

function svg<K extends keyof SVGElementTagNameMap>(tag: K, attrs: Record<string, string | number> = {},
  text?: string): SVGElementTagNameMap[K] {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
  if (text !== undefined) node.textContent = text;
  return node;
}

// 1, 2, 2.5 or 5 times a power of ten, at or above x: a tick step people read easily.
function niceStep(x: number): number {
  if (!(x > 0)) return 1;
  const p = 10 ** Math.floor(Math.log10(x));
  for (const m of [1, 2, 2.5, 5, 10]) if (m * p >= x) return m * p;
  return 10 * p;
}

function yScaleTop(spec: BarChartSpec): { top: number; step: number } {
  if (spec.yMax !== undefined) return { top: spec.yMax, step: niceStep(spec.yMax / 5) };
  let max = 0;
  for (const g of spec.groups)
    for (const s of spec.series) {
      const v = spec.value(g, s.name);
      if (v) max = Math.max(max, v.value, v.hi ?? 0);
    }
  const step = niceStep((max > 0 ? max : 1) / 5);
  return { top: Math.max(step, Math.ceil(max / step - 1e-9) * step), step };
}

// The legend's entries laid out in rows that fit the width; returns each entry's x, y.
function legendPlaces(names: string[], width: number): { x: number; row: number }[] {
  const places: { x: number; row: number }[] = [];
  let x = LEFT;
  let row = 0;
  for (const name of names) {
    const w = 22 + 6.5 * name.length;
    if (x + w > width - RIGHT && x > LEFT) {
      row += 1;
      x = LEFT;
    }
    places.push({ x, row });
    x += w + 10;
  }
  return places;
}

function drawAxes(root: SVGSVGElement, spec: BarChartSpec, l: Layout, top: number, step: number): (v: number) => number {
  const y = (v: number) => l.plotBottom - ((l.plotBottom - l.plotTop) * Math.min(Math.max(v, 0), top)) / top;
  const fmt = spec.format ?? ((v: number) => String(Number(v.toFixed(2))));
  for (let t = 0; t <= top + 1e-9; t += step) {
    root.append(svg('line', { class: 'chart-grid', x1: l.left, x2: l.width - l.right, y1: y(t), y2: y(t) }));
    root.append(svg('text', { class: 'chart-tick', x: l.left - 6, y: y(t) + 4, 'text-anchor': 'end' }, fmt(t)));
  }
  root.append(svg('line', { class: 'chart-axis', x1: l.left, x2: l.left, y1: l.plotTop, y2: l.plotBottom }));
  root.append(svg('line', { class: 'chart-axis', x1: l.left, x2: l.width - l.right, y1: l.plotBottom, y2: l.plotBottom }));
  const mid = (l.plotTop + l.plotBottom) / 2;
  root.append(svg('text', { class: 'chart-axis-label', x: 14, y: mid, transform: `rotate(-90 14 ${mid})`,
    'text-anchor': 'middle' }, spec.yLabel));
  root.append(svg('text', { class: 'chart-title', x: l.left, y: 18 }, spec.title));
  return y;
}

function drawBar(root: SVGElement, spec: BarChartSpec, group: string, series: { name: string; color: string },
  x: number, w: number, y: (v: number) => number, plotBottom: number): void {
  const v = spec.value(group, series.name);
  const fmt = spec.valueFormat ?? ((n: number) => n.toFixed(2));
  if (!v || !Number.isFinite(v.value)) {
    root.append(svg('text', { class: 'chart-missing', x: x + w / 2, y: plotBottom - 4, 'text-anchor': 'middle' }, '–'));
    return;
  }
  const bar = svg('rect', { class: 'chart-bar', x, width: w, y: y(v.value), height: Math.max(0, plotBottom - y(v.value)),
    fill: series.color, 'data-group': group, 'data-series': series.name, 'data-value': String(v.value) });
  const interval = v.lo !== undefined && v.hi !== undefined ? ` [${fmt(v.lo)}, ${fmt(v.hi)}]` : '';
  bar.append(svg('title', {}, `${series.name} · ${group}: ${fmt(v.value)}${interval}${v.note ? ` (${v.note})` : ''}`));
  root.append(bar);
  if (v.lo === undefined || v.hi === undefined) return;
  const cx = x + w / 2;
  const cap = Math.min(6, w / 3);
  const whisker = svg('g', { class: 'chart-whisker' });
  whisker.append(svg('line', { x1: cx, x2: cx, y1: y(v.lo), y2: y(v.hi) }),
    svg('line', { x1: cx - cap, x2: cx + cap, y1: y(v.lo), y2: y(v.lo) }),
    svg('line', { x1: cx - cap, x2: cx + cap, y1: y(v.hi), y2: y(v.hi) }));
  root.append(whisker);
}

export function barChart(spec: BarChartSpec): SVGSVGElement {
  const places = legendPlaces(spec.series.map((s) => s.name), WIDTH);
  const legendRows = places.length ? places[places.length - 1].row + 1 : 0;
  const l: Layout = { width: WIDTH, plotTop: TOP, plotBottom: TOP + PLOT_HEIGHT, left: LEFT, right: RIGHT };
  const height = l.plotBottom + 26 + legendRows * LEGEND_ROW + 6;
  const root = svg('svg', { class: 'chart', viewBox: `0 0 ${WIDTH} ${height}`, width: WIDTH, height,
    role: 'img', 'aria-label': spec.title });
  if (spec.testid) root.setAttribute('data-testid', spec.testid);
  const { top, step } = yScaleTop(spec);
  const y = drawAxes(root, spec, l, top, step);
  const groupWidth = (l.width - l.left - l.right) / Math.max(1, spec.groups.length);
  const pad = groupWidth * 0.15;
  const barWidth = (groupWidth - 2 * pad) / Math.max(1, spec.series.length);
  spec.groups.forEach((group, gi) => {
    const x0 = l.left + gi * groupWidth + pad;
    spec.series.forEach((s, si) => drawBar(root, spec, group, s, x0 + si * barWidth + 1, Math.max(1, barWidth - 2), y, l.plotBottom));
    root.append(svg('text', { class: 'chart-group', x: l.left + (gi + 0.5) * groupWidth, y: l.plotBottom + 16,
      'text-anchor': 'middle' }, group));
  });
  const legendTop = l.plotBottom + 30;
  spec.series.forEach((s, i) => {
    const { x, row } = places[i];
    const yRow = legendTop + row * LEGEND_ROW;
    root.append(svg('rect', { x, y: yRow - 9, width: 14, height: 10, fill: s.color }),
      svg('text', { class: 'chart-legend', x: x + 18, y: yRow }, s.name));
  });
  return root;
}

// Distinct colours for up to 10 series, then repeating: the same order gives the same colour.
const PALETTE = ['#2a6f97', '#d9822b', '#2e8b57', '#8e44ad', '#c0392b', '#7f8c8d', '#b8860b', '#16a085', '#e377c2', '#34495e'];
export const seriesColor = (index: number): string => PALETTE[index % PALETTE.length];
