import { describe, expect, it } from 'vitest';
import * as fc from 'fast-check';
import {
  type BezierPatch,
  createPatch,
  createPatchDerivatives,
  evaluatePatch,
  evaluatePatchDerivatives,
  patchNormal,
  subPatchControlPoints,
} from '../../../../src/tess/patches/bezier-patch.ts';
import {
  baseSpreadOfSubPatch,
  baseSurfaceFromPatch,
  createBaseSpread,
  displacedPatches,
} from '../../../../src/tess/displacement/displaced-patch.ts';
import {
  type BaseSurface,
  type SurfaceFrame,
  createDisplacedSurface,
  createSurfaceFrame,
  displacementBound,
  resolveDisplacementOptions,
} from '../../../../src/tess/displacement/displaced-surface.ts';
import { displaceMesh } from '../../../../src/tess/displacement/displaced-mesh.ts';
import { measureDisplacedError } from '../../../../src/tess/displacement/displaced-error.ts';
import { parseDisplacementRule } from '../../../../src/tess/displacement/displaced-tessellation.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import { type HeightField } from '../../../../src/tess/displacement/height-map.ts';
import type { Mesh } from '../../../../src/tess/core/mesh.ts';
import { heightFieldFromMap } from '../../../../src/tess/displacement/minmax-mipmap.ts';
import {
  SPIKE_CENTER_S,
  SPIKE_CENTER_T,
  createProceduralField,
  proceduralHeightMap,
} from '../../../../src/tess/displacement/procedural-maps.ts';
import { getModel } from '../../../../src/tess/patches/models/index.ts';

const SEED = 9001;
const inner = fc.double({ min: 0, max: 1, noNaN: true });

/** The plane P = (Ls·s, Lt·t, 0): tangents of lengths Ls, Lt, normal +z, no curvature. */
function plane(Ls: number, Lt: number): BaseSurface {
  return {
    frameAt(s, t, out) {
      out.point.set([Ls * s, Lt * t, 0]);
      out.ds.set([Ls, 0, 0]);
      out.dt.set([0, Lt, 0]);
      out.normal.set([0, 0, 1]);
      out.dss.fill(0);
      out.dst.fill(0);
      out.dtt.fill(0);
      out.hasSecondDerivatives = true;
      return out;
    },
  };
}

/** A saddle z = ½(s² − t²) + ¼st with exact second derivatives, or (exact = false) without them. */
function saddle(exact: boolean): BaseSurface {
  return {
    frameAt(s, t, out: SurfaceFrame) {
      const x = s - 0.5,
        y = t - 0.5;
      out.point.set([x, y, 0.5 * (x * x - y * y) + 0.25 * x * y]);
      out.ds.set([1, 0, x + 0.25 * y]);
      out.dt.set([0, 1, -y + 0.25 * x]);
      const n = [-(x + 0.25 * y), -(-y + 0.25 * x), 1];
      const len = Math.hypot(n[0]!, n[1]!, n[2]!);
      out.normal.set([n[0]! / len, n[1]! / len, n[2]! / len]);
      out.dss.set([0, 0, 1]);
      out.dst.set([0, 0, 0.25]);
      out.dtt.set([0, 0, -1]);
      out.hasSecondDerivatives = exact;
      return out;
    },
  };
}

/** Normal of D by central differences of displaced positions (step h). */
function normalByPositionDifferences(
  pointAt: (s: number, t: number, out: Float64Array) => Float64Array,
  s: number,
  t: number,
  h = 1e-6,
): number[] {
  const a = new Float64Array(3),
    b = new Float64Array(3),
    c = new Float64Array(3),
    d = new Float64Array(3);
  pointAt(s + h, t, a);
  pointAt(s - h, t, b);
  pointAt(s, t + h, c);
  pointAt(s, t - h, d);
  const u = [0, 1, 2].map((k) => (a[k]! - b[k]!) / (2 * h));
  const v = [0, 1, 2].map((k) => (c[k]! - d[k]!) / (2 * h));
  const n = [u[1]! * v[2]! - u[2]! * v[1]!, u[2]! * v[0]! - u[0]! * v[2]!, u[0]! * v[1]! - u[1]! * v[0]!];
  const len = Math.hypot(n[0]!, n[1]!, n[2]!);
  return n.map((x) => x / len);
}

function angle(a: ArrayLike<number>, b: ArrayLike<number>): number {
  const dot = a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
  return Math.acos(Math.min(1, Math.max(-1, dot)));
}

