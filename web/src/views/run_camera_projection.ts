// Where a world point appears in a head-camera picture, as a fraction of the picture's width and
// height (so it holds for any picture size: a w x h picture covers the camera's whole field of
// view, camera pixel centres at integer coordinates). The camera pose T_W_C is the optical frame
// in the world: z forward, x right, y down.
import type { SceneGeometry, Xyz } from '../scene_geometry';

export type Camera = SceneGeometry['camera'];

// [fraction of width, fraction of height], or null when the point is behind the camera.
export function projectToFraction(camera: Camera, p_W: Xyz): [number, number] | null {
  const { position_m: t, orientation_wxyz: q } = camera.T_W_C;
  const d: Xyz = [p_W[0] - t[0], p_W[1] - t[1], p_W[2] - t[2]];
  const [x, y, z] = rotateInverse(q, d);
  if (z <= 1e-6) return null;
  const k = camera.intrinsics;
  const u = (k.fx_px * x) / z + k.cx_px;
  const v = (k.fy_px * y) / z + k.cy_px;
  return [(u + 0.5) / k.width_px, (v + 0.5) / k.height_px];
}

// The eight corners of an axis-aligned box, and its twelve edges as corner index pairs.
export function boxCorners(min: Xyz, max: Xyz): Xyz[] {
  const corners: Xyz[] = [];
  for (let i = 0; i < 8; i++) corners.push([i & 1 ? max[0] : min[0], i & 2 ? max[1] : min[1], i & 4 ? max[2] : min[2]]);
  return corners;
}
export const BOX_EDGES: [number, number][] = [
  [0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7],
];

// R(q)^T d for a unit quaternion q = [w, x, y, z]: a world direction in the camera's frame.
function rotateInverse([w, x, y, z]: [number, number, number, number], d: Xyz): Xyz {
  // Rotating by the conjugate (w, -x, -y, -z): v' = v + 2 w' (r x v) + 2 r x (r x v), r = -(x, y, z).
  const r: Xyz = [-x, -y, -z];
  const c1 = cross(r, d);
  const c2 = cross(r, c1);
  return [d[0] + 2 * (w * c1[0] + c2[0]), d[1] + 2 * (w * c1[1] + c2[1]), d[2] + 2 * (w * c1[2] + c2[2])];
}

function cross(a: Xyz, b: Xyz): Xyz {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}
