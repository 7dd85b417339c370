// What one planning step adds to the top view: the robot's trail so far, the base goals, the
// candidate paths coloured by utility with tau* thicker, the candidate views as camera glyphs
// coloured by information gain, the grasps at the target, and where the robot goes next.
import type { StepSnapshot } from '../api';
import type { Path, Pose } from '../generated/step_snapshot';
import type { Xy } from '../scene_geometry';
import type { TopView } from './topview';
import { CHOSEN_PATH_COLOR, igColor, qualityColor, unitScale, utilityColor } from './view3d_colors';

export interface SnapshotLayerState {
  steps: StepSnapshot[];
  index: number;               // the step shown
  hoveredPath: number | null;  // into steps[index].paths
}

// The scales (utility, IG, quality, tau*) are the 3D view's (view3d_colors.ts): both views agree.
const COLORS = {
  trail: '#2a6f97', feasible: '#2e8b57', noPath: '#d9822b', infeasible: '#999', chosenEdge: '#111',
  hover: '#111', decidedGrasp: '#ff3b30', camera: '#1d232a', next: '#2a6f97', unstable: '#aaa',
};
const PATH_WIDTH_PX = 2;
const CHOSEN_WIDTH_PX = 5;
const GOAL_RADIUS_PX = 5;
const CAMERA_GLYPH_PX = 7;

export interface SnapshotScales { utility: [number, number]; ig: [number, number] }

const rangeOf = (values: number[]): [number, number] => {
  const finite = values.filter(Number.isFinite);
  return finite.length === 0 ? [0, 0] : [Math.min(...finite), Math.max(...finite)];
};
const viewIgs = (s: StepSnapshot): number[] => s.paths.flatMap((p) => p.views.map((v) => v.ig));

// The ranges the colours of one step span, min to max as unitScale maps them (the legend prints them).
export function scalesOf(s: StepSnapshot | undefined): SnapshotScales {
  if (!s) return { utility: [0, 0], ig: [0, 0] };
  return { utility: rangeOf(s.paths.map((p) => p.utility)), ig: rangeOf(viewIgs(s)) };
}

// Registers the layers once; each reads the state when the view redraws.
export function installSnapshotLayers(view: TopView, state: () => SnapshotLayerState): void {
  const current = (): StepSnapshot | undefined => state().steps[state().index];
  view.setLayer('episode-trail', () => drawTrail(view, state()));
  view.setLayer('episode-goals', () => { const s = current(); if (s) drawGoals(view, s); });
  view.setLayer('episode-paths', () => { const s = current(); if (s) drawPaths(view, s, state().hoveredPath); });
  view.setLayer('episode-views', () => { const s = current(); if (s) drawViews(view, s); });
  view.setLayer('episode-grasps', () => { const s = current(); if (s) drawGrasps(view, s); });
  view.setLayer('episode-next', () => { const s = current(); if (s) drawNext(view, s); });
}

// The path whose polyline passes within tolerance_px of the point, the nearest first.
export function pathAt(view: TopView, s: StepSnapshot | undefined, p: Xy, tolerance_px = 6): number | null {
  if (!s) return null;
  let best: number | null = null;
  let bestPx = tolerance_px;
  s.paths.forEach((path, i) => {
    const d = distanceToPolyline(p, path.points_m as Xy[]) * view.pxPerM;
    if (d <= bestPx) {
      bestPx = d;
      best = i;
    }
  });
  return best;
}

function drawTrail(view: TopView, st: SnapshotLayerState): void {
  const bases: Xy[] = st.steps.slice(0, st.index + 1).map((s) => [s.base.x_m, s.base.y_m]);
  view.polyline(bases, COLORS.trail, 2, [6, 4]);
  const { ctx } = view;
  ctx.fillStyle = COLORS.trail;
  for (const [x, y] of bases) {
    const [u, v] = view.toPx(x, y);
    ctx.fillRect(u - 2, v - 2, 4, 4);
  }
}

function drawGoals(view: TopView, s: StepSnapshot): void {
  const { ctx } = view;
  for (const g of s.goals) {
    const [u, v] = view.toPx(g.pose.x_m, g.pose.y_m);
    ctx.beginPath();
    ctx.arc(u, v, GOAL_RADIUS_PX, 0, 2 * Math.PI);
    ctx.lineWidth = 1.5;
    if (g.status !== 'Feasible') {
      ctx.strokeStyle = COLORS.infeasible;
      ctx.stroke();
      cross(ctx, u, v, GOAL_RADIUS_PX * 0.7, COLORS.infeasible);
    } else if (g.path_status !== 'Solved') {
      ctx.strokeStyle = COLORS.noPath;
      ctx.stroke();
    } else {
      ctx.fillStyle = COLORS.feasible;
      ctx.fill();
    }
  }
}

