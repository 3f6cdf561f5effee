/**
 * Displacement mapping: a base surface P(s, t) pushed along its normal (and optionally along its
 * tangents) by a height field h(s, t) ∈ [0, 1], with normals recomputed from the displaced surface.
 *
 *     D(s, t) = P + (h − c)·W,        W = A·N + a_s·∂P/∂s + a_t·∂P/∂t
 *
 * A is the amplitude along the unit normal N (world units per unit of height), c the height that
 * means "no displacement" (default 0), and a_s, a_t shift the point along the tangents by a_s·(h − c)
 * in s (to first order: a move within the surface by that much parameter), the lecture's
 * "horizontal displacement in the s/t tangent directions".
 *
 * Recomputed normal (product rule on D):
 *     ∂D/∂s = ∂P/∂s + ∂h/∂s·W + (h − c)·∂W/∂s,    ∂W/∂s = A·∂N/∂s + a_s·∂²P/∂s² + a_t·∂²P/∂s∂t
 *     ∂D/∂t = ∂P/∂t + ∂h/∂t·W + (h − c)·∂W/∂t,    ∂W/∂t = A·∂N/∂t + a_s·∂²P/∂s∂t + a_t·∂²P/∂t²
 *     N' = (∂D/∂s × ∂D/∂t) / |…|
 * (for pure normal displacement this is the familiar ∂P'/∂s = ∂P/∂s + A(∂h/∂s·N + h·∂N/∂s)).
 * The normal's derivative comes from differentiating N = n/|n|, n = ∂P/∂s × ∂P/∂t:
 *     ∂n/∂s = ∂²P/∂s² × ∂P/∂t + ∂P/∂s × ∂²P/∂s∂t,    ∂N/∂s = (∂n/∂s − N·(N·∂n/∂s)) / |n|
 * (the Weingarten equations say the same through the fundamental forms). A base surface that
 * cannot give second derivatives gets them, and ∂N/∂s, ∂N/∂t, by differences of its own frames with
 * step FRAME_DIFFERENCE_STEP (central inside, second-order one-sided at the borders). Height
 * gradients are always analytic: differencing the displaced surface itself would smear the kinks of a
 * bilinear map.
 *
 * How the three subdivision rules use this surface, and how every mode displaces its mesh, is the
 * design note of displaced-tessellation.ts. The measurement against D is displaced-error.ts, the
 * output stage (displacing a finished mesh, welding its borders) displaced-mesh.ts.
 */
import { TessInputError } from '../core/errors.ts';
import type { HeightField } from './height-map.ts';

/** Parameter step of the frame differences (central error O(step²); rounding ≈ ε/step ≈ 1e-12). */
export const FRAME_DIFFERENCE_STEP = 1e-4;

/**
 * A base surface's local frame at one (s, t); every field is a 3-vector the caller owns.
 * `normal` is the base's unit normal with its own fallback at poles (bezier-patch's patchNormal).
 */
export interface SurfaceFrame {
  point: Float64Array;
  /** ∂P/∂s */
  ds: Float64Array;
  /** ∂P/∂t */
  dt: Float64Array;
  /** unit normal of the base */
  normal: Float64Array;
  /** ∂²P/∂s², ∂²P/∂s∂t, ∂²P/∂t²: valid when hasSecondDerivatives (or after differences fill them) */
  dss: Float64Array;
  dst: Float64Array;
  dtt: Float64Array;
  hasSecondDerivatives: boolean;
  /** ∂N/∂s, ∂N/∂t: filled by the displacement code */
  dnds: Float64Array;
  dndt: Float64Array;
}

export function createSurfaceFrame(): SurfaceFrame {
  const v = () => new Float64Array(3);
  return {
    point: v(),
    ds: v(),
    dt: v(),
    normal: v(),
    dss: v(),
    dst: v(),
    dtt: v(),
    hasSecondDerivatives: false,
    dnds: v(),
    dndt: v(),
  };
}

/**
 * Anything that can give its frame at (s, t) ∈ [0, 1]²: fill point, ds, dt and a unit normal; fill
 * dss, dst, dtt and set hasSecondDerivatives = true if it can (else set it false). Returns out.
 * A Bezier patch adapts with a few lines (displaced-patch.ts).
 */
