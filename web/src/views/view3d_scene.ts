// The true scene in 3D (world frame, z up): the table (top slab and legs) and the obstacles as
// solid muted prisms, the objects faint and translucent with the target's edges outlined. Built
// once per scene into few draw calls (all solids one mesh, the other objects one mesh), lighting
// baked into vertex colours (view3d_shading.ts); dispose() frees what it built.
import {
  BufferGeometry, EdgesGeometry, Float32BufferAttribute, Group, LineBasicMaterial, LineSegments,
  Mesh, MeshBasicMaterial,
} from 'three';
import type { Mesh as SceneMesh, SceneGeometry, Xy } from '../scene_geometry';
import { bakeGeometry, hexRgb } from './view3d_shading';

const TABLE_THICKNESS_M = 0.04;  // the scene generator's default
const TABLE_LEG_M = 0.05;
const OUTLINE_ANGLE_DEG = 25;    // edges between faces turning more than this are outlined

export const SCENE_COLORS = {
  table: 0xc9b79c, obstacle: 0x6b6b6b, object: 0x7d8fa8, target: 0xd9822b,
};

// A vertical prism over a convex footprint (the scene's footprints are boxes' rectangles), flat
// shaded: each face its own vertices. Either winding of the footprint gives outward faces.
export function prismGeometry(footprint: Xy[], z0: number, z1: number): BufferGeometry {
  const p: number[] = [];
  const n = footprint.length;
  const ccw = signedArea(footprint) >= 0;
  const at = (i: number, z: number) => {
    const q = footprint[ccw ? i : n - 1 - i]!;
    return [q[0], q[1], z];
  };
  const tri = (a: number[], b: number[], c: number[]) => p.push(...a, ...b, ...c);
  for (let i = 1; i + 1 < n; i++) {
    tri(at(0, z1), at(i, z1), at(i + 1, z1));
    tri(at(0, z0), at(i + 1, z0), at(i, z0));
  }
  for (let i = 0; i < n; i++) {
    const j = (i + 1) % n;
    tri(at(i, z0), at(j, z0), at(j, z1));
    tri(at(i, z0), at(j, z1), at(i, z1));
  }
  const g = new BufferGeometry();
  g.setAttribute('position', new Float32BufferAttribute(p, 3));
  g.computeVertexNormals();
  return g;
}

function signedArea(poly: Xy[]): number {
  let a = 0;
  for (let i = 0; i < poly.length; i++) {
    const [x0, y0] = poly[i]!;
    const [x1, y1] = poly[(i + 1) % poly.length]!;
    a += x0 * y1 - x1 * y0;
  }
  return a / 2;
}

// Four legs under the table top's corners, a leg's side in so they stand inside a turned top too.
function legFootprints(top: Xy[]): Xy[][] {
  const cx = top.reduce((s, q) => s + q[0], 0) / top.length;
  const cy = top.reduce((s, q) => s + q[1], 0) / top.length;
  return top.map(([x, y]) => {
    const f = TABLE_LEG_M / (Math.hypot(cx - x, cy - y) || 1);
    const lx = x + (cx - x) * f;
    const ly = y + (cy - y) * f;
    const h = TABLE_LEG_M / 2;
    return [[lx - h, ly - h], [lx + h, ly - h], [lx + h, ly + h], [lx - h, ly + h]] as Xy[];
  });
}

// An object's mesh flat shaded (its clustered triangles read as facets, not as a blob).
function objectGeometry(m: SceneMesh): BufferGeometry {
  const p = new Float32Array(m.triangles.length * 3);
  m.triangles.forEach((v, i) => p.set(m.vertices_m.slice(3 * v, 3 * v + 3), 3 * i));
  const g = new BufferGeometry();
  g.setAttribute('position', new Float32BufferAttribute(p, 3));
  g.computeVertexNormals();
  return g;
}

// One non-indexed geometry of several (position, normal, color): one draw call for all of them.
function merged(parts: BufferGeometry[]): BufferGeometry {
  const out = new BufferGeometry();
  for (const name of ['position', 'normal', 'color']) {
    const arrays = parts.map((g) => g.getAttribute(name).array as Float32Array);
    const all = new Float32Array(arrays.reduce((n, a) => n + a.length, 0));
    let at = 0;
    for (const a of arrays) {
      all.set(a, at);
      at += a.length;
    }
    out.setAttribute(name, new Float32BufferAttribute(all, 3));
  }
  for (const g of parts) g.dispose();
  return out;
}

export class SceneModel {
  readonly group = new Group();
  private readonly disposables: { dispose(): void }[] = [];

  constructor(geometry: SceneGeometry) {
    const top = geometry.table.top_z_m;
    const table = hexRgb(SCENE_COLORS.table);
    const solids = [
      bakeGeometry(prismGeometry(geometry.table.footprint_m, top - TABLE_THICKNESS_M, top), table),
      ...legFootprints(geometry.table.footprint_m).map((leg) => bakeGeometry(prismGeometry(leg, 0, top - TABLE_THICKNESS_M), table)),
      ...geometry.obstacles.map((o) => bakeGeometry(prismGeometry(o.footprint_m, 0, o.height_m), hexRgb(SCENE_COLORS.obstacle))),
    ];
    this.add(new Mesh(this.keep(merged(solids)), this.keep(new MeshBasicMaterial({ vertexColors: true }))));

    const visible = geometry.objects.filter((o) => o.mesh.triangles.length > 0);
    const others = visible.filter((o) => !o.is_target).map((o) => bakeGeometry(objectGeometry(o.mesh), hexRgb(SCENE_COLORS.object), true));
    const faint = (opacity: number) => this.keep(new MeshBasicMaterial({ vertexColors: true, transparent: true, opacity, depthWrite: false }));
    if (others.length > 0) this.add(new Mesh(this.keep(merged(others)), faint(0.3)), 2);
    const outline = this.keep(new LineBasicMaterial({ color: SCENE_COLORS.target }));
    for (const o of visible.filter((v) => v.is_target)) {
      const g = this.keep(bakeGeometry(objectGeometry(o.mesh), hexRgb(SCENE_COLORS.target), true));
      this.add(new Mesh(g, faint(0.35)), 2);
      this.add(new LineSegments(this.keep(new EdgesGeometry(g, OUTLINE_ANGLE_DEG)), outline));
    }
  }

  dispose(): void {
    this.group.removeFromParent();
    for (const d of this.disposables) d.dispose();
  }

  // Static: world matrices computed once. Translucent parts draw after the opaque ones.
  private add(o: Mesh | LineSegments, renderOrder = 0): void {
    o.matrixAutoUpdate = false;
    o.updateMatrix();
    o.renderOrder = renderOrder;
    this.group.add(o);
  }

  private keep<T extends { dispose(): void }>(d: T): T {
    this.disposables.push(d);
    return d;
  }
}