describe('resolveDisplacementOptions', () => {
  it('needs a finite amplitude and finite extras', () => {
    expect(() => resolveDisplacementOptions({ amplitude: NaN })).toThrow(/amplitude must be a finite number, got NaN/);
    expect(() => resolveDisplacementOptions({ amplitude: 1, tangentS: Infinity })).toThrow(TessInputError);
    expect(resolveDisplacementOptions({ amplitude: -2 })).toEqual({
      amplitude: -2,
      offset: 0,
      tangentS: 0,
      tangentT: 0,
    });
  });
});

describe('recomputed normals on a plane match the analytic normal of the height field', () => {
  // D = (Ls·s, Lt·t, A·(h − c)), so N' ∝ (−A·h_s/Ls, −A·h_t/Lt, 1).
  const waves = createProceduralField('waves');
  for (const [A, c] of [
    [0.3, 0],
    [-0.05, 0.5],
    [2, 0.25],
  ] as const) {
    it(`amplitude ${A}, offset ${c}`, () => {
      const Ls = 2,
        Lt = 0.5;
      const surface = createDisplacedSurface(plane(Ls, Lt), waves, { amplitude: A, offset: c });
      const p = new Float64Array(3),
        n = new Float64Array(3),
        g = new Float64Array(3);
      fc.assert(
        fc.property(inner, inner, (s, t) => {
          surface.pointAndNormalAt(s, t, p, n);
          waves.heightAndGradientAt(s, t, g);
          const e = [(-A * g[1]!) / Ls, (-A * g[2]!) / Lt, 1];
          const len = Math.hypot(e[0]!, e[1]!, e[2]!);
          for (let k = 0; k < 3; k++) expect(Math.abs(n[k]! - e[k]! / len)).toBeLessThan(1e-12);
          expect(Math.abs(p[2]! - A * (g[0]! - c))).toBeLessThan(1e-12);
          expect(p[0]).toBeCloseTo(Ls * s, 12);
        }),
        { seed: SEED, numRuns: 300 },
      );
    });
  }

  it('is not the base normal where the height field slopes (normals are recomputed, not carried over)', () => {
    const surface = createDisplacedSurface(plane(1, 1), createProceduralField('waves'), { amplitude: 0.2 });
    const p = new Float64Array(3),
      n = new Float64Array(3);
    surface.pointAndNormalAt(0.0, 0.125, p, n); // ∂h/∂s = ½·4π·sin(3π/4) ≠ 0
    expect(angle(n, [0, 0, 1])).toBeGreaterThan(0.5);
  });

  it('follows a bilinear map exactly inside a texel cell, and tangent shifts move points within the plane', () => {
    const field = heightFieldFromMap(proceduralHeightMap('noise', 16, 16, { seed: 2 }));
    const surface = createDisplacedSurface(plane(1, 1), field, { amplitude: 0.1, tangentS: 0.05 });
    const p = new Float64Array(3),
      n = new Float64Array(3),
      g = new Float64Array(3);
    fc.assert(
      fc.property(inner, inner, (s, t) => {
        surface.pointAndNormalAt(s, t, p, n);
        field.heightAndGradientAt(s, t, g);
        // D = (s + 0.05h, t, 0.1h): D_s = (1 + 0.05h_s, 0, 0.1h_s), D_t = (0.05h_t, 1, 0.1h_t)
        const ds = [1 + 0.05 * g[1]!, 0, 0.1 * g[1]!],
          dt = [0.05 * g[2]!, 1, 0.1 * g[2]!];
        const e = [
          ds[1]! * dt[2]! - ds[2]! * dt[1]!,
          ds[2]! * dt[0]! - ds[0]! * dt[2]!,
          ds[0]! * dt[1]! - ds[1]! * dt[0]!,
        ];
        const len = Math.hypot(e[0]!, e[1]!, e[2]!);
        for (let k = 0; k < 3; k++) expect(Math.abs(n[k]! - e[k]! / len)).toBeLessThan(1e-12);
        expect(p[0]).toBeCloseTo(s + 0.05 * g[0]!, 12);
      }),
      { seed: SEED, numRuns: 200 },
    );
  });
});

