// The run page's top view: the scene from above with its rough target box (dashed), labels on
// hover, and the two ways to pick a target there: click an object, or drag a box.
import { el } from '../dom';
import { showMessage } from '../notify';
import type { SceneGeometry, Xy } from '../scene_geometry';
import { COLORS, TopView } from './topview';
import { boxFromDrag, judgedBy, objectBox, xyBounds, type TargetChoice } from './run_target';

const DRAG_MIN_PX = 5;           // a shorter move is a click
const ASPECT = 0.78;             // canvas height / width
const MIN_WIDTH_PX = 320;
const MAX_WIDTH_PX = 760;
const CLOSE_MARGIN_M = 0.15;     // the close-up's margin around the objects
const CHOICE_COLOR = COLORS.target;  // orange: the target the episode will use
const CHOICE_FILL = 'rgba(217, 130, 43, 0.12)';
const REPLACED_BOX_COLOR = '#8a8a80';  // the scene's own box once another target is chosen

export class RunTopView {
  readonly element: HTMLElement;
  readonly view: TopView;
  private choice: TargetChoice | null = null;
  // What the canvas says while it has no scene to draw.
  emptyText = 'load a scene to see it from above';
  private closeUp = true;
  private drag: { start: Xy; startPx: Xy; end: Xy; moved: boolean } | null = null;
  private readonly resizeObserver: ResizeObserver;
  private readonly zoomButton: HTMLButtonElement;

  constructor(private readonly onChoose: (choice: TargetChoice) => void) {
    this.view = new TopView(560, Math.round(560 * ASPECT));
    const canvas = this.view.canvas;
    canvas.dataset.testid = 'run-topview';
    canvas.classList.add('run-topview');
    canvas.setAttribute('aria-label', 'the scene from above: click an object or drag a box to choose the target');
    this.view.enableHoverLabels((o) => {
      if (!this.drag) canvas.style.cursor = o ? 'pointer' : 'crosshair';
    });
    canvas.addEventListener('pointerdown', (e) => this.pointerDown(e));
    canvas.addEventListener('pointermove', (e) => this.pointerMove(e));
    canvas.addEventListener('pointerup', (e) => this.pointerUp(e));
    canvas.addEventListener('pointercancel', () => this.cancelDrag());
    this.zoomButton = el('button', { type: 'button', title: 'frame the objects, or the table and the robot' });
    this.zoomButton.onclick = () => {
      this.closeUp = !this.closeUp;
      this.frame();
    };
    this.updateZoomButton();
    this.element = el('div', { class: 'run-topview-wrap' }, canvas,
      el('div', { class: 'run-topview-tools' }, this.zoomButton,
        el('span', { class: 'muted' }, 'click an object, or drag a box, to choose the target')));
    this.view.setLayer('scene-target', (_ctx, v) => this.drawSceneTarget(v));
    this.view.setLayer('choice', (_ctx, v) => this.drawChoice(v));
    this.view.setLayer('drag', (_ctx, v) => this.drawDrag(v));
    this.view.setLayer('robot-pointer', (ctx, v) => drawRobotPointer(ctx, v));
    this.view.setLayer('empty', (ctx, v) => {
      if (v.geometry) return;
      ctx.fillStyle = '#889';
      ctx.font = '14px system-ui, sans-serif';
      ctx.textAlign = 'center';
      ctx.fillText(this.emptyText, v.canvas.width / 2, v.canvas.height / 2);
      ctx.textAlign = 'start';
    });
    this.resizeObserver = new ResizeObserver(() => this.fitToPanel());
    this.resizeObserver.observe(this.element);
  }

  setGeometry(g: SceneGeometry | null): void {
    this.view.geometry = g;
    this.view.hovered = null;
    if (g) this.view.robot = g.robot_start;
    this.frame();
  }

  showChoice(choice: TargetChoice | null): void {
    this.choice = choice;
    if (!choice) this.view.targetIndex = undefined;
    else if (choice.kind === 'object') this.view.targetIndex = choice.object.index;
    else if (choice.kind === 'box') this.view.targetIndex = choice.judged?.index ?? null;
    else this.view.targetIndex = undefined;
    this.view.requestDraw();
  }

  destroy(): void {
    this.resizeObserver.disconnect();
  }

  private frame(): void {
    const g = this.view.geometry;
    this.updateZoomButton();
    if (!g) return this.view.draw();
    if (this.closeUp) {
      const box = g.target_rough_box;
      const points: Xy[] = [...g.objects.flatMap((o) => o.footprint_m), [box.min_m[0], box.min_m[1]], [box.max_m[0], box.max_m[1]]];
      const [min, max] = xyBounds(points);
      const m = CLOSE_MARGIN_M;
      this.view.fit(min[0] - m, min[1] - m, max[0] + m, max[1] + m);
    } else {
      this.view.fitAround(g);
    }
    this.view.draw();
  }

