/**
 * The measured error of a mesh against the displaced surface D (the stats' maxError under
 * displacement): the same measure as surfaces/surface-error.ts, sampling each triangle densely,
 * against D instead of the base patch.
 */
import type { Camera } from '../core/camera.ts';
import { worldToPixels } from '../core/camera.ts';
import { TessInputError, requireIntegerIn } from '../core/errors.ts';
import type { Mesh } from '../core/mesh.ts';
import type { DisplacedSurface } from './displaced-surface.ts';

export interface DisplacedErrorOptions {
  /** Samples per triangle edge at least (default 6); see maxParamSpacing. */
  samplesPerEdge?: number;
  /**
   * Largest spacing between samples in (s, t); each triangle gets enough samples per edge to meet it
   * (capped at MAX_SAMPLES_PER_EDGE). Use about half a texel of the map, or a narrow peak inside a
   * large triangle goes unmeasured, the very miss the midpoint rule makes.
   */
  maxParamSpacing?: number;
  camera?: Camera;
  /** When given (one entry per triangle), receives each triangle's largest sampled error (for colour-by-error). */
  triangleMax?: Float32Array;
  /** Called with the fraction of triangles done, MEASURE_PROGRESS_STEPS times (a long measurement can show it). */
  onProgress?: (fraction: number) => void;
}

export const MEASURE_PROGRESS_STEPS = 20;

export const MAX_SAMPLES_PER_EDGE = 1024;

export interface DisplacedErrorReport {
  maxError: number;
  /** The (s, t) and patch of the worst sample, so a figure can point at it. */
  worstS: number;
  worstT: number;
  worstPatch: number;
  samples: number;
}

/** Samples per edge measureDisplacedError takes on the triangle with these (s, t) corners. */
export function displacedSamplesPerEdge(
  sa: number,
  ta: number,
  sb: number,
  tb: number,
  sc: number,
  tc: number,
  kMin: number,
  spacing: number,
): number {
  const longest = Math.max(Math.hypot(sb - sa, tb - ta), Math.hypot(sc - sb, tc - tb), Math.hypot(sa - sc, ta - tc));
  return Math.min(MAX_SAMPLES_PER_EDGE, Math.max(kMin, Math.ceil(longest / spacing)));
}

/**
 * Measured parametric deviation of `mesh` from the displaced surfaces (mesh.patchIds index
 * `surfaces`): for each triangle and each sample with barycentric weights (a, b, c),
 * |D(a·st_A + b·st_B + c·st_C) − (a·A + b·B + c·C)| — the same measure as surface-error.ts, against
 * D instead of P. Optionally in pixels through a camera.
 */
export function measureDisplacedError(
  surfaces: readonly DisplacedSurface[],
  mesh: Mesh,
  options: DisplacedErrorOptions = {},
): DisplacedErrorReport {
  const kMin = requireIntegerIn('samplesPerEdge', options.samplesPerEdge ?? 6, 1, MAX_SAMPLES_PER_EDGE);
  const spacing = options.maxParamSpacing ?? Infinity;
  if (!(spacing > 0)) throw new TessInputError(`maxParamSpacing must be > 0, got ${String(spacing)}`);
  const { positions: P, params: ST, patchIds, indices } = mesh;
  const q = new Float64Array(3);
  const report: DisplacedErrorReport = { maxError: 0, worstS: 0, worstT: 0, worstPatch: 0, samples: 0 };
  const perTriangle = options.triangleMax;
  if (perTriangle && perTriangle.length < indices.length / 3) {
    throw new TessInputError(
      `triangleMax needs one entry per triangle (${indices.length / 3}), got ${perTriangle.length}`,
    );
  }
  const triangles = indices.length / 3;
  const progressEvery = Math.max(1, Math.ceil(triangles / MEASURE_PROGRESS_STEPS));
  for (let tri = 0; tri < triangles; tri++) {
    let triMax = 0;
    const ia = indices[tri * 3]!,
      ib = indices[tri * 3 + 1]!,
      ic = indices[tri * 3 + 2]!;
    const patch = patchIds[ia]!;
    const surface = surfaces[patch];
    if (!surface)
      throw new TessInputError(
        `mesh vertex ${ia} names patch ${patch}, but only ${surfaces.length} surfaces were given`,
      );
    const sa = ST[ia * 2]!,
      ta = ST[ia * 2 + 1]!,
      sb = ST[ib * 2]!,
      tb = ST[ib * 2 + 1]!,
      scc = ST[ic * 2]!,
      tc = ST[ic * 2 + 1]!;
    const k = displacedSamplesPerEdge(sa, ta, sb, tb, scc, tc, kMin, spacing);
    for (let i = 0; i <= k; i++) {
      for (let j = 0; j <= k - i; j++) {
        const wb = i / k,
          wc = j / k,
          wa = 1 - wb - wc;
        const s = wa * sa + wb * sb + wc * scc,
          t = wa * ta + wb * tb + wc * tc;
        surface.pointAt(s, t, q);
        let e = Math.hypot(
          q[0]! - (wa * P[ia * 3]! + wb * P[ib * 3]! + wc * P[ic * 3]!),
          q[1]! - (wa * P[ia * 3 + 1]! + wb * P[ib * 3 + 1]! + wc * P[ic * 3 + 1]!),
          q[2]! - (wa * P[ia * 3 + 2]! + wb * P[ib * 3 + 2]! + wc * P[ic * 3 + 2]!),
        );
        if (options.camera) e = worldToPixels(options.camera, e, q);
        report.samples++;
        if (e > triMax) triMax = e;
        if (e > report.maxError) {
          report.maxError = e;
          report.worstS = s;
          report.worstT = t;
          report.worstPatch = patch;
        }
      }
    }
    if (perTriangle) perTriangle[tri] = triMax;
    if (options.onProgress && ((tri + 1) % progressEvery === 0 || tri + 1 === triangles))
      options.onProgress((tri + 1) / triangles);
  }
  return report;
}