describe('recomputed normals on curved bases agree with differences of displaced positions', () => {
  const fields: HeightField[] = [
    createProceduralField('waves'),
    createProceduralField('noise', { seed: 3 }),
    createProceduralField('bumps'),
  ];
  for (const field of fields) {
    for (const exact of [true, false]) {
      it(`saddle, ${field.name}, ${exact ? 'exact second derivatives' : 'frame differences'}, with and without tangent shifts`, () => {
        for (const opts of [{ amplitude: 0.15 }, { amplitude: 0.1, offset: 0.3, tangentS: 0.04, tangentT: -0.03 }]) {
          const surface = createDisplacedSurface(saddle(exact), field, opts);
          const p = new Float64Array(3),
            n = new Float64Array(3);
          fc.assert(
            fc.property(
              fc.double({ min: 1e-3, max: 1 - 1e-3, noNaN: true }),
              fc.double({ min: 1e-3, max: 1 - 1e-3, noNaN: true }),
              (s, t) => {
                surface.pointAndNormalAt(s, t, p, n);
                const fd = normalByPositionDifferences((a, b, o) => surface.pointAt(a, b, o), s, t);
                expect(angle(n, fd)).toBeLessThan(2e-6);
              },
            ),
            { seed: SEED, numRuns: 150 },
          );
        }
      });
    }
  }

  it('exact and differenced second derivatives give the same normals, at the borders too', () => {
    const field = createProceduralField('waves');
    const a = createDisplacedSurface(saddle(true), field, { amplitude: 0.2, tangentS: 0.05, tangentT: 0.05 });
    const b = createDisplacedSurface(saddle(false), field, { amplitude: 0.2, tangentS: 0.05, tangentT: 0.05 });
    const p = new Float64Array(3),
      na = new Float64Array(3),
      nb = new Float64Array(3);
    fc.assert(
      fc.property(fc.constantFrom(0, 1e-5, 0.5, 1 - 1e-5, 1), inner, (s, t) => {
        a.pointAndNormalAt(s, t, p, na);
        b.pointAndNormalAt(s, t, p, nb);
        expect(angle(na, nb)).toBeLessThan(1e-7);
      }),
      { seed: SEED, numRuns: 100 },
    );
  });

  it('on random bicubic Bezier patches (through the patch adapter)', () => {
    const coord = fc.double({ min: -1, max: 1, noNaN: true });
    // A bumpy but regular patch: the grid (i/3, j/3) plus random offsets up to ±0.3.
    const arbPatch = fc.array(fc.tuple(coord, coord, coord), { minLength: 16, maxLength: 16 }).map((off) =>
      createPatch(
        3,
        3,
        off.flatMap(([x, y, z], k) => [(k % 4) / 3 + 0.1 * x, Math.floor(k / 4) / 3 + 0.1 * y, 0.3 * z]),
      ),
    );
    const field = createProceduralField('waves');
    const p = new Float64Array(3),
      n = new Float64Array(3);
    fc.assert(
      fc.property(
        arbPatch,
        fc.double({ min: 0.01, max: 0.99, noNaN: true }),
        fc.double({ min: 0.01, max: 0.99, noNaN: true }),
        (patch, s, t) => {
          const surface = createDisplacedSurface(baseSurfaceFromPatch(patch), field, {
            amplitude: 0.05,
            tangentS: 0.02,
          });
          surface.pointAndNormalAt(s, t, p, n);
          const fd = normalByPositionDifferences((a, b, o) => surface.pointAt(a, b, o), s, t);
          expect(angle(n, fd)).toBeLessThan(1e-5);
          expect(Math.hypot(n[0]!, n[1]!, n[2]!)).toBeCloseTo(1, 12);
        },
      ),
      { seed: SEED, numRuns: 150 },
    );
  });

  it("the patch adapter gives the patch code's point and first derivatives, and second derivatives equal to differences of them", () => {
    const coord = fc.double({ min: -2, max: 2, noNaN: true });
    const arb = fc
      .record({ m: fc.integer({ min: 1, max: 5 }), n: fc.integer({ min: 1, max: 5 }) })
      .chain(({ m, n }) =>
        fc
          .array(coord, { minLength: (m + 1) * (n + 1) * 3, maxLength: (m + 1) * (n + 1) * 3 })
          .map((pts) => createPatch(m, n, pts)),
      );
    const d = createPatchDerivatives(),
      d1 = createPatchDerivatives(),
      d2 = createPatchDerivatives();
    const f = createSurfaceFrame();
    fc.assert(
      fc.property(
        arb,
        fc.double({ min: 0.01, max: 0.99, noNaN: true }),
        fc.double({ min: 0.01, max: 0.99, noNaN: true }),
        (patch, s, t) => {
          baseSurfaceFromPatch(patch).frameAt(s, t, f);
          evaluatePatchDerivatives(patch, s, t, d);
          const h = 1e-5;
          evaluatePatchDerivatives(patch, s + h, t, d1);
          evaluatePatchDerivatives(patch, s - h, t, d2);
          const fdSS = [0, 1, 2].map((c) => (d1.ds[c]! - d2.ds[c]!) / (2 * h));
          evaluatePatchDerivatives(patch, s, t + h, d1);
          evaluatePatchDerivatives(patch, s, t - h, d2);
          const fdTT = [0, 1, 2].map((c) => (d1.dt[c]! - d2.dt[c]!) / (2 * h));
          for (let c = 0; c < 3; c++) {
            expect(f.point[c]).toBeCloseTo(d.point[c]!, 10);
            expect(f.ds[c]).toBeCloseTo(d.ds[c]!, 9);
            expect(f.dt[c]).toBeCloseTo(d.dt[c]!, 9);
            expect(f.dst[c]).toBeCloseTo(d.dst[c]!, 8);
            expect(Math.abs(f.dss[c]! - fdSS[c]!)).toBeLessThan(1e-4 * (1 + Math.abs(fdSS[c]!)));
            expect(Math.abs(f.dtt[c]! - fdTT[c]!)).toBeLessThan(1e-4 * (1 + Math.abs(fdTT[c]!)));
          }
          expect(f.hasSecondDerivatives).toBe(true);
        },
      ),
      { seed: SEED, numRuns: 200 },
    );
  });

  it("the first-order frame (what pointAt uses) is bit-identical to frameAt's point, tangents and normal, poles included", () => {
    const coord = fc.double({ min: -2, max: 2, noNaN: true });
    const arb = fc
      .record({ m: fc.integer({ min: 1, max: 5 }), n: fc.integer({ min: 1, max: 5 }) })
      .chain(({ m, n }) =>
        fc
          .array(coord, { minLength: (m + 1) * (n + 1) * 3, maxLength: (m + 1) * (n + 1) * 3 })
          .map((pts) => createPatch(m, n, pts)),
      );
    const full = createSurfaceFrame(),
      first = createSurfaceFrame();
    const pole = getModel('collapsed-edge').patches[0]!;
    const check = (patch: BezierPatch, s: number, t: number): void => {
      const base = baseSurfaceFromPatch(patch);
      base.frameAt(s, t, full);
      base.pointFrameAt!(s, t, first);
      for (const key of ['point', 'ds', 'dt', 'normal'] as const) expect([...first[key]]).toEqual([...full[key]]);
      expect(first.hasSecondDerivatives).toBe(false);
    };
    for (const [s, t] of [
      [0, 0],
      [0.5, 1],
      [1, 1],
      [0.3, 0.7],
    ] as const)
      check(pole, s, t);
    fc.assert(
      fc.property(arb, inner, inner, (patch, s, t) => check(patch, s, t)),
      { seed: SEED, numRuns: 200 },
    );
  });

  it('a pole (collapsed edge) still gives a finite unit normal', () => {
    // t = 1 row collapsed to one point: ∂P/∂s vanishes there.
    const pts: number[] = [];
    for (let j = 0; j < 4; j++)
      for (let i = 0; i < 4; i++) pts.push(j === 3 ? 0.5 : i / 3, j === 3 ? 1 : j / 3, j === 3 ? 0.2 : 0);
    const surface = displacedPatches([createPatch(3, 3, pts)], createProceduralField('waves'), { amplitude: 0.1 })[0]!;
    const p = new Float64Array(3),
      n = new Float64Array(3);
    for (const s of [0, 0.3, 0.5, 1]) {
      surface.pointAndNormalAt(s, 1, p, n);
      expect(n.every(Number.isFinite)).toBe(true);
      expect(Math.hypot(n[0]!, n[1]!, n[2]!)).toBeCloseTo(1, 9);
    }
  });
});

