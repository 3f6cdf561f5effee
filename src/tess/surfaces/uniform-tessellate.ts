/**
 * Uniform tessellation (lecture, "Uniform Tessellation"): an nS × nT grid per patch.
 *
 * Layout of the output, per patch (patches in model order, each with its own vertices):
 *   vertex (a, b), a = 0..nS along s, b = 0..nT along t, is vertex base + b·(nS+1) + a,
 *   at (s, t) = (a/nS, b/nT);
 *   each cell gives two triangles (v00, v10, v11) and (v00, v11, v01), diagonal from (s0,t0) to
 *   (s1,t1), counter-clockwise seen from the front (the side ∂x/∂s × ∂x/∂t points to).
 * The same layout as tessellateParametricGrid in parametric-surfaces.ts.
 *
 * Speed: Bernstein weights and their derivatives for the grid's s and t values are computed once
 * per resolution and degree; per grid line of constant t the t-curves are contracted once
 * (R_i = Σ_j B_j(t) P_ij), so each vertex costs (m+1) multiply-adds per coordinate for the point and
 * each tangent. Nothing is allocated per vertex. Border vertices come from patch-borders.ts so that
 * neighbouring patches' border vertices are bit-identical (weld by position joins them).
 *
 * Displacement (option displacement): the grid is made as above, then moved onto the displaced
 * surfaces with recomputed normals (displaced-tessellation.ts); the rule is irrelevant here, since a
 * uniform grid samples the map where it falls.
 */
import { type BezierPatch, MAX_PATCH_DEGREE, patchExtent, patchNormal } from '../patches/bezier-patch.ts';
import {
  type SurfaceDisplacement,
  displacedMeshOf,
  resolveSurfaceDisplacement,
} from '../displacement/displaced-tessellation.ts';
import { TessInputError, requireIntegerIn } from '../core/errors.ts';
import type { Mesh } from '../core/mesh.ts';
import { type PatchBorder, borderPoint, canonicalBorders, canonicalCurvePoint } from '../patches/patch-borders.ts';

/** Largest grid per patch direction. */
export const MAX_UNIFORM_SEGMENTS = 1024;
/** Output size cap: total vertices of one uniform tessellation. */
export const MAX_UNIFORM_VERTICES = 1 << 25;

/** Bernstein weights B_i(u_a) and B'_i(u_a) for u_a = a/N, a = 0..N, i = 0..degree. */
interface BasisTable {
  values: Float64Array;
  derivatives: Float64Array;
}

/** Keyed by degree · (MAX_UNIFORM_SEGMENTS + 1) + segments: mixed dicing looks one up per subpatch. */
const basisCache = new Map<number, BasisTable>();

function binomial(n: number, k: number): number {
  let r = 1;
  for (let q = 1; q <= k; q++) r = (r * (n - k + q)) / q;
  return r;
}

let lastKey = -1;
let lastTable: BasisTable | null = null;

/** Weights for one degree and resolution, cached (a few distinct pairs per session). */
function basisTable(degree: number, segments: number): BasisTable {
  const key = degree * (MAX_UNIFORM_SEGMENTS + 1) + segments;
  // Mixed dicing asks for the same table twice per subpatch, thousands of times: skip the map then.
  if (key === lastKey) return lastTable!;
  const hit = basisCache.get(key);
  lastKey = key;
  if (hit) return (lastTable = hit);
  const count = degree + 1;
  const values = new Float64Array((segments + 1) * count);
  const derivatives = new Float64Array((segments + 1) * count);
  for (let a = 0; a <= segments; a++) {
    const u = a / segments;
    const v = 1 - u;
    for (let i = 0; i <= degree; i++) {
      values[a * count + i] = binomial(degree, i) * u ** i * v ** (degree - i);
      // d/du B_i^d = d (B_{i-1}^{d-1} − B_i^{d-1})
      const left = i > 0 ? binomial(degree - 1, i - 1) * u ** (i - 1) * v ** (degree - i) : 0;
      const right = i < degree ? binomial(degree - 1, i) * u ** i * v ** (degree - 1 - i) : 0;
      derivatives[a * count + i] = degree * (left - right);
    }
  }
  const table = { values, derivatives };
  if (basisCache.size > 64) basisCache.clear();
  basisCache.set(key, table);
  return (lastTable = table);
}

const R = new Float64Array((MAX_PATCH_DEGREE + 1) * 3);
const dR = new Float64Array((MAX_PATCH_DEGREE + 1) * 3);
const fallbackNormal = new Float64Array(3);
const borderScratch = new Float64Array(3);

