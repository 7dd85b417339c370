// The episodes list (#/episodes): newest first, filtered by status, policy, scene kind and outcome
// (kept in the URL's query, so a reload or a shared link shows the same), 50 a page. A row opens
// the episode; its policy carries the preset's badge. Live: created / ended / removed events
// fetch the page again (debounced), steps update a shown row's count in place; a reconnect
// fetches again.
import { api, type EpisodeFilter, type EpisodeView } from '../api';
import { el, fmt } from '../dom';
import type { Route, Unmount } from '../main';
import { showError } from '../notify';
import type { Outcome } from '../generated/episode_view';
import { presetBadge, presetOf } from '../views/preset_badge';
import { live } from '../ws';
import './episodes.css';

const PAGE_SIZE = 50;
const REFRESH_DEBOUNCE_MS = 300;
const ACTIVE = new Set(['queued', 'running', 'paused']);

type FilterKey = 'status' | 'policy' | 'scene_kind' | 'outcome';
// Typed by the schema's enums: a status or outcome renamed in C++ fails the type check here.
const STATUSES: EpisodeView['status'][] = ['queued', 'running', 'paused', 'finished', 'stopped', 'error'];
const OUTCOMES: Outcome[] = ['success', 'abort', 'slipped', 'collided', 'missed', 'no_ik', 'no_arm_plan'];
const FILTERS: { key: FilterKey; label: string; fixed: string[] }[] = [
  { key: 'status', label: 'status', fixed: STATUSES },
  { key: 'policy', label: 'policy', fixed: [] },          // from GET /api/defaults
  { key: 'scene_kind', label: 'scene kind', fixed: [] },  // from GET /api/defaults
  { key: 'outcome', label: 'outcome', fixed: OUTCOMES },
];

function filterSelect(key: FilterKey, options: string[], value: string): HTMLSelectElement {
  const all = value && !options.includes(value) ? [...options, value] : options;
  const select = el('select', { 'data-testid': `filter-${key}`, name: key },
    el('option', { value: '' }, 'all'), ...all.map((o) => el('option', { value: o }, o)));
  select.value = value;
  return select;
}

function cells(e: EpisodeView): (string | number | HTMLElement)[] {
  const { labels, result } = e;
  // A running episode's result holds placeholders until it ends.
  const ended = !ACTIVE.has(e.status);
  const outcome = ended ? result.outcome : '–';
  return [
    el('a', { href: `#/episode/${encodeURIComponent(e.id)}` }, e.id),
    el('span', {}, labels.policy, presetBadge(presetOf(e))),
    `${labels.scene_kind} #${labels.scene_seed}`,
    el('span', { class: 'episodes-status', 'data-status': e.status }, e.status),
    el('span', { class: `episodes-outcome episodes-outcome-${outcome}`, title: ended ? result.detail : '' }, outcome),
    String(e.steps),
    ended ? fmt(result.views, 0) : '–',
    ended ? fmt(result.base_distance_m, 2) : '–',
    ended ? fmt(result.wall_s, 1) : '–',
  ];
}

function episodeRow(e: EpisodeView): HTMLTableRowElement {
  const row = el('tr', { 'data-testid': 'episode-row', 'data-id': e.id, class: 'episodes-row' },
    ...cells(e).map((c, i) => el('td', { class: i >= 5 ? 'episodes-num' : undefined }, c)));
  row.addEventListener('click', (event) => {
    if (!(event.target as HTMLElement).closest('a')) location.hash = `#/episode/${encodeURIComponent(e.id)}`;
  });
  return row;
}

