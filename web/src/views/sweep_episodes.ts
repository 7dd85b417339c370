// One cell's episodes of a sweep, read from its episodes.csv (sweep episodes live in the sweep's
// results store, not in the server's episode list): seed, outcome, why, views, distance, timing.
import { api } from '../api';
import { el, fmt } from '../dom';

export type CsvRow = Record<string, string>;

// RFC 4180: fields in double quotes may hold commas, newlines and doubled quotes.
export function parseCsv(text: string): CsvRow[] {
  const rows: string[][] = [];
  let row: string[] = [];
  let field = '';
  let quoted = false;
  for (let i = 0; i < text.length; ++i) {
    const ch = text[i];
    if (quoted) {
      if (ch === '"' && text[i + 1] === '"') { field += '"'; ++i; }
      else if (ch === '"') quoted = false;
      else field += ch;
    } else if (ch === '"') quoted = true;
    else if (ch === ',') { row.push(field); field = ''; }
    else if (ch === '\n' || ch === '\r') {
      if (ch === '\r' && text[i + 1] === '\n') ++i;
      row.push(field); rows.push(row); row = []; field = '';
    } else field += ch;
  }
  if (field || row.length) { row.push(field); rows.push(row); }
  const [head, ...body] = rows;
  if (!head) return [];
  return body.filter((r) => r.length > 1).map((r) => Object.fromEntries(head.map((h, i) => [h, r[i] ?? ''])));
}

export async function loadSweepEpisodes(id: string): Promise<CsvRow[]> {
  const url = api.sweepResultsUrl(id, 'episodes.csv');
  let response: Response;
  try {
    response = await fetch(url);
  } catch (err) {
    throw new Error(`the server did not answer GET ${url} (${(err as Error).message})`);
  }
  const text = await response.text();
  if (!response.ok) throw new Error(`GET ${url} answered ${response.status}: ${text.slice(0, 200)}`);
  return parseCsv(text);
}

const num = (s: string, digits: number): string => (s === '' ? '–' : fmt(Number(s), digits));

export function sweepEpisodesTable(rows: CsvRow[], cell: string, kinds: string[]): HTMLElement {
  const mine = rows.filter((r) => r.cell === cell)
    .sort((a, b) => kinds.indexOf(a.scene_kind) - kinds.indexOf(b.scene_kind) || Number(a.seed) - Number(b.seed));
  const body = el('tbody');
  for (const r of mine)
    body.append(el('tr', { 'data-testid': 'sweep-episode-row', 'data-outcome': r.outcome },
      el('td', {}, r.scene_kind), el('td', {}, r.seed), el('td', {}, r.criterion),
      el('td', { class: `sweep-outcome sweep-outcome-${r.outcome}` }, r.outcome),
      el('td', {}, r.views), el('td', {}, num(r.base_distance_m, 2)), el('td', {}, r.steps),
      el('td', {}, num(r.grasp_quality, 3)), el('td', {}, num(r.wall_s, 1)),
      el('td', { class: 'sweep-detail', title: r.detail }, r.detail)));
  const head = el('tr', {}, ...['scene kind', 'seed', 'criterion', 'outcome', 'views', 'distance (m)', 'steps',
    'grasp quality', 'wall (s)', 'detail'].map((h) => el('th', {}, h)));
  return el('div', { class: 'sweep-episodes', 'data-testid': 'sweep-episodes' },
    el('h3', {}, `Episodes of ${cell} (${mine.length})`),
    mine.length ? el('table', {}, el('thead', {}, head), body) : el('p', { class: 'muted' }, 'none stored yet'));
}
