// Everything of one planning step in 3D: the robot and its head camera, the candidate paths (by
// utility, tau* as a bright ribbon), the candidate views (small frusta by information gain), the
// grasps (gripper glyphs by quality, stable ones solid) and the target's TSDF surface. The objects
// and their materials live as long as the view; a step only refills buffers and moves poses.
import {
  BoxGeometry, BufferAttribute, BufferGeometry, Color, CylinderGeometry, DoubleSide, Group,
  InstancedMesh, LineBasicMaterial, LineSegments, Matrix4, Mesh, MeshBasicMaterial,
  Quaternion, SRGBColorSpace, Vector3,
} from 'three';
import type { StepSnapshot, Pose } from '../generated/step_snapshot';
import { DynamicBuffer } from './view3d_buffers';
import { CHOSEN_PATH_RGB, igRgb, qualityRgb, unitScale, utilityRgb } from './view3d_colors';
import { bakeGeometry, hexRgb } from './view3d_shading';

export interface Surface { vertices_m: number[]; normals: number[]; triangles: number[] }
export interface Intrinsics { fx_px: number; fy_px: number; cx_px: number; cy_px: number; width_px: number; height_px: number }

// The episode config's camera (320 x 240, fx = fy = 230.5) until a scene says otherwise.
export const DEFAULT_INTRINSICS: Intrinsics = { fx_px: 230.5, fy_px: 230.5, cx_px: 160, cy_px: 120, width_px: 320, height_px: 240 };

const PATH_Z_M = 0.006;            // just above the floor grid
const CHOSEN_Z_M = 0.01;
const CHOSEN_WIDTH_M = 0.05;
const VIEW_DEPTH_M = 0.09;         // candidate view frusta
const HEAD_DEPTH_M = 0.35;         // the head camera's frustum
const ROBOT = { radius_m: 0.27, height_m: 1.0, color: 0x2a6f97, heading_m: 0.45 };
const SURFACE_COLOR = 0xe0892f;
// The gripper in the grasp frame G (z approach, y closing): fingers span z in [tip - depth, tip].
const GRIPPER = { finger_depth_m: 0.05, tip_m: 0.02, finger_thickness_m: 0.01, finger_width_m: 0.02, palm_depth_m: 0.03, stem_m: 0.05 };

type Rgb = [number, number, number];

// Temporaries reused by every step (the replay allocates nothing per glyph).
const tmpV = new Vector3();
const tmpQ = new Quaternion();
const unitScaleV = new Vector3(1, 1, 1);
const tmpM = new Matrix4();
const tmpLocal = new Matrix4();
const tmpRgb: Rgb = [0, 0, 0];
const tmpColor = new Color();

export function poseMatrix(pose: Pose, out: Matrix4): Matrix4 {
  const p = pose.position_m;
  const q = pose.orientation_wxyz;
  tmpV.set(p[0]!, p[1]!, p[2]!);
  tmpQ.set(q[1]!, q[2]!, q[3]!, q[0]!).normalize();
  return out.compose(tmpV, tmpQ, unitScaleV);
}

// Writes m * (x, y, z) into the buffer without allocating.
function vertexAt(buf: DynamicBuffer, m: Matrix4, x: number, y: number, z: number): void {
  const e = m.elements;
  buf.vertex(e[0]! * x + e[4]! * y + e[8]! * z + e[12]!, e[1]! * x + e[5]! * y + e[9]! * z + e[13]!,
    e[2]! * x + e[6]! * y + e[10]! * z + e[14]!);
}

function segment(buf: DynamicBuffer, m: Matrix4, a: readonly number[], b: readonly number[]): void {
  vertexAt(buf, m, a[0]!, a[1]!, a[2]!);
  vertexAt(buf, m, b[0]!, b[1]!, b[2]!);
}

