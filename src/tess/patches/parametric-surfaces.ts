import type { Mesh } from '../core/mesh.ts';
import { requireIntegerIn } from '../core/errors.ts';

/**
 * Analytic surfaces x = f(s, t) on the unit square, for the lessons that introduce parametric
 * surfaces before Bezier patches. Each writes into `out` and allocates nothing.
 */
export type SurfaceFunction = (s: number, t: number, out: Float64Array | number[]) => void;

export interface NamedSurface {
  name: string;
  description: string;
  evaluate: SurfaceFunction;
}

const TAU = Math.PI * 2;

export const PARAMETRIC_SURFACES: Readonly<Record<string, NamedSurface>> = {
  wave: {
    name: 'wave',
    description: 'a sheet with one ripple across it',
    evaluate(s, t, out) {
      out[0] = 2 * s - 1;
      out[1] = 0.35 * Math.sin(TAU * 0.75 * s) * Math.cos(Math.PI * (t - 0.5));
      out[2] = 1 - 2 * t;
    },
  },
  dome: {
    name: 'dome',
    description: 'part of a sphere: s runs around, t runs up',
    evaluate(s, t, out) {
      const phi = (s - 0.5) * Math.PI * 1.2;
      const theta = t * Math.PI * 0.45;
      out[0] = Math.sin(phi) * Math.cos(theta);
      out[1] = Math.sin(theta) - 0.3;
      out[2] = Math.cos(phi) * Math.cos(theta) - 0.5;
    },
  },
  twist: {
    name: 'twist',
    description: 'a ribbon given a half turn along t',
    evaluate(s, t, out) {
      const angle = Math.PI * (t - 0.5);
      const r = 2 * s - 1;
      out[0] = r * Math.cos(angle);
      out[1] = r * Math.sin(angle) * 0.8;
      out[2] = 1.2 - 2.4 * t;
    },
  },
};

/**
 * Points along an iso-parameter line: with `fixed = 's'` the curve t -> f(value, t), else
 * s -> f(s, value). `samples` points, 3 floats each.
 */
export function sampleIsoLine(
  surface: SurfaceFunction,
  fixed: 's' | 't',
  value: number,
  samples: number,
  out: Float32Array = new Float32Array(samples * 3),
): Float32Array {
  const p = [0, 0, 0];
  for (let i = 0; i < samples; i++) {
    const u = samples === 1 ? 0 : i / (samples - 1);
    if (fixed === 's') surface(value, u, p);
    else surface(u, value, p);
    out[i * 3] = p[0]!;
    out[i * 3 + 1] = p[1]!;
    out[i * 3 + 2] = p[2]!;
  }
  return out;
}

/** Upper bound on grid lines per direction, so no slider or link can ask for millions of vertices. */
export const MAX_GRID_RESOLUTION = 512;

/**
 * Uniform tessellation of any f(s, t): an (nS+1)×(nT+1) grid of vertices, two triangles per cell,
 * counter-clockwise seen from the side ∂f/∂s × ∂f/∂t points to. Normals by central differences
 * (these analytic surfaces have no patch derivatives), one-sided at the borders.
 */
export function tessellateParametricGrid(surface: SurfaceFunction, nS: number, nT: number): Mesh {
  requireIntegerIn('grid resolution in s', nS, 1, MAX_GRID_RESOLUTION);
  requireIntegerIn('grid resolution in t', nT, 1, MAX_GRID_RESOLUTION);
  const vertexCount = (nS + 1) * (nT + 1);
  const positions = new Float32Array(vertexCount * 3);
  const normals = new Float32Array(vertexCount * 3);
  const params = new Float32Array(vertexCount * 2);
  const patchIds = new Uint32Array(vertexCount);
  const indices = new Uint32Array(nS * nT * 6);
  const p = [0, 0, 0];
  const a = [0, 0, 0];
  const b = [0, 0, 0];
  const h = 1e-4;
  for (let j = 0; j <= nT; j++) {
    const t = j / nT;
    for (let i = 0; i <= nS; i++) {
      const s = i / nS;
      const v = j * (nS + 1) + i;
      surface(s, t, p);
      positions.set(p, v * 3);
      params[v * 2] = s;
      params[v * 2 + 1] = t;
      // ∂f/∂s and ∂f/∂t by differences inside [0, 1].
      surface(Math.min(1, s + h), t, a);
      surface(Math.max(0, s - h), t, b);
      const dsx = a[0]! - b[0]!,
        dsy = a[1]! - b[1]!,
        dsz = a[2]! - b[2]!;
      surface(s, Math.min(1, t + h), a);
      surface(s, Math.max(0, t - h), b);
      const dtx = a[0]! - b[0]!,
        dty = a[1]! - b[1]!,
        dtz = a[2]! - b[2]!;
      const nx = dsy * dtz - dsz * dty;
      const ny = dsz * dtx - dsx * dtz;
      const nz = dsx * dty - dsy * dtx;
      const length = Math.hypot(nx, ny, nz) || 1;
      normals[v * 3] = nx / length;
      normals[v * 3 + 1] = ny / length;
      normals[v * 3 + 2] = nz / length;
    }
  }
  let o = 0;
  for (let j = 0; j < nT; j++) {
    for (let i = 0; i < nS; i++) {
      const v00 = j * (nS + 1) + i;
      const v10 = v00 + 1;
      const v01 = v00 + nS + 1;
      const v11 = v01 + 1;
      indices[o++] = v00;
      indices[o++] = v10;
      indices[o++] = v11;
      indices[o++] = v00;
      indices[o++] = v11;
      indices[o++] = v01;
    }
  }
  return { positions, normals, params, patchIds, indices };
}
