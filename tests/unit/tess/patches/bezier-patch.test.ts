import { describe, expect, it, vi } from 'vitest';
import * as fc from 'fast-check';
import {
  MAX_PATCH_DEGREE,
  createPatch,
  createPatchDerivatives,
  evaluatePatch,
  evaluatePatchDerivatives,
  evaluatePatchTThenS,
  patchNormal,
  patchNormalMethod,
  sCurvePointsAt,
  subPatchControlPoints,
  tCurvePointsAt,
  type BezierPatch,
} from '../../../../src/tess/patches/bezier-patch.ts';
import { convexHull, hullVolume, isInsideHull } from '../../../../src/tess/core/convex-hull.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import {
  MODEL_NAMES,
  TEASET_MODEL_NAMES,
  collapsedEdgePatch,
  getModel,
} from '../../../../src/tess/patches/models/index.ts';

// Heavy property and whole-teapot checks; the machine running them may be shared.
vi.setConfig({ testTimeout: 60_000 });

const SEED = 20260513;
const coord = fc.double({ min: -10, max: 10, noNaN: true, noDefaultInfinity: true });
const unit = fc.double({ min: 0, max: 1, noNaN: true });

/** A random patch of degree m×n with coordinates in [-10, 10]. */
const arbPatch = fc
  .record({ m: fc.integer({ min: 1, max: 5 }), n: fc.integer({ min: 1, max: 5 }) })
  .chain(({ m, n }) =>
    fc
      .array(coord, { minLength: (m + 1) * (n + 1) * 3, maxLength: (m + 1) * (n + 1) * 3 })
      .map((pts) => createPatch(m, n, pts)),
  );

function dist(a: Float64Array, b: Float64Array): number {
  return Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!);
}

describe('createPatch', () => {
  it('rejects wrong point counts, degrees and non-finite values with a message that states the rule', () => {
    expect(() => createPatch(3, 3, new Float64Array(47))).toThrow(/16 control points \(48 numbers\), got 47/);
    expect(() => createPatch(0, 3, new Float64Array(12))).toThrow(TessInputError);
    expect(() => createPatch(MAX_PATCH_DEGREE + 1, 1, [])).toThrow(/from 1 to 15/);
    expect(() => createPatch(1, 1, [0, 0, 0, 1, 0, 0, 0, 1, 0, NaN, 1, 0])).toThrow(/control point 3 has a non-finite/);
  });
});