export interface UniformSurfaceOptions {
  /** Displace the grid by a height field (module comment); omit for none. */
  displacement?: SurfaceDisplacement;
}

/** Uniform N×M tessellation of every patch (segmentsT defaults to segmentsS). */
export function tessellateUniform(
  patches: readonly BezierPatch[],
  segmentsS: number,
  segmentsT = segmentsS,
  options: UniformSurfaceOptions = {},
): Mesh {
  const base = tessellateUniformBase(patches, segmentsS, segmentsT);
  if (!options.displacement) return base;
  return displacedMeshOf(base, resolveSurfaceDisplacement(patches, options.displacement, null, null));
}

function tessellateUniformBase(patches: readonly BezierPatch[], segmentsS: number, segmentsT: number): Mesh {
  requireIntegerIn('segments in s', segmentsS, 1, MAX_UNIFORM_SEGMENTS);
  requireIntegerIn('segments in t', segmentsT, 1, MAX_UNIFORM_SEGMENTS);
  const nS = segmentsS;
  const nT = segmentsT;
  const perPatch = (nS + 1) * (nT + 1);
  const vertexTotal = perPatch * patches.length;
  if (vertexTotal > MAX_UNIFORM_VERTICES) {
    throw new TessInputError(
      `uniform tessellation would make ${vertexTotal} vertices, more than the cap ${MAX_UNIFORM_VERTICES}; use fewer segments`,
    );
  }
  const positions = new Float32Array(vertexTotal * 3);
  const normals = new Float32Array(vertexTotal * 3);
  const params = new Float32Array(vertexTotal * 2);
  const patchIds = new Uint32Array(vertexTotal);
  const indices = new Uint32Array(patches.length * nS * nT * 6);

  // (s, t) of the grid, shared by all patches.
  for (let b = 0; b <= nT; b++) {
    for (let a = 0; a <= nS; a++) {
      const v = b * (nS + 1) + a;
      params[v * 2] = a / nS;
      params[v * 2 + 1] = b / nT;
    }
  }
  for (let p = 1; p < patches.length; p++) params.copyWithin(p * perPatch * 2, 0, perPatch * 2);

  for (let p = 0; p < patches.length; p++) {
    const patch = patches[p]!;
    const base = p * perPatch;
    patchIds.fill(p, base, base + perPatch);
    writeGridVertices(patch, nS, nT, positions, normals, base);
    if (patch.degreeS === 3 && patch.degreeT === 3) writeBorders(patch, nS, nT, positions, base);
    writeGridIndices(nS, nT, indices, p * nS * nT * 6, base);
  }
  return { positions, normals, params, patchIds, indices };
}

/**
 * Points and unit normals of an nS × nT grid over the whole of `patch`, from vertex `base` on, in the
 * layout of the module comment (only rows rowFrom..rowTo, columns colFrom..colTo). Border points of a
 * bicubic patch are not yet canonical (writeBorders); mixed dicing calls this with a subpatch's own
 * control net, skipping border rows and columns its neighbours wrote, and fixes its patch borders.
 */
export function writeGridVertices(
  patch: BezierPatch,
  nS: number,
  nT: number,
  positions: Float32Array,
  normals: Float32Array,
  base: number,
  rowFrom = 0,
  rowTo = nT,
  colFrom = 0,
  colTo = nS,
): void {
  if (patch.degreeS === 3 && patch.degreeT === 3)
    writeBicubicGrid(patch, nS, nT, positions, normals, base, rowFrom, rowTo, colFrom, colTo);
  else writePatchGrid(patch, nS, nT, positions, normals, base, rowFrom, rowTo, colFrom, colTo);
}

/** The triangles of one patch's grid, written in place from indices[o] on, vertex ids from `base` on. */
function writeGridIndices(nS: number, nT: number, indices: Uint32Array, o: number, base: number): void {
  for (let b = 0; b < nT; b++) {
    let v00 = base + b * (nS + 1);
    for (let a = 0; a < nS; a++, v00++) {
      const v01 = v00 + nS + 1;
      indices[o++] = v00;
      indices[o++] = v00 + 1;
      indices[o++] = v01 + 1;
      indices[o++] = v00;
      indices[o++] = v01 + 1;
      indices[o++] = v01;
    }
  }
}

