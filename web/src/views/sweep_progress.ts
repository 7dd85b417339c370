// A sweep's progress bar: filled by completed / planned, the failed share in red, with the counts
// on data-done / data-total (what tests read) and as text.
import { el } from '../dom';
import type { SweepProgress } from './sweep_types';
import './sweep_progress.css';

export function progressBar(testid?: string): HTMLElement {
  return el('div', { class: 'sweep-bar', 'data-testid': testid, role: 'progressbar', 'aria-valuemin': 0 },
    el('div', { class: 'sweep-bar-done' }), el('div', { class: 'sweep-bar-failed' }),
    el('span', { class: 'sweep-bar-text' }));
}

export function updateProgressBar(bar: HTMLElement, p: SweepProgress): void {
  const total = Math.max(0, p.planned);
  const completed = Math.min(total, p.completed);
  const pct = (n: number) => (total > 0 ? (100 * n) / total : 100);
  bar.dataset.done = String(completed);
  bar.dataset.total = String(total);
  bar.setAttribute('aria-valuemax', String(total));
  bar.setAttribute('aria-valuenow', String(completed));
  (bar.querySelector('.sweep-bar-done') as HTMLElement).style.width = `${pct(completed - p.failed)}%`;
  const failed = bar.querySelector('.sweep-bar-failed') as HTMLElement;
  failed.style.left = `${pct(completed - p.failed)}%`;
  failed.style.width = `${pct(p.failed)}%`;
  const extra = [p.skipped > 0 ? `${p.skipped} stored before` : '', p.failed > 0 ? `${p.failed} failed` : '']
    .filter(Boolean).join(', ');
  bar.querySelector('.sweep-bar-text')!.textContent =
    `${completed} / ${total} (${pct(completed).toFixed(0)}%)${extra ? ` · ${extra}` : ''}`;
}
