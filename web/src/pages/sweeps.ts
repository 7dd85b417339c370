// The sweeps page (#/sweeps): the launch form and every sweep, newest first, with its status and
// progress. Active sweeps update live from their topics; the list is fetched again on a
// reconnect and every few seconds (no topic announces a sweep another client started).
import { api } from '../api';
import { el } from '../dom';
import type { Route, Unmount } from '../main';
import { showError } from '../notify';
import { live } from '../ws';
import { sweepForm } from '../views/sweep_form';
import { progressBar, updateProgressBar } from '../views/sweep_progress';
import { asSweepView, humanDuration, isActiveSweep, type SweepView } from '../views/sweep_types';
import './sweeps.css';

const LIST_EVERY_MS = 10000;

function summary(v: SweepView): string {
  const s = v.spec;
  const sets = s.overrides.length ? ` + ${s.overrides.length} override set${s.overrides.length === 1 ? '' : 's'}` : '';
  return `${s.policies.join(', ')} × ${s.scene_kinds.join(', ')} × ${s.episodes} seeds${sets} (${s.criteria.join(', ')})`;
}

function sweepRow(v: SweepView): HTMLTableRowElement {
  const bar = progressBar();
  updateProgressBar(bar, v.progress);
  const open = () => { location.hash = `#/sweep/${encodeURIComponent(v.id)}`; };
  return el('tr', { 'data-testid': 'sweep-row', 'data-id': v.id, 'data-status': v.status, class: 'sweeps-row', onclick: open },
    el('td', {}, el('a', { href: `#/sweep/${encodeURIComponent(v.id)}` }, v.id)),
    el('td', {}, el('span', { class: 'sweep-status', 'data-status': v.status }, v.status)),
    el('td', { class: 'sweeps-summary' }, summary(v)),
    el('td', {}, bar),
    el('td', { class: 'sweeps-num-cell' }, isActiveSweep(v.status) ? humanDuration(v.progress.eta_s) : '–'),
    el('td', { class: 'sweeps-num-cell' }, humanDuration(v.progress.elapsed_s)));
}

export function mount(root: HTMLElement, _route: Route): Unmount {
  let disposed = false;
  const topics = new Map<string, () => void>();  // active sweeps' live subscriptions
  const body = el('tbody');
  const note = el('p', { class: 'muted' }, 'loading…');
  const refreshButton = el('button', { type: 'button' }, 'refresh');
  root.append(
    sweepForm((id) => { location.hash = `#/sweep/${encodeURIComponent(id)}`; }),
    el('section', { class: 'panel sweeps-list' },
      el('div', { class: 'row sweeps-list-head' }, el('h2', {}, 'Sweeps'), refreshButton),
      el('table', {}, el('thead', {}, el('tr', {}, ...['id', 'status', 'grid', 'progress', 'ETA', 'elapsed']
        .map((h) => el('th', {}, h)))), body),
      note));

  const replaceRow = (v: SweepView) => {
    const old = body.querySelector(`tr[data-id="${CSS.escape(v.id)}"]`);
    if (old) old.replaceWith(sweepRow(v));
    if (!isActiveSweep(v.status)) {
      topics.get(v.id)?.();
      topics.delete(v.id);
    }
  };

  const follow = (views: SweepView[]) => {
    const active = new Set(views.filter((v) => isActiveSweep(v.status)).map((v) => v.id));
    for (const [id, unsubscribe] of topics)
      if (!active.has(id)) { unsubscribe(); topics.delete(id); }
    for (const id of active)
      if (!topics.has(id))
        topics.set(id, live.subscribe(`sweep:${id}`, {
          onMessage: (m) => { if (m.type === 'sweep' && m.view?.id === id && !disposed) replaceRow(asSweepView(m.view)); },
        }));
  };

  const refresh = async () => {
    try {
      const json = await api.sweeps();
      if (disposed) return;
      const views = (Array.isArray(json.sweeps) ? json.sweeps : []).map(asSweepView);
      body.replaceChildren(...views.map(sweepRow));
      note.textContent = views.length ? `${views.length} sweep${views.length === 1 ? '' : 's'}` : 'no sweeps yet: launch one above';
      follow(views);
    } catch (err) {
      if (!disposed) showError(err, 'GET /api/sweeps');
    }
  };

  refreshButton.onclick = () => void refresh();
  const poll = setInterval(() => void refresh(), LIST_EVERY_MS);
  const unState = live.onState((_s, reconnected) => { if (reconnected) void refresh(); });
  void refresh();
  return () => {
    disposed = true;
    clearInterval(poll);
    unState();
    for (const unsubscribe of topics.values()) unsubscribe();
    topics.clear();
  };
}
