// Diffuse lighting baked into vertex colours: the lights are fixed in the world and diffuse light
// does not depend on the viewer, so colours computed once per geometry look the same as a lit
// material while the GPU runs the cheapest shader (MeshBasicMaterial). That is what keeps the
// view smooth on software WebGL (SwiftShader), where every fragment's lighting costs CPU.
import { Float32BufferAttribute } from 'three';
import type { BufferGeometry } from 'three';

type Rgb = readonly [number, number, number];  // sRGB components in [0, 1]

// A sky-to-ground ambient (by the normal's z) plus one sun from above, south-east.
const SUN = (() => {
  const [x, y, z] = [2, -3, 5];
  const n = Math.hypot(x, y, z);
  return [x / n, y / n, z / n] as const;
})();
const AMBIENT_DOWN = 0.38;
const AMBIENT_UP = 0.62;
const SUN_GAIN = 0.42;

export const srgbToLinear = (c: number): number => (c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4));

// The light arriving on a surface with unit normal n.
export function diffuseLight(nx: number, ny: number, nz: number): number {
  const ambient = AMBIENT_DOWN + (AMBIENT_UP - AMBIENT_DOWN) * (nz + 1) / 2;
  const sun = Math.max(0, nx * SUN[0] + ny * SUN[1] + nz * SUN[2]);
  return Math.min(1, ambient + SUN_GAIN * sun);
}

// Writes lit linear colours for every vertex into out (3 per vertex). twoSided: a face seen from
// behind is lit as if it faced the viewer's side (the brighter of both), for open meshes.
export function bakeColors(normals: ArrayLike<number>, albedo: Rgb, out: Float32Array, twoSided = false): Float32Array {
  const r = srgbToLinear(albedo[0]);
  const g = srgbToLinear(albedo[1]);
  const b = srgbToLinear(albedo[2]);
  for (let i = 0; i + 2 < normals.length; i += 3) {
    const nx = normals[i]!;
    const ny = normals[i + 1]!;
    const nz = normals[i + 2]!;
    let light = diffuseLight(nx, ny, nz);
    if (twoSided) light = Math.max(light, diffuseLight(-nx, -ny, -nz));
    out[i] = r * light;
    out[i + 1] = g * light;
    out[i + 2] = b * light;
  }
  return out;
}

// Adds a baked 'color' attribute to a geometry that has normals.
export function bakeGeometry(geometry: BufferGeometry, albedo: Rgb, twoSided = false): BufferGeometry {
  const normals = geometry.getAttribute('normal');
  if (!normals) geometry.computeVertexNormals();
  const n = geometry.getAttribute('normal').array;
  geometry.setAttribute('color', new Float32BufferAttribute(bakeColors(n, albedo, new Float32Array(n.length), twoSided), 3));
  return geometry;
}

export const hexRgb = (hex: number): Rgb => [((hex >> 16) & 255) / 255, ((hex >> 8) & 255) / 255, (hex & 255) / 255];
