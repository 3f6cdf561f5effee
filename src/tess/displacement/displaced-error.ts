/**
 * The measured error of a mesh against the displaced surface D (the stats' maxError under
 * displacement): the same measure as surfaces/surface-error.ts, sampling each triangle on a
 * barycentric grid, against D instead of the base patch, with a certified upper bound on the
 * error between the samples (maxErrorBound; the proof is at measureDisplacedError). Dense samples
 * (half a texel apart) give a number close to the truth; coarse ones are several times cheaper and
 * still bracket it: the true maximum lies in [maxError, maxErrorBound].
 */
import type { Camera } from '../core/camera.ts';
import { viewDepth, worldToPixels } from '../core/camera.ts';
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
  /** When given (one entry per triangle), receives each triangle's certified bound (rounded up to float32). */
  triangleBound?: Float32Array;
  /**
   * When given (≥ 1): triangles whose bound exceeds boundRatio × the sampled max are sampled again
   * with twice the steps, highest bound first, within a budget of extra samples (boundSampleBudget),
   * so the bound ends within that ratio of the sampled max unless the budget runs out. Coarse
   * samples then cost little where the map is calm, and more only where the bound needs them.
   */
  boundRatio?: number;
  /** The tightening's extra samples at most (default: the first pass's, or BOUND_SAMPLE_FLOOR if more). */
  boundSampleBudget?: number;
  /** Called with the fraction of triangles done, MEASURE_PROGRESS_STEPS times (a long measurement can show it). */
  onProgress?: (fraction: number) => void;
}

export const MEASURE_PROGRESS_STEPS = 20;

export const MAX_SAMPLES_PER_EDGE = 1024;

/** The tightening's extra samples at most: this many times the first pass's, or BOUND_SAMPLE_FLOOR if more. */
export const BOUND_SAMPLE_BUDGET = 1;
export const BOUND_SAMPLE_FLOOR = 1 << 20;