export interface BaseSurface {
  frameAt(s: number, t: number, out: SurfaceFrame): SurfaceFrame;
  /**
   * Optional and cheaper: only point, ds, dt and the unit normal, equal to frameAt's (all a
   * displaced point needs). Without it pointAt uses frameAt.
   */
  pointFrameAt?(s: number, t: number, out: SurfaceFrame): SurfaceFrame;
  /**
   * Optional: certified bounds over [s0, s1] × [t0, t1] (BaseBoundsOverRect), for the sampled error
   * estimate. Spreads are exact-rectangle bounds only when `withSpreads` (else trivial ones).
   */
  boundsOver?(
    s0: number,
    s1: number,
    t0: number,
    t1: number,
    withSpreads: boolean,
    jacobian: Float64Array | null,
    out: BaseBoundsOverRect,
  ): BaseBoundsOverRect;
}

export interface DisplacementOptions {
  /** Displacement along the unit normal per unit height, in world units (negative pushes inwards). */
  amplitude: number;
  /** The height that means "not displaced" (0: heights only push out; 0.5: signed around the base). */
  offset?: number;
  /** Parameter shift along ∂P/∂s per unit height (default 0). */
  tangentS?: number;
  /** Parameter shift along ∂P/∂t per unit height (default 0). */
  tangentT?: number;
}

export interface ResolvedDisplacement {
  readonly amplitude: number;
  readonly offset: number;
  readonly tangentS: number;
  readonly tangentT: number;
}

/** Checks the options (all finite) and fills defaults. */
export function resolveDisplacementOptions(options: DisplacementOptions): ResolvedDisplacement {
  const pick = (name: string, v: number | undefined, fallback: number): number => {
    const x = v ?? fallback;
    if (!Number.isFinite(x)) throw new TessInputError(`displacement ${name} must be a finite number, got ${String(v)}`);
    return x;
  };
  return {
    amplitude: pick('amplitude', options.amplitude, NaN),
    offset: pick('offset', options.offset, 0),
    tangentS: pick('tangentS', options.tangentS, 0),
    tangentT: pick('tangentT', options.tangentT, 0),
  };
}

/** out = P + (h − c)·(A·N + a_s·∂P/∂s + a_t·∂P/∂t). Needs point, ds, dt, normal of the frame. */
export function displacedPoint(
  out: Float64Array,
  f: SurfaceFrame,
  height: number,
  d: ResolvedDisplacement,
): Float64Array {
  const k = height - d.offset;
  const { point: p, ds, dt, normal: n } = f;
  for (let c = 0; c < 3; c++) {
    out[c] = p[c]! + k * (d.amplitude * n[c]! + d.tangentS * ds[c]! + d.tangentT * dt[c]!);
  }
  return out;
}

/**
 * The recomputed unit normal N' = ∂D/∂s × ∂D/∂t normalised (formulas in the header), from a frame
 * with dnds, dndt (and dss, dst, dtt when tangent shifts are non-zero) and `hg` = (h, ∂h/∂s, ∂h/∂t).
 * If the displaced tangents are parallel or vanish, returns the base normal. Allocates nothing.
 */