/** Points and normals of one patch's grid (rows rowFrom..rowTo, columns colFrom..colTo) from vertex `base` on. */
function writePatchGrid(
  patch: BezierPatch,
  nS: number,
  nT: number,
  positions: Float32Array,
  normals: Float32Array,
  base: number,
  rowFrom: number,
  rowTo: number,
  colFrom: number,
  colTo: number,
): void {
  const { degreeS: m, degreeT: n, points: P } = patch;
  const bs = basisTable(m, nS);
  const bt = basisTable(n, nT);
  const cs = m + 1;
  const ct = n + 1;
  const extent = patchExtent(patch);
  const tiny = 1e-20 * extent * extent * extent * extent; // |ds × dt|² below this: a pole, use the fallback
  for (let b = rowFrom; b <= rowTo; b++) {
    // Contract the t-curves at t_b: R_i = Σ_j B_j(t) P_ij and dR_i = Σ_j B'_j(t) P_ij.
    for (let i = 0; i < cs; i++) {
      let x = 0,
        y = 0,
        z = 0,
        dx = 0,
        dy = 0,
        dz = 0;
      for (let j = 0; j < ct; j++) {
        const w = bt.values[b * ct + j]!;
        const dw = bt.derivatives[b * ct + j]!;
        const q = (j * cs + i) * 3;
        const px = P[q]!,
          py = P[q + 1]!,
          pz = P[q + 2]!;
        x += w * px;
        y += w * py;
        z += w * pz;
        dx += dw * px;
        dy += dw * py;
        dz += dw * pz;
      }
      R[i * 3] = x;
      R[i * 3 + 1] = y;
      R[i * 3 + 2] = z;
      dR[i * 3] = dx;
      dR[i * 3 + 1] = dy;
      dR[i * 3 + 2] = dz;
    }
    const rowBase = base + b * (nS + 1);
    for (let a = colFrom; a <= colTo; a++) {
      let x = 0,
        y = 0,
        z = 0,
        sx = 0,
        sy = 0,
        sz = 0,
        tx = 0,
        ty = 0,
        tz = 0;
      for (let i = 0; i < cs; i++) {
        const w = bs.values[a * cs + i]!;
        const dw = bs.derivatives[a * cs + i]!;
        const rx = R[i * 3]!,
          ry = R[i * 3 + 1]!,
          rz = R[i * 3 + 2]!;
        x += w * rx;
        y += w * ry;
        z += w * rz;
        sx += dw * rx;
        sy += dw * ry;
        sz += dw * rz;
        tx += w * dR[i * 3]!;
        ty += w * dR[i * 3 + 1]!;
        tz += w * dR[i * 3 + 2]!;
      }
      const v = rowBase + a;
      const vo = v * 3;
      if (a === 0 || a === nS || b === 0 || b === nT) {
        // Border: bit-identical with the neighbour's border (see patch-borders.ts).
        if (a === 0 || a === nS) borderPoint(patch, a === 0 ? 's0' : 's1', b / nT, (nT - b) / nT, borderScratch);
        else borderPoint(patch, b === 0 ? 't0' : 't1', a / nS, (nS - a) / nS, borderScratch);
        x = borderScratch[0]!;
        y = borderScratch[1]!;
        z = borderScratch[2]!;
      }
      positions[vo] = x;
      positions[vo + 1] = y;
      positions[vo + 2] = z;
      writeGridNormal(normals, vo, sx, sy, sz, tx, ty, tz, tiny, patch, a, nS, b, nT, extent);
    }
  }
}

/**
 * The unit normal ∂s × ∂t at offset vo, or where it nearly vanishes (|∂s × ∂t|² ≤ tiny: a pole)
 * the fallback of patchNormal at grid point (s, t) = (a/nS, b/nT).
 */
function writeGridNormal(
  normals: Float32Array,
  vo: number,
  sx: number,
  sy: number,
  sz: number,
  tx: number,
  ty: number,
  tz: number,
  tiny: number,
  patch: BezierPatch,
  a: number,
  nS: number,
  b: number,
  nT: number,
  extent: number,
): void {
  const nx = sy * tz - sz * ty;
  const ny = sz * tx - sx * tz;
  const nz = sx * ty - sy * tx;
  const len2 = nx * nx + ny * ny + nz * nz;
  if (len2 > tiny) {
    const k = 1 / Math.sqrt(len2);
    normals[vo] = nx * k;
    normals[vo + 1] = ny * k;
    normals[vo + 2] = nz * k;
  } else {
    patchNormal(patch, a / nS, b / nT, fallbackNormal, extent);
    normals[vo] = fallbackNormal[0]!;
    normals[vo + 1] = fallbackNormal[1]!;
    normals[vo + 2] = fallbackNormal[2]!;
  }
}

