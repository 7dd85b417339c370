// The floor grid (z = 0), its lines cut into segments: software WebGL (SwiftShader) drops a line
// whose end lies behind the camera instead of clipping it, so one long line per row vanished
// whenever the camera stood over the grid. Few segments: each costs software WebGL time.
import { BufferGeometry, Float32BufferAttribute, LineBasicMaterial, LineSegments } from 'three';
import { hexRgb, srgbToLinear } from './view3d_shading';

export interface GridParams {
  size_m: number;    // side of the square grid
  cell_m: number;    // line spacing
  segment_m: number;    // lines are cut into pieces this long (a multiple of cell_m)
  major_every: number;  // every n-th line darker
}

const MINOR = 0xd9d9d2;
const MAJOR = 0xb4b4ac;

export function floorGrid(p: GridParams): LineSegments {
  const n = Math.round(p.size_m / p.cell_m);
  const h = (n * p.cell_m) / 2;
  const pos: number[] = [];
  const col: number[] = [];
  const linear = (hex: number) => hexRgb(hex).map(srgbToLinear);
  const [minor, major] = [linear(MINOR), linear(MAJOR)];
  for (let i = 0; i <= n; i++) {
    const c = i % p.major_every === Math.round(n / 2) % p.major_every ? major : minor;
    const u = -h + i * p.cell_m;
    const pieces = Math.max(1, Math.round((2 * h) / p.segment_m));
    for (let j = 0; j < pieces; j++) {
      const v0 = -h + (j * 2 * h) / pieces;
      const v1 = -h + ((j + 1) * 2 * h) / pieces;
      pos.push(u, v0, 0, u, v1, 0, v0, u, 0, v1, u, 0);
      for (let k = 0; k < 4; k++) col.push(...c);
    }
  }
  const g = new BufferGeometry();
  g.setAttribute('position', new Float32BufferAttribute(pos, 3));
  g.setAttribute('color', new Float32BufferAttribute(col, 3));
  const grid = new LineSegments(g, new LineBasicMaterial({ vertexColors: true }));
  grid.renderOrder = -1;
  return grid;
}

export function disposeGrid(grid: LineSegments): void {
  grid.geometry.dispose();
  (grid.material as LineBasicMaterial).dispose();
}