export function displacedNormal(
  out: Float64Array,
  f: SurfaceFrame,
  hg: Float64Array,
  d: ResolvedDisplacement,
): Float64Array {
  const k = hg[0]! - d.offset;
  const hs = hg[1]!,
    ht = hg[2]!;
  const A = d.amplitude,
    as = d.tangentS,
    at = d.tangentT;
  const { ds, dt, normal: n, dss, dst, dtt, dnds, dndt } = f;
  let sx = 0,
    sy = 0,
    sz = 0,
    tx = 0,
    ty = 0,
    tz = 0;
  for (let c = 0; c < 3; c++) {
    const w = A * n[c]! + as * ds[c]! + at * dt[c]!;
    const ws = k === 0 ? 0 : A * dnds[c]! + as * dss[c]! + at * dst[c]!;
    const wt = k === 0 ? 0 : A * dndt[c]! + as * dst[c]! + at * dtt[c]!;
    const a = ds[c]! + hs * w + k * ws;
    const b = dt[c]! + ht * w + k * wt;
    if (c === 0) {
      sx = a;
      tx = b;
    } else if (c === 1) {
      sy = a;
      ty = b;
    } else {
      sz = a;
      tz = b;
    }
  }
  const nx = sy * tz - sz * ty,
    ny = sz * tx - sx * tz,
    nz = sx * ty - sy * tx;
  const len = Math.hypot(nx, ny, nz);
  const scale = Math.hypot(sx, sy, sz) * Math.hypot(tx, ty, tz);
  if (!(len > 1e-12 * scale && Number.isFinite(len))) {
    out[0] = n[0]!;
    out[1] = n[1]!;
    out[2] = n[2]!;
    return out;
  }
  out[0] = nx / len;
  out[1] = ny / len;
  out[2] = nz / len;
  return out;
}

/**
 * ∂N/∂s, ∂N/∂t from the frame's exact second derivatives:
 * ∂N/∂s = (∂n/∂s − N(N·∂n/∂s))/|n| with ∂n/∂s = P_ss × P_t + P_s × P_st (likewise t).
 * Returns false where |n| is too small for that to mean anything (poles): use differences there.
 */
export function normalDerivativesFromSecond(f: SurfaceFrame): boolean {
  const { ds: a, dt: b, dss, dst, dtt, normal: N } = f;
  const nx = a[1]! * b[2]! - a[2]! * b[1]!,
    ny = a[2]! * b[0]! - a[0]! * b[2]!,
    nz = a[0]! * b[1]! - a[1]! * b[0]!;
  const len = Math.hypot(nx, ny, nz);
  const scale = Math.hypot(a[0]!, a[1]!, a[2]!) * Math.hypot(b[0]!, b[1]!, b[2]!);
  if (!(len > 1e-8 * scale && len > 0)) return false;
  crossSumProject(dss, b, a, dst, N, len, f.dnds);
  crossSumProject(dst, b, a, dtt, N, len, f.dndt);
  return true;
}

/** out = (I − N Nᵀ)(p × b + a × q) / len. */
function crossSumProject(
  p: Float64Array,
  b: Float64Array,
  a: Float64Array,
  q: Float64Array,
  N: Float64Array,
  len: number,
  out: Float64Array,
): void {
  const x = p[1]! * b[2]! - p[2]! * b[1]! + a[1]! * q[2]! - a[2]! * q[1]!;
  const y = p[2]! * b[0]! - p[0]! * b[2]! + a[2]! * q[0]! - a[0]! * q[2]!;
  const z = p[0]! * b[1]! - p[1]! * b[0]! + a[0]! * q[1]! - a[1]! * q[0]!;
  const along = N[0]! * x + N[1]! * y + N[2]! * z;
  out[0] = (x - along * N[0]!) / len;
  out[1] = (y - along * N[1]!) / len;
  out[2] = (z - along * N[2]!) / len;
}

/**
 * Difference weights (w0, w1, w2) on the frames at (u, u1, u2) for d/du at u within [0, 1]:
 * central (u ± h) inside, (−3, 4, −1)/2h forward at the low border, (3, −4, 1)/2h backward at the high.
 * Writes [u1, u2, w0, w1, w2] into out.
 */
function stencil(u: number, h: number, out: Float64Array): void {
  if (u - h >= 0 && u + h <= 1) {
    out[0] = u - h;
    out[1] = u + h;
    out[2] = 0;
    out[3] = -1 / (2 * h);
    out[4] = 1 / (2 * h);
  } else if (u - h < 0) {
    out[0] = u + h;
    out[1] = u + 2 * h;
    out[2] = -3 / (2 * h);
    out[3] = 4 / (2 * h);
    out[4] = -1 / (2 * h);
  } else {
    out[0] = u - h;
    out[1] = u - 2 * h;
    out[2] = 3 / (2 * h);
    out[3] = -4 / (2 * h);
    out[4] = 1 / (2 * h);
  }
}

