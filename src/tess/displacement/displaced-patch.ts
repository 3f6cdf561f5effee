/**
 * Bezier patches as base surfaces for displacement: the adapter between bezier-patch.ts and
 * displacement.ts. The frame (point, first and second derivatives) is the tensor-product Bernstein
 * sum x = Σ B_i^m(s) B_j^n(t) q_ij with the basis derivatives
 *     B_i^m' = m (B_{i−1}^{m−1} − B_i^{m−1}),   B_i^m'' = m(m−1) (B_{i−2}^{m−2} − 2B_{i−1}^{m−2} + B_i^{m−2}),
 * one pass over the net per (s, t), so the displaced normal's ∂N/∂s, ∂N/∂t are exact (no frame
 * differences). The normal is the plain cross product, or patchNormal's pole fallback.
 *
 * Also the certified base terms of the mipmap rule on a curved patch (baseSpreadOfSubPatch): how
 * much the normal and the tangents can vary over a sub-rectangle, from its control points.
 */
import {
  type BezierPatch,
  MAX_PATCH_DEGREE,
  patchExtent,
  patchNormal,
  subPatchControlPoints,
} from '../patches/bezier-patch.ts';
import {
  type BaseBoundsOverRect,
  type BaseSpreadOverRect,
  type BaseSurface,
  type DisplacedSurface,
  type DisplacementOptions,
  type SurfaceFrame,
  createDisplacedSurface,
} from './displaced-surface.ts';
import type { HeightField } from './height-map.ts';

const basisRow = new Float64Array(MAX_PATCH_DEGREE + 1);
const basisRow1 = new Float64Array(MAX_PATCH_DEGREE + 1);
const basisRow2 = new Float64Array(MAX_PATCH_DEGREE + 1);

/**
 * Bernstein basis of degree m at u with first and second derivatives, into b, d1, d2 (m+1 each;
 * d2 null: first derivatives only): the rows of degree m−2 and m−1 are kept on the way up the
 * triangle B^{k+1}_i = (1−u)B^k_i + u B^k_{i−1}.
 */
function bernsteinWithDerivatives(
  m: number,
  u: number,
  b: Float64Array,
  d1: Float64Array,
  d2: Float64Array | null,
): void {
  basisRow[0] = 1;
  for (let k = 0; k <= m; k++) {
    if (k > 0) {
      // Row of degree k from the row of degree k−1 (entry k−1 is the last one set).
      basisRow[k] = u * basisRow[k - 1]!;
      for (let i = k - 1; i >= 1; i--) basisRow[i] = (1 - u) * basisRow[i]! + u * basisRow[i - 1]!;
      basisRow[0] = (1 - u) * basisRow[0]!;
    }
    if (k === m - 2) for (let i = 0; i <= k; i++) basisRow2[i] = basisRow[i]!;
    if (k === m - 1) for (let i = 0; i <= k; i++) basisRow1[i] = basisRow[i]!;
  }
  // Entries beyond a row's degree are read as 0 below (never from the arrays).
  for (let i = 0; i <= m; i++) {
    b[i] = basisRow[i]!;
    const a1 = i >= 1 ? basisRow1[i - 1]! : 0;
    d1[i] = m * (a1 - (i <= m - 1 ? basisRow1[i]! : 0));
    if (!d2) continue;
    if (m >= 2) {
      const c2 = i >= 2 ? basisRow2[i - 2]! : 0;
      const c1 = i >= 1 && i - 1 <= m - 2 ? basisRow2[i - 1]! : 0;
      const c0 = i <= m - 2 ? basisRow2[i]! : 0;
      d2[i] = m * (m - 1) * (c2 - 2 * c1 + c0);
    } else {
      d2[i] = 0;
    }
  }
}

/**
 * The patch as a BaseSurface with exact second derivatives (hasSecondDerivatives = true), and a
 * first-order frame for pointAt (half the sums: measuring samples D millions of times).
 */
