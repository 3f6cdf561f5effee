/**
 * Tensor-product Bezier patches of degree m×n (bicubic, 3×3, is the common case).
 *
 * Layout of the control net (the teaset's "row by row" order):
 *   control point P[i][j], i = 0..m along s, j = 0..n along t, is stored at
 *   points[(j * (m + 1) + i) * 3 + 0..2].
 * A stored row (fixed j, contiguous) is an s-curve; a column (fixed i) is a t-curve. For a bicubic
 * patch the 16 teaset indices k = 0..15 map to i = k % 4 (runs along s) and j = floor(k / 4)
 * (runs along t): the teaset's four rows are the lecture's four s-curves.
 *
 * The front of the surface is the side ∂x/∂s × ∂x/∂t points to (the lecture's convention). With this
 * layout the teapot's normals point out of the pot.
 *
 * One primitive, de Casteljau, gives points and derivatives; no per-call allocation (module-scope
 * scratch, gl-matrix-style `out` parameters).
 */
import { TessInputError } from '../core/errors.ts';

/** Highest degree in s or t a patch may have: keeps scratch buffers small and fixed. */
export const MAX_PATCH_DEGREE = 15;

export interface BezierPatch {
  /** Degree along s (m): the net has m + 1 points along s. */
  readonly degreeS: number;
  /** Degree along t (n): the net has n + 1 points along t. */
  readonly degreeT: number;
  /** (m+1)(n+1) points, P[i][j] at (j*(m+1)+i)*3. See the module comment. */
  readonly points: Float64Array;
}

/** Validates and builds a patch; `points` is copied. */
export function createPatch(degreeS: number, degreeT: number, points: ArrayLike<number>): BezierPatch {
  for (const [name, d] of [
    ['degree in s', degreeS],
    ['degree in t', degreeT],
  ] as const) {
    if (!(Number.isInteger(d) && d >= 1 && d <= MAX_PATCH_DEGREE)) {
      throw new TessInputError(`patch ${name} must be a whole number from 1 to ${MAX_PATCH_DEGREE}, got ${String(d)}`);
    }
  }
  const expected = (degreeS + 1) * (degreeT + 1) * 3;
  if (points.length !== expected) {
    throw new TessInputError(
      `a ${degreeS}×${degreeT} patch needs ${expected / 3} control points (${expected} numbers), got ${points.length} numbers`,
    );
  }
  const copy = Float64Array.from(points);
  for (let k = 0; k < copy.length; k++) {
    if (!Number.isFinite(copy[k])) {
      throw new TessInputError(`control point ${Math.floor(k / 3)} has a non-finite coordinate (${String(copy[k])})`);
    }
  }
  return { degreeS, degreeT, points: copy };
}

/** A bicubic patch from 16 points [x, y, z], teaset order (index k → i = k&3 along s, j = k>>2 along t). */
export function bicubicPatch(points: ReadonlyArray<readonly [number, number, number]>): BezierPatch {
  if (points.length !== 16) throw new TessInputError(`a bicubic patch needs 16 control points, got ${points.length}`);
  return createPatch(3, 3, points.flat());
}

/** Offset of P[i][j] (x coordinate) in patch.points. */
export function controlPointOffset(patch: BezierPatch, i: number, j: number): number {
  return (j * (patch.degreeS + 1) + i) * 3;
}

// ---------------------------------------------------------------------------------------------
// de Casteljau on a strip of 3-vectors

const work = new Float64Array((MAX_PATCH_DEGREE + 1) * 3);
const curveQ = new Float64Array((MAX_PATCH_DEGREE + 1) * 3);
const curveDQ = new Float64Array((MAX_PATCH_DEGREE + 1) * 3);

/**
 * de Casteljau on `count` points already copied into `buf` (destroyed). Writes the point into
 * out[outOff..+2] and, when `dOut` is given, the first derivative d/du into dOut[dOff..+2]
 * (degree · (b1 − b0) from the last level, the standard identity).
 * Lerps as a + u(b − a), so a collapsed strip (all points equal) returns exactly that point.
 */
