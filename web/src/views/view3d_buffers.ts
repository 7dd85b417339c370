// A vertex buffer refilled every step (lines or triangles with per-vertex colours): it keeps its
// arrays and GPU buffers while a step fits, so a replay uploads data but allocates nothing. It
// doubles its capacity when a step needs more. Objects drawing it set frustumCulled = false (no
// bounding sphere is kept up to date).
import { BufferAttribute, BufferGeometry, DynamicDrawUsage } from 'three';
import { srgbToLinear } from './view3d_shading';

export class DynamicBuffer {
  geometry = new BufferGeometry();
  private positions = new Float32Array(0);
  private colors = new Float32Array(0);
  private count = 0;  // vertices written since begin()
  private r = 1;
  private g = 1;
  private b = 1;

  constructor(initialVertices = 1024) {
    this.allocate(initialVertices);
  }

  begin(): void {
    this.count = 0;
  }

  // sRGB components in [0, 1] (as the colour scales give them), stored linear as three.js
  // shades in linear light: a path is the same colour here as on the 2D canvas.
  color(r: number, g: number, b: number): void {
    this.r = srgbToLinear(r);
    this.g = srgbToLinear(g);
    this.b = srgbToLinear(b);
  }

  vertex(x: number, y: number, z: number): void {
    if (this.count * 3 >= this.positions.length) this.grow();
    const i = this.count * 3;
    this.positions[i] = x;
    this.positions[i + 1] = y;
    this.positions[i + 2] = z;
    this.colors[i] = this.r;
    this.colors[i + 1] = this.g;
    this.colors[i + 2] = this.b;
    this.count++;
  }

  // Uploads only the part written this step.
  end(): void {
    const n = this.count * 3;
    for (const name of ['position', 'color'] as const) {
      const a = this.geometry.getAttribute(name) as BufferAttribute;
      a.clearUpdateRanges();
      if (n > 0) a.addUpdateRange(0, n);
      a.needsUpdate = true;
    }
    this.geometry.setDrawRange(0, this.count);
  }

  dispose(): void {
    this.geometry.dispose();
  }

  private allocate(vertices: number): void {
    const positions = new Float32Array(vertices * 3);
    const colors = new Float32Array(vertices * 3);
    positions.set(this.positions.subarray(0, this.count * 3));
    colors.set(this.colors.subarray(0, this.count * 3));
    this.positions = positions;
    this.colors = colors;
    // New sizes need new GL buffers: a fresh geometry (the old one's buffers freed).
    this.geometry.dispose();
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(positions, 3).setUsage(DynamicDrawUsage));
    geometry.setAttribute('color', new BufferAttribute(colors, 3).setUsage(DynamicDrawUsage));
    this.geometry = geometry;
  }

  private grow(): void {
    this.allocate(Math.max(1024, (this.positions.length / 3) * 2));
    this.onResize?.(this.geometry);
  }

  // Set by the owner: the object drawing this buffer takes the new geometry.
  onResize?: (geometry: BufferGeometry) => void;
}