describe('evaluatePatch', () => {
  it('interpolates the four corner control points', () => {
    const patch = getModel('teapot').patches[5]!;
    const out = new Float64Array(3);
    const corner = (i: number, j: number): number[] =>
      Array.from(patch.points.slice((j * 4 + i) * 3, (j * 4 + i) * 3 + 3));
    expect(Array.from(evaluatePatch(patch, 0, 0, out))).toEqual(corner(0, 0));
    expect(Array.from(evaluatePatch(patch, 1, 0, out))).toEqual(corner(3, 0));
    expect(Array.from(evaluatePatch(patch, 0, 1, out))).toEqual(corner(0, 3));
    expect(Array.from(evaluatePatch(patch, 1, 1, out))).toEqual(corner(3, 3));
  });

  it('s-then-t equals t-then-s (the lecture: either order gives the same point)', () => {
    const a = new Float64Array(3);
    const b = new Float64Array(3);
    fc.assert(
      fc.property(arbPatch, unit, unit, (patch, s, t) => {
        evaluatePatch(patch, s, t, a);
        evaluatePatchTThenS(patch, s, t, b);
        expect(dist(a, b)).toBeLessThanOrEqual(1e-12 * 30);
      }),
      { seed: SEED, numRuns: 500 },
    );
  });

  it('the step-by-step points (s-curves at s, or t-curves at t) lead to the same surface point', () => {
    const patch = getModel('teacup').patches[3]!;
    const Q = sCurvePointsAt(patch, 0.3, new Float64Array(12));
    const R = tCurvePointsAt(patch, 0.7, new Float64Array(12));
    const viaQ = evaluatePatch(createPatch(3, 1, [...Q, ...Q]), 0.7, 0, new Float64Array(3)); // the t-curve through Q
    const viaR = evaluatePatch(createPatch(3, 1, [...R, ...R]), 0.3, 0, new Float64Array(3)); // the s-curve through R
    const direct = evaluatePatch(patch, 0.3, 0.7, new Float64Array(3));
    expect(dist(viaQ, direct)).toBeLessThan(1e-12);
    expect(dist(viaR, direct)).toBeLessThan(1e-12);
  });

  it('matches the Bernstein sum Σ B_i(s) B_j(t) P_ij', () => {
    const out = new Float64Array(3);
    const bern = (d: number, i: number, u: number): number => {
      let c = 1;
      for (let q = 1; q <= i; q++) c = (c * (d - i + q)) / q;
      return c * u ** i * (1 - u) ** (d - i);
    };
    fc.assert(
      fc.property(arbPatch, unit, unit, (patch, s, t) => {
        const { degreeS: m, degreeT: n, points } = patch;
        const ref = new Float64Array(3);
        for (let j = 0; j <= n; j++) {
          for (let i = 0; i <= m; i++) {
            const w = bern(m, i, s) * bern(n, j, t);
            for (let c = 0; c < 3; c++) ref[c]! += w * points[(j * (m + 1) + i) * 3 + c]!;
          }
        }
        expect(dist(evaluatePatch(patch, s, t, out), ref)).toBeLessThan(1e-10);
      }),
      { seed: SEED, numRuns: 200 },
    );
  });

  it('partial derivatives match central differences', () => {
    const d = createPatchDerivatives();
    const p = new Float64Array(3);
    const q = new Float64Array(3);
    const h = 1e-6;
    fc.assert(
      fc.property(
        arbPatch,
        fc.double({ min: 0.01, max: 0.99, noNaN: true }),
        fc.double({ min: 0.01, max: 0.99, noNaN: true }),
        (patch, s, t) => {
          evaluatePatchDerivatives(patch, s, t, d);
          evaluatePatch(patch, s + h, t, p);
          evaluatePatch(patch, s - h, t, q);
          for (let c = 0; c < 3; c++) expect(d.ds[c]!).toBeCloseTo((p[c]! - q[c]!) / (2 * h), 3);
          evaluatePatch(patch, s, t + h, p);
          evaluatePatch(patch, s, t - h, q);
          for (let c = 0; c < 3; c++) expect(d.dt[c]!).toBeCloseTo((p[c]! - q[c]!) / (2 * h), 3);
        },
      ),
      { seed: SEED, numRuns: 100 },
    );
  });

  it('subPatchControlPoints reproduces the surface on the sub-rectangle', () => {
    const a = new Float64Array(3);
    const b = new Float64Array(3);
    fc.assert(
      fc.property(arbPatch, unit, unit, unit, unit, unit, unit, (patch, sa, sb, ta, tb, u, v) => {
        const [s0, s1] = sa <= sb ? [sa, sb] : [sb, sa];
        const [t0, t1] = ta <= tb ? [ta, tb] : [tb, ta];
        const sub = createPatch(
          patch.degreeS,
          patch.degreeT,
          subPatchControlPoints(patch, s0, s1, t0, t1, new Float64Array(patch.points.length)),
        );
        evaluatePatch(sub, u, v, a);
        evaluatePatch(patch, s0 + (s1 - s0) * u, t0 + (t1 - t0) * v, b);
        expect(dist(a, b)).toBeLessThan(1e-9);
      }),
      { seed: SEED, numRuns: 300 },
    );
  });
});