export function baseSurfaceFromPatch(patch: BezierPatch): BaseSurface {
  const { degreeS: m, degreeT: n, points: q } = patch;
  const extent = patchExtent(patch);
  // Same threshold as patchNormal: |∂s × ∂t| below 1e-10·extent² is a vanished tangent.
  const tiny = 1e-10 * extent * extent;
  const bs = new Float64Array(m + 1),
    ds1 = new Float64Array(m + 1),
    ds2 = new Float64Array(m + 1);
  const bt = new Float64Array(n + 1),
    dt1 = new Float64Array(n + 1),
    dt2 = new Float64Array(n + 1);
  return {
    boundsOver: patchBoundsOver(patch, tiny),
    frameAt(s, t, out) {
      bernsteinWithDerivatives(m, s, bs, ds1, ds2);
      bernsteinWithDerivatives(n, t, bt, dt1, dt2);
      const { point, ds, dt, dss, dst, dtt } = out;
      for (let c = 0; c < 3; c++) {
        // One coordinate at a time in scalar accumulators: 6 sums over the (m+1)(n+1) net.
        let p = 0,
          ps = 0,
          pt = 0,
          pss = 0,
          pst = 0,
          ptt = 0;
        for (let j = 0; j <= n; j++) {
          const b = bt[j]!,
            b1 = dt1[j]!,
            b2 = dt2[j]!;
          // The s-curve of row j and its first two s-derivatives, then weighted by the t-basis.
          let r = 0,
            r1 = 0,
            r2 = 0;
          for (let i = 0; i <= m; i++) {
            const x = q[(j * (m + 1) + i) * 3 + c]!;
            r += bs[i]! * x;
            r1 += ds1[i]! * x;
            r2 += ds2[i]! * x;
          }
          p += b * r;
          ps += b * r1;
          pss += b * r2;
          pt += b1 * r;
          pst += b1 * r1;
          ptt += b2 * r;
        }
        point[c] = p;
        ds[c] = ps;
        dt[c] = pt;
        dss[c] = pss;
        dst[c] = pst;
        dtt[c] = ptt;
      }
      out.hasSecondDerivatives = true;
      unitNormal(s, t, out);
      return out;
    },
    pointFrameAt(s, t, out) {
      bernsteinWithDerivatives(m, s, bs, ds1, null);
      bernsteinWithDerivatives(n, t, bt, dt1, null);
      const { point, ds, dt } = out;
      for (let c = 0; c < 3; c++) {
        // The same sums in the same order as frameAt's, so point and normal are bit-identical.
        let p = 0,
          ps = 0,
          pt = 0;
        for (let j = 0; j <= n; j++) {
          const b = bt[j]!,
            b1 = dt1[j]!;
          let r = 0,
            r1 = 0;
          for (let i = 0; i <= m; i++) {
            const x = q[(j * (m + 1) + i) * 3 + c]!;
            r += bs[i]! * x;
            r1 += ds1[i]! * x;
          }
          p += b * r;
          ps += b * r1;
          pt += b1 * r;
        }
        point[c] = p;
        ds[c] = ps;
        dt[c] = pt;
      }
      out.hasSecondDerivatives = false;
      unitNormal(s, t, out);
      return out;
    },
  };

  /** The plain cross product, or patchNormal's pole fallback where a tangent vanishes. */
  function unitNormal(s: number, t: number, out: SurfaceFrame): void {
    const { ds, dt } = out;
    const nx = ds[1]! * dt[2]! - ds[2]! * dt[1]!,
      ny = ds[2]! * dt[0]! - ds[0]! * dt[2]!,
      nz = ds[0]! * dt[1]! - ds[1]! * dt[0]!;
    const len = Math.hypot(nx, ny, nz);
    if (len > tiny && Number.isFinite(len)) {
      out.normal[0] = nx / len;
      out.normal[1] = ny / len;
      out.normal[2] = nz / len;
    } else {
      patchNormal(patch, s, t, out.normal, extent);
    }
  }
}

