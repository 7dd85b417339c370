// The planner's time per stage for one step: one segment per stage, as wide as its share of the
// step, with the stage's name and milliseconds (data-stage, data-ms) and the step's total beside.
import './timing_bar.css';
import type { StepSnapshot } from '../api';
import { el, fmt } from '../dom';
import { setData, setText } from './episode_dom';

type Stage = Exclude<keyof StepSnapshot['timings_ms'], 'total'>;
const STAGES: { key: Stage; label: string; color: string }[] = [
  { key: 'integrate', label: 'integrate', color: '#2a6f97' },
  { key: 'detect', label: 'detect', color: '#61a5c2' },
  { key: 'goals', label: 'goals', color: '#7b9e3c' },
  { key: 'astar', label: 'A*', color: '#b5c44b' },
  { key: 'ig', label: 'IG', color: '#d9822b' },
  { key: 'reach', label: 'reach', color: '#c0392b' },
  { key: 'exec_check', label: 'exec check', color: '#8e5ea2' },
];

export class TimingBar {
  readonly element: HTMLElement;
  private readonly bar = el('div', { class: 'tb-bar', 'data-testid': 'timing-bar' });
  private readonly total = el('span', { class: 'tb-total' });
  private readonly segments = new Map<Stage, HTMLElement>();
  private readonly keys = new Map<Stage, HTMLElement>();  // the legend's "label ms" texts
  private readonly legend = el('div', { class: 'tb-legend' });

  constructor() {
    for (const s of STAGES) {
      const seg = el('div', { class: 'tb-seg', 'data-stage': s.key }, el('span', {}, s.label));
      seg.style.background = s.color;
      this.segments.set(s.key, seg);
      this.bar.append(seg);
      const swatch = el('i', {});
      swatch.style.background = s.color;
      const key = el('span', {}, s.label);
      this.keys.set(s.key, key);
      this.legend.append(el('span', { class: 'tb-key' }, swatch, key));
    }
    this.element = el('div', { class: 'tb' }, el('div', { class: 'tb-head' }, el('b', {}, 'planning time'), this.total),
      this.bar, this.legend);
  }

  // Called up to once per frame: writes only what changed.
  show(s: StepSnapshot | undefined): void {
    const t = s?.timings_ms;
    const sum = t ? STAGES.reduce((n, st) => n + Math.max(0, t[st.key]), 0) : 0;
    setText(this.total, t ? `step ${s.step_index}: ${fmt(t.total, 1)} ms total` : 'no step yet');
    setData(this.total, 'ms', t ? String(t.total) : '');
    for (const st of STAGES) {
      const ms = t ? Math.max(0, t[st.key]) : 0;
      const seg = this.segments.get(st.key)!;
      setData(seg, 'ms', String(t ? t[st.key] : 0));
      const grow = String(sum > 0 ? ms / sum : 1 / STAGES.length);
      if (seg.style.flexGrow !== grow) seg.style.flexGrow = grow;
      const title = `${st.label}: ${fmt(ms, 2)} ms`;
      if (seg.title !== title) seg.title = title;
      setText(this.keys.get(st.key)!, `${st.label} ${fmt(ms, 1)}`);
    }
  }
}