/** Two triangles over the rectangle R, displaced corners: the flat approximation the splitter would accept. */
function rectMesh(
  surface: { pointAt(s: number, t: number, out: Float64Array): Float64Array },
  s0: number,
  s1: number,
  t0: number,
  t1: number,
): Mesh {
  const q = new Float64Array(3);
  const corners = [
    [s0, t0],
    [s1, t0],
    [s1, t1],
    [s0, t1],
  ] as const;
  const positions = new Float32Array(12);
  const params = new Float32Array(8);
  corners.forEach(([s, t], k) => {
    surface.pointAt(s, t, q);
    positions.set(q, k * 3);
    params.set([s, t], k * 2);
  });
  return {
    positions,
    normals: new Float32Array(12),
    params,
    patchIds: new Uint32Array(4),
    indices: Uint32Array.from([0, 1, 2, 0, 2, 3]),
  };
}

describe('displacementBoundOver', () => {
  it('bounds the measured deviation of the two flat triangles over a rectangle, on a plane (base error 0)', () => {
    const fields = [
      createProceduralField('waves'),
      heightFieldFromMap(proceduralHeightMap('noise', 32, 32)),
      createProceduralField('ridges'),
    ];
    fc.assert(
      fc.property(
        fc.constantFrom(0, 1, 2),
        inner,
        inner,
        fc.double({ min: 1e-3, max: 0.5, noNaN: true }),
        fc.double({ min: 1e-3, max: 0.5, noNaN: true }),
        fc.boolean(),
        (fi, s, t, w, h, shift) => {
          const s0 = Math.min(s, 1 - w),
            t0 = Math.min(t, 1 - h);
          const opts = shift ? { amplitude: 0.3, tangentS: 0.05, tangentT: 0.02 } : { amplitude: 0.3 };
          const surface = createDisplacedSurface(plane(1, 2), fields[fi]!, opts);
          const spread = { normalSpread: 0, maxTangentS: 1, maxTangentT: 2, tangentSSpread: 0, tangentTSpread: 0 };
          const bound = surface.displacementBoundOver(s0, s0 + w, t0, t0 + h, spread);
          const measured = measureDisplacedError([surface], rectMesh(surface, s0, s0 + w, t0, t0 + h), {
            samplesPerEdge: 24,
          }).maxError;
          // float32 mesh positions: a little slack
          expect(measured).toBeLessThanOrEqual(bound + 1e-6);
        },
      ),
      { seed: SEED, numRuns: 200 },
    );
  });

  it('the general bound formula: range·max|W| + max|h − c|·spread(W)', () => {
    const d = resolveDisplacementOptions({ amplitude: -2, offset: 0.5, tangentS: 1, tangentT: 0 });
    const spread = { normalSpread: 0.1, maxTangentS: 3, maxTangentT: 7, tangentSSpread: 0.5, tangentTSpread: 9 };
    // range 0.4 · (2 + 1·3) + max(|0.2 − 0.5|, |0.6 − 0.5|) · (2·0.1 + 1·0.5)
    expect(displacementBound(0.2, 0.6, d, spread)).toBeCloseTo(0.4 * 5 + 0.3 * 0.7, 12);
    expect(displacementBound(0.3, 0.3, resolveDisplacementOptions({ amplitude: 1 }))).toBe(0);
  });

  it('spike: a midpoint-style check sees a flat mesh, the mipmap bound sees the peak, and the measured error agrees with the bound', () => {
    const A = 0.5;
    const surface = createDisplacedSurface(plane(1, 1), heightFieldFromMap(proceduralHeightMap('spike', 256)), {
      amplitude: A,
    });
    // Depth-5 cell containing the spike, and its midpoint-rule samples: corners, edge midpoints, centre.
    const n = 32;
    const i = Math.floor(SPIKE_CENTER_S * n),
      j = Math.floor(SPIKE_CENTER_T * n);
    const q = new Float64Array(3);
    for (const [a, b] of [
      [0, 0],
      [0.5, 0],
      [1, 0],
      [0, 0.5],
      [0.5, 0.5],
      [1, 0.5],
      [0, 1],
      [0.5, 1],
      [1, 1],
    ] as const) {
      expect(surface.pointAt((i + a) / n, (j + b) / n, q)[2]).toBe(0);
    }
    const bound = surface.displacementBoundOver(i / n, (i + 1) / n, j / n, (j + 1) / n);
    expect(bound).toBe(A);
    const mesh = rectMesh(surface, i / n, (i + 1) / n, j / n, (j + 1) / n);
    // Half-texel sample spacing finds the peak (a fixed 6 samples per edge would catch it only by luck).
    const dense = measureDisplacedError([surface], mesh, { maxParamSpacing: 0.5 / 256 });
    expect(dense.maxError).toBeGreaterThan(0.5 * A);
    expect(dense.maxError).toBeLessThanOrEqual(bound + 1e-6);
    expect(Math.abs(dense.worstS - SPIKE_CENTER_S)).toBeLessThan(1 / 256);
    // A cell away from the spike: bound 0, so the mipmap rule accepts it at once.
    expect(surface.displacementBoundOver((i + 2) / n, (i + 3) / n, j / n, (j + 1) / n)).toBe(0);
  });

  it('measureDisplacedError rejects a mesh naming a patch it was not given', () => {
    const surface = createDisplacedSurface(plane(1, 1), createProceduralField('waves'), { amplitude: 1 });
    const mesh = rectMesh(surface, 0, 1, 0, 1);
    mesh.patchIds[0] = 3;
    expect(() => measureDisplacedError([surface], mesh)).toThrow(/names patch 3, but only 1 surfaces/);
    expect(() => measureDisplacedError([surface], mesh, { maxParamSpacing: 0 })).toThrow(/maxParamSpacing must be > 0/);
  });
});