/** One displaced surface per patch, in model order (index them by a mesh's patchIds). */
export function displacedPatches(
  patches: readonly BezierPatch[],
  field: HeightField,
  options: DisplacementOptions,
): DisplacedSurface[] {
  return patches.map((p) => createDisplacedSurface(baseSurfaceFromPatch(p), field, options));
}

// ---------------------------------------------------------------------------------------------
// Certified spreads over a sub-patch.

const MAX_HODOGRAPH = MAX_PATCH_DEGREE * (MAX_PATCH_DEGREE + 1) * 3;
const hodoS = new Float64Array(MAX_HODOGRAPH);
const hodoT = new Float64Array(MAX_HODOGRAPH);
const crossNet = new Float64Array(4 * MAX_PATCH_DEGREE * MAX_PATCH_DEGREE * 3);
/** The unit axis of the last crossNet (zero when it had no non-zero vector). */
const crossAxis = new Float64Array(3);
const binomialRows: Float64Array[] = [];
for (let k = 0; k <= 2 * MAX_PATCH_DEGREE; k++) {
  const row = new Float64Array(k + 1);
  row[0] = 1;
  for (let r = 1; r <= k; r++) row[r] = (row[r - 1]! * (k - r + 1)) / r;
  binomialRows.push(row);
}
function binomial(k: number, r: number): number {
  return binomialRows[k]![r]!;
}

/** Largest |a − b| over pairs of the first `count` vectors of `net` (≥ the diameter of its hull). */
function netDiameter(net: Float64Array, count: number): number {
  let d2 = 0;
  for (let a = 0; a < count; a++) {
    for (let b = a + 1; b < count; b++) {
      const x = net[a * 3]! - net[b * 3]!,
        y = net[a * 3 + 1]! - net[b * 3 + 1]!,
        z = net[a * 3 + 2]! - net[b * 3 + 2]!;
      d2 = Math.max(d2, x * x + y * y + z * z);
    }
  }
  return Math.sqrt(d2);
}

function netMaxLength(net: Float64Array, count: number): number {
  let l2 = 0;
  for (let a = 0; a < count; a++) l2 = Math.max(l2, net[a * 3]! ** 2 + net[a * 3 + 1]! ** 2 + net[a * 3 + 2]! ** 2);
  return Math.sqrt(l2);
}

/**
 * Certified BaseSpreadOverRect of a sub-patch (control points q of degree m×n over a rectangle of
 * size spanS × spanT in the patch's own (s, t), from subPatchControlPoints), for
 * DisplacedSurface.displacementBoundOver:
 *  - tangents: ∂P/∂s over the rectangle is the Bezier patch of the hodograph net
 *    m·(q_{i+1,j} − q_{i,j}) / spanS (degree m−1 × n), so it lies in that net's convex hull: its
 *    longest vector bounds |∂P/∂s| and its diameter bounds the spread (same for t);
 *  - normal: n = ∂P/∂s × ∂P/∂t is a Bezier patch of degree (2m−1) × (2n−1) whose control vectors
 *    are the Bernstein products c_ab = Σ_{i+k=a, j+l=b} [C(m−1,i)C(m,k)/C(2m−1,a)]·[C(n,j)C(n−1,l)/C(2n−1,b)]·(S_ij × T_kl).
 *    Every n(s, t) is a non-negative combination of them, so if they all lie within angle θ < 90°
 *    of an axis, every unit normal does, and |N(p) − N(q)| ≤ 2·sin θ. Otherwise the spread is 2.
 * Allocates nothing; O(m²n²) cross products (144 for bicubic).
 */