function deCasteljau(
  buf: Float64Array,
  count: number,
  u: number,
  out: Float64Array,
  outOff: number,
  dOut?: Float64Array,
  dOff = 0,
): void {
  const degree = count - 1;
  if (degree === 0) {
    out[outOff] = buf[0]!;
    out[outOff + 1] = buf[1]!;
    out[outOff + 2] = buf[2]!;
    if (dOut) dOut[dOff] = dOut[dOff + 1] = dOut[dOff + 2] = 0;
    return;
  }
  for (let level = degree; level > 1; level--) {
    for (let k = 0; k < level; k++) {
      const a = k * 3;
      buf[a] = buf[a]! + u * (buf[a + 3]! - buf[a]!);
      buf[a + 1] = buf[a + 1]! + u * (buf[a + 4]! - buf[a + 1]!);
      buf[a + 2] = buf[a + 2]! + u * (buf[a + 5]! - buf[a + 2]!);
    }
  }
  const dx = buf[3]! - buf[0]!;
  const dy = buf[4]! - buf[1]!;
  const dz = buf[5]! - buf[2]!;
  out[outOff] = buf[0]! + u * dx;
  out[outOff + 1] = buf[1]! + u * dy;
  out[outOff + 2] = buf[2]! + u * dz;
  if (dOut) {
    dOut[dOff] = degree * dx;
    dOut[dOff + 1] = degree * dy;
    dOut[dOff + 2] = degree * dz;
  }
}

/** Copies the s-curve P[0..m][j] (stored row j, contiguous) into `work`. */
function loadSCurve(patch: BezierPatch, j: number): void {
  const p = patch.points;
  const count = (patch.degreeS + 1) * 3;
  const base = j * count;
  for (let k = 0; k < count; k++) work[k] = p[base + k]!;
}

/** Copies the t-curve P[i][0..n] (stored column i) into `work`. */
function loadTCurve(patch: BezierPatch, i: number): void {
  const p = patch.points;
  const stride = (patch.degreeS + 1) * 3;
  for (let j = 0, src = i * 3; j <= patch.degreeT; j++, src += stride) {
    work[j * 3] = p[src]!;
    work[j * 3 + 1] = p[src + 1]!;
    work[j * 3 + 2] = p[src + 2]!;
  }
}

function loadStrip(src: Float64Array, count: number): void {
  for (let k = 0; k < count * 3; k++) work[k] = src[k]!;
}

/**
 * The surface point x(s, t), computed as the lecture does: solve each of the n+1 s-curves
 * (stored rows) at s, then evaluate the t-curve through those points at t. Returns `out`.
 */
export function evaluatePatch(patch: BezierPatch, s: number, t: number, out: Float64Array): Float64Array {
  const { degreeS: m, degreeT: n } = patch;
  if (m === 3 && n === 3) return evaluateBicubic(patch.points, s, t, out);
  for (let j = 0; j <= n; j++) {
    loadSCurve(patch, j);
    deCasteljau(work, m + 1, s, curveQ, j * 3);
  }
  loadStrip(curveQ, n + 1);
  deCasteljau(work, n + 1, t, out, 0);
  return out;
}

/** The same point in the other order: the m+1 t-curves (stored columns) at t, then the s-curve at s. */
export function evaluatePatchTThenS(patch: BezierPatch, s: number, t: number, out: Float64Array): Float64Array {
  const { degreeS: m, degreeT: n } = patch;
  for (let i = 0; i <= m; i++) {
    loadTCurve(patch, i);
    deCasteljau(work, n + 1, t, curveQ, i * 3);
  }
  loadStrip(curveQ, m + 1);
  deCasteljau(work, m + 1, s, out, 0);
  return out;
}

/** Point and derivatives at one (s, t); each field is a 3-vector the caller owns. */
export interface PatchDerivatives {
  point: Float64Array;
  /** ∂x/∂s */
  ds: Float64Array;
  /** ∂x/∂t */
  dt: Float64Array;
  /** ∂²x/∂s∂t (the twist), used for the pole fallback */
  dst: Float64Array;
}

export function createPatchDerivatives(): PatchDerivatives {
  return { point: new Float64Array(3), ds: new Float64Array(3), dt: new Float64Array(3), dst: new Float64Array(3) };
}

/**
 * Point, ∂x/∂s, ∂x/∂t and ∂²x/∂s∂t at (s, t). The s-curves give Q_j(s) and Q'_j(s); the t-curve
 * through Q gives the point and ∂/∂t, the t-curve through Q' gives ∂/∂s and the mixed derivative.
 */