describe('baseSpreadOfSubPatch (certified base terms for curved patches)', () => {
  const coord = fc.double({ min: -1, max: 1, noNaN: true });
  /** A patch of degree m×n: a grid plus random offsets (amount sets how curved it gets). */
  const arbPatch = (amount: number) =>
    fc.record({ m: fc.integer({ min: 1, max: 4 }), n: fc.integer({ min: 1, max: 4 }) }).chain(({ m, n }) =>
      fc
        .array(fc.tuple(coord, coord, coord), { minLength: (m + 1) * (n + 1), maxLength: (m + 1) * (n + 1) })
        .map((off) =>
          createPatch(
            m,
            n,
            off.flatMap(([x, y, z], k) => [
              (k % (m + 1)) / m + amount * x,
              Math.floor(k / (m + 1)) / n + amount * y,
              amount * z,
            ]),
          ),
        ),
    );
  const arbRect = fc
    .record({
      s: fc.double({ min: 0, max: 0.9, noNaN: true }),
      t: fc.double({ min: 0, max: 0.9, noNaN: true }),
      w: fc.double({ min: 0.01, max: 1, noNaN: true }),
      h: fc.double({ min: 0.01, max: 1, noNaN: true }),
    })
    .map(({ s, t, w, h }) => ({ s0: s, s1: Math.min(1, s + w), t0: t, t1: Math.min(1, t + h) }));

  it('bounds the spread of normals and tangents and the tangent lengths sampled over the sub-rectangle', () => {
    const d = createPatchDerivatives();
    const q = new Float64Array(16 * 16 * 3);
    const spread = createBaseSpread();
    fc.assert(
      fc.property(fc.oneof(arbPatch(0.1), arbPatch(0.6)), arbRect, (patch, r) => {
        subPatchControlPoints(patch, r.s0, r.s1, r.t0, r.t1, q);
        baseSpreadOfSubPatch(q, patch.degreeS, patch.degreeT, r.s1 - r.s0, r.t1 - r.t0, spread);
        const N: number[][] = [],
          S: number[][] = [],
          T: number[][] = [];
        const k = 8;
        for (let b = 0; b <= k; b++) {
          for (let a = 0; a <= k; a++) {
            const s = r.s0 + ((r.s1 - r.s0) * a) / k,
              t = r.t0 + ((r.t1 - r.t0) * b) / k;
            evaluatePatchDerivatives(patch, s, t, d);
            S.push([...d.ds]);
            T.push([...d.dt]);
            N.push([...patchNormal(patch, s, t, new Float64Array(3))]);
          }
        }
        const diam = (vs: number[][]) => {
          let m = 0;
          for (const a of vs)
            for (const b of vs) m = Math.max(m, Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!));
          return m;
        };
        const longest = (vs: number[][]) => Math.max(...vs.map((v) => Math.hypot(v[0]!, v[1]!, v[2]!)));
        const tol = 1e-9 * (1 + spread.maxTangentS + spread.maxTangentT);
        expect(diam(N)).toBeLessThanOrEqual(spread.normalSpread + 1e-9);
        expect(longest(S)).toBeLessThanOrEqual(spread.maxTangentS + tol);
        expect(longest(T)).toBeLessThanOrEqual(spread.maxTangentT + tol);
        expect(diam(S)).toBeLessThanOrEqual(spread.tangentSSpread + tol);
        expect(diam(T)).toBeLessThanOrEqual(spread.tangentTSpread + tol);
      }),
      { seed: SEED, numRuns: 150 },
    );
  });

  it('is tight where it should be: a plane has no normal spread, and spreads shrink with the rectangle', () => {
    const flat = createPatch(
      3,
      3,
      Array.from({ length: 16 }, (_, k) => [(k % 4) / 3, Math.floor(k / 4) / 3, 0]).flat(),
    );
    const q = new Float64Array(48);
    const spread = createBaseSpread();
    baseSpreadOfSubPatch(subPatchControlPoints(flat, 0.2, 0.7, 0.1, 0.4, q), 3, 3, 0.5, 0.3, spread);
    expect(spread.normalSpread).toBeLessThan(1e-9);
    expect(spread.maxTangentS).toBeCloseTo(1, 9);
    expect(spread.tangentSSpread).toBeLessThan(1e-9);
    const bowl = createPatch(
      2,
      2,
      [0, 0, 0, 0.5, 0, 0.5, 1, 0, 0, 0, 0.5, 0.5, 0.5, 0.5, 1, 1, 0.5, 0.5, 0, 1, 0, 0.5, 1, 0.5, 1, 1, 0],
    );
    const q2 = new Float64Array(27);
    const sizes = [0.5, 0.25, 0.125, 0.0625].map(
      (w) =>
        baseSpreadOfSubPatch(
          subPatchControlPoints(bowl, 0.5 - w / 2, 0.5 + w / 2, 0.5 - w / 2, 0.5 + w / 2, q2),
          2,
          2,
          w,
          w,
          createBaseSpread(),
        ).normalSpread,
    );
    for (let k = 1; k < sizes.length; k++) expect(sizes[k]!).toBeLessThan(0.6 * sizes[k - 1]!);
  });

  it('with it, the displacement bound covers the extra deviation that displacement adds on curved patches', () => {
    const q = new Float64Array(16 * 16 * 3);
    const spread = createBaseSpread();
    const fields = [
      createProceduralField('waves'),
      heightFieldFromMap(proceduralHeightMap('noise', 32, 32, { seed: 4 })),
    ];
    const pb = new Float64Array(3),
      pd = new Float64Array(3);
    fc.assert(
      fc.property(arbPatch(0.3), arbRect, fc.constantFrom(0, 1), fc.boolean(), (patch, r, fi, shift) => {
        const base = baseSurfaceFromPatch(patch);
        const surface = createDisplacedSurface(
          base,
          fields[fi]!,
          shift ? { amplitude: 0.2, offset: 0.5, tangentS: 0.05, tangentT: -0.04 } : { amplitude: 0.2 },
        );
        subPatchControlPoints(patch, r.s0, r.s1, r.t0, r.t1, q);
        baseSpreadOfSubPatch(q, patch.degreeS, patch.degreeT, r.s1 - r.s0, r.t1 - r.t0, spread);
        const bound = surface.displacementBoundOver(r.s0, r.s1, r.t0, r.t1, spread);
        // Corners of the rectangle on P and on D; the two triangles share the diagonal (s0,t0)-(s1,t1).
        const cs = [
          [r.s0, r.t0],
          [r.s1, r.t0],
          [r.s1, r.t1],
          [r.s0, r.t1],
        ] as const;
        const frame = createSurfaceFrame();
        const P = cs.map(([s, t]) => [...base.frameAt(s, t, frame).point]);
        const D = cs.map(([s, t]) => [...surface.pointAt(s, t, new Float64Array(3))]);
        let worstExtra = -Infinity;
        const k = 12;
        for (let b = 0; b <= k; b++) {
          for (let a = 0; a <= k; a++) {
            const u = a / k,
              v = b / k;
            // triangle (0,1,2) below the diagonal (u ≥ v), (0,2,3) above
            const w = u >= v ? [1 - u, u - v, v, 0] : [1 - v, 0, u, v - u];
            const s = r.s0 + (r.s1 - r.s0) * u,
              t = r.t0 + (r.t1 - r.t0) * v;
            pb.set(base.frameAt(s, t, frame).point);
            surface.pointAt(s, t, pd);
            const lerp = (X: number[][], c: number) => w.reduce((acc, wi, i) => acc + wi * X[i]![c]!, 0);
            const eBase = Math.hypot(pb[0]! - lerp(P, 0), pb[1]! - lerp(P, 1), pb[2]! - lerp(P, 2));
            const eDisp = Math.hypot(pd[0]! - lerp(D, 0), pd[1]! - lerp(D, 1), pd[2]! - lerp(D, 2));
            worstExtra = Math.max(worstExtra, eDisp - eBase);
          }
        }
        expect(worstExtra).toBeLessThanOrEqual(bound + 1e-9);
      }),
      { seed: SEED, numRuns: 150 },
    );
  });
});

