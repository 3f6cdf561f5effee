/**
 * The limit reference for uniform dicing (bench only): the plainest typed-array loop that makes
 * the same mesh as tessellateUniform for bicubic patches, bit for bit. Bernstein weights per
 * segment count, then per patch and grid row the four contracted t-curves, positions, normals,
 * (s, t), patch ids and indices written in place; border points from the canonical border curves
 * and the pole fallback normal, as the real code must. Nothing else: no validation, no caches, no
 * other degrees, no displacement.
 */
import { type BezierPatch, patchExtent, patchNormal } from '../../src/tess/patches/bezier-patch.ts';
import type { Mesh } from '../../src/tess/core/mesh.ts';
import { canonicalBorders, canonicalCurvePoint } from '../../src/tess/patches/patch-borders.ts';

function weights(n: number): { w: Float64Array; d: Float64Array } {
  const w = new Float64Array((n + 1) * 4),
    d = new Float64Array((n + 1) * 4);
  const binomial = [1, 3, 3, 1],
    lower = [1, 2, 1];
  for (let a = 0; a <= n; a++) {
    const u = a / n,
      v = 1 - u;
    for (let i = 0; i <= 3; i++) {
      w[a * 4 + i] = binomial[i]! * u ** i * v ** (3 - i);
      const left = i > 0 ? lower[i - 1]! * u ** (i - 1) * v ** (3 - i) : 0;
      const right = i < 3 ? lower[i]! * u ** i * v ** (2 - i) : 0;
      d[a * 4 + i] = 3 * (left - right);
    }
  }
  return { w, d };
}

const fallback = new Float64Array(3);
/** The four contracted t-curve points, then their t-derivatives. */
const R = new Float64Array(24);

export function uniformReference(patches: readonly BezierPatch[], n: number): Mesh {
  const { w, d } = weights(n);
  const perPatch = (n + 1) * (n + 1);
  const total = perPatch * patches.length;
  const positions = new Float32Array(total * 3),
    normals = new Float32Array(total * 3),
    params = new Float32Array(total * 2);
  const patchIds = new Uint32Array(total),
    indices = new Uint32Array(patches.length * n * n * 6);
  let vo = 0,
    io = 0;
  for (let p = 0; p < patches.length; p++) {
    const patch = patches[p]!,
      P = patch.points;
    const extent = patchExtent(patch);
    const tiny = 1e-20 * extent * extent * extent * extent;
    const first = p * perPatch;
    for (let b = 0; b <= n; b++) {
      for (let i = 0; i < 4; i++) {
        for (let c = 0; c < 3; c++) {
          const p0 = P[i * 3 + c]!,
            p1 = P[12 + i * 3 + c]!,
            p2 = P[24 + i * 3 + c]!,
            p3 = P[36 + i * 3 + c]!;
          R[i * 3 + c] = w[b * 4]! * p0 + w[b * 4 + 1]! * p1 + w[b * 4 + 2]! * p2 + w[b * 4 + 3]! * p3;
          R[12 + i * 3 + c] = d[b * 4]! * p0 + d[b * 4 + 1]! * p1 + d[b * 4 + 2]! * p2 + d[b * 4 + 3]! * p3;
        }
      }
      const r0x = R[0]!,
        r0y = R[1]!,
        r0z = R[2]!,
        r1x = R[3]!,
        r1y = R[4]!,
        r1z = R[5]!;
      const r2x = R[6]!,
        r2y = R[7]!,
        r2z = R[8]!,
        r3x = R[9]!,
        r3y = R[10]!,
        r3z = R[11]!;
      const q0x = R[12]!,
        q0y = R[13]!,
        q0z = R[14]!,
        q1x = R[15]!,
        q1y = R[16]!,
        q1z = R[17]!;
      const q2x = R[18]!,
        q2y = R[19]!,
        q2z = R[20]!,
        q3x = R[21]!,
        q3y = R[22]!,
        q3z = R[23]!;
      for (let a = 0; a <= n; a++, vo++) {
        const u0 = w[a * 4]!,
          u1 = w[a * 4 + 1]!,
          u2 = w[a * 4 + 2]!,
          u3 = w[a * 4 + 3]!;
        const e0 = d[a * 4]!,
          e1 = d[a * 4 + 1]!,
          e2 = d[a * 4 + 2]!,
          e3 = d[a * 4 + 3]!;
        const o = vo * 3;
        positions[o] = u0 * r0x + u1 * r1x + u2 * r2x + u3 * r3x;
        positions[o + 1] = u0 * r0y + u1 * r1y + u2 * r2y + u3 * r3y;
        positions[o + 2] = u0 * r0z + u1 * r1z + u2 * r2z + u3 * r3z;
        const sx = e0 * r0x + e1 * r1x + e2 * r2x + e3 * r3x,
          sy = e0 * r0y + e1 * r1y + e2 * r2y + e3 * r3y;
        const sz = e0 * r0z + e1 * r1z + e2 * r2z + e3 * r3z;
        const tx = u0 * q0x + u1 * q1x + u2 * q2x + u3 * q3x,
          ty = u0 * q0y + u1 * q1y + u2 * q2y + u3 * q3y;
        const tz = u0 * q0z + u1 * q1z + u2 * q2z + u3 * q3z;
        const nx = sy * tz - sz * ty,
          ny = sz * tx - sx * tz,
          nz = sx * ty - sy * tx;
        const len2 = nx * nx + ny * ny + nz * nz;
        if (len2 > tiny) {
          const k = 1 / Math.sqrt(len2);
          normals[o] = nx * k;
          normals[o + 1] = ny * k;
          normals[o + 2] = nz * k;
        } else {
          patchNormal(patch, a / n, b / n, fallback, extent);
          normals[o] = fallback[0]!;
          normals[o + 1] = fallback[1]!;
          normals[o + 2] = fallback[2]!;
        }
        params[vo * 2] = a / n;
        params[vo * 2 + 1] = b / n;
        patchIds[vo] = p;
        if (a < n && b < n) {
          const v00 = vo,
            v10 = vo + 1,
            v01 = vo + n + 1,
            v11 = v01 + 1;
          indices[io++] = v00;
          indices[io++] = v10;
          indices[io++] = v11;
          indices[io++] = v00;
          indices[io++] = v11;
          indices[io++] = v01;
        }
      }
    }
    // Borders from the canonical curves (reversed ones at (n − k)/n, exactly).
    const cb = canonicalBorders(patch);
    const along = (border: 's0' | 's1' | 't0' | 't1', start: number, step: number, from: number, to: number): void => {
      for (let k = from; k <= to; k++)
        canonicalCurvePoint(
          cb.points[border],
          cb.reversed[border] ? (n - k) / n : k / n,
          positions,
          (first + start + k * step) * 3,
        );
    };
    along('s0', 0, n + 1, 0, n);
    along('s1', n, n + 1, 0, n);
    along('t0', 0, 1, 1, n - 1);
    along('t1', n * (n + 1), 1, 1, n - 1);
  }
  return { positions, normals, params, patchIds, indices };
}