export function evaluatePatchDerivatives(
  patch: BezierPatch,
  s: number,
  t: number,
  out: PatchDerivatives,
): PatchDerivatives {
  const { degreeS: m, degreeT: n } = patch;
  if (m === 3 && n === 3) return evaluateBicubicDerivatives(patch.points, s, t, out);
  for (let j = 0; j <= n; j++) {
    loadSCurve(patch, j);
    deCasteljau(work, m + 1, s, curveQ, j * 3, curveDQ, j * 3);
  }
  loadStrip(curveQ, n + 1);
  deCasteljau(work, n + 1, t, out.point, 0, out.dt, 0);
  loadStrip(curveDQ, n + 1);
  deCasteljau(work, n + 1, t, out.ds, 0, out.dst, 0);
  return out;
}

/** Diagonal of the axis-aligned box of the control net (a length scale for relative thresholds). */
export function patchExtent(patch: BezierPatch): number {
  const p = patch.points;
  let x0 = Infinity,
    y0 = Infinity,
    z0 = Infinity,
    x1 = -Infinity,
    y1 = -Infinity,
    z1 = -Infinity;
  for (let k = 0; k < p.length; k += 3) {
    x0 = Math.min(x0, p[k]!);
    x1 = Math.max(x1, p[k]!);
    y0 = Math.min(y0, p[k + 1]!);
    y1 = Math.max(y1, p[k + 1]!);
    z0 = Math.min(z0, p[k + 2]!);
    z1 = Math.max(z1, p[k + 2]!);
  }
  return Math.hypot(x1 - x0, y1 - y0, z1 - z0);
}

const normalScratch = createPatchDerivatives();

/** Writes a × b normalised into out; returns the length before normalising (0 → out untouched). */
function crossNormalised(
  ax: number,
  ay: number,
  az: number,
  bx: number,
  by: number,
  bz: number,
  out: Float64Array,
  sign: number,
): number {
  const nx = ay * bz - az * by;
  const ny = az * bx - ax * bz;
  const nz = ax * by - ay * bx;
  const len = Math.hypot(nx, ny, nz);
  if (len > 0 && Number.isFinite(len)) {
    const k = sign / len;
    out[0] = nx * k;
    out[1] = ny * k;
    out[2] = nz * k;
  }
  return len;
}

/**
 * Unit normal n = (∂x/∂s × ∂x/∂t) / |…| at (s, t). Never NaN, never zero length.
 *
 * Poles (an edge of the net collapsed to one point, as on the teapot lid top and bottom) make one
 * tangent vanish along that edge. Fallbacks, in order:
 *  1. If ∂x/∂t vanished at the edge s = s*, then near it ∂x/∂t ≈ (s − s*)·∂²x/∂s∂t, so the limit of
 *     the normal is ±(∂x/∂s × ∂²x/∂s∂t), sign + at s* = 0 and − at s* = 1 (symmetric for ∂x/∂s).
 *  2. The limit along the way into the patch: the normal at points moved towards the centre.
 *  3. A fully degenerate net (a point or a line): +z, so callers still get a unit vector.
 * `extent` (optional) is the net's size; pass patchExtent(patch) when calling in a loop.
 */
export function patchNormal(
  patch: BezierPatch,
  s: number,
  t: number,
  out: Float64Array,
  extent?: number,
): Float64Array {
  patchNormalMethod(patch, s, t, out, extent);
  return out;
}

/** Which way patchNormal found the normal (for the lesson on poles). */
export type NormalMethod = 'cross' | 'twist' | 'limit' | 'default';