function drawPaths(view: TopView, s: StepSnapshot, hovered: number | null): void {
  const scale = unitScale(s.paths.map((p) => p.utility));
  const color = (p: Path, i: number) => (i === s.chosen_path ? CHOSEN_PATH_COLOR : utilityColor(scale(p.utility)));
  s.paths.forEach((p, i) => {
    if (i !== s.chosen_path && i !== hovered) view.polyline(p.points_m as Xy[], color(p, i), PATH_WIDTH_PX);
  });
  const chosen = s.paths[s.chosen_path];
  if (chosen) {
    view.polyline(chosen.points_m as Xy[], COLORS.chosenEdge, CHOSEN_WIDTH_PX + 2);
    view.polyline(chosen.points_m as Xy[], CHOSEN_PATH_COLOR, CHOSEN_WIDTH_PX);
  }
  const hover = hovered === null ? undefined : s.paths[hovered];
  if (hover && hovered !== null) {
    view.polyline(hover.points_m as Xy[], COLORS.hover, PATH_WIDTH_PX + 4);
    view.polyline(hover.points_m as Xy[], color(hover, hovered), PATH_WIDTH_PX + 1);
  }
}

// A wedge at the camera's position opening along its optical axis (seen from above).
function drawViews(view: TopView, s: StepSnapshot): void {
  const scale = unitScale(viewIgs(s));
  const { ctx } = view;
  for (const p of s.paths) {
    for (const cam of p.views) {
      const [u, v] = view.toPx(cam.T_W_C.position_m[0], cam.T_W_C.position_m[1]);
      const [fx, fy] = opticalAxisXy(cam.T_W_C);
      const angle = Math.atan2(-fy, fx);  // canvas y points down
      ctx.beginPath();
      ctx.moveTo(u, v);
      ctx.arc(u, v, CAMERA_GLYPH_PX, angle - 0.5, angle + 0.5);
      ctx.closePath();
      ctx.fillStyle = igColor(scale(cam.ig));
      ctx.fill();
      ctx.strokeStyle = COLORS.camera;
      ctx.lineWidth = 0.75;
      ctx.stroke();
    }
  }
}

// Stable grasps: filled by quality, outline as thick as their reach; unstable ones small and grey.
function drawGrasps(view: TopView, s: StepSnapshot): void {
  const { ctx } = view;
  const decided = s.decision.kind === 'Grasp' ? s.decision.grasp_index : undefined;
  s.grasps.forEach((g, i) => {
    const [u, v] = view.toPx(g.T_W_G.position_m[0], g.T_W_G.position_m[1]);
    const [ax, ay] = approachXy(g.T_W_G);
    ctx.beginPath();
    ctx.moveTo(u - ax * 10, v + ay * 10);
    ctx.lineTo(u, v);
    ctx.strokeStyle = g.stable ? '#000' : COLORS.unstable;
    ctx.lineWidth = 1;
    ctx.stroke();
    ctx.beginPath();
    ctx.rect(u - 4, v - 4, 8, 8);
    ctx.fillStyle = g.stable ? qualityColor(g.quality) : COLORS.unstable;
    ctx.fill();
    ctx.lineWidth = g.stable ? 1 + 3 * Math.max(0, Math.min(1, g.best_reach)) : 0.5;
    ctx.strokeStyle = i === decided ? COLORS.decidedGrasp : '#000';
    ctx.stroke();
  });
}

// Where the decision sends the base next, as a faint robot.
function drawNext(view: TopView, s: StepSnapshot): void {
  const n = s.decision.next_base;
  if (s.decision.kind === 'Abort') return;
  view.drawRobot(n.x_m, n.y_m, n.yaw_rad, COLORS.next, 0.25);
}

function cross(ctx: CanvasRenderingContext2D, u: number, v: number, r: number, color: string): void {
  ctx.beginPath();
  ctx.moveTo(u - r, v - r);
  ctx.lineTo(u + r, v + r);
  ctx.moveTo(u + r, v - r);
  ctx.lineTo(u - r, v + r);
  ctx.strokeStyle = color;
  ctx.stroke();
}

// The pose's z axis (a camera's optical axis, a gripper's approach) projected on the floor, unit.
function zAxisXy(T: Pose): Xy {
  const [w, x, y, z] = T.orientation_wxyz;
  const ax = 2 * (x * z + w * y);
  const ay = 2 * (y * z - w * x);
  const n = Math.hypot(ax, ay);
  return n > 1e-9 ? [ax / n, ay / n] : [0, 0];
}
const opticalAxisXy = zAxisXy;
const approachXy = zAxisXy;

function distanceToPolyline([px, py]: Xy, points: Xy[]): number {
  let best = Infinity;
  for (let i = 1; i < points.length; i++) {
    const [ax, ay] = points[i - 1];
    const [bx, by] = points[i];
    const [dx, dy] = [bx - ax, by - ay];
    const len2 = dx * dx + dy * dy;
    const t = len2 > 0 ? Math.max(0, Math.min(1, ((px - ax) * dx + (py - ay) * dy) / len2)) : 0;
    best = Math.min(best, Math.hypot(px - ax - t * dx, py - ay - t * dy));
  }
  if (points.length === 1) best = Math.hypot(px - points[0][0], py - points[0][1]);
  return best;
}