describe('patchNormal', () => {
  const grid = 24;
  function checkUnitNormals(patches: readonly BezierPatch[]): number {
    const n = new Float64Array(3);
    let checked = 0;
    for (const patch of patches) {
      for (let a = 0; a <= grid; a++) {
        for (let b = 0; b <= grid; b++) {
          patchNormal(patch, a / grid, b / grid, n);
          const len = Math.hypot(n[0]!, n[1]!, n[2]!);
          if (!(Number.isFinite(len) && Math.abs(len - 1) < 1e-9)) {
            throw new Error(`normal at (${a / grid}, ${b / grid}) is ${Array.from(n).join(',')}`);
          }
          checked++;
        }
      }
    }
    return checked;
  }

  for (const name of TEASET_MODEL_NAMES) {
    it(`is finite and unit length on a dense grid with borders and poles: ${name}`, () => {
      expect(checkUnitNormals(getModel(name).patches)).toBe(getModel(name).patches.length * (grid + 1) ** 2);
    });
  }

  it('is finite and unit on every preset, and on random nets', () => {
    checkUnitNormals(
      MODEL_NAMES.filter((n) => !(TEASET_MODEL_NAMES as readonly string[]).includes(n)).flatMap(
        (n) => getModel(n).patches,
      ),
    );
    const n = new Float64Array(3);
    fc.assert(
      fc.property(arbPatch, unit, unit, (patch, s, t) => {
        patchNormal(patch, s, t, n);
        expect(Math.abs(Math.hypot(n[0]!, n[1]!, n[2]!) - 1)).toBeLessThan(1e-9);
      }),
      { seed: SEED, numRuns: 300 },
    );
  });

  it('at the teapot lid top and bottom poles equals the limit from inside the patch (pole fallback)', () => {
    const teapot = getModel('teapot');
    const atPole = new Float64Array(3);
    const near = new Float64Array(3);
    // Patches 20..23 (lid knob) and 28..31 (bottom) have their t = 0 edge collapsed to a point.
    for (const k of [20, 21, 22, 23, 28, 29, 30, 31]) {
      for (const s of [0, 0.3, 0.5, 1]) {
        patchNormal(teapot.patches[k]!, s, 0, atPole);
        patchNormal(teapot.patches[k]!, s, 1e-5, near);
        expect(dist(atPole, near)).toBeLessThan(1e-3);
      }
    }
    patchNormal(teapot.patches[20]!, 0.5, 0, atPole);
    expect(atPole[2]).toBeCloseTo(1, 9); // lid top faces up
    patchNormal(teapot.patches[28]!, 0.5, 0, atPole);
    expect(atPole[2]).toBeCloseTo(-1, 9); // bottom faces down
  });

  it('uses the fallback on the collapsed-edge preset (its plain cross product is zero at s = 0)', () => {
    const patch = collapsedEdgePatch();
    const d = evaluatePatchDerivatives(patch, 0, 0.5, createPatchDerivatives());
    const cross = Math.hypot(
      d.ds[1]! * d.dt[2]! - d.ds[2]! * d.dt[1]!,
      d.ds[2]! * d.dt[0]! - d.ds[0]! * d.dt[2]!,
      d.ds[0]! * d.dt[1]! - d.ds[1]! * d.dt[0]!,
    );
    expect(cross).toBe(0);
    const n = patchNormal(patch, 0, 0.5, new Float64Array(3));
    expect(n[2]).toBeCloseTo(1, 9);
  });

  it('reports which rule found the normal: cross product inside, twist at the lid pole', () => {
    const lid = getModel('teapot').patches[20]!;
    const n = new Float64Array(3);
    expect(patchNormalMethod(lid, 0.5, 0.5, n)).toBe('cross');
    expect(patchNormalMethod(lid, 0.5, 0, n)).toBe('twist');
    expect(patchNormalMethod(createPatch(1, 1, new Float64Array(12).fill(2)), 0.5, 0.5, n)).toBe('default');
  });

  it('gives +z for a fully degenerate net instead of NaN', () => {
    const n = patchNormal(createPatch(1, 1, new Float64Array(12).fill(2)), 0.5, 0.5, new Float64Array(3));
    expect(Array.from(n)).toEqual([0, 0, 1]);
  });
});

describe('convex hull property', () => {
  it('every surface point lies inside the hull of the control net (random nets)', () => {
    const p = new Float64Array(3);
    fc.assert(
      fc.property(arbPatch, fc.array(fc.tuple(unit, unit), { minLength: 20, maxLength: 20 }), (patch, samples) => {
        const hull = convexHull(patch.points);
        for (const [s, t] of samples) {
          evaluatePatch(patch, s, t, p);
          expect(isInsideHull(hull, p[0]!, p[1]!, p[2]!, 1e-9)).toBe(true);
        }
      }),
      { seed: SEED, numRuns: 200 },
    );
  });

  it('every surface point lies inside the hull on every model patch, including flat and degenerate ones', () => {
    const p = new Float64Array(3);
    for (const name of MODEL_NAMES) {
      for (const patch of getModel(name).patches) {
        const hull = convexHull(patch.points);
        for (let a = 0; a <= 10; a++) {
          for (let b = 0; b <= 10; b++) {
            evaluatePatch(patch, a / 10, b / 10, p);
            expect(isInsideHull(hull, p[0]!, p[1]!, p[2]!, 1e-9)).toBe(true);
          }
        }
      }
    }
  });

  it('can fail: a point pushed outside the net is reported outside', () => {
    const patch = getModel('bump').patches[0]!;
    const hull = convexHull(patch.points);
    expect(hull.kind).toBe('solid');
    expect(isInsideHull(hull, 0, 0, -0.01)).toBe(false); // below the base plane z = 0
    expect(isInsideHull(hull, 1.01, 0, 0)).toBe(false); // beside the net
    expect(isInsideHull(hull, 0, 0, 1.3)).toBe(false);
    expect(isInsideHull(hull, 0, 0, 0.5)).toBe(true);
  });

  it('hullVolume: a unit cube (with a point inside) holds 1, a flat net 0, and each half of a split patch less', () => {
    const cube = [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1, 0.5, 0.5, 0.5];
    expect(hullVolume(convexHull(cube), cube)).toBeCloseTo(1, 12);
    const flat = getModel('flat').patches[0]!;
    expect(hullVolume(convexHull(flat.points), flat.points)).toBe(0);
    const bump = getModel('bump').patches[0]!;
    const whole = hullVolume(convexHull(bump.points), bump.points);
    const left = subPatchControlPoints(bump, 0, 0.5, 0, 1, new Float64Array(48));
    expect(hullVolume(convexHull(left), left)).toBeLessThan(whole);
    expect(hullVolume(convexHull(left), left)).toBeGreaterThan(0);
  });
});