  private updateZoomButton(): void {
    this.zoomButton.textContent = this.closeUp ? 'show the robot too' : 'close-up of the objects';
  }

  // The canvas follows its panel's width (its pixels stay one per CSS pixel).
  private fitToPanel(): void {
    const width = Math.round(Math.min(MAX_WIDTH_PX, Math.max(MIN_WIDTH_PX, this.element.clientWidth)));
    this.view.resize(width, Math.round(width * ASPECT));
  }

  private pointerDown(e: PointerEvent): void {
    if (!this.view.geometry || e.button !== 0) return;
    const p = this.view.eventWorld(e);
    this.drag = { start: p, startPx: [e.clientX, e.clientY], end: p, moved: false };
    this.view.canvas.setPointerCapture(e.pointerId);
  }

  private pointerMove(e: PointerEvent): void {
    if (!this.drag) return;
    this.drag.end = this.view.eventWorld(e);
    if (Math.hypot(e.clientX - this.drag.startPx[0], e.clientY - this.drag.startPx[1]) >= DRAG_MIN_PX) this.drag.moved = true;
    if (this.drag.moved) this.view.requestDraw();
  }

  private pointerUp(e: PointerEvent): void {
    const drag = this.drag;
    const g = this.view.geometry;
    this.cancelDrag();
    if (!drag || !g) return;
    if (drag.moved) {
      const box = boxFromDrag(g, drag.start, this.view.eventWorld(e));
      this.onChoose({ kind: 'box', box, judged: judgedBy(g, box) });
      return;
    }
    const hit = this.view.hit(drag.start);
    if (hit) this.onChoose({ kind: 'object', object: hit });
    else showMessage('no object there: click on an object, or drag a box around the target', 'info');
  }

  private cancelDrag(): void {
    if (!this.drag) return;
    this.drag = null;
    this.view.requestDraw();
  }

  private drawSceneTarget(v: TopView): void {
    const box = v.geometry?.target_rough_box;
    if (!box) return;
    const replaced = this.choice !== null;
    v.box([box.min_m[0], box.min_m[1]], [box.max_m[0], box.max_m[1]], replaced ? REPLACED_BOX_COLOR : COLORS.target, [6, 4], replaced ? 1 : 2);
  }

  private drawChoice(v: TopView): void {
    const c = this.choice;
    if (!c || c.kind === 'point') return;
    const object = c.kind === 'object' ? c.object : c.judged;
    const box = c.kind === 'object' ? objectBox(c.object) : c.box;
    v.box([box.min_m[0], box.min_m[1]], [box.max_m[0], box.max_m[1]], CHOICE_COLOR, [5, 3], 2, CHOICE_FILL);
    if (object) v.polygon(object.footprint_m, null, COLORS.outline, 2.5);
  }

  private drawDrag(v: TopView): void {
    if (!this.drag?.moved) return;
    const { start, end } = this.drag;
    v.box([Math.min(start[0], end[0]), Math.min(start[1], end[1])], [Math.max(start[0], end[0]), Math.max(start[1], end[1])],
      CHOICE_COLOR, [4, 3], 1.5, CHOICE_FILL);
  }
}

// Where the robot starts when the close-up leaves it out: an arrow at the edge, with its distance.
function drawRobotPointer(ctx: CanvasRenderingContext2D, v: TopView): void {
  const g = v.geometry;
  if (!g) return;
  const { width, height } = v.canvas;
  const [u, w] = v.toPx(g.robot_start.x_m, g.robot_start.y_m);
  if (u >= 0 && u <= width && w >= 0 && w <= height) return;
  const cx = width / 2;
  const cy = height / 2;
  const inset = 22;
  const t = Math.min((cx - inset) / Math.abs(u - cx || 1e-9), (cy - inset) / Math.abs(w - cy || 1e-9));
  const [x, y] = [cx + (u - cx) * t, cy + (w - cy) * t];
  const angle = Math.atan2(w - cy, u - cx);
  ctx.save();
  ctx.translate(x, y);
  ctx.rotate(angle);
  ctx.fillStyle = COLORS.robot;
  ctx.beginPath();
  ctx.moveTo(14, 0);
  ctx.lineTo(-6, -8);
  ctx.lineTo(-6, 8);
  ctx.closePath();
  ctx.fill();
  ctx.restore();
  const box = g.target_rough_box;
  const centre = [(box.min_m[0] + box.max_m[0]) / 2, (box.min_m[1] + box.max_m[1]) / 2];
  const [wx, wy] = v.toWorld(x - Math.cos(angle) * 40, y - Math.sin(angle) * 40);
  const distance = Math.hypot(g.robot_start.x_m - centre[0], g.robot_start.y_m - centre[1]);
  v.label(`robot start, ${distance.toFixed(1)} m`, wx, wy, COLORS.robot);
}
