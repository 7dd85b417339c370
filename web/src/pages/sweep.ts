// One sweep (#/sweep/<id>): status, progress with rate and ETA, stop; its results so far as the
// paper's table and bar charts, downloads, and one cell's episodes on a row's click. Live from
// the sweep's topic; everything fetched again after a reconnect.
import { api } from '../api';
import { el, fmt } from '../dom';
import type { Route, Unmount } from '../main';
import { describeError, showError } from '../notify';
import { live } from '../ws';
import { resultsTable } from '../views/results_table';
import { sweepCharts } from '../views/sweep_charts';
import { loadSweepEpisodes, sweepEpisodesTable } from '../views/sweep_episodes';
import { progressBar, updateProgressBar } from '../views/sweep_progress';
import {
  asSweepResults, asSweepView, humanDuration, isActiveSweep, type CellResult, type SweepResults, type SweepView,
} from '../views/sweep_types';
import './sweep.css';

const RESULTS_EVERY_MS = 1500;  // partial results at most this often while episodes end

interface Parts {
  status: HTMLElement; progress: HTMLElement; rate: HTMLElement; eta: HTMLElement; elapsed: HTMLElement;
  stop: HTMLButtonElement; error: HTMLElement; spec: HTMLElement; resultsNote: HTMLElement;
  table: HTMLElement; charts: HTMLElement; episodes: HTMLElement;
}

function download(id: string, format: 'csv' | 'episodes.csv' | 'md', testid: string, text: string): HTMLElement {
  return el('a', { href: api.sweepResultsUrl(id, format), download: `${id}-${format.replace('.', '-')}`,
    'data-testid': testid, class: 'sweep-download' }, text);
}

function layout(root: HTMLElement, id: string): Parts {
  const p: Parts = {
    status: el('span', { class: 'sweep-status', 'data-testid': 'sweep-status' }, '…'),
    progress: progressBar('sweep-progress'),
    rate: el('span', { 'data-testid': 'sweep-rate' }, '–'),
    eta: el('span', { 'data-testid': 'sweep-eta' }, '–'),
    elapsed: el('span', {}, '–'),
    stop: el('button', { class: 'stop', 'data-testid': 'sweep-stop', disabled: true }, 'Stop sweep'),
    error: el('p', { class: 'sweep-error', hidden: true }),
    spec: el('dl', { class: 'sweep-spec' }),
    resultsNote: el('p', { class: 'muted', 'data-testid': 'sweep-results-note' }, 'loading results…'),
    table: el('div', { class: 'sweep-table-box' }),
    charts: el('div'),
    episodes: el('div'),
  };
  const figures = el('div', { class: 'sweep-figures' },
    el('span', {}, 'rate ', p.rate), el('span', {}, 'ETA ', p.eta), el('span', {}, 'elapsed ', p.elapsed));
  root.append(
    el('p', {}, el('a', { href: '#/sweeps' }, '← all sweeps')),
    el('section', { class: 'panel sweep-head' },
      el('div', { class: 'row sweep-title' }, el('h2', {}, `Sweep ${id}`), p.status, p.stop),
      p.progress, figures, p.error, p.spec),
    el('section', { class: 'panel sweep-results' },
      el('div', { class: 'row sweep-title' }, el('h2', {}, 'Results'),
        el('span', { class: 'sweep-downloads' }, 'download: ', download(id, 'csv', 'sweep-csv', 'cells.csv'),
          download(id, 'episodes.csv', 'sweep-episodes-csv', 'episodes.csv'),
          download(id, 'md', 'sweep-md', 'tables.md'))),
      p.resultsNote, p.table, p.charts, p.episodes));
  return p;
}

function specList(view: SweepView): HTMLElement[] {
  const s = view.spec;
  const seeds = `${s.seed_start} … ${s.seed_start + s.episodes - 1}`;
  const rows: [string, string][] = [
    ['policies', s.policies.join(', ')], ['scene kinds', s.scene_kinds.join(', ')],
    ['episodes per cell', `${s.episodes} (seeds ${seeds})`], ['criteria', s.criteria.join(', ')],
    ['overrides', s.overrides.length ? s.overrides.map((o) => JSON.stringify(o)).join('; ') : 'none (defaults only)'],
    ['planned', `${s.planned} episodes on ${s.threads} threads`],
  ];
  return rows.flatMap(([k, v]) => [el('dt', {}, k), el('dd', {}, v)]);
}

function showView(p: Parts, view: SweepView): void {
  const active = isActiveSweep(view.status);
  p.status.textContent = view.status;
  p.status.dataset.status = view.status;
  updateProgressBar(p.progress, view.progress);
  p.rate.textContent = `${fmt(view.progress.rate_per_min, 1)} episodes/min`;
  p.eta.textContent = active ? humanDuration(view.progress.eta_s) : view.status === 'finished' ? 'done' : '–';
  p.eta.dataset.seconds = view.progress.eta_s === null ? '' : String(view.progress.eta_s);
  p.elapsed.textContent = humanDuration(view.progress.elapsed_s);
  p.stop.disabled = !active;
  p.error.hidden = !view.error;
  p.error.textContent = view.error ?? '';
  p.spec.replaceChildren(...specList(view));
}

