// The target a person picks on the run page, and what the episode request sends for it. The
// server judges the object the sent box covers (apps/src/user_target.cpp): the one whose world
// bounds hold the box's centre, else the nearest in the plane within PICK_RADIUS_M; judgedBy
// repeats that rule so the page can say which object a dragged box will select.
import type { TargetBox } from '../api';
import type { SceneGeometry, SceneObject, Xy, Xyz } from '../scene_geometry';

// The server's kPickRadiusM (apps/src/user_target.hpp).
export const PICK_RADIUS_M = 0.3;
// A dragged box reaches this far above the tallest object it covers.
export const BOX_HEADROOM_M = 0.05;

export type TargetChoice =
  | { kind: 'object'; object: SceneObject }
  // A dragged box: judged is the object the server will take as the target (null: none).
  | { kind: 'box'; box: TargetBox; judged: SceneObject | null }
  // A camera pick while the scene's geometry is unavailable: the server resolves the point.
  | { kind: 'point'; point_m: Xyz; id: string | null };

// What data-testid="target-label" shows: the object's id, or "box" for a dragged box.
export function targetLabel(choice: TargetChoice | null): string {
  if (!choice) return '';
  if (choice.kind === 'object') return choice.object.id;
  if (choice.kind === 'box') return 'box';
  return choice.id ?? 'point';
}

export function requestTarget(choice: TargetChoice): TargetBox | { point_m: Xyz } {
  if (choice.kind === 'object') return objectBox(choice.object);
  if (choice.kind === 'box') return choice.box;
  return { point_m: choice.point_m };
}

// The box the request sends for an object: its footprint's xy bounds, its z extent.
export function objectBox(o: SceneObject): TargetBox {
  const [min, max] = xyBounds(o.footprint_m);
  return { min_m: [min[0], min[1], o.z_min_m], max_m: [max[0], max[1], o.z_max_m] };
}

// The box dragged between two world points: from the table top to BOX_HEADROOM_M above the
// tallest object whose footprint it overlaps (the table top plus the headroom when none).
export function boxFromDrag(g: SceneGeometry, a: Xy, b: Xy): TargetBox {
  const min: Xy = [Math.min(a[0], b[0]), Math.min(a[1], b[1])];
  const max: Xy = [Math.max(a[0], b[0]), Math.max(a[1], b[1])];
  const covered = g.objects.filter((o) => overlaps(xyBounds(o.footprint_m), [min, max]));
  const top = Math.max(g.table.top_z_m, ...covered.map((o) => o.z_max_m));
  return { min_m: [min[0], min[1], g.table.top_z_m], max_m: [max[0], max[1], top + BOX_HEADROOM_M] };
}

// The server's rule for the object a box selects.
export function judgedBy(g: SceneGeometry, box: TargetBox): SceneObject | null {
  const c = box.min_m.map((v, i) => (v + box.max_m[i]) / 2) as Xyz;
  let best: SceneObject | null = null;
  let bestDistance = PICK_RADIUS_M;
  for (const o of g.objects) {
    const b = objectBox(o);
    if (c.every((v, i) => v >= b.min_m[i] && v <= b.max_m[i])) return o;
    const d = Math.hypot((b.min_m[0] + b.max_m[0]) / 2 - c[0], (b.min_m[1] + b.max_m[1]) / 2 - c[1]);
    if (d < bestDistance) {
      bestDistance = d;
      best = o;
    }
  }
  return best;
}

export function xyBounds(points: Xy[]): [Xy, Xy] {
  const xs = points.map((p) => p[0]);
  const ys = points.map((p) => p[1]);
  return [[Math.min(...xs), Math.min(...ys)], [Math.max(...xs), Math.max(...ys)]];
}

function overlaps([aMin, aMax]: [Xy, Xy], [bMin, bMax]: [Xy, Xy]): boolean {
  return aMin[0] <= bMax[0] && bMin[0] <= aMax[0] && aMin[1] <= bMax[1] && bMin[1] <= aMax[1];
}