export function baseSpreadOfSubPatch(
  q: Float64Array,
  m: number,
  n: number,
  spanS: number,
  spanT: number,
  out: BaseSpreadOverRect,
): BaseSpreadOverRect {
  const cs = m + 1;
  // Hodographs in the patch's parameters: S is m × (n+1), T is (m+1) × n, row-major in t.
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i < m; i++) {
      for (let c = 0; c < 3; c++)
        hodoS[(j * m + i) * 3 + c] = (m * (q[(j * cs + i + 1) * 3 + c]! - q[(j * cs + i) * 3 + c]!)) / spanS;
    }
  }
  for (let j = 0; j < n; j++) {
    for (let i = 0; i <= m; i++) {
      for (let c = 0; c < 3; c++)
        hodoT[(j * cs + i) * 3 + c] = (n * (q[((j + 1) * cs + i) * 3 + c]! - q[(j * cs + i) * 3 + c]!)) / spanT;
    }
  }
  const countS = m * (n + 1),
    countT = (m + 1) * n;
  out.maxTangentS = netMaxLength(hodoS, countS);
  out.maxTangentT = netMaxLength(hodoT, countT);
  out.tangentSSpread = netDiameter(hodoS, countS);
  out.tangentTSpread = netDiameter(hodoT, countT);

  // Control net of S × T: degree (2m−1) in s, (2n−1) in t.
  const da = 2 * m - 1,
    db = 2 * n - 1;
  crossNet.fill(0, 0, (da + 1) * (db + 1) * 3);
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i < m; i++) {
      const so = (j * m + i) * 3;
      const sx = hodoS[so]!,
        sy = hodoS[so + 1]!,
        sz = hodoS[so + 2]!;
      for (let l = 0; l < n; l++) {
        for (let k = 0; k <= m; k++) {
          const to = (l * cs + k) * 3;
          const tx = hodoT[to]!,
            ty = hodoT[to + 1]!,
            tz = hodoT[to + 2]!;
          const a = i + k,
            b = j + l;
          const w =
            ((binomial(m - 1, i) * binomial(m, k)) / binomial(da, a)) *
            ((binomial(n, j) * binomial(n - 1, l)) / binomial(db, b));
          const o = (b * (da + 1) + a) * 3;
          crossNet[o] = crossNet[o]! + w * (sy * tz - sz * ty);
          crossNet[o + 1] = crossNet[o + 1]! + w * (sz * tx - sx * tz);
          crossNet[o + 2] = crossNet[o + 2]! + w * (sx * ty - sy * tx);
        }
      }
    }
  }
  // Axis: the sum of the unit control vectors; zero vectors (poles) add nothing to any combination.
  const count = (da + 1) * (db + 1);
  let ax = 0,
    ay = 0,
    az = 0;
  for (let k = 0; k < count; k++) {
    const x = crossNet[k * 3]!,
      y = crossNet[k * 3 + 1]!,
      z = crossNet[k * 3 + 2]!;
    const len = Math.hypot(x, y, z);
    if (len > 0) {
      ax += x / len;
      ay += y / len;
      az += z / len;
    }
  }
  const axisLen = Math.hypot(ax, ay, az);
  crossAxis[0] = axisLen > 0 ? ax / axisLen : 0;
  crossAxis[1] = axisLen > 0 ? ay / axisLen : 0;
  crossAxis[2] = axisLen > 0 ? az / axisLen : 0;
  let cosMin = axisLen > 0 ? 1 : -1;
  for (let k = 0; k < count && cosMin > 0; k++) {
    const x = crossNet[k * 3]!,
      y = crossNet[k * 3 + 1]!,
      z = crossNet[k * 3 + 2]!;
    const len = Math.hypot(x, y, z);
    if (len > 0) cosMin = Math.min(cosMin, (x * ax + y * ay + z * az) / (len * axisLen));
  }
  // Unit vectors within θ of one axis are at most 2θ apart: chord 2·sin θ (θ < 90°).
  out.normalSpread = cosMin > 0 ? Math.min(2, 2 * Math.sqrt(Math.max(0, 1 - cosMin * cosMin)) * (1 + 1e-12)) : 2;
  return out;
}

