// A sweep's results as bar charts: SR, AR, GFR (95% Wilson whiskers, 0..100 %), d_total and
// v_total (whiskers ± one std); groups by scene kind, one bar per cell in the table's colours.
import { el } from '../dom';
import { barChart, seriesColor, type BarValue } from './charts';
import { cellLabels, KIND_TITLES } from './results_table';
import type { CellResult, MeanStd, RateEstimate } from './sweep_types';

interface ChartDef { metric: string; title: string; yLabel: string; percent: boolean; value: (c: CellResult) => BarValue | null }

const fromRate = (r: RateEstimate, n: number): BarValue =>
  ({ value: r.percent, lo: r.lo_percent, hi: r.hi_percent, note: `${r.count} of ${n}, 95% interval` });

const fromMeanStd = (m: MeanStd, n: number): BarValue | null => {
  if (m.mean === null) return null;
  if (m.std === null) return { value: m.mean, note: `n=${n}` };
  return { value: m.mean, lo: Math.max(0, m.mean - m.std), hi: m.mean + m.std, note: `n=${n}, ± 1 std` };
};

const CHARTS: ChartDef[] = [
  { metric: 'sr', title: 'Success rate (SR) ↑', yLabel: 'SR (%)', percent: true, value: (c) => fromRate(c.success, c.n) },
  { metric: 'ar', title: 'Abort rate (AR) ↓', yLabel: 'AR (%)', percent: true, value: (c) => fromRate(c.abort, c.n) },
  { metric: 'gfr', title: 'Grasp failure rate (GFR) ↓', yLabel: 'GFR (%)', percent: true,
    value: (c) => fromRate(c.grasp_failure, c.n) },
  { metric: 'distance', title: 'Base distance d_total ↓', yLabel: 'd_total (m)', percent: false,
    value: (c) => fromMeanStd(c.base_distance_m, c.n) },
  { metric: 'views', title: 'Views v_total ↓', yLabel: 'v_total', percent: false, value: (c) => fromMeanStd(c.views, c.n) },
];

export function sweepCharts(cells: CellResult[], kinds: string[]): HTMLElement {
  const byKey = new Map(cells.map((c) => [`${c.scene_kind}|${c.cell}`, c] as const));
  const series = cellLabels(cells).map((name, i) => ({ name, color: seriesColor(i) }));
  const titleToKind = new Map(kinds.map((k) => [KIND_TITLES[k] ?? k, k] as const));
  const box = el('div', { class: 'sweep-charts' });
  for (const def of CHARTS) {
    box.append(barChart({
      title: def.title,
      yLabel: def.yLabel,
      groups: [...titleToKind.keys()],
      series,
      value: (group, name) => {
        const c = byKey.get(`${titleToKind.get(group)}|${name}`);
        return c ? def.value(c) : null;
      },
      yMax: def.percent ? 100 : undefined,
      format: def.percent ? (v) => v.toFixed(0) : (v) => String(Number(v.toFixed(2))),
      valueFormat: (v) => v.toFixed(def.percent ? 1 : 2),
      testid: `sweep-chart-${def.metric}`,
    }));
  }
  return box;
}