/** patchNormal that also says which rule produced the normal: plain cross product or a fallback. */
export function patchNormalMethod(
  patch: BezierPatch,
  s: number,
  t: number,
  out: Float64Array,
  extent?: number,
): NormalMethod {
  const scale = extent ?? patchExtent(patch);
  // |ds × dt| below this is treated as a vanished tangent (scale² relative; exact poles give ~0).
  const tiny = 1e-10 * scale * scale;
  const d = evaluatePatchDerivatives(patch, s, t, normalScratch);
  const { ds, dt, dst } = d;
  if (crossNormalised(ds[0]!, ds[1]!, ds[2]!, dt[0]!, dt[1]!, dt[2]!, out, 1) > tiny) return 'cross';

  // 1. Replace the vanished tangent by the twist, pointing into the domain.
  const lenS = Math.hypot(ds[0]!, ds[1]!, ds[2]!);
  const lenT = Math.hypot(dt[0]!, dt[1]!, dt[2]!);
  if (lenT <= lenS) {
    const sign = s < 0.5 ? 1 : -1;
    if (crossNormalised(ds[0]!, ds[1]!, ds[2]!, dst[0]!, dst[1]!, dst[2]!, out, sign) > tiny) return 'twist';
  } else {
    const sign = t < 0.5 ? 1 : -1;
    if (crossNormalised(dst[0]!, dst[1]!, dst[2]!, dt[0]!, dt[1]!, dt[2]!, out, sign) > tiny) return 'twist';
  }

  // 2. Limit from inside: step towards the patch centre until the plain normal is defined.
  for (const f of [1e-6, 1e-4, 1e-2, 0.1, 0.5]) {
    const s2 = s + (0.5 - s) * f;
    const t2 = t + (0.5 - t) * f;
    evaluatePatchDerivatives(patch, s2, t2, normalScratch);
    if (crossNormalised(ds[0]!, ds[1]!, ds[2]!, dt[0]!, dt[1]!, dt[2]!, out, 1) > tiny * f * f) return 'limit';
  }

  // 3. Nothing to go on.
  out[0] = 0;
  out[1] = 0;
  out[2] = 1;
  return 'default';
}

/**
 * The lecture's evaluation, step by step (for the animated lesson): the n+1 points Q_j where the
 * s-curves (stored rows) meet s, written into out (3 numbers each). evaluatePatch then evaluates
 * the t-curve through them at t. Returns out.
 */
export function sCurvePointsAt(patch: BezierPatch, s: number, out: Float64Array): Float64Array {
  const { degreeS: m, degreeT: n } = patch;
  for (let j = 0; j <= n; j++) {
    loadSCurve(patch, j);
    deCasteljau(work, m + 1, s, out, j * 3);
  }
  return out;
}

/** The other order: the m+1 points where the t-curves (stored columns) meet t. Returns out. */
export function tCurvePointsAt(patch: BezierPatch, t: number, out: Float64Array): Float64Array {
  const { degreeS: m, degreeT: n } = patch;
  for (let i = 0; i <= m; i++) {
    loadTCurve(patch, i);
    deCasteljau(work, n + 1, t, out, i * 3);
  }
  return out;
}

/**
 * The control points of the sub-patch over [s0,s1]×[t0,t1] (same degrees), written into `out`
 * ((m+1)(n+1)·3 numbers). Blossoming by two de Casteljau splits per direction; used by the
 * certified bound and by projected-size estimates.
 */
export function subPatchControlPoints(
  patch: BezierPatch,
  s0: number,
  s1: number,
  t0: number,
  t1: number,
  out: Float64Array,
): Float64Array {
  const { degreeS: m, degreeT: n } = patch;
  const src = patch.points;
  const stride = (m + 1) * 3;
  // Along s for every stored row j, then along t for every column i.
  for (let j = 0; j <= n; j++) {
    const base = j * stride;
    for (let k = 0; k < stride; k++) work[k] = src[base + k]!;
    restrictStrip(m, s0, s1);
    for (let k = 0; k < stride; k++) out[base + k] = work[k]!;
  }
  for (let i = 0; i <= m; i++) {
    for (let j = 0; j <= n; j++) {
      const o = j * stride + i * 3;
      work[j * 3] = out[o]!;
      work[j * 3 + 1] = out[o + 1]!;
      work[j * 3 + 2] = out[o + 2]!;
    }
    restrictStrip(n, t0, t1);
    for (let j = 0; j <= n; j++) {
      const o = j * stride + i * 3;
      out[o] = work[j * 3]!;
      out[o + 1] = work[j * 3 + 1]!;
      out[o + 2] = work[j * 3 + 2]!;
    }
  }
  return out;
}

const stripTmp = new Float64Array((MAX_PATCH_DEGREE + 1) * 3);

/** Replaces the curve in `work` (degree d) by its piece over [u0, u1]. */
function restrictStrip(d: number, u0: number, u1: number): void {
  if (u0 === 0 && u1 === 1) return;
  // Right part from u0 (the curve on [u0, 1]), then its left part up to the image of u1.
  if (u0 !== 0) rightPolygon(d, u0);
  // Now work holds the curve over [u0, 1]; take its left part up to (u1 − u0)/(1 − u0).
  const v = u0 === 0 ? u1 : (u1 - u0) / (1 - u0);
  if (v !== 1) leftPolygon(d, v);
}

