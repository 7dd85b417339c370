// The episode's result as the API gives it: one element per metric (data-value is the API's raw
// value, so a test can compare it with GET /api/episodes/{id}) and the grasp attempts.
import './metrics_panel.css';
import type { EpisodeView } from '../api';
import { el, fmt } from '../dom';
import { setData, setText } from './episode_dom';
import { isActive } from './episode_words';

type Result = Record<string, unknown>;  // read by key: the metrics are listed by name
type Shown = (v: unknown) => string;

const num = (digits: number, unit = ''): Shown => (v) => (typeof v === 'number' ? `${fmt(v, digits)}${unit}` : '–');
const text: Shown = (v) => (v === undefined || v === null || v === '' ? '–' : String(v));
const METRICS: { key: string; label: string; show: Shown }[] = [
  { key: 'outcome', label: 'outcome', show: text },
  { key: 'steps', label: 'steps', show: text },
  { key: 'views', label: 'views', show: text },
  { key: 'base_distance_m', label: 'base distance', show: num(2, ' m') },
  { key: 'wall_s', label: 'wall time', show: num(2, ' s') },
  { key: 'plan_ms_mean', label: 'planning mean', show: num(1, ' ms') },
  { key: 'plan_ms_max', label: 'planning max', show: num(1, ' ms') },
  { key: 'detail', label: 'detail', show: text },
];

interface Attempt { step?: number; quality?: number; reference?: string; reference_detail?: string; physical?: string; physical_detail?: string }

export class MetricsPanel {
  readonly element: HTMLElement;
  private readonly values = new Map<string, HTMLElement>();
  private readonly attempts = el('div', { class: 'mp-attempts', 'data-testid': 'grasp-attempts' });
  private attemptsShown: string | null = null;  // the list drawn last, as JSON (redrawn only when it changes)

  constructor() {
    const rows = METRICS.map((m) => {
      const value = el('dd', { 'data-testid': `metric-${m.key}` }, '–');
      this.values.set(m.key, value);
      return [el('dt', {}, m.label), value];
    }).flat();
    this.element = el('div', { class: 'mp', 'data-testid': 'metrics' }, el('dl', {}, ...rows),
      el('h3', {}, 'grasp attempts'), this.attempts);
  }

  // While the episode runs the result grows; outcome and detail are only decided at its end.
  show(view: EpisodeView | null): void {
    const result = (view?.result ?? {}) as Result;
    const undecided = isActive(view?.status);
    for (const m of METRICS) {
      const node = this.values.get(m.key)!;
      const v = result[m.key];
      if (v === undefined) delete node.dataset.value;
      else setData(node, 'value', String(v));
      setText(node, undecided && (m.key === 'outcome' || m.key === 'detail') ? 'not decided yet' : m.show(v));
      const title = typeof v === 'string' ? v : '';
      if (node.title !== title) node.title = title;
    }
    this.showAttempts(Array.isArray(result.attempts) ? (result.attempts as Attempt[]) : []);
  }

  private showAttempts(list: Attempt[]): void {
    const json = JSON.stringify(list);
    if (json === this.attemptsShown) return;
    this.attemptsShown = json;
    if (list.length === 0) {
      this.attempts.replaceChildren(el('span', { class: 'muted' }, 'none'));
      return;
    }
    const head = el('tr', {}, el('th', {}, 'step'), el('th', {}, 'quality'), el('th', {}, 'reference'), el('th', {}, 'physical'));
    const rows = list.map((a) => el('tr', { 'data-testid': 'grasp-attempt' },
      el('td', {}, text(a.step)), el('td', {}, num(3)(a.quality)),
      el('td', { title: a.reference_detail ?? '' }, verdict(a.reference)),
      el('td', { title: a.physical_detail ?? '' }, verdict(a.physical))));
    this.attempts.replaceChildren(el('table', {}, head, ...rows));
  }
}

const verdict = (v: string | undefined): HTMLElement =>
  el('span', { class: `mp-verdict ${v === 'success' ? 'ok' : 'bad'}` }, v ?? '–');