/** out = w0·a + w1·b + w2·c */
function combine(
  out: Float64Array,
  a: Float64Array,
  b: Float64Array,
  c: Float64Array,
  w0: number,
  w1: number,
  w2: number,
): void {
  for (let k = 0; k < 3; k++) out[k] = w0 * a[k]! + w1 * b[k]! + w2 * c[k]!;
}

/** A height field displacing a base surface; evaluates D and N' and bounds D's deviation over rectangles. */
export interface DisplacedSurface {
  readonly base: BaseSurface;
  readonly field: HeightField;
  readonly displacement: ResolvedDisplacement;
  /** D(s, t) into out. */
  pointAt(s: number, t: number, out: Float64Array): Float64Array;
  /** D(s, t) and the recomputed unit normal N'(s, t). Allocates nothing. */
  pointAndNormalAt(s: number, t: number, outPoint: Float64Array, outNormal: Float64Array): void;
  /**
   * An upper bound on how far the displacement can pull D away from any interpolation (convex
   * weights) of D's values at points of [s0, s1] × [t0, t1], beyond the base surface's own error
   * (see displacementBoundOver).
   */
  displacementBoundOver(s0: number, s1: number, t0: number, t1: number, base?: BaseSpreadOverRect): number;
  /**
   * An upper bound on |D(p) − D(q) − J(p − q)| for any p, q in [s0, s1] × [t0, t1] at most
   * `distance` apart in (s, t), J the `jacobian` (columns J_s, J_t; none: 0) (see variationBound);
   * Infinity when the base surface cannot bound itself (no boundsOver).
   */
  variationBoundOver(
    s0: number,
    s1: number,
    t0: number,
    t1: number,
    distance: number,
    jacobian?: Float64Array | null,
  ): number;
}

/**
 * What only the base surface can know about a rectangle (all are maxima over the rectangle; 0 for
 * a plane, which is the default). Needed for a certified bound on curved bases; tangent entries
 * matter only with tangent shifts.
 */
export interface BaseSpreadOverRect {
  /** max |N(p) − N(q)| (≤ 2). */
  normalSpread: number;
  /** max |∂P/∂s|, max |∂P/∂t| */
  maxTangentS: number;
  maxTangentT: number;
  /** max |∂P/∂s(p) − ∂P/∂s(q)|, same for t */
  tangentSSpread: number;
  tangentTSpread: number;
}

/** A BaseSpreadOverRect plus Lipschitz constants in (s, t) for the sampled error estimate. */
export interface BaseBoundsOverRect extends BaseSpreadOverRect {
  /** Of the unit normal (Infinity: none known). */
  normalLipschitz: number;
  /**
   * max ‖∇P − J‖ over the rectangle (spectral norm, ∇P = [∂P/∂s, ∂P/∂t]), J the jacobian passed to
   * boundsOver (its two columns [J_s, J_t] as 6 numbers), or max ‖∇P‖ without one.
   */
  tangentOffset: number;
}

export const FLAT_BASE_SPREAD: Readonly<BaseSpreadOverRect> = {
  normalSpread: 0,
  maxTangentS: 0,
  maxTangentT: 0,
  tangentSSpread: 0,
  tangentTSpread: 0,
};

/**
 * The displacement's share of the deviation bound over a rectangle, given its height range:
 * with V = (h − c)·W the displacement vector and L any convex combination of V at points q_i of R,
 *     |V(p) − L| ≤ max_i |V(p) − V(q_i)| ≤ (h_max − h_min)·max|W| + max|h − c|·max|W(p) − W(q)|,
 *     max|W| ≤ |A| + |a_s|·max|P_s| + |a_t|·max|P_t|,
 *     max|W(p) − W(q)| ≤ |A|·normalSpread + |a_s|·tangentSSpread + |a_t|·tangentTSpread.
 * The triangle (or stitched polygon) over R deviates from D by at most the base surface's deviation
 * bound plus this. For normal displacement of a plane it is |A|·(h_max − h_min).
 */