/** work ← right sub-polygon after splitting at u (the curve on [u, 1]). */
function rightPolygon(d: number, u: number): void {
  // In-place de Casteljau: after pass r, stripTmp[k] (k ≤ d − r) holds b_k^r, and the right
  // polygon is R_k = b_k^{d−k}: the last entry of each pass.
  for (let k = 0; k <= d * 3 + 2; k++) stripTmp[k] = work[k]!;
  const right = curveDQ; // scratch, not used concurrently
  for (let c = 0; c < 3; c++) right[d * 3 + c] = stripTmp[d * 3 + c]!;
  for (let r = 1; r <= d; r++) {
    for (let k = 0; k <= d - r; k++) {
      const a = k * 3;
      for (let c = 0; c < 3; c++) stripTmp[a + c] = stripTmp[a + c]! + u * (stripTmp[a + 3 + c]! - stripTmp[a + c]!);
    }
    const last = (d - r) * 3;
    for (let c = 0; c < 3; c++) right[(d - r) * 3 + c] = stripTmp[last + c]!;
  }
  for (let k = 0; k <= d * 3 + 2; k++) work[k] = right[k]!;
}

/** work ← left sub-polygon after splitting at u (the curve on [0, u]). */
function leftPolygon(d: number, u: number): void {
  for (let k = 0; k <= d * 3 + 2; k++) stripTmp[k] = work[k]!;
  const left = curveDQ;
  for (let c = 0; c < 3; c++) left[c] = stripTmp[c]!;
  for (let r = 1; r <= d; r++) {
    for (let k = 0; k <= d - r; k++) {
      const a = k * 3;
      for (let c = 0; c < 3; c++) stripTmp[a + c] = stripTmp[a + c]! + u * (stripTmp[a + 3 + c]! - stripTmp[a + c]!);
    }
    for (let c = 0; c < 3; c++) left[r * 3 + c] = stripTmp[c]!;
  }
  for (let k = 0; k <= d * 3 + 2; k++) work[k] = left[k]!;
}

const pointNormalScratch = createPatchDerivatives();

/**
 * Point and unit normal at (s, t) from one derivative evaluation (the mesher's per-vertex call);
 * the same normal as patchNormal, whose fallbacks run only where the tangents' cross product vanishes.
 */
export function evaluatePatchPointAndNormal(
  patch: BezierPatch,
  s: number,
  t: number,
  outPoint: Float64Array,
  outNormal: Float64Array,
  extent: number,
): void {
  const d = evaluatePatchDerivatives(patch, s, t, pointNormalScratch);
  outPoint[0] = d.point[0]!;
  outPoint[1] = d.point[1]!;
  outPoint[2] = d.point[2]!;
  const tiny = 1e-10 * extent * extent;
  const { ds, dt } = d;
  if (crossNormalised(ds[0]!, ds[1]!, ds[2]!, dt[0]!, dt[1]!, dt[2]!, outNormal, 1) > tiny) return;
  patchNormal(patch, s, t, outNormal, extent);
}

/**
 * Bicubic fast path of evaluatePatch, in the same order: each of the four s-curves (stored rows)
 * is solved at s with the cubic Bernstein weights, then the t-curve through the four points at t.
 */
function evaluateBicubic(P: Float64Array, s: number, t: number, out: Float64Array): Float64Array {
  const a = 1 - s,
    b = 1 - t;
  const s0 = a * a * a,
    s1 = 3 * s * a * a,
    s2 = 3 * s * s * a,
    s3 = s * s * s;
  const t0 = b * b * b,
    t1 = 3 * t * b * b,
    t2 = 3 * t * t * b,
    t3 = t * t * t;
  for (let c = 0; c < 3; c++) {
    const q0 = s0 * P[c]! + s1 * P[3 + c]! + s2 * P[6 + c]! + s3 * P[9 + c]!;
    const q1 = s0 * P[12 + c]! + s1 * P[15 + c]! + s2 * P[18 + c]! + s3 * P[21 + c]!;
    const q2 = s0 * P[24 + c]! + s1 * P[27 + c]! + s2 * P[30 + c]! + s3 * P[33 + c]!;
    const q3 = s0 * P[36 + c]! + s1 * P[39 + c]! + s2 * P[42 + c]! + s3 * P[45 + c]!;
    out[c] = t0 * q0 + t1 * q1 + t2 * q2 + t3 * q3;
  }
  return out;
}

