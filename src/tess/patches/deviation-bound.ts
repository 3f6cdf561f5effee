/**
 * Bounds on how far a Bezier sub-patch strays from its triangles, from its control net alone:
 * the certified deviation bound that the 'bound' rule, mixed mode and the ray tracers' boxes
 * rely on, and the nearest view depth of a net (for pixel tolerances).
 */
import type { Camera } from '../core/camera.ts';

/**
 * Upper bound on |x(s,t) − T(s,t)| over a sub-patch with control points Q (degree m×n), for T
 * either of the triangulations the mesher makes (two triangles on the diagonal, or a fan from the
 * centre to surface points on the boundary). Derivation:
 *   B = the bilinear patch through the 4 corners; its degree-elevated net is L_ij = B(i/m, j/n), so
 *   x − B = Σ (Q_ij − L_ij) B_i B_j and |x − B| ≤ ε = max |Q_ij − L_ij| (convex combination).
 *   B − (its linear interpolant) = w·(uv − I(uv)), w = c00 − c10 − c01 + c11 (the twist term);
 *   |uv − I(uv)| ≤ 1/4 on the two triangles, ≤ 1/16 on the centre fan.
 *   Two triangles interpolate x at the corners, where x = B: error ≤ ε + |w|/4.
 *   The fan interpolates x at boundary and centre points, where |x − B| ≤ ε: error ≤ 2ε + |w|/16.
 * Returns max of the two. `directions` receives [ε_s, ε_t], the net's deviation from being linear
 * along s and along t (to choose the split direction).
 */
export function certifiedDeviationBound(q: Float64Array, m: number, n: number, directions?: Float64Array): number {
  const cs = m + 1;
  const at = (i: number, j: number, c: number): number => q[(j * cs + i) * 3 + c]!;
  let eps = 0,
    epsS = 0,
    epsT = 0,
    w2 = 0;
  for (let c = 0; c < 3; c++) {
    const w = at(0, 0, c) - at(m, 0, c) - at(0, n, c) + at(m, n, c);
    w2 += w * w;
  }
  for (let j = 0; j <= n; j++) {
    const v = j / n;
    for (let i = 0; i <= m; i++) {
      const u = i / m;
      let d2 = 0,
        ds2 = 0,
        dt2 = 0;
      for (let c = 0; c < 3; c++) {
        const bil =
          (1 - u) * (1 - v) * at(0, 0, c) + u * (1 - v) * at(m, 0, c) + (1 - u) * v * at(0, n, c) + u * v * at(m, n, c);
        const d = at(i, j, c) - bil;
        d2 += d * d;
        const alongS = at(i, j, c) - ((1 - u) * at(0, j, c) + u * at(m, j, c));
        const alongT = at(i, j, c) - ((1 - v) * at(i, 0, c) + v * at(i, n, c));
        ds2 += alongS * alongS;
        dt2 += alongT * alongT;
      }
      eps = Math.max(eps, d2);
      epsS = Math.max(epsS, ds2);
      epsT = Math.max(epsT, dt2);
    }
  }
  eps = Math.min(Math.sqrt(eps), secondDifferenceBound(q, m, n, true), secondDifferenceBound(q, m, n, false));
  const w = Math.sqrt(w2);
  if (directions) {
    directions[0] = Math.sqrt(epsS);
    directions[1] = Math.sqrt(epsT);
  }
  return Math.max(eps + w / 4, 2 * eps + w / 16);
}

/**
 * Another bound on |x − B| (see certifiedDeviationBound), often tighter for arcs: x − B is the
 * chord deviation of the s-curves plus, between the two t-borders' chords, that of the borders.
 * A degree-k curve's deviation from its chord is ≤ k(k−1)/8 · max |Δ²b| (its second derivative
 * is k(k−1) Σ Δ²b B^{k−2}, and a function zero at both ends is ≤ 1/8 of its largest second
 * derivative). sFirst false takes the t-curves first instead.
 */
function secondDifferenceBound(q: Float64Array, m: number, n: number, sFirst: boolean): number {
  const km = (m * (m - 1)) / 8,
    kn = (n * (n - 1)) / 8;
  return sFirst
    ? km * maxSecondDifference(q, m, n, true, 0, n, 1) + kn * maxSecondDifference(q, m, n, false, 0, m, Math.max(1, m))
    : kn * maxSecondDifference(q, m, n, false, 0, m, 1) + km * maxSecondDifference(q, m, n, true, 0, n, Math.max(1, n));
}

/**
 * Largest |Q_k − 2 Q_k+1 + Q_k+2| of a net of degree m × n along s (alongS) or t, over the rows
 * (along s: the j; along t: the i) first, first + step, … ≤ last.
 */
function maxSecondDifference(
  q: Float64Array,
  m: number,
  n: number,
  alongS: boolean,
  first: number,
  last: number,
  step: number,
): number {
  const cs = m + 1;
  const degree = alongS ? m : n;
  // Offsets of Q(k) in the row: along s consecutive points, along t a row of the net apart.
  const stride = alongS ? 3 : cs * 3;
  let worst = 0;
  for (let r = first; r <= last; r += step) {
    const rowStart = alongS ? r * cs * 3 : r * 3;
    for (let k = 0; k + 2 <= degree; k++) {
      const a = rowStart + k * stride;
      let d2 = 0;
      for (let c = 0; c < 3; c++) d2 += (q[a + c]! - 2 * q[a + stride + c]! + q[a + 2 * stride + c]!) ** 2;
      worst = Math.max(worst, d2);
    }
  }
  return Math.sqrt(worst);
}

/** Smallest view depth (camera.ts viewDepth) of the first `count` points of a net (from net[offset]). */
export function minNetDepth(camera: Camera, net: Float64Array, count: number, offset = 0): number {
  const [ex, ey, ez] = camera.eye;
  const [fx, fy, fz] = camera.forward;
  let min = Infinity;
  for (let k = offset; k < offset + count * 3; k += 3)
    min = Math.min(min, (net[k]! - ex) * fx + (net[k + 1]! - ey) * fy + (net[k + 2]! - ez) * fz);
  return min;
}