export function createBaseSpread(): BaseSpreadOverRect {
  return { normalSpread: 0, maxTangentS: 0, maxTangentT: 0, tangentSSpread: 0, tangentTSpread: 0 };
}

export function createBaseBounds(): BaseBoundsOverRect {
  return { ...createBaseSpread(), normalLipschitz: 0, tangentOffset: 0 };
}

/**
 * A Lipschitz constant in (s, t) of the unit normal over the sub-patch whose crossNet
 * baseSpreadOfSubPatch has just built (Infinity where none can be certified: a pole, or a normal
 * that turns too far). N = n/|n| with n = ∂P/∂s × ∂P/∂t, so ∂N/∂s = (I − N Nᵀ)·∂n/∂s / |n| and
 * |∂N/∂s| ≤ |∂n/∂s| / |n|. n is the Bezier patch of the crossNet (degree da × db on the unit square
 * of the sub-patch), so |∂n/∂s| ≤ da · max |c_{a+1,b} − c_{a,b}| / spanS (its hodograph's hull;
 * likewise t), and, being a convex combination of the c_k, n · â ≥ min_k c_k · â =: ν for the unit
 * axis â: |n| ≥ ν. If ν > tiny (the threshold below which the patch's normal switches to its pole
 * fallback) N is n/|n| on the whole sub-patch and |N(p) − N(q)| ≤ √(N_s² + N_t²)·|p − q|.
 */
function normalLipschitzOfCrossNet(m: number, n: number, spanS: number, spanT: number, tiny: number): number {
  const da = 2 * m - 1,
    db = 2 * n - 1;
  const cs = da + 1;
  let nu = Infinity,
    stepS = 0,
    stepT = 0;
  for (let b = 0; b <= db; b++) {
    for (let a = 0; a <= da; a++) {
      const o = (b * cs + a) * 3;
      nu = Math.min(
        nu,
        crossNet[o]! * crossAxis[0]! + crossNet[o + 1]! * crossAxis[1]! + crossNet[o + 2]! * crossAxis[2]!,
      );
      if (a < da) {
        const o1 = o + 3;
        stepS = Math.max(
          stepS,
          Math.hypot(
            crossNet[o1]! - crossNet[o]!,
            crossNet[o1 + 1]! - crossNet[o + 1]!,
            crossNet[o1 + 2]! - crossNet[o + 2]!,
          ),
        );
      }
      if (b < db) {
        const o1 = o + cs * 3;
        stepT = Math.max(
          stepT,
          Math.hypot(
            crossNet[o1]! - crossNet[o]!,
            crossNet[o1 + 1]! - crossNet[o + 1]!,
            crossNet[o1 + 2]! - crossNet[o + 2]!,
          ),
        );
      }
    }
  }
  if (!(nu > tiny)) return Infinity;
  // A little slack for the rounding of the net's sums (relative 1e-12 ≫ their ε·terms).
  return (Math.hypot((da * stepS) / spanS, (db * stepT) / spanT) / nu) * (1 + 1e-9);
}

/** Cells per side of the grid whose bounds a patch keeps for boundsOver. */
const BOUNDS_GRID = 16;

/**
 * max ‖∇P − J‖ over a sub-patch (control points q, degree m × n, spans in the patch's (s, t)):
 * ∂P/∂s lies in the hull of its hodograph net S_k = m·Δ_s q / spanS, so |∂P/∂s − J_s| ≤ max_k |S_k − J_s|
 * (likewise t), and the spectral norm of [a, b] is at most √(|a|² + |b|²).
 */