export interface DisplacedErrorReport {
  maxError: number;
  /**
   * Certified: no point of the triangles (not only the samples) is further from D than this, over
   * the triangles whose samples all have a finite error (in pixels: none at or behind the near
   * plane). Infinity when a surface cannot bound itself, or a triangle nears the camera's near
   * plane within its bound.
   */
  maxErrorBound: number;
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
 * The radius within which every point of the triangle (sa, ta), (sb, tb), (sc, tc) has a vertex:
 * the longest side over √3 (a point p sees the three sides under angles that sum to 360°, so one,
 * say AB, under ≥ 120°, and then |AB|² ≥ |pA|² + |pB|² + |pA||pB| ≥ 3·min(|pA|, |pB|)²), or, for a
 * triangle with no obtuse angle, the circumradius R (the circumcentre O is inside; the part of
 * triangle OAB nearer A than B is the triangle A, O, midpoint of AB, all within R of A).
 */
export function vertexCoveringRadius(sa: number, ta: number, sb: number, tb: number, sc: number, tc: number): number {
  const a2 = (sb - sc) ** 2 + (tb - tc) ** 2,
    b2 = (sa - sc) ** 2 + (ta - tc) ** 2,
    c2 = (sa - sb) ** 2 + (ta - tb) ** 2;
  const longest2 = Math.max(a2, b2, c2);
  const bySide = Math.sqrt(longest2 / 3);
  const twiceArea = Math.abs((sb - sa) * (tc - ta) - (sc - sa) * (tb - ta));
  // Not obtuse: the longest side's square is at most the sum of the other two.
  if (twiceArea > 0 && 2 * longest2 <= a2 + b2 + c2) {
    // R = c / (2 sin C) ≥ c/2: the max only repairs underflow in a near-degenerate triangle.
    const circumradius = Math.max(Math.sqrt(a2 * b2 * c2) / (2 * twiceArea), Math.sqrt(longest2) / 2);
    return Math.min(bySide, circumradius);
  }
  return bySide;
}

/** Float32 at or above x (so a stored bound still bounds). */
function float32Up(x: number): number {
  const f = Math.fround(x);
  return f >= x ? f : Math.fround(x * (1 + 2 ** -22));
}

/**
 * Measured parametric deviation of `mesh` from the displaced surfaces (mesh.patchIds index
 * `surfaces`): for each triangle and each sample with barycentric weights (a, b, c),
 * |D(a·st_A + b·st_B + c·st_C) − (a·A + b·B + c·C)| — the same measure as surface-error.ts, against
 * D instead of P. Optionally in pixels through a camera.
 *
 * The bound (maxErrorBound). Write e(w) = |F(w)|, F(w) = D(st(w)) − T(w), for barycentric w, st(w)
 * the point in (s, t) and T(w) the point on the triangle. k steps per edge cut the triangle into
 * k² copies of itself scaled by 1/k, whose corners are the samples; so every w has a sample w'
 * with |st(w) − st(w')| ≤ r = vertexCoveringRadius(triangle)/k, both in the triangle's (s, t)
 * bounding box R. T is affine in (s, t) with derivative J (interpolantJacobian), so
 *     e(w) ≤ e(w') + |F(w) − F(w')| = e(w') + |D(p) − D(p') − J(p − p')| ≤ e(w') + V,
 * V = surface.variationBoundOver(R, r, J): Lipschitz constants over R of P − J·(s, t) (from the
 * sub-patch's hodograph), of the map (its slopes) and of the normal (displaced-surface.ts,
 * variationBound). A triangle with no area in (s, t) takes V without J plus |T(w) − T(w')| ≤ the
 * longest world edge / k instead. In pixels e is scaled by f/z with z the view depth of D (unit
 * forward), and |z(w) − z(w')| ≤ V₀ = V without J, so e_px(w) ≤ f·(e(w') + V)/(z(w') − V₀) while
 * z(w') − V₀ stays beyond the near plane (Infinity otherwise). The triangle's bound is the largest
 * of these over its samples; the report's, the largest over triangles.
 */
export function measureDisplacedError(
  surfaces: readonly DisplacedSurface[],
  mesh: Mesh,
  options: DisplacedErrorOptions = {},
): DisplacedErrorReport {
  const kMin = requireIntegerIn('samplesPerEdge', options.samplesPerEdge ?? 6, 1, MAX_SAMPLES_PER_EDGE);
  const spacing = options.maxParamSpacing ?? Infinity;
  if (!(spacing > 0)) throw new TessInputError(`maxParamSpacing must be > 0, got ${String(spacing)}`);
  const ratio = options.boundRatio;
  if (ratio !== undefined && !(ratio >= 1)) throw new TessInputError(`boundRatio must be ≥ 1, got ${String(ratio)}`);
  if (options.boundSampleBudget !== undefined && !(options.boundSampleBudget >= 0))
    throw new TessInputError(`boundSampleBudget must be ≥ 0, got ${String(options.boundSampleBudget)}`);
  const { positions: P, params: ST, patchIds, indices } = mesh;
  const q = new Float64Array(3);
  const jacobian = new Float64Array(6);
  const report: DisplacedErrorReport = {
    maxError: 0,
    maxErrorBound: 0,
    worstS: 0,
    worstT: 0,
    worstPatch: 0,
    samples: 0,
  };
  const { triangleMax: perTriangle, triangleBound: perTriangleBound, camera } = options;
  for (const [name, array] of [
    ['triangleMax', perTriangle],
    ['triangleBound', perTriangleBound],
  ] as const) {
    if (array && array.length < indices.length / 3) {
      throw new TessInputError(`${name} needs one entry per triangle (${indices.length / 3}), got ${array.length}`);
    }
  }
  const triangles = indices.length / 3;
  const progressEvery = Math.max(1, Math.ceil(triangles / MEASURE_PROGRESS_STEPS));
  const steps = new Uint16Array(triangles);
  const triMaxOf = new Float64Array(triangles);
  const triBoundOf = new Float64Array(triangles);
  const measured = { max: 0, bound: 0 };

  /** Samples triangle `tri` with k steps per edge: its max and bound into `measured`, the worst into report. */
  function measureTriangle(tri: number, k: number): void {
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
    // What a point between the samples can add (the proof above): V from D, step from T.
    const r = vertexCoveringRadius(sa, ta, sb, tb, scc, tc) / k;
    const s0 = Math.min(sa, sb, scc),
      s1 = Math.max(sa, sb, scc),
      t0 = Math.min(ta, tb, tc),
      t1 = Math.max(ta, tb, tc);
    const flat = !interpolantJacobian(P, ia, ib, ic, sa, ta, sb, tb, scc, tc, jacobian);
    const variation = surface.variationBoundOver(s0, s1, t0, t1, r, flat ? null : jacobian);
    // D moves by at most variationBoundOver (without J); in pixels, the depth with it.
    const depthVariation = camera && !flat ? surface.variationBoundOver(s0, s1, t0, t1, r) : variation;
    const step = flat ? copyDiameter(P, ia, ib, ic, k) : 0;
    // Rounding of the samples' sums: far below any error that matters, but the bound must hold.
    const slack = 1e-12 * (Math.abs(P[ia * 3]!) + Math.abs(P[ia * 3 + 1]!) + Math.abs(P[ia * 3 + 2]!) + 1);
    let triBound = 0;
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
        let bound = e + variation + step + slack;
        if (camera) {
          const depth = viewDepth(camera, q);
          e = worldToPixels(camera, e, q);
          bound = depth - depthVariation > camera.near ? (bound / (depth - depthVariation)) * camera.focalPx : Infinity;
        }
        if (bound > triBound) triBound = bound;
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
    measured.max = triMax;
    measured.bound = triBound;
  }

  /** Measures with k steps and keeps the result; returns the triangle's bound if its max is finite, else 0. */
  function keep(tri: number, k: number): number {
    measureTriangle(tri, k);
    steps[tri] = k;
    triMaxOf[tri] = measured.max;
    triBoundOf[tri] = measured.bound;
    // Like the workbench's max, the bound is of the triangles measured finite.
    return Number.isFinite(measured.max) ? measured.bound : 0;
  }

  let bound = 0;
  for (let tri = 0; tri < triangles; tri++) {
    const a = indices[tri * 3]! * 2,
      b = indices[tri * 3 + 1]! * 2,
      c = indices[tri * 3 + 2]! * 2;
    const k = displacedSamplesPerEdge(ST[a]!, ST[a + 1]!, ST[b]!, ST[b + 1]!, ST[c]!, ST[c + 1]!, kMin, spacing);
    bound = Math.max(bound, keep(tri, k));
    if (options.onProgress && ((tri + 1) % progressEvery === 0 || tri + 1 === triangles))
      options.onProgress((tri + 1) / triangles);
  }
  // Tightening: the triangle with the highest bound is sampled again with twice the steps (the old
  // samples among the new), and again, while that bound stands above ratio × the sampled max and
  // the extra samples stay within the budget. The report's bound is the highest triangle's, so
  // refining any other would not lower it.
  if (ratio !== undefined) {
    const extra = options.boundSampleBudget ?? Math.max(report.samples * BOUND_SAMPLE_BUDGET, BOUND_SAMPLE_FLOOR);
    const budget = report.samples + extra;
    const heap = new BoundHeap(triBoundOf);
    for (let tri = 0; tri < triangles; tri++) if (Number.isFinite(triMaxOf[tri]!)) heap.push(tri);
    while (heap.size > 0 && report.samples < budget) {
      const tri = heap.top();
      const top = triBoundOf[tri]!;
      // An infinite bound (in pixels, at the near plane) does not shrink by sampling.
      if (!(top > ratio * report.maxError && top < Infinity) || steps[tri]! * 2 > MAX_SAMPLES_PER_EDGE) break;
      heap.pop();
      keep(tri, steps[tri]! * 2);
      heap.push(tri);
    }
    bound = heap.size > 0 ? triBoundOf[heap.top()]! : 0;
  }
  report.maxErrorBound = bound;
  for (let tri = 0; tri < triangles; tri++) {
    if (perTriangle) perTriangle[tri] = triMaxOf[tri]!;
    if (perTriangleBound) perTriangleBound[tri] = float32Up(triBoundOf[tri]!);
  }
  return report;
}

/**
 * The derivative J of the triangle's linear interpolant T in (s, t), columns J_s, J_t into out[0..5]:
 * T = A + (B − A)·α + (C − A)·β with (α, β) = M⁻¹·(s − sa, t − ta), so J = [B − A, C − A]·M⁻¹.
 * False (out unusable) when the triangle has no area in (s, t).
 */
function interpolantJacobian(
  P: ArrayLike<number>,
  ia: number,
  ib: number,
  ic: number,
  sa: number,
  ta: number,
  sb: number,
  tb: number,
  sc: number,
  tc: number,
  out: Float64Array,
): boolean {
  const det = (sb - sa) * (tc - ta) - (sc - sa) * (tb - ta);
  for (let c = 0; c < 3; c++) {
    const a = P[ia * 3 + c]!,
      b = P[ib * 3 + c]!,
      d = P[ic * 3 + c]!;
    out[c] = ((b - a) * (tc - ta) - (d - a) * (tb - ta)) / det;
    out[3 + c] = ((d - a) * (sb - sa) - (b - a) * (sc - sa)) / det;
  }
  return Number.isFinite(Math.hypot(...out));
}

/** The longest world edge of the triangle over k: any two points of one of its k² copies are closer. */
function copyDiameter(P: ArrayLike<number>, ia: number, ib: number, ic: number, k: number): number {
  let e1 = 0,
    e2 = 0,
    e3 = 0;
  for (let c = 0; c < 3; c++) {
    const a = P[ia * 3 + c]!,
      b = P[ib * 3 + c]!,
      d = P[ic * 3 + c]!;
    e1 += (b - a) ** 2;
    e2 += (d - b) ** 2;
    e3 += (a - d) ** 2;
  }
  return Math.sqrt(Math.max(e1, e2, e3)) / k;
}

/** A max-heap of triangle indices keyed by their bounds (read when compared: update, then push). */
class BoundHeap {
  private readonly items: number[] = [];
  constructor(private readonly keys: Float64Array) {}
  get size(): number {
    return this.items.length;
  }
  top(): number {
    return this.items[0]!;
  }
  push(tri: number): void {
    const { items, keys } = this;
    let i = items.push(tri) - 1;
    while (i > 0) {
      const parent = (i - 1) >> 1;
      if (keys[items[parent]!]! >= keys[tri]!) break;
      items[i] = items[parent]!;
      i = parent;
    }
    items[i] = tri;
  }
  pop(): number {
    const { items, keys } = this;
    const top = items[0]!;
    const last = items.pop()!;
    if (items.length === 0) return top;
    let i = 0;
    for (;;) {
      const l = 2 * i + 1;
      if (l >= items.length) break;
      const c = l + 1 < items.length && keys[items[l + 1]!]! > keys[items[l]!]! ? l + 1 : l;
      if (keys[items[c]!]! <= keys[last]!) break;
      items[i] = items[c]!;
      i = c;
    }
    items[i] = last;
    return top;
  }
}
