// The paper's results table (Tables I/II): one row per cell (a policy with its overrides), per
// scene kind n, SR / AR / GFR in % with their 95% Wilson intervals, d_total and v_total as
// mean ± std. The best value of each column (more than one row) is bold, as in the paper.
import { el, fmt } from '../dom';
import type { CellResult, MeanStd, RateEstimate } from './sweep_types';
import './results_table.css';

export interface ResultsTableOptions {
  kinds: string[];                                   // column groups, in this order
  episodesHref: (cell: CellResult) => string;        // where a cell's n links to
  onSelect?: (cellLabel: string) => void;            // a row clicked (not on a link)
}

type Metric = { key: string; head: string; better: 'high' | 'low'; value: (c: CellResult) => number | null;
  render: (c: CellResult) => HTMLElement };

const rate = (r: RateEstimate): HTMLElement =>
  el('span', {}, fmt(r.percent, 1), el('small', { class: 'results-interval' }, `[${fmt(r.lo_percent, 1)}, ${fmt(r.hi_percent, 1)}]`));
const meanStd = (m: MeanStd, digits: number): HTMLElement =>
  el('span', {}, fmt(m.mean, digits), el('small', { class: 'results-interval' }, `± ${fmt(m.std, digits)}`));

const METRICS: Metric[] = [
  { key: 'sr', head: 'SR (%) ↑', better: 'high', value: (c) => c.success.percent, render: (c) => rate(c.success) },
  { key: 'ar', head: 'AR (%) ↓', better: 'low', value: (c) => c.abort.percent, render: (c) => rate(c.abort) },
  { key: 'gfr', head: 'GFR (%) ↓', better: 'low', value: (c) => c.grasp_failure.percent, render: (c) => rate(c.grasp_failure) },
  { key: 'distance', head: 'd_total (m) ↓', better: 'low', value: (c) => c.base_distance_m.mean, render: (c) => meanStd(c.base_distance_m, 2) },
  { key: 'views', head: 'v_total ↓', better: 'low', value: (c) => c.views.mean, render: (c) => meanStd(c.views, 1) },
];

export const KIND_TITLES: Record<string, string> = {
  simple: 'Simple scenes', complex: 'Complex scenes', complex_hard: 'Complex scenes (hard grasps)', complex_occluded: 'Complex scenes (occluded target)',
};

// Cell labels in the order the results list them (the server sorts them in the paper's row order).
export function cellLabels(cells: CellResult[]): string[] {
  return [...new Set(cells.map((c) => c.cell))];
}

function outcomeTitle(c: CellResult): string {
  const parts = Object.entries(c.outcomes ?? {}).filter(([, n]) => n > 0).map(([k, n]) => `${k} ${n}`);
  return `${c.n} episodes: ${parts.join(', ') || 'none'}; plan ${fmt(c.plan_ms_per_step, 1)} ms/step, ` +
    `${fmt(c.wall_s_mean, 1)} s/episode`;
}

function bestValues(cells: Map<string, CellResult>, kind: string, labels: string[]): Map<string, number> {
  const best = new Map<string, number>();
  if (labels.length < 2) return best;
  for (const m of METRICS)
    for (const label of labels) {
      const c = cells.get(`${kind}|${label}`);
      const v = c ? m.value(c) : null;
      if (v === null || !Number.isFinite(v)) continue;
      const old = best.get(m.key);
      if (old === undefined || (m.better === 'high' ? v > old : v < old)) best.set(m.key, v);
    }
  return best;
}

function header(kinds: string[]): HTMLElement {
  const top = el('tr', {}, el('th', { rowspan: 2 }, 'Approach'));
  const sub = el('tr');
  for (const kind of kinds) {
    top.append(el('th', { colspan: METRICS.length + 1, class: 'results-kind' }, KIND_TITLES[kind] ?? kind));
    sub.append(el('th', { class: 'results-first' }, 'n'), ...METRICS.map((m) => el('th', {}, m.head)));
  }
  return el('thead', {}, top, sub);
}

export function resultsTable(cells: CellResult[], options: ResultsTableOptions): HTMLTableElement {
  const byKey = new Map(cells.map((c) => [`${c.scene_kind}|${c.cell}`, c] as const));
  const labels = cellLabels(cells);
  const best = new Map(options.kinds.map((k) => [k, bestValues(byKey, k, labels)] as const));
  const body = el('tbody');
  for (const label of labels) {
    const row = el('tr', { 'data-testid': 'sweep-table-row', 'data-cell': label }, el('th', { class: 'results-cell' }, label));
    for (const kind of options.kinds) {
      const c = byKey.get(`${kind}|${label}`);
      if (!c) {
        row.append(el('td', { class: 'results-first muted', colspan: METRICS.length + 1 }, 'no episodes yet'));
        continue;
      }
      row.append(el('td', { class: 'results-first' },
        el('a', { href: options.episodesHref(c), 'data-testid': 'sweep-cell-episodes',
          title: `${outcomeTitle(c)}. The link: the episode list filtered to ${c.policy} on ${c.scene_kind}` }, c.n)));
      for (const m of METRICS) {
        const v = m.value(c);
        const isBest = v !== null && best.get(kind)?.get(m.key) === v;
        row.append(el('td', { class: isBest ? 'results-best' : undefined, 'data-metric': m.key, 'data-kind': kind,
          'data-value': v === null ? '' : String(v) }, m.render(c)));
      }
    }
    if (options.onSelect) {
      row.classList.add('results-selectable');
      row.addEventListener('click', (e) => {
        if (!(e.target as HTMLElement).closest('a')) options.onSelect!(label);
      });
    }
    body.append(row);
  }
  return el('table', { class: 'results-table', 'data-testid': 'sweep-table' }, header(options.kinds), body);
}
