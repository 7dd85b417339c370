// The scene from above on a 2D canvas (no WebGL needed): the true table, objects, obstacles and
// the robot, plus layers other panels add (paths, views, grasps, a target box). World x to the
// right, y up; the view fits the region given and keeps metres square. Hover and click report
// world coordinates; hit() finds the object under a point. Optional extras: object labels on
// hover (enableHoverLabels), a scale bar (showScaleBar), another object drawn as the target.
import type { SceneGeometry, SceneObject, Xy } from '../scene_geometry';

export interface Viewport { cx_m: number; cy_m: number; px_per_m: number }
export type Layer = (ctx: CanvasRenderingContext2D, view: TopView) => void;

export const COLORS = {
  floor: '#f4f4f0', table: '#c9b79c', object: '#7d8fa8', target: '#d9822b', obstacle: '#555',
  robot: '#2a6f97', outline: '#333',
};
const ROBOT_RADIUS_M = 0.27;
// Scale bar lengths to choose from: the longest that fits SCALE_BAR_MAX_PX.
const SCALE_BAR_STEPS_M = [0.05, 0.1, 0.2, 0.25, 0.5, 1, 2, 5, 10];
const SCALE_BAR_MAX_PX = 140;

export class TopView {
  readonly canvas: HTMLCanvasElement;
  readonly ctx: CanvasRenderingContext2D;
  geometry: SceneGeometry | null = null;
  robot: { x_m: number; y_m: number; yaw_rad: number } | null = null;
  // The object drawn in the target's colour: undefined = the scene's own (is_target), null = none.
  targetIndex: number | null | undefined = undefined;
  showScaleBar = true;
  // The object under the mouse while hover labels are on.
  hovered: SceneObject | null = null;
  private viewport: Viewport = { cx_m: 0, cy_m: 0, px_per_m: 80 };
  private region: [number, number, number, number] | null = null;  // the last fit(), world metres
  private readonly layers = new Map<string, Layer>();
  private pending = false;

  constructor(width_px: number, height_px: number) {
    this.canvas = document.createElement('canvas');
    this.canvas.width = width_px;
    this.canvas.height = height_px;
    this.canvas.className = 'topview';
    this.ctx = this.canvas.getContext('2d')!;
  }

  setGeometry(geometry: SceneGeometry): void {
    this.geometry = geometry;
    this.robot ??= geometry.robot_start;
    this.fitAround(geometry);
    this.draw();
  }

  // A new canvas size (e.g. when its panel resizes): keeps the framed region if a scene is shown.
  resize(width_px: number, height_px: number): void {
    if (width_px === this.canvas.width && height_px === this.canvas.height) return;
    this.canvas.width = width_px;
    this.canvas.height = height_px;
    if (this.region) this.fit(...this.region);
    this.draw();
  }

  // Frames the robot's start and the table with a margin (what an episode moves within).
  fitAround(g: SceneGeometry, margin_m = 0.8): void {
    const xs = [g.robot_start.x_m, ...g.table.footprint_m.map((p) => p[0])];
    const ys = [g.robot_start.y_m, ...g.table.footprint_m.map((p) => p[1])];
    this.fit(Math.min(...xs) - margin_m, Math.min(...ys) - margin_m, Math.max(...xs) + margin_m, Math.max(...ys) + margin_m);
  }

  // The viewport is also on the canvas (data-viewport) so tests can aim at a world point.
  fit(x0: number, y0: number, x1: number, y1: number): void {
    this.region = [x0, y0, x1, y1];
    const scale = Math.min(this.canvas.width / (x1 - x0), this.canvas.height / (y1 - y0));
    this.viewport = { cx_m: (x0 + x1) / 2, cy_m: (y0 + y1) / 2, px_per_m: scale };
    this.canvas.dataset.viewport = JSON.stringify(this.viewport);
  }

  toPx(x_m: number, y_m: number): Xy {
    const v = this.viewport;
    return [this.canvas.width / 2 + (x_m - v.cx_m) * v.px_per_m, this.canvas.height / 2 - (y_m - v.cy_m) * v.px_per_m];
  }