/** Bicubic fast path of evaluatePatchDerivatives (Bernstein weights and their derivatives). */
function evaluateBicubicDerivatives(P: Float64Array, s: number, t: number, out: PatchDerivatives): PatchDerivatives {
  const a = 1 - s,
    b = 1 - t;
  const s0 = a * a * a,
    s1 = 3 * s * a * a,
    s2 = 3 * s * s * a,
    s3 = s * s * s;
  const t0 = b * b * b,
    t1 = 3 * t * b * b,
    t2 = 3 * t * t * b,
    t3 = t * t * t;
  // d/du of the cubic Bernstein basis: 3(B²_{i−1} − B²_i)
  const e0 = -3 * a * a,
    e1 = 3 * a * a - 6 * s * a,
    e2 = 6 * s * a - 3 * s * s,
    e3 = 3 * s * s;
  const f0 = -3 * b * b,
    f1 = 3 * b * b - 6 * t * b,
    f2 = 6 * t * b - 3 * t * t,
    f3 = 3 * t * t;
  const { point, ds, dt, dst } = out;
  for (let c = 0; c < 3; c++) {
    const r0 = 0,
      r1 = 12,
      r2 = 24,
      r3 = 36;
    const q0 = s0 * P[r0 + c]! + s1 * P[r0 + 3 + c]! + s2 * P[r0 + 6 + c]! + s3 * P[r0 + 9 + c]!;
    const q1 = s0 * P[r1 + c]! + s1 * P[r1 + 3 + c]! + s2 * P[r1 + 6 + c]! + s3 * P[r1 + 9 + c]!;
    const q2 = s0 * P[r2 + c]! + s1 * P[r2 + 3 + c]! + s2 * P[r2 + 6 + c]! + s3 * P[r2 + 9 + c]!;
    const q3 = s0 * P[r3 + c]! + s1 * P[r3 + 3 + c]! + s2 * P[r3 + 6 + c]! + s3 * P[r3 + 9 + c]!;
    const g0 = e0 * P[r0 + c]! + e1 * P[r0 + 3 + c]! + e2 * P[r0 + 6 + c]! + e3 * P[r0 + 9 + c]!;
    const g1 = e0 * P[r1 + c]! + e1 * P[r1 + 3 + c]! + e2 * P[r1 + 6 + c]! + e3 * P[r1 + 9 + c]!;
    const g2 = e0 * P[r2 + c]! + e1 * P[r2 + 3 + c]! + e2 * P[r2 + 6 + c]! + e3 * P[r2 + 9 + c]!;
    const g3 = e0 * P[r3 + c]! + e1 * P[r3 + 3 + c]! + e2 * P[r3 + 6 + c]! + e3 * P[r3 + 9 + c]!;
    point[c] = t0 * q0 + t1 * q1 + t2 * q2 + t3 * q3;
    dt[c] = f0 * q0 + f1 * q1 + f2 * q2 + f3 * q3;
    ds[c] = t0 * g0 + t1 * g1 + t2 * g2 + t3 * g3;
    dst[c] = f0 * g0 + f1 * g1 + f2 * g2 + f3 * g3;
  }
  return out;
}

/**
 * The distance from `point` to the nearest of the patch's points on an (n + 1) × (n + 1) grid of
 * (s, t), with the (s, t) where it is found. An upper bound on the true distance, exact at the
 * grid's corners and edges' grid points: enough to show that a corner control point lies on its
 * patch (0) while an inner one does not.
 */
export function sampledDistanceToPatch(
  patch: BezierPatch,
  point: ArrayLike<number>,
  n = 64,
): { distance: number; s: number; t: number } {
  const samples = Math.max(1, Math.min(1024, Math.floor(n)));
  const p = new Float64Array(3);
  let best = { distance: Infinity, s: 0, t: 0 };
  for (let j = 0; j <= samples; j++) {
    for (let i = 0; i <= samples; i++) {
      const s = i / samples;
      const t = j / samples;
      evaluatePatch(patch, s, t, p);
      const d = Math.hypot(p[0]! - point[0]!, p[1]! - point[1]!, p[2]! - point[2]!);
      if (d < best.distance) best = { distance: d, s, t };
    }
  }
  return best;
}