// The image corners at unit depth (optical frame: x right, y down, z forward).
function unitCorners(k: Intrinsics): number[][] {
  const c = (u: number, v: number) => [(u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1];
  return [c(0, 0), c(k.width_px, 0), c(k.width_px, k.height_px), c(0, k.height_px)];
}

// Apex to the four corners and the image rectangle, depth metres in front of the camera.
function frustum(buf: DynamicBuffer, m: Matrix4, corners: number[][], depth: number): void {
  for (let i = 0; i < 4; i++) {
    const a = corners[i]!;
    const b = corners[(i + 1) % 4]!;
    vertexAt(buf, m, 0, 0, 0);
    vertexAt(buf, m, a[0]! * depth, a[1]! * depth, depth);
    vertexAt(buf, m, a[0]! * depth, a[1]! * depth, depth);
    vertexAt(buf, m, b[0]! * depth, b[1]! * depth, depth);
  }
}

function lineObject(buf: DynamicBuffer, material: LineBasicMaterial): LineSegments {
  const o = new LineSegments(buf.geometry, material);
  o.frustumCulled = false;
  buf.onResize = (g) => { o.geometry = g; };
  return o;
}

export class StepModel {
  readonly group = new Group();
  private readonly paths = new DynamicBuffer();
  private readonly chosen = new DynamicBuffer();
  private readonly views = new DynamicBuffer();
  private readonly graspLines = new DynamicBuffer();
  private readonly head = new DynamicBuffer(32);
  private readonly robot = new Group();
  private readonly surface: Mesh;
  // A unit box lit in its own frame (white, times each grasp's colour): its faces differ in
  // brightness whichever way the grasp turns, with the unlit shader every other mesh uses.
  private readonly boxGeometry = bakeGeometry(new BoxGeometry(1, 1, 1), [1, 1, 1]);
  private readonly graspMaterial = new MeshBasicMaterial({ vertexColors: true });
  private stable: InstancedMesh;
  private readonly disposables: { dispose(): void }[] = [];
  private corners = unitCorners(DEFAULT_INTRINSICS);
  private shown: StepSnapshot | null = null;

  constructor() {
    const lines = (opts: ConstructorParameters<typeof LineBasicMaterial>[0]) => this.keep(new LineBasicMaterial(opts));
    this.group.add(lineObject(this.paths, lines({ vertexColors: true })));
    this.group.add(lineObject(this.views, lines({ vertexColors: true })));
    this.group.add(lineObject(this.graspLines, lines({ vertexColors: true, transparent: true, opacity: 0.55 })));
    this.group.add(lineObject(this.head, lines({ vertexColors: true })));
    const ribbon = new Mesh(this.chosen.geometry, this.keep(new MeshBasicMaterial({ vertexColors: true, side: DoubleSide })));
    ribbon.frustumCulled = false;
    this.chosen.onResize = (g) => { ribbon.geometry = g; };
    this.group.add(ribbon);

    this.surface = new Mesh(new BufferGeometry(), this.keep(new MeshBasicMaterial({ vertexColors: true, side: DoubleSide })));
    // A degenerate placeholder with the attributes a real surface has: the shader program compiled
    // up front (withAllVisible) is then the one the first real surface uses.
    this.setSurface({ vertices_m: [0, 0, 0, 0, 0, 0, 0, 0, 0], normals: [0, 0, 1, 0, 0, 1, 0, 0, 1], triangles: [0, 1, 2] });
    this.surface.visible = false;
    this.group.add(this.surface);

    this.stable = this.instancedGrasps(64);
    this.group.add(this.stable);
    this.buildRobot();
    this.group.add(this.robot);
    this.keep(this.boxGeometry);
    this.keep(this.graspMaterial);
    for (const b of [this.paths, this.chosen, this.views, this.graspLines, this.head]) this.keep(b);
    this.group.visible = false;  // no robot, no paths before the first step
  }

  setIntrinsics(k: Intrinsics): void {
    this.corners = unitCorners(k);
    this.shown = null;  // the frusta change shape: the next update redraws
  }

  update(s: StepSnapshot, surface: Surface | null): void {
    if (surface) this.setSurface(surface);
    if (s === this.shown) return;  // the same step again (its surface arrived): glyphs stand
    this.shown = s;
    this.group.visible = true;
    this.placeRobot(s);
    this.drawPaths(s);
    this.drawViews(s);
    this.drawGrasps(s);
  }

  // Draws one frame with every part holding a degenerate primitive (no pixels): software WebGL
  // builds a shader program and a pipeline for each kind of draw the first time it sees it, which
  // stalls that frame for a long while, so this happens before a replay, not at its first grasp.
  warmUp(render: () => void): void {
    const [group, surface] = [this.group.visible, this.surface.visible];
    this.group.visible = this.surface.visible = true;
    for (const b of [this.paths, this.views, this.graspLines, this.head, this.chosen]) {
      b.begin();
      for (let i = 0; i < 6; i++) b.vertex(0, 0, 0);
      b.end();
    }
    this.stable.setMatrixAt(0, tmpLocal.makeScale(0, 0, 0));
    this.stable.count = 1;
    this.stable.instanceMatrix.needsUpdate = true;
    render();
    for (const b of [this.paths, this.views, this.graspLines, this.head, this.chosen]) {
      b.begin();
      b.end();
    }
    this.stable.count = 0;
    [this.group.visible, this.surface.visible] = [group, surface];
    const shown = this.shown;  // the buffers were emptied: draw the step shown again
    this.shown = null;
    if (shown) this.update(shown, null);
  }

  dispose(): void {
    this.group.removeFromParent();
    this.surface.geometry.dispose();
    this.stable.dispose();
    for (const d of this.disposables) d.dispose();
  }

  private placeRobot(s: StepSnapshot): void {
    this.robot.position.set(s.base.x_m, s.base.y_m, 0);
    this.robot.rotation.set(0, 0, s.base.yaw_rad);
    const head = this.head;
    head.begin();
    head.color(0.09, 0.2, 0.31);
    frustum(head, poseMatrix(s.T_W_C, tmpM), this.corners, HEAD_DEPTH_M);
    // A tick above the image's top edge (-y in the optical frame) shows which way is up.
    const [a, b] = [this.corners[0]!, this.corners[1]!];
    const d = HEAD_DEPTH_M;
    segment(head, tmpM, [a[0]! * d * 0.3, a[1]! * d, d], [0, a[1]! * d * 1.35, d]);
    segment(head, tmpM, [0, a[1]! * d * 1.35, d], [b[0]! * d * 0.3, b[1]! * d, d]);
    head.end();
  }

  private drawPaths(s: StepSnapshot): void {
    const scale = unitScale(s.paths.map((p) => p.utility));
    const buf = this.paths;
    buf.begin();
    s.paths.forEach((p, i) => {
      if (i === s.chosen_path) return;
      const c = utilityRgb(scale(p.utility), tmpRgb);
      buf.color(c[0], c[1], c[2]);
      for (let k = 1; k < p.points_m.length; k++) {
        const a = p.points_m[k - 1]!;
        const b = p.points_m[k]!;
        buf.vertex(a[0]!, a[1]!, PATH_Z_M);
        buf.vertex(b[0]!, b[1]!, PATH_Z_M);
      }
    });
    buf.end();
    this.drawChosen(s.paths[s.chosen_path]?.points_m ?? []);
  }

  // tau* as a flat ribbon (WebGL lines are one pixel wide whatever linewidth says).
  private drawChosen(points: number[][]): void {
    const buf = this.chosen;
    buf.begin();
    buf.color(...CHOSEN_PATH_RGB);
    const h = CHOSEN_WIDTH_M / 2;
    let prevL: [number, number] | null = null;
    let prevR: [number, number] = [0, 0];
    for (let k = 0; k < points.length; k++) {
      const p = points[k]!;
      const a = points[Math.max(0, k - 1)]!;
      const b = points[Math.min(points.length - 1, k + 1)]!;
      const dx = b[0]! - a[0]!;
      const dy = b[1]! - a[1]!;
      const n = Math.hypot(dx, dy) || 1;
      const l: [number, number] = [p[0]! - (dy / n) * h, p[1]! + (dx / n) * h];
      const r: [number, number] = [p[0]! + (dy / n) * h, p[1]! - (dx / n) * h];
      if (prevL) {
        buf.vertex(prevL[0], prevL[1], CHOSEN_Z_M); buf.vertex(prevR[0], prevR[1], CHOSEN_Z_M); buf.vertex(r[0], r[1], CHOSEN_Z_M);
        buf.vertex(prevL[0], prevL[1], CHOSEN_Z_M); buf.vertex(r[0], r[1], CHOSEN_Z_M); buf.vertex(l[0], l[1], CHOSEN_Z_M);
      }
      prevL = l;
      prevR = r;
    }
    buf.end();
  }

  private drawViews(s: StepSnapshot): void {
    const scale = unitScale(function* () { for (const p of s.paths) for (const v of p.views) yield v.ig; }());
    const buf = this.views;
    buf.begin();
    for (const p of s.paths)
      for (const v of p.views) {
        const c = igRgb(scale(v.ig), tmpRgb);
        buf.color(c[0], c[1], c[2]);
        frustum(buf, poseMatrix(v.T_W_C, tmpM), this.corners, VIEW_DEPTH_M);
      }
    buf.end();
  }

  private drawGrasps(s: StepSnapshot): void {
    const stableCount = s.grasps.reduce((n, g) => n + (g.stable ? 1 : 0), 0);
    if (stableCount * 3 > this.stable.instanceMatrix.count) {
      this.stable.removeFromParent();
      this.stable.dispose();
      this.stable = this.instancedGrasps(Math.max(stableCount * 3, this.stable.instanceMatrix.count * 2));
      this.group.add(this.stable);
    }
    const lines = this.graspLines;
    lines.begin();
    let instance = 0;
    for (const g of s.grasps) {
      const c = qualityRgb(g.quality, tmpRgb);
      poseMatrix(g.T_W_G, tmpM);
      if (g.stable) instance = this.gripperBoxes(instance, tmpM, g.width_m, c);
      else this.gripperLines(lines, tmpM, g.width_m, c);
    }
    lines.end();
    this.stable.count = instance;
    this.stable.instanceMatrix.needsUpdate = true;
    if (this.stable.instanceColor) this.stable.instanceColor.needsUpdate = true;
  }

  // Fingers at y = +-width/2 spanning z in [tip - depth, tip], the palm behind them, a stem.
  private gripperLines(buf: DynamicBuffer, m: Matrix4, width: number, c: Rgb): void {
    const y = width / 2;
    const z0 = GRIPPER.tip_m - GRIPPER.finger_depth_m;
    const z1 = GRIPPER.tip_m;
    buf.color(c[0], c[1], c[2]);
    segment(buf, m, [0, -y, z0], [0, -y, z1]);
    segment(buf, m, [0, y, z0], [0, y, z1]);
    segment(buf, m, [0, -y, z0], [0, y, z0]);
    segment(buf, m, [0, 0, z0], [0, 0, z0 - GRIPPER.stem_m]);
  }

  // Solid glyph: two finger boxes and the palm as three instances of one unit box.
  private gripperBoxes(instance: number, m: Matrix4, width: number, c: Rgb): number {
    const G = GRIPPER;
    const fingerZ = G.tip_m - G.finger_depth_m / 2;
    const fingerY = width / 2 + G.finger_thickness_m / 2;
    const palmZ = G.tip_m - G.finger_depth_m - G.palm_depth_m / 2;
    tmpColor.setRGB(c[0], c[1], c[2], SRGBColorSpace);
    this.box(instance, m, -fingerY, fingerZ, G.finger_width_m, G.finger_thickness_m, G.finger_depth_m);
    this.box(instance + 1, m, fingerY, fingerZ, G.finger_width_m, G.finger_thickness_m, G.finger_depth_m);
    this.box(instance + 2, m, 0, palmZ, G.finger_width_m, width + 2 * G.finger_thickness_m, G.palm_depth_m);
    return instance + 3;
  }

  // Instance i: the unit box scaled to (sx, sy, sz) and centred at (0, y, z) of the grasp frame.
  private box(i: number, m: Matrix4, y: number, z: number, sx: number, sy: number, sz: number): void {
    tmpLocal.makeScale(sx, sy, sz).setPosition(0, y, z);
    this.stable.setMatrixAt(i, tmpLocal.premultiply(m));
    this.stable.setColorAt(i, tmpColor);
  }

  private instancedGrasps(capacity: number): InstancedMesh {
    const mesh = new InstancedMesh(this.boxGeometry, this.graspMaterial, capacity);
    mesh.setColorAt(0, tmpColor.set(0xffffff));  // allocates instanceColor once, up front
    mesh.count = 0;
    mesh.frustumCulled = false;
    return mesh;
  }

  // The surface's colours are baked from its normals (both sides: a hole shows its inside lit).
  private setSurface(s: Surface): void {
    const old = this.surface.geometry;
    const g = new BufferGeometry();
    g.setAttribute('position', new BufferAttribute(Float32Array.from(s.vertices_m), 3));
    if (s.normals.length === s.vertices_m.length) g.setAttribute('normal', new BufferAttribute(Float32Array.from(s.normals), 3));
    g.setIndex(new BufferAttribute(Uint32Array.from(s.triangles), 1));
    bakeGeometry(g, hexRgb(SURFACE_COLOR), true);
    this.surface.geometry = g;
    this.surface.visible = s.triangles.length > 0;
    old.dispose();
  }

  // A translucent body (front faces only: one pass) over a solid base with a heading arrow.
  private buildRobot(): void {
    const color = hexRgb(ROBOT.color);
    const body = new CylinderGeometry(ROBOT.radius_m, ROBOT.radius_m, ROBOT.height_m, 32);
    body.rotateX(Math.PI / 2).translate(0, 0, ROBOT.height_m / 2);
    const bodyMaterial = new MeshBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.25, depthWrite: false });
    const bodyMesh = new Mesh(bakeGeometry(body, color), bodyMaterial);
    bodyMesh.renderOrder = 1;
    const base = new CylinderGeometry(ROBOT.radius_m, ROBOT.radius_m, 0.12, 32);
    base.rotateX(Math.PI / 2).translate(0, 0, 0.06);
    const baseMaterial = new MeshBasicMaterial({ vertexColors: true });
    // The heading: a flat arrow on the base's top pointing along the robot's x.
    const arrow = new BufferGeometry();
    const r = ROBOT.heading_m;
    arrow.setAttribute('position', new BufferAttribute(new Float32Array([
      r, 0, 0.125, 0.05, 0.12, 0.125, 0.05, -0.12, 0.125,
    ]), 3));
    const arrowMaterial = new MeshBasicMaterial({ color: 0xffffff, side: DoubleSide });
    this.robot.add(bodyMesh, new Mesh(bakeGeometry(base, color), baseMaterial), new Mesh(arrow, arrowMaterial));
    for (const d of [body, bodyMaterial, base, baseMaterial, arrow, arrowMaterial]) this.keep(d);
  }

  private keep<T extends { dispose(): void }>(d: T): T {
    this.disposables.push(d);
    return d;
  }
}