  toWorld(u_px: number, v_px: number): Xy {
    const v = this.viewport;
    return [v.cx_m + (u_px - this.canvas.width / 2) / v.px_per_m, v.cy_m - (v_px - this.canvas.height / 2) / v.px_per_m];
  }

  get pxPerM(): number { return this.viewport.px_per_m; }

  // The world point under a mouse event.
  eventWorld(e: MouseEvent): Xy {
    const r = this.canvas.getBoundingClientRect();
    return this.toWorld((e.clientX - r.left) * (this.canvas.width / r.width), (e.clientY - r.top) * (this.canvas.height / r.height));
  }

  // The object whose footprint contains the point, the topmost (highest) first.
  hit(p: Xy): SceneObject | null {
    const hits = (this.geometry?.objects ?? []).filter((o) => insidePolygon(p, o.footprint_m));
    hits.sort((a, b) => b.z_max_m - a.z_max_m);
    return hits[0] ?? null;
  }

  // Layers draw in insertion order over the scene; setting a name again replaces that layer.
  setLayer(name: string, layer: Layer | null): void {
    if (layer) this.layers.set(name, layer);
    else this.layers.delete(name);
    this.requestDraw();
  }

  requestDraw(): void {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.draw();
    });
  }

  draw(): void {
    const { ctx, canvas } = this;
    ctx.fillStyle = COLORS.floor;
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    const g = this.geometry;
    if (g) {
      this.polygon(g.table.footprint_m, COLORS.table);
      for (const o of g.obstacles) this.polygon(o.footprint_m, COLORS.obstacle);
      for (const o of g.objects) this.polygon(o.footprint_m, this.isDrawnAsTarget(o) ? COLORS.target : COLORS.object);
    }
    for (const layer of this.layers.values()) layer(ctx, this);
    if (this.robot) this.drawRobot(this.robot.x_m, this.robot.y_m, this.robot.yaw_rad, COLORS.robot);
    if (this.hovered) this.drawHovered(this.hovered);
    if (this.showScaleBar && g) this.drawScaleBar();
  }

  private isDrawnAsTarget(o: SceneObject): boolean {
    return this.targetIndex === undefined ? o.is_target : o.index === this.targetIndex;
  }

  // An axis-aligned rectangle in world coordinates (a target box seen from above).
  box(min_m: Xy, max_m: Xy, stroke: string, dash: number[] = [6, 4], lineWidth = 2, fill: string | null = null): void {
    const [x0, y0] = min_m;
    const [x1, y1] = max_m;
    const corners: Xy[] = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
    if (fill) this.polygon(corners, fill, null);
    this.polyline([...corners, corners[0]], stroke, lineWidth, dash);
  }

  // A text tag on a light background with its lower-left corner just above a world point.
  label(text: string, x_m: number, y_m: number, color = COLORS.outline): void {
    const { ctx } = this;
    const [u, v] = this.toPx(x_m, y_m);
    ctx.font = '12px system-ui, sans-serif';
    const w = ctx.measureText(text).width + 8;
    const left = Math.min(Math.max(u - w / 2, 2), this.canvas.width - w - 2);
    const top = Math.max(v - 26, 2);
    ctx.fillStyle = 'rgba(255, 255, 255, 0.92)';
    ctx.fillRect(left, top, w, 18);
    ctx.strokeStyle = color;
    ctx.lineWidth = 1;
    ctx.strokeRect(left + 0.5, top + 0.5, w - 1, 17);
    ctx.fillStyle = color;
    ctx.textBaseline = 'middle';
    ctx.fillText(text, left + 4, top + 9);
  }

  // Labels the object under the mouse (and reports it through onHover, e.g. for a cursor).
  enableHoverLabels(onHover?: (o: SceneObject | null) => void): void {
    const update = (o: SceneObject | null) => {
      if (o === this.hovered) return;
      this.hovered = o;
      onHover?.(o);
      this.requestDraw();
    };
    this.canvas.addEventListener('mousemove', (e) => update(this.hit(this.eventWorld(e))));
    this.canvas.addEventListener('mouseleave', () => update(null));
  }

  private drawHovered(o: SceneObject): void {
    this.polygon(o.footprint_m, null, COLORS.outline, 2);
    const top = o.footprint_m.reduce((best, p) => (p[1] > best[1] ? p : best), o.footprint_m[0]);
    const height_cm = Math.round((o.z_max_m - o.z_min_m) * 100);
    this.label(`${o.id}${o.is_target ? ' (scene target)' : ''} · ${height_cm} cm tall`, o.center_m[0], top[1]);
  }

  private drawScaleBar(): void {
    const { ctx } = this;
    const length_m = [...SCALE_BAR_STEPS_M].reverse().find((m) => m * this.pxPerM <= SCALE_BAR_MAX_PX) ?? SCALE_BAR_STEPS_M[0];
    const length_px = length_m * this.pxPerM;
    const x = 12;
    const y = this.canvas.height - 14;
    ctx.fillStyle = 'rgba(255, 255, 255, 0.8)';
    ctx.fillRect(x - 6, y - 20, length_px + 12, 28);
    ctx.strokeStyle = COLORS.outline;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x, y - 5);
    ctx.lineTo(x, y);
    ctx.lineTo(x + length_px, y);
    ctx.lineTo(x + length_px, y - 5);
    ctx.stroke();
    ctx.fillStyle = COLORS.outline;
    ctx.font = '11px system-ui, sans-serif';
    ctx.textBaseline = 'alphabetic';
    ctx.fillText(length_m < 1 ? `${Math.round(length_m * 100)} cm` : `${length_m} m`, x, y - 8);
  }

  // Starts a path through the world points (in pixels).
  private trace(points: Xy[]): void {
    this.ctx.beginPath();
    points.forEach(([x, y], i) => {
      const [u, v] = this.toPx(x, y);
      if (i === 0) this.ctx.moveTo(u, v);
      else this.ctx.lineTo(u, v);
    });
  }

  polygon(points: Xy[], fill: string | null, stroke: string | null = COLORS.outline, lineWidth = 1): void {
    if (points.length < 2) return;
    const { ctx } = this;
    this.trace(points);
    ctx.closePath();
    if (fill) {
      ctx.fillStyle = fill;
      ctx.fill();
    }
    if (stroke) {
      ctx.strokeStyle = stroke;
      ctx.lineWidth = lineWidth;
      ctx.stroke();
    }
  }

  polyline(points: Xy[], stroke: string, lineWidth = 2, dash: number[] = []): void {
    if (points.length < 2) return;
    const { ctx } = this;
    this.trace(points);
    ctx.setLineDash(dash);
    ctx.strokeStyle = stroke;
    ctx.lineWidth = lineWidth;
    ctx.stroke();
    ctx.setLineDash([]);
  }

  drawRobot(x_m: number, y_m: number, yaw_rad: number, color: string, alpha = 1): void {
    const { ctx } = this;
    const [u, v] = this.toPx(x_m, y_m);
    const r = ROBOT_RADIUS_M * this.pxPerM;
    ctx.globalAlpha = alpha;
    ctx.beginPath();
    ctx.arc(u, v, r, 0, 2 * Math.PI);
    ctx.fillStyle = color;
    ctx.fill();
    ctx.beginPath();
    ctx.moveTo(u, v);
    ctx.lineTo(u + Math.cos(yaw_rad) * r * 1.4, v - Math.sin(yaw_rad) * r * 1.4);
    ctx.strokeStyle = '#fff';
    ctx.lineWidth = 2;
    ctx.stroke();
    ctx.globalAlpha = 1;
  }
}

export function insidePolygon([x, y]: Xy, polygon: Xy[]): boolean {
  let inside = false;
  for (let i = 0, j = polygon.length - 1; i < polygon.length; j = i++) {
    const [xi, yi] = polygon[i];
    const [xj, yj] = polygon[j];
    if (yi > y !== yj > y && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}
