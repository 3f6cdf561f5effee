/**
 * Measured error of a surface mesh: the parametric deviation, sampled densely.
 *
 * For every triangle with corners A, B, C (positions, and (s, t) on the same patch), and every
 * sample with barycentric weights (a, b, c) on a regular grid of the triangle,
 *     deviation = | x(a·st_A + b·st_B + c·st_C)  −  (a·A + b·B + c·C) |,
 * the surface at the interpolated (s, t) against the triangle's point with the same weights. This is
 * exactly what the certified bound of adaptive-tessellate.ts guarantees, so tests can compare the
 * two. With a camera, each deviation is converted to pixels at the surface point (Infinity at or
 * behind the near plane).
 *
 * meanError is the average deviation weighted by each triangle's area in (s, t), so meshes with
 * different triangle sizes compare fairly.
 */
import { type BezierPatch, evaluatePatch } from '../patches/bezier-patch.ts';
import { type Camera, worldToPixels } from '../core/camera.ts';
import { requireIntegerIn } from '../core/errors.ts';
import type { Mesh } from '../core/mesh.ts';

export interface SurfaceErrorOptions {
  /** Subdivisions of each triangle edge for the sample grid ((k+1)(k+2)/2 samples); default 6. */
  samplesPerEdge?: number;
  /** Measure in pixels through this camera instead of world units. */
  camera?: Camera;
}

export interface SurfaceErrorReport {
  maxError: number;
  meanError: number;
  triangles: number;
  vertices: number;
  /** Per triangle: the largest and the mean sampled deviation. */
  triangleMax: Float32Array;
  triangleMean: Float32Array;
}

const surface = new Float64Array(3);

/** Measures `mesh` against the patches it was made from (mesh.patchIds index `patches`). */
export function measureSurfaceError(
  patches: readonly BezierPatch[],
  mesh: Mesh,
  options: SurfaceErrorOptions = {},
): SurfaceErrorReport {
  const k = requireIntegerIn('samplesPerEdge', options.samplesPerEdge ?? 6, 1, 64);
  const camera = options.camera;
  const { positions: P, params: ST, patchIds, indices } = mesh;
  const triangles = indices.length / 3;
  const triangleMax = new Float32Array(triangles);
  const triangleMean = new Float32Array(triangles);
  let maxError = 0;
  let weightedSum = 0;
  let areaSum = 0;
  let plainSum = 0;
  for (let tri = 0; tri < triangles; tri++) {
    const ia = indices[tri * 3]!,
      ib = indices[tri * 3 + 1]!,
      ic = indices[tri * 3 + 2]!;
    const patch = patches[patchIds[ia]!]!;
    const sa = ST[ia * 2]!,
      ta = ST[ia * 2 + 1]!;
    const sb = ST[ib * 2]!,
      tb = ST[ib * 2 + 1]!;
    const sc = ST[ic * 2]!,
      tc = ST[ic * 2 + 1]!;
    let triMax = 0;
    let triSum = 0;
    let count = 0;
    for (let i = 0; i <= k; i++) {
      for (let j = 0; j <= k - i; j++) {
        const wb = i / k,
          wc = j / k,
          wa = 1 - wb - wc;
        evaluatePatch(patch, wa * sa + wb * sb + wc * sc, wa * ta + wb * tb + wc * tc, surface);
        const dx = surface[0]! - (wa * P[ia * 3]! + wb * P[ib * 3]! + wc * P[ic * 3]!);
        const dy = surface[1]! - (wa * P[ia * 3 + 1]! + wb * P[ib * 3 + 1]! + wc * P[ic * 3 + 1]!);
        const dz = surface[2]! - (wa * P[ia * 3 + 2]! + wb * P[ib * 3 + 2]! + wc * P[ic * 3 + 2]!);
        let d = Math.hypot(dx, dy, dz);
        if (camera) d = worldToPixels(camera, d, surface);
        triMax = Math.max(triMax, d);
        triSum += d;
        count++;
      }
    }
    const mean = triSum / count;
    triangleMax[tri] = triMax;
    triangleMean[tri] = mean;
    maxError = Math.max(maxError, triMax);
    const area = Math.abs((sb - sa) * (tc - ta) - (sc - sa) * (tb - ta)) / 2;
    weightedSum += mean * area;
    areaSum += area;
    plainSum += mean;
  }
  const meanError = areaSum > 0 ? weightedSum / areaSum : triangles > 0 ? plainSum / triangles : 0;
  return { maxError, meanError, triangles, vertices: P.length / 3, triangleMax, triangleMean };
}