export function displacementBound(
  minHeight: number,
  maxHeight: number,
  d: ResolvedDisplacement,
  base: Readonly<BaseSpreadOverRect> = FLAT_BASE_SPREAD,
): number {
  const A = Math.abs(d.amplitude),
    as = Math.abs(d.tangentS),
    at = Math.abs(d.tangentT);
  const wMax = A + as * base.maxTangentS + at * base.maxTangentT;
  const wSpread = A * base.normalSpread + as * base.tangentSSpread + at * base.tangentTSpread;
  const far = Math.max(Math.abs(minHeight - d.offset), Math.abs(maxHeight - d.offset));
  return (maxHeight - minHeight) * wMax + far * wSpread;
}

/**
 * How far D − J·(s, t) can move between two points p, q of a rectangle R at most ρ apart in (s, t),
 * for a fixed 3×2 matrix J (the derivative of a triangle's linear interpolant; 0 for D alone), from
 * bounds over R. With k = h − c, D = P + k·W:
 *     D(p) − D(q) − J(p − q) = [P(p) − P(q) − J(p − q)] + [k(p) − k(q)]·W(p) + k(q)·[W(p) − W(q)]
 *     |P(p) − P(q) − J(p − q)| ≤ max‖∇P − J‖·ρ                   (mean value along the segment pq ⊂ R)
 *     |k(p) − k(q)| ≤ min(max|∇h|·ρ, h_max − h_min)              (slope, or the height range)
 *     |W(p)| ≤ |A| + |a_s|·max|P_s| + |a_t|·max|P_t|,   |k(q)| ≤ max|h − c|
 *     |W(p) − W(q)| ≤ |A|·min(Lip(N)·ρ, normalSpread) + |a_s|·tangentSSpread + |a_t|·tangentTSpread.
 * Every term but the spreads shrinks with ρ; the spreads only enter where a Lipschitz constant is
 * missing (a pole's normal, or tangent shifts), and shrink with R instead. `slope` is Infinity when
 * the field has no slopeOver.
 */
export function variationBound(
  distance: number,
  minHeight: number,
  maxHeight: number,
  slope: number,
  d: ResolvedDisplacement,
  base: Readonly<BaseBoundsOverRect>,
): number {
  const A = Math.abs(d.amplitude),
    as = Math.abs(d.tangentS),
    at = Math.abs(d.tangentT);
  const wMax = A + as * base.maxTangentS + at * base.maxTangentT;
  const far = Math.max(Math.abs(minHeight - d.offset), Math.abs(maxHeight - d.offset));
  const heightStep = stepWithin(slope, distance, maxHeight - minHeight);
  const normalStep = A === 0 ? 0 : stepWithin(base.normalLipschitz, distance, base.normalSpread);
  const wStep = A * normalStep + as * base.tangentSSpread + at * base.tangentTSpread;
  return base.tangentOffset * distance + heightStep * wMax + far * wStep;
}

/** min(lipschitz·distance, cap), and the cap alone where no Lipschitz constant is known. */
function stepWithin(lipschitz: number, distance: number, cap: number): number {
  return lipschitz < Infinity ? Math.min(lipschitz * distance, cap) : cap;
}

/** Base frames and scratch owned by one DisplacedSurface (so two surfaces never share scratch). */
interface Scratch {
  f: SurfaceFrame;
  f1: SurfaceFrame;
  f2: SurfaceFrame;
  hg: Float64Array;
  st: Float64Array;
  range: Float64Array;
  bounds: BaseBoundsOverRect;
}

/**
 * Fills f.dss/dst/dtt (if the base did not) and f.dnds/dndt by frame differences at (s, t) with
 * step `step` (see stencil). f must already hold the frame at (s, t).
 */