/** An (n+1)² grid per patch, positions from evaluatePatch (the base mesh a uniform mode makes). */
function gridMesh(patches: readonly BezierPatch[], n: number): Mesh {
  const per = (n + 1) * (n + 1);
  const positions = new Float32Array(patches.length * per * 3),
    params = new Float32Array(patches.length * per * 2);
  const patchIds = new Uint32Array(patches.length * per),
    indices: number[] = [];
  const q = new Float64Array(3);
  patches.forEach((patch, p) => {
    for (let b = 0; b <= n; b++) {
      for (let a = 0; a <= n; a++) {
        const v = p * per + b * (n + 1) + a;
        positions.set(evaluatePatch(patch, a / n, b / n, q), v * 3);
        params.set([a / n, b / n], v * 2);
        patchIds[v] = p;
        if (a < n && b < n) indices.push(v, v + 1, v + n + 2, v, v + n + 2, v + n + 1);
      }
    }
  });
  return {
    positions,
    normals: new Float32Array(positions.length),
    params,
    patchIds,
    indices: Uint32Array.from(indices),
  };
}

describe('displaceMesh', () => {
  // Two gently curved bicubic patches side by side, sharing the edge x = 1 (same control points).
  const row = (x0: number) =>
    Array.from({ length: 16 }, (_, k) => {
      const i = k % 4,
        j = Math.floor(k / 4);
      const x = x0 + i / 3,
        y = j / 3;
      return [x, y, 0.2 * Math.sin(x) * Math.cos(y)];
    }).flat();
  const patches = [createPatch(3, 3, row(0)), createPatch(3, 3, row(1))];
  const field = createProceduralField('noise', { seed: 12 });

  it('moves every vertex to D(s, t) with the recomputed normal of its patch', () => {
    const base = gridMesh(patches, 6);
    const surfaces = displacedPatches(patches, field, { amplitude: 0.1 });
    const out = displaceMesh(base, surfaces, { weldBorders: false });
    const p = new Float64Array(3),
      n = new Float64Array(3);
    for (let v = 0; v < base.patchIds.length; v++) {
      surfaces[base.patchIds[v]!]!.pointAndNormalAt(base.params[v * 2]!, base.params[v * 2 + 1]!, p, n);
      for (let c = 0; c < 3; c++) {
        expect(out.positions[v * 3 + c]).toBeCloseTo(p[c]!, 6);
        expect(out.normals[v * 3 + c]).toBeCloseTo(n[c]!, 6);
      }
    }
    expect(out.indices).toBe(base.indices);
    expect(out.params).toBe(base.params);
  });

  it('opens the shared border without welding (each patch samples its own (s, t)) and closes it with welding', () => {
    const base = gridMesh(patches, 6);
    const surfaces = displacedPatches(patches, field, { amplitude: 0.1 });
    // vertex (6, b) of patch 0 and (0, b) of patch 1 share a base position
    const pairs = Array.from({ length: 7 }, (_, b) => [b * 7 + 6, 49 + b * 7] as const);
    for (const [a, b] of pairs)
      for (let c = 0; c < 3; c++) expect(base.positions[a * 3 + c]).toBe(base.positions[b * 3 + c]);
    const gap = (m: Mesh) =>
      Math.max(
        ...pairs.map(([a, b]) =>
          Math.hypot(
            m.positions[a * 3]! - m.positions[b * 3]!,
            m.positions[a * 3 + 1]! - m.positions[b * 3 + 1]!,
            m.positions[a * 3 + 2]! - m.positions[b * 3 + 2]!,
          ),
        ),
      );
    expect(gap(displaceMesh(base, surfaces, { weldBorders: false }))).toBeGreaterThan(1e-3);
    const welded = displaceMesh(base, surfaces);
    expect(gap(welded)).toBe(0);
    for (const [a] of pairs)
      expect(Math.hypot(welded.normals[a * 3]!, welded.normals[a * 3 + 1]!, welded.normals[a * 3 + 2]!)).toBeCloseTo(
        1,
        6,
      );
  });

  it('names the rules', () => {
    expect(parseDisplacementRule(' mipmap')).toBe('mipmap');
    expect(() => parseDisplacementRule('bound')).toThrow(
      /unknown displacement rule "bound"; choose one of midpoint, mipmap, subpixel/,
    );
  });
});
