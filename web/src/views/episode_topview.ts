// The episode's top view: the shared TopView with the snapshot layers, a legend of the colour
// scales, and the tooltip naming a candidate path's costs under the mouse.
import './episode_topview.css';
import type { StepSnapshot } from '../api';
import { el, fmt } from '../dom';
import type { SceneGeometry, Xy } from '../scene_geometry';
import { setText } from './episode_dom';
import { installSnapshotLayers, pathAt, scalesOf, type SnapshotLayerState, type SnapshotScales } from './snapshot_layers';
import { TopView } from './topview';
import { CHOSEN_PATH_COLOR, igGradientCss, qualityGradientCss, utilityGradientCss } from './view3d_colors';

const WIDTH_PX = 620;
const HEIGHT_PX = 500;
const MARGIN_M = 0.6;

export class EpisodeTopView {
  readonly element: HTMLElement;
  private readonly view = new TopView(WIDTH_PX, HEIGHT_PX);
  private readonly tooltip = el('div', { class: 'ep-tooltip', 'data-testid': 'path-tooltip', hidden: true });
  private readonly legend: Legend = new Legend();
  private readonly state: SnapshotLayerState = { steps: [], index: 0, hoveredPath: null };
  private fitted = false;

  constructor() {
    this.view.canvas.dataset.testid = 'episode-topview';
    installSnapshotLayers(this.view, () => this.state);
    const stage = el('div', { class: 'ep-topview-stage' }, this.view.canvas, this.tooltip);
    this.element = el('div', { class: 'ep-topview' }, stage, this.legend.element);
    this.view.canvas.addEventListener('mousemove', (e) => this.hover(e));
    this.view.canvas.addEventListener('mouseleave', () => this.setHover(null, null));
  }

  setGeometry(geometry: SceneGeometry): void {
    this.view.setGeometry(geometry);
    this.fitted = false;
    this.refit();
  }

  // Draws step `index` of `steps` (the trail is steps 0..index) now: the page calls it from its
  // animation frame, and waiting for the top view's own frame would show it a frame later.
  show(steps: StepSnapshot[], index: number): void {
    this.state.steps = steps;
    this.state.index = index;
    const s = steps[index];
    if (this.state.hoveredPath !== null && !s?.paths[this.state.hoveredPath]) this.setHover(null, null);
    if (s) this.view.robot = s.base;
    if (!this.fitted || this.outside(s)) this.refit();
    this.legend.show(s);
    this.view.draw();
  }

  // Frames the table, the start, every base and goal known so far (refit only when one leaves).
  private refit(): void {
    const pts = this.pointsToFrame();
    if (pts.length === 0) return;
    const xs = pts.map((p) => p[0]);
    const ys = pts.map((p) => p[1]);
    this.view.fit(Math.min(...xs) - MARGIN_M, Math.min(...ys) - MARGIN_M, Math.max(...xs) + MARGIN_M, Math.max(...ys) + MARGIN_M);
    this.fitted = true;
  }

  private pointsToFrame(): Xy[] {
    const g = this.view.geometry;
    const pts: Xy[] = g ? [...g.table.footprint_m, [g.robot_start.x_m, g.robot_start.y_m]] : [];
    for (const s of this.state.steps) {
      pts.push([s.base.x_m, s.base.y_m]);
      for (const goal of s.goals) pts.push([goal.pose.x_m, goal.pose.y_m]);
    }
    return pts;
  }

  private outside(s: StepSnapshot | undefined): boolean {
    if (!s) return false;
    const pts: Xy[] = [[s.base.x_m, s.base.y_m], ...s.goals.map((g): Xy => [g.pose.x_m, g.pose.y_m])];
    const { width, height } = this.view.canvas;
    return pts.some(([x, y]) => {
      const [u, v] = this.view.toPx(x, y);
      return u < 0 || v < 0 || u > width || v > height;
    });
  }

  private hover(e: MouseEvent): void {
    const s = this.state.steps[this.state.index];
    const i = pathAt(this.view, s, this.view.eventWorld(e));
    const r = this.view.canvas.getBoundingClientRect();
    this.setHover(i, [e.clientX - r.left, e.clientY - r.top]);
  }

  private setHover(i: number | null, at: Xy | null): void {
    const changed = i !== this.state.hoveredPath;
    this.state.hoveredPath = i;
    const s = this.state.steps[this.state.index];
    const path = i === null ? undefined : s?.paths[i];
    this.tooltip.hidden = !path;
    if (path && at && s) {
      const goal = s.goals.find((g) => g.index === path.goal_index);
      const lines: HTMLElement[] = [
        el('b', {}, `path ${i} to goal ${path.goal_index}${i === s.chosen_path ? ' (τ*, chosen)' : ''}`),
        line('J_IG', fmt(path.j_ig, 2)), line('J_exec', fmt(path.j_exec, 3)),
        line('utility (total)', fmt(path.utility, 3)), line('length', `${fmt(path.length_m, 2)} m`),
        line('best reach', fmt(path.best_reach, 3)), line('views', String(path.views.length)),
      ];
      if (goal) lines.push(line('goal', `${goal.status}, ${goal.path_status}`));
      this.tooltip.replaceChildren(...lines);
      this.tooltip.dataset.pathIndex = String(i);
      this.tooltip.style.left = `${at[0] + 14}px`;
      this.tooltip.style.top = `${at[1] + 14}px`;
    }
    if (changed) this.view.requestDraw();
  }
}

const line = (name: string, value: string): HTMLElement =>
  el('div', { class: 'ep-tooltip-line' }, el('span', {}, name), el('span', {}, value));

// The colour scales with the step's ranges, and the glyphs' keys: built once, the ranges updated.
class Legend {
  readonly element = el('div', { class: 'ep-legend' });
  private readonly ranges: { name: keyof SnapshotScales; lo: HTMLElement; hi: HTMLElement }[] = [];

  constructor() {
    const chosen = el('i', { class: 'ep-key-chosen' });
    chosen.style.background = CHOSEN_PATH_COLOR;
    const grasp = el('i', { class: 'ep-key-grasp' });
    grasp.style.background = qualityGradientCss();
    this.element.append(this.scale('utility', 'utility', utilityGradientCss()), this.scale('ig', 'view IG', igGradientCss()),
      el('span', { class: 'ep-key' }, chosen, 'τ* (chosen)'),
      el('span', { class: 'ep-key' }, el('i', { class: 'ep-key-goal ok' }), 'goal'),
      el('span', { class: 'ep-key' }, el('i', { class: 'ep-key-goal nopath' }), 'no path'),
      el('span', { class: 'ep-key' }, el('i', { class: 'ep-key-goal bad' }), 'infeasible'),
      el('span', { class: 'ep-key' }, grasp, 'grasp (fill: quality 0 to 1, edge: reach)'),
      el('span', { class: 'ep-key' }, el('i', { class: 'ep-key-trail' }), 'bases so far'));
  }

  show(s: StepSnapshot | undefined): void {
    const scales = scalesOf(s);
    for (const r of this.ranges) {
      setText(r.lo, fmt(scales[r.name][0], 1));
      setText(r.hi, fmt(scales[r.name][1], 1));
    }
  }

  private scale(name: keyof SnapshotScales, label: string, gradient: string): HTMLElement {
    const bar = el('span', { class: 'ep-scale-bar' });
    bar.style.background = gradient;
    const range = { name, lo: el('span', { class: 'muted' }, '–'), hi: el('span', { class: 'muted' }, '–') };
    this.ranges.push(range);
    return el('span', { class: 'ep-scale' }, `${label} `, range.lo, bar, range.hi);
  }
}