const episodesHref = (c: CellResult): string =>
  `#/episodes?${new URLSearchParams({ policy: c.policy, scene_kind: c.scene_kind })}`;

export function mount(root: HTMLElement, route: Route): Unmount {
  const id = route.id;
  if (!id) {
    root.append(el('p', {}, 'No sweep given: ', el('a', { href: '#/sweeps' }, 'choose one')));
    return () => {};
  }
  const p = layout(root, id);
  let disposed = false;
  let view: SweepView | null = null;
  let results: SweepResults | null = null;
  let selected: string | null = null;
  let shownCompleted = -1;
  let lastLoad = 0;
  let timer: ReturnType<typeof setTimeout> | undefined;
  let loading = false;
  let again = false;

  const kinds = (): string[] => view?.spec.scene_kinds ?? [...new Set(results?.cells.map((c) => c.scene_kind))];

  const drawResults = () => {
    if (!results) return;
    const running = view ? isActiveSweep(view.status) : false;
    const partial = results.episodes < results.planned;
    p.resultsNote.textContent = results.cells.length === 0 ? 'no episode has ended yet'
      : `${results.episodes} of ${results.planned} episodes${partial ? (running ? ' so far (partial results)' : ' (incomplete)') : ''}` +
        '; intervals: 95% Wilson for rates, ± 1 std for distance and views. Click a row for its episodes.';
    if (results.cells.length === 0) {
      p.table.replaceChildren();
      p.charts.replaceChildren();
      return;
    }
    const table = resultsTable(results.cells, { kinds: kinds(), episodesHref, onSelect: (label) => void selectCell(label) });
    for (const row of table.querySelectorAll<HTMLElement>('tr[data-cell]'))
      row.classList.toggle('results-selected', row.dataset.cell === selected);
    p.table.replaceChildren(table);
    p.charts.replaceChildren(sweepCharts(results.cells, kinds()));
  };

  const selectCell = async (label: string) => {
    selected = label;
    drawResults();
    p.episodes.replaceChildren(el('p', { class: 'muted' }, `loading the episodes of ${label}…`));
    try {
      const rows = await loadSweepEpisodes(id);
      if (!disposed && selected === label) p.episodes.replaceChildren(sweepEpisodesTable(rows, label, kinds()));
    } catch (err) {
      if (!disposed) showError(err, `episodes of sweep ${id}`);
    }
  };

  const loadResults = async () => {
    timer = undefined;
    loading = true;
    lastLoad = Date.now();
    try {
      const r = asSweepResults(await api.sweepResults(id));
      if (disposed) return;
      results = r;
      drawResults();
    } catch (err) {
      if (!disposed) showError(err, `results of sweep ${id}`);
    } finally {
      loading = false;
      if (again && !disposed) {
        again = false;
        wantResults();
      }
    }
  };

  // Throttled: a fast sweep ends episodes faster than results are worth recomputing.
  const wantResults = () => {
    if (loading) { again = true; return; }
    if (timer !== undefined) return;
    timer = setTimeout(() => void loadResults(), Math.max(0, lastLoad + RESULTS_EVERY_MS - Date.now()));
  };

  const update = (next: SweepView) => {
    const ended = view !== null && isActiveSweep(view.status) && !isActiveSweep(next.status);
    view = next;
    showView(p, next);
    if (next.progress.completed !== shownCompleted || ended) {
      shownCompleted = next.progress.completed;
      wantResults();
    }
  };

  const refresh = async () => {
    try {
      const v = asSweepView(await api.sweep(id));
      if (disposed) return;
      shownCompleted = -1;  // results fetched again too: the server may have moved on
      update(v);
    } catch (err) {
      if (disposed) return;
      showError(err, `sweep ${id}`);
      if (!view) p.resultsNote.textContent = `cannot show sweep ${id}: ${describeError(err)}`;
    }
  };

  p.stop.onclick = async () => {
    p.stop.disabled = true;
    try {
      update(asSweepView(await api.stopSweep(id)));
    } catch (err) {
      showError(err, `stop sweep ${id}`);
      void refresh();
    }
  };

  const unsubscribe = live.subscribe(`sweep:${id}`, {
    onMessage: (m) => {
      if (m.type === 'sweep' && m.view?.id === id && !disposed) update(asSweepView(m.view));
    },
  });
  const unState = live.onState((_state, reconnected) => {
    if (reconnected) void refresh();
  });
  void refresh();
  return () => {
    disposed = true;
    unsubscribe();
    unState();
    if (timer !== undefined) clearTimeout(timer);
  };
}