/** Border vertices of a patch grid: overwrite positions with the canonical border points. */
function writeBorders(patch: BezierPatch, nS: number, nT: number, positions: Float32Array, base: number): void {
  const cb = canonicalBorders(patch);
  const rowStride = nS + 1;
  const along = (border: PatchBorder, n: number, first: number, step: number, from: number, to: number): void => {
    const pts = cb.points[border];
    const reversed = cb.reversed[border];
    for (let k = from; k <= to; k++) {
      // The exact flip: (n − k)/n, never 1 − k/n.
      canonicalCurvePoint(pts, reversed ? (n - k) / n : k / n, positions, (base + first + k * step) * 3);
    }
  };
  along('s0', nT, 0, rowStride, 0, nT);
  along('s1', nT, nS, rowStride, 0, nT);
  along('t0', nS, 0, 1, 1, nS - 1);
  along('t1', nS, nT * rowStride, 1, 1, nS - 1);
}

/**
 * The bicubic case of writePatchGrid, unrolled: the four contracted t-curve points and their
 * t-derivatives live in locals for a whole grid row, the s-weights are read per column.
 */
function writeBicubicGrid(
  patch: BezierPatch,
  nS: number,
  nT: number,
  positions: Float32Array,
  normals: Float32Array,
  base: number,
  rowFrom: number,
  rowTo: number,
  colFrom: number,
  colTo: number,
): void {
  const P = patch.points;
  const bs = basisTable(3, nS);
  const bt = basisTable(3, nT);
  const sv = bs.values,
    sd = bs.derivatives,
    tv = bt.values,
    td = bt.derivatives;
  const extent = patchExtent(patch);
  const tiny = 1e-20 * extent * extent * extent * extent;
  for (let b = rowFrom; b <= rowTo; b++) {
    const w0 = tv[b * 4]!,
      w1 = tv[b * 4 + 1]!,
      w2 = tv[b * 4 + 2]!,
      w3 = tv[b * 4 + 3]!;
    const d0 = td[b * 4]!,
      d1 = td[b * 4 + 1]!,
      d2 = td[b * 4 + 2]!,
      d3 = td[b * 4 + 3]!;
    // R_i = Σ_j B_j(t) P_ij (P_ij at (4j + i)·3) and dR_i = Σ_j B'_j(t) P_ij.
    for (let i = 0; i < 4; i++) {
      for (let c = 0; c < 3; c++) {
        const p0 = P[i * 3 + c]!,
          p1 = P[12 + i * 3 + c]!,
          p2 = P[24 + i * 3 + c]!,
          p3 = P[36 + i * 3 + c]!;
        R[i * 3 + c] = w0 * p0 + w1 * p1 + w2 * p2 + w3 * p3;
        dR[i * 3 + c] = d0 * p0 + d1 * p1 + d2 * p2 + d3 * p3;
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
    const q0x = dR[0]!,
      q0y = dR[1]!,
      q0z = dR[2]!,
      q1x = dR[3]!,
      q1y = dR[4]!,
      q1z = dR[5]!;
    const q2x = dR[6]!,
      q2y = dR[7]!,
      q2z = dR[8]!,
      q3x = dR[9]!,
      q3y = dR[10]!,
      q3z = dR[11]!;
    let vo = (base + b * (nS + 1) + colFrom) * 3;
    for (let a = colFrom; a <= colTo; a++, vo += 3) {
      const u0 = sv[a * 4]!,
        u1 = sv[a * 4 + 1]!,
        u2 = sv[a * 4 + 2]!,
        u3 = sv[a * 4 + 3]!;
      const e0 = sd[a * 4]!,
        e1 = sd[a * 4 + 1]!,
        e2 = sd[a * 4 + 2]!,
        e3 = sd[a * 4 + 3]!;
      positions[vo] = u0 * r0x + u1 * r1x + u2 * r2x + u3 * r3x;
      positions[vo + 1] = u0 * r0y + u1 * r1y + u2 * r2y + u3 * r3y;
      positions[vo + 2] = u0 * r0z + u1 * r1z + u2 * r2z + u3 * r3z;
      const sx = e0 * r0x + e1 * r1x + e2 * r2x + e3 * r3x;
      const sy = e0 * r0y + e1 * r1y + e2 * r2y + e3 * r3y;
      const sz = e0 * r0z + e1 * r1z + e2 * r2z + e3 * r3z;
      const tx = u0 * q0x + u1 * q1x + u2 * q2x + u3 * q3x;
      const ty = u0 * q0y + u1 * q1y + u2 * q2y + u3 * q3y;
      const tz = u0 * q0z + u1 * q1z + u2 * q2z + u3 * q3z;
      writeGridNormal(normals, vo, sx, sy, sz, tx, ty, tz, tiny, patch, a, nS, b, nT, extent);
    }
  }
}