export function mount(root: HTMLElement, route: Route): Unmount {
  let disposed = false;
  let offset = Math.max(0, Math.floor(Number(route.query.get('offset') ?? 0)) || 0);
  const filter: Record<FilterKey, string> = { status: '', policy: '', scene_kind: '', outcome: '' };
  for (const f of FILTERS) filter[f.key] = route.query.get(f.key) ?? '';

  const filterBox = el('div', { class: 'row episodes-filters' });
  const total = el('span', { 'data-testid': 'episodes-total' }, '…');
  const range = el('span', { class: 'muted' });
  const prev = el('button', { type: 'button', 'data-testid': 'episodes-prev' }, '← newer');
  const next = el('button', { type: 'button', 'data-testid': 'episodes-next' }, 'older →');
  const body = el('tbody');
  const empty = el('p', { class: 'muted', hidden: true }, 'no episodes match');
  root.append(el('section', { class: 'panel episodes' },
    el('div', { class: 'row episodes-head' }, el('h2', {}, 'Episodes'),
      el('span', { class: 'episodes-count' }, total, ' match'), filterBox),
    el('table', { class: 'episodes-table' }, el('thead', {}, el('tr', {}, ...['id', 'policy', 'scene', 'status', 'outcome',
      'steps', 'views', 'distance (m)', 'wall (s)'].map((h, i) => el('th', { class: i >= 5 ? 'episodes-num' : undefined }, h)))), body),
    empty,
    el('div', { class: 'row episodes-pager' }, prev, range, next)));

  // The query in the URL without a hashchange (which would mount the page again).
  const keepInUrl = () => {
    const q = new URLSearchParams();
    for (const f of FILTERS) if (filter[f.key]) q.set(f.key, filter[f.key]);
    if (offset > 0) q.set('offset', String(offset));
    const text = q.toString();
    history.replaceState(null, '', `#/episodes${text ? `?${text}` : ''}`);
  };

  let loadSeq = 0;
  const load = async () => {
    const seq = ++loadSeq;
    const query: EpisodeFilter = { ...filter, offset, limit: PAGE_SIZE };
    try {
      const list = await api.episodes(query);
      if (disposed || seq !== loadSeq) return;  // a newer load is under way
      if (list.episodes.length === 0 && offset > 0 && list.total > 0) {
        offset = Math.max(0, Math.floor((list.total - 1) / PAGE_SIZE) * PAGE_SIZE);  // past the end: last page
        keepInUrl();
        return void load();
      }
      body.replaceChildren(...list.episodes.map(episodeRow));
      total.textContent = String(list.total);
      range.textContent = list.total ? `${offset + 1}–${offset + list.episodes.length} of ${list.total}` : '';
      empty.hidden = list.total > 0;
      prev.disabled = offset === 0;
      next.disabled = offset + list.episodes.length >= list.total;
    } catch (err) {
      if (!disposed) showError(err, 'GET /api/episodes');
    }
  };

  const drawFilters = (options: Record<FilterKey, string[]>) => {
    filterBox.replaceChildren(...FILTERS.map((f) => {
      const select = filterSelect(f.key, options[f.key], filter[f.key]);
      select.onchange = () => {
        filter[f.key] = select.value;
        offset = 0;
        keepInUrl();
        void load();
      };
      return el('label', {}, f.label, select);
    }));
  };
  const fixed = Object.fromEntries(FILTERS.map((f) => [f.key, f.fixed])) as Record<FilterKey, string[]>;
  drawFilters(fixed);
  api.defaults().then((d) => {
    if (disposed) return;
    drawFilters({ ...fixed, policy: Object.keys(d.policies ?? {}),
      scene_kind: Array.isArray(d.scene_kinds) ? d.scene_kinds.map(String) : [] });
  }).catch((err) => showError(err, 'GET /api/defaults'));

  prev.onclick = () => { offset = Math.max(0, offset - PAGE_SIZE); keepInUrl(); void load(); };
  next.onclick = () => { offset += PAGE_SIZE; keepInUrl(); void load(); };

  let debounce: ReturnType<typeof setTimeout> | undefined;
  const loadSoon = () => {
    if (debounce !== undefined) return;
    debounce = setTimeout(() => { debounce = undefined; void load(); }, REFRESH_DEBOUNCE_MS);
  };
  const unsubscribe = live.subscribe('episodes', {
    onMessage: (m) => {
      if (disposed) return;
      if (m.type === 'episode') loadSoon();
      else if (m.type === 'step') {
        const row = body.querySelector<HTMLTableRowElement>(`tr[data-id="${CSS.escape(String(m.episode))}"]`);
        if (!row || typeof m.index !== 'number') return;
        row.cells[5].textContent = String(m.index + 1);
        // No event says an episode left the queue: its first step does; the server's view tells how.
        if (row.querySelector<HTMLElement>('.episodes-status')?.dataset.status === 'queued') loadSoon();
      }
    },
  });
  const unState = live.onState((_s, reconnected) => { if (reconnected) void load(); });
  void load();
  return () => {
    disposed = true;
    unsubscribe();
    unState();
    if (debounce !== undefined) clearTimeout(debounce);
  };
}