export function fillSecondOrderByDifferences(
  base: BaseSurface,
  s: number,
  t: number,
  f: SurfaceFrame,
  step: number,
  f1: SurfaceFrame,
  f2: SurfaceFrame,
  st: Float64Array,
): void {
  const exact = f.hasSecondDerivatives;
  // along s: P_ss ≈ Δ P_s, and ∂N/∂s ≈ Δ N; P_st from the s-differences of P_t
  stencil(s, step, st);
  let w0 = st[2]!,
    w1 = st[3]!,
    w2 = st[4]!;
  base.frameAt(st[0]!, t, f1);
  base.frameAt(st[1]!, t, f2);
  if (!exact) {
    combine(f.dss, f.ds, f1.ds, f2.ds, w0, w1, w2);
    combine(f.dst, f.dt, f1.dt, f2.dt, w0, w1, w2);
  }
  combine(f.dnds, f.normal, f1.normal, f2.normal, w0, w1, w2);
  stencil(t, step, st);
  w0 = st[2]!;
  w1 = st[3]!;
  w2 = st[4]!;
  base.frameAt(s, st[0]!, f1);
  base.frameAt(s, st[1]!, f2);
  if (!exact) combine(f.dtt, f.dt, f1.dt, f2.dt, w0, w1, w2);
  combine(f.dndt, f.normal, f1.normal, f2.normal, w0, w1, w2);
}

/**
 * A displaced surface over `base` by `field` (see the header). The returned object owns its scratch
 * memory; its methods allocate nothing.
 */
export function createDisplacedSurface(
  base: BaseSurface,
  field: HeightField,
  options: DisplacementOptions,
): DisplacedSurface {
  const d = resolveDisplacementOptions(options);
  const sc: Scratch = {
    f: createSurfaceFrame(),
    f1: createSurfaceFrame(),
    f2: createSurfaceFrame(),
    hg: new Float64Array(3),
    st: new Float64Array(5),
    range: new Float64Array(2),
    bounds: { ...FLAT_BASE_SPREAD, normalLipschitz: 0, tangentOffset: 0 },
  };
  const usesTangents = d.tangentS !== 0 || d.tangentT !== 0;
  return {
    base,
    field,
    displacement: d,
    pointAt(s, t, out) {
      if (base.pointFrameAt) base.pointFrameAt(s, t, sc.f);
      else base.frameAt(s, t, sc.f);
      return displacedPoint(out, sc.f, field.heightAt(s, t), d);
    },
    pointAndNormalAt(s, t, outPoint, outNormal) {
      const f = base.frameAt(s, t, sc.f);
      field.heightAndGradientAt(s, t, sc.hg);
      // Where h = c the curvature terms are multiplied by 0: skip the second-order work.
      if (sc.hg[0]! !== d.offset) {
        // Exact second derivatives give ∂N exactly, except at poles; the tangent terms need
        // dss/dst/dtt, which differences supply when the base has none.
        const exactN = f.hasSecondDerivatives && normalDerivativesFromSecond(f);
        if (!exactN || (usesTangents && !f.hasSecondDerivatives)) {
          fillSecondOrderByDifferences(base, s, t, f, FRAME_DIFFERENCE_STEP, sc.f1, sc.f2, sc.st);
        }
      }
      displacedPoint(outPoint, f, sc.hg[0]!, d);
      displacedNormal(outNormal, f, sc.hg, d);
    },
    displacementBoundOver(s0, s1, t0, t1, spread = FLAT_BASE_SPREAD) {
      field.heightRangeOver(s0, s1, t0, t1, sc.range);
      return displacementBound(sc.range[0]!, sc.range[1]!, d, spread);
    },
    variationBoundOver(s0, s1, t0, t1, distance, jacobian = null) {
      if (!base.boundsOver) return Infinity;
      field.heightRangeOver(s0, s1, t0, t1, sc.range);
      const slope = field.slopeOver ? field.slopeOver(s0, s1, t0, t1) : Infinity;
      const k = Math.max(Math.abs(sc.range[0]! - d.offset), Math.abs(sc.range[1]! - d.offset));
      let b = base.boundsOver(s0, s1, t0, t1, false, jacobian, sc.bounds);
      // The rectangle's own spreads cost a cross-product net: only where they enter (see variationBound).
      if (k > 0 && (usesTangents || (d.amplitude !== 0 && !(b.normalLipschitz < Infinity))))
        b = base.boundsOver(s0, s1, t0, t1, true, jacobian, sc.bounds);
      return variationBound(distance, sc.range[0]!, sc.range[1]!, slope, d, b);
    },
  };
}