function tangentOffsetOfSubPatch(
  q: Float64Array,
  m: number,
  n: number,
  spanS: number,
  spanT: number,
  jacobian: Float64Array,
): number {
  const cs = m + 1;
  let ds2 = 0,
    dt2 = 0;
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i <= m; i++) {
      const o = (j * cs + i) * 3;
      let a = 0,
        b = 0;
      for (let c = 0; c < 3; c++) {
        if (i < m) a += ((m * (q[o + 3 + c]! - q[o + c]!)) / spanS - jacobian[c]!) ** 2;
        if (j < n) b += ((n * (q[o + cs * 3 + c]! - q[o + c]!)) / spanT - jacobian[3 + c]!) ** 2;
      }
      ds2 = Math.max(ds2, a);
      dt2 = Math.max(dt2, b);
    }
  }
  return Math.sqrt(ds2 + dt2) * (1 + 1e-9);
}

/**
 * boundsOver for a patch (BaseSurface.boundsOver): the tangent maxima and the normal's Lipschitz
 * constant are maxima over the cells of a BOUNDS_GRID² grid that the rectangle touches (each cell's
 * from its sub-patch, computed once when first touched; a maximum over cells bounds the derivative
 * along any segment through them). ‖∇P − J‖ and the spreads, which do not add up over cells that
 * way, come from the rectangle's own sub-patch; the spreads only when asked for (else the trivial
 * 2 and 2·max|∂P|).
 */
function patchBoundsOver(patch: BezierPatch, tiny: number): NonNullable<BaseSurface['boundsOver']> {
  const { degreeS: m, degreeT: n } = patch;
  const g = BOUNDS_GRID;
  const cells = new Float64Array(g * g * 3).fill(NaN);
  const net = new Float64Array((m + 1) * (n + 1) * 3);
  const spread = createBaseSpread();
  const cellIndex = (u: number): number => Math.min(g - 1, Math.max(0, Math.floor(u * g)));
  return (s0, s1, t0, t1, withSpreads, jacobian, out) => {
    let ts = 0,
      tt = 0,
      lip = 0;
    for (let j = cellIndex(t0); j <= cellIndex(t1); j++) {
      for (let i = cellIndex(s0); i <= cellIndex(s1); i++) {
        const o = (j * g + i) * 3;
        if (Number.isNaN(cells[o])) {
          subPatchControlPoints(patch, i / g, (i + 1) / g, j / g, (j + 1) / g, net);
          baseSpreadOfSubPatch(net, m, n, 1 / g, 1 / g, spread);
          cells[o] = spread.maxTangentS;
          cells[o + 1] = spread.maxTangentT;
          cells[o + 2] = normalLipschitzOfCrossNet(m, n, 1 / g, 1 / g, tiny);
        }
        ts = Math.max(ts, cells[o]!);
        tt = Math.max(tt, cells[o + 1]!);
        lip = Math.max(lip, cells[o + 2]!);
      }
    }
    out.maxTangentS = ts;
    out.maxTangentT = tt;
    out.normalLipschitz = lip;
    // Without the rectangle's own net: ‖∇P − J‖ ≤ ‖∇P‖ + ‖J‖ (Frobenius, ≥ spectral).
    out.tangentOffset = Math.hypot(ts, tt) + (jacobian ? Math.hypot(...jacobian) : 0);
    out.normalSpread = 2;
    out.tangentSSpread = 2 * ts;
    out.tangentTSpread = 2 * tt;
    if (s1 > s0 && t1 > t0 && (withSpreads || jacobian)) {
      subPatchControlPoints(patch, s0, s1, t0, t1, net);
      if (jacobian) out.tangentOffset = tangentOffsetOfSubPatch(net, m, n, s1 - s0, t1 - t0, jacobian);
      if (withSpreads) {
        baseSpreadOfSubPatch(net, m, n, s1 - s0, t1 - t0, spread);
        out.normalSpread = spread.normalSpread;
        out.tangentSSpread = Math.min(spread.tangentSSpread, 2 * ts);
        out.tangentTSpread = Math.min(spread.tangentTSpread, 2 * tt);
      }
    }
    return out;
  };
}
