/**
 * The certified bound of the sampled displaced error (displaced-error.ts): each piece of its proof
 * checked on random cases (the map's slopes, the covering radius, the displaced surface's
 * variation), then the whole: a denser measurement nested in the coarse one always lands in
 * [coarse sampled max, coarse bound], per triangle and overall, in world units and in pixels, on
 * the procedural maps over the teapot's and other patches; and the bound is not vacuous.
 */
import { describe, expect, it } from 'vitest';
import * as fc from 'fast-check';
import { makeCamera } from '../../../../src/tess/core/camera.ts';
import type { Mesh } from '../../../../src/tess/core/mesh.ts';
import { displacedPatches } from '../../../../src/tess/displacement/displaced-patch.ts';
import { measureDisplacedError, vertexCoveringRadius } from '../../../../src/tess/displacement/displaced-error.ts';
import { sampleHeight } from '../../../../src/tess/displacement/height-map.ts';
import { heightFieldFromMap } from '../../../../src/tess/displacement/minmax-mipmap.ts';
import { proceduralHeightField } from '../../../../src/tess/displacement/procedural-fields.ts';
import { type ProceduralHeightName, createProceduralField } from '../../../../src/tess/displacement/procedural-maps.ts';
import type { BezierPatch } from '../../../../src/tess/patches/bezier-patch.ts';
import { getModel } from '../../../../src/tess/patches/models/index.ts';
import { tessellateAdaptive } from '../../../../src/tess/surfaces/adaptive-tessellate.ts';
import { tessellateUniform } from '../../../../src/tess/surfaces/uniform-tessellate.ts';
import { arbHeightMap } from '../../support/height-map-fixtures.ts';

const unit = fc.double({ min: 0, max: 1, noNaN: true });

describe('the pieces of the proof', () => {
  it('slopeOver bounds |h(p) − h(q)| / |p − q| inside the rectangle, on random maps', () => {
    fc.assert(
      fc.property(arbHeightMap(12), fc.array(unit, { minLength: 8, maxLength: 8 }), (map, u) => {
        const field = heightFieldFromMap(map);
        const s0 = Math.min(u[0]!, u[1]!) * 1.2 - 0.1,
          s1 = Math.max(u[0]!, u[1]!) * 1.2 - 0.1,
          t0 = Math.min(u[2]!, u[3]!) * 1.2 - 0.1,
          t1 = Math.max(u[2]!, u[3]!) * 1.2 - 0.1;
        const slope = field.slopeOver!(s0, s1, t0, t1);
        const at = (a: number, b: number): [number, number] => [s0 + a * (s1 - s0), t0 + b * (t1 - t0)];
        const [ps, pt] = at(u[4]!, u[5]!);
        const [qs, qt] = at(u[6]!, u[7]!);
        const dh = Math.abs(sampleHeight(map, ps, pt) - sampleHeight(map, qs, qt));
        expect(dh).toBeLessThanOrEqual(slope * Math.hypot(ps - qs, pt - qt) + 1e-6);
      }),
      { seed: 14, numRuns: 400 },
    );
  });

  it('every point of a triangle is within vertexCoveringRadius of a vertex', () => {
    fc.assert(
      fc.property(fc.array(unit, { minLength: 8, maxLength: 8 }), (u) => {
        const [sa, ta, sb, tb, sc, tc] = u as [number, number, number, number, number, number];
        let a = u[6]!,
          b = u[7]!;
        if (a + b > 1) [a, b] = [1 - a, 1 - b];
        const ps = sa + a * (sb - sa) + b * (sc - sa),
          pt = ta + a * (tb - ta) + b * (tc - ta);
        const nearest = Math.min(
          Math.hypot(ps - sa, pt - ta),
          Math.hypot(ps - sb, pt - tb),
          Math.hypot(ps - sc, pt - tc),
        );
        expect(nearest).toBeLessThanOrEqual(vertexCoveringRadius(sa, ta, sb, tb, sc, tc) * (1 + 1e-9) + 1e-12);
      }),
      { seed: 15, numRuns: 2000 },
    );
    // Tight where it should be: the equilateral triangle's circumcentre, the right triangle's hypotenuse midpoint.
    expect(vertexCoveringRadius(0, 0, 1, 0, 0.5, Math.sqrt(3) / 2)).toBeCloseTo(1 / Math.sqrt(3), 12);
    expect(vertexCoveringRadius(0, 0, 1, 0, 0, 1)).toBeCloseTo(Math.SQRT2 / 2, 12);
  });

  it('variationBoundOver bounds |D(p) − D(q) − J(p − q)| on the teapot, with and without J, tangent shifts and offsets', () => {
    const teapot = getModel('teapot').patches;
    const fields = (['spike', 'noise', 'bumps'] as const).map((name) => proceduralHeightField(name));
    fc.assert(
      fc.property(
        fc.integer({ min: 0, max: teapot.length - 1 }),
        fc.integer({ min: 0, max: fields.length - 1 }),
        fc.array(unit, { minLength: 14, maxLength: 14 }),
        fc.boolean(),
        fc.boolean(),
        (patch, f, u, withJ, shifted) => {
          const [surface] = displacedPatches([teapot[patch]!], fields[f]!, {
            amplitude: 0.3 * (u[12]! - 0.5),
            ...(shifted ? { offset: 0.5, tangentS: 0.02, tangentT: -0.03 } : {}),
          });
          const size = 10 ** (-3 * u[0]!);
          const s0 = u[1]! * (1 - size),
            t0 = u[2]! * (1 - size);
          const s1 = s0 + size * (0.2 + 0.8 * u[3]!),
            t1 = t0 + size * (0.2 + 0.8 * u[4]!);
          const ps = s0 + u[5]! * (s1 - s0),
            pt = t0 + u[6]! * (t1 - t0);
          const qs = s0 + u[7]! * (s1 - s0),
            qt = t0 + u[8]! * (t1 - t0);
          const J = Float64Array.from({ length: 6 }, (_, k) => 4 * (u[9 + (k % 3)]! - 0.5) * (k < 3 ? 1 : -1));
          const p = surface!.pointAt(ps, pt, new Float64Array(3));
          const q = surface!.pointAt(qs, qt, new Float64Array(3));
          const ds = ps - qs,
            dt = pt - qt;
          const moved = Math.hypot(...[0, 1, 2].map((c) => p[c]! - q[c]! - (withJ ? J[c]! * ds + J[3 + c]! * dt : 0)));
          const bound = surface!.variationBoundOver(s0, s1, t0, t1, Math.hypot(ds, dt), withJ ? J : null);
          expect(moved).toBeLessThanOrEqual(bound + 1e-12);
        },
      ),
      { seed: 16, numRuns: 600 },
    );
  });
});

/** The coarse measurement and one with `refine` × the steps (its samples include the coarse ones). */
function bracket(
  patches: readonly BezierPatch[],
  mesh: Mesh,
  name: ProceduralHeightName,
  amplitude: number,
  kMin: number,
  camera?: ReturnType<typeof makeCamera>,
  refine = 4,
): { coarse: number; dense: number; bound: number; perTriangleHolds: boolean } {
  const surfaces = displacedPatches(patches, proceduralHeightField(name), { amplitude });
  const n = mesh.indices.length / 3;
  const coarseMax = new Float32Array(n),
    coarseBound = new Float32Array(n),
    denseMax = new Float32Array(n);
  const view = camera ? { camera } : {};
  const coarse = measureDisplacedError(surfaces, mesh, {
    samplesPerEdge: kMin,
    triangleMax: coarseMax,
    triangleBound: coarseBound,
    ...view,
  });
  const dense = measureDisplacedError(surfaces, mesh, {
    samplesPerEdge: kMin * refine,
    triangleMax: denseMax,
    ...view,
  });
  let perTriangleHolds = true;
  for (let tri = 0; tri < n; tri++) {
    if (!(coarseMax[tri]! <= denseMax[tri]! && denseMax[tri]! <= coarseBound[tri]!)) perTriangleHolds = false;
  }
  return { coarse: coarse.maxError, dense: dense.maxError, bound: coarse.maxErrorBound, perTriangleHolds };
}

describe('a denser measurement lands between the sampled max and the bound', () => {
  const teapot = getModel('teapot').patches;
  const maps: ProceduralHeightName[] = ['spike', 'spikes', 'bumps', 'ridges', 'noise', 'text', 'waves'];

  it.each(maps)('%s on the teapot, adaptive under the mipmap rule (world units)', (name) => {
    const field = proceduralHeightField(name);
    const { mesh } = tessellateAdaptive(teapot, {
      tolerance: 0.05,
      displacement: { field, amplitude: 0.1, rule: 'mipmap' },
      maxLeaves: 1 << 14,
    });
    const r = bracket(teapot, mesh, name, 0.1, 1);
    expect(r.perTriangleHolds).toBe(true);
    expect(r.coarse).toBeLessThanOrEqual(r.dense);
    expect(r.dense).toBeLessThanOrEqual(r.bound);
    expect(Number.isFinite(r.bound)).toBe(true);
  });

  it.each([
    ['wave', 'noise', 0.2],
    ['teacup', 'ridges', 0.05],
    ['saddle', 'waves', -0.15],
    ['collapsed-edge', 'bumps', 0.1],
  ] as const)('%s with %s, a uniform grid (midpoint-rule meshes miss the peaks)', (model, name, amplitude) => {
    const patches = getModel(model).patches;
    const mesh = tessellateUniform(patches, 6, 6, {
      displacement: { field: proceduralHeightField(name), amplitude },
    });
    const r = bracket(patches, mesh, name, amplitude, 2);
    expect(r.perTriangleHolds).toBe(true);
    expect(r.coarse).toBeLessThanOrEqual(r.dense);
    expect(r.dense).toBeLessThanOrEqual(r.bound);
  });

  it('in pixels through a camera, the bound is in pixels too', () => {
    const camera = makeCamera({ eye: [0, -9, 5], target: [0, 0, 1.5], up: [0, 0, 1], fovYDeg: 35, heightPx: 300 });
    const mesh = tessellateUniform(teapot, 8, 8, {
      displacement: { field: proceduralHeightField('bumps'), amplitude: 0.1 },
    });
    const r = bracket(teapot, mesh, 'bumps', 0.1, 2, camera);
    expect(r.perTriangleHolds).toBe(true);
    expect(r.dense).toBeLessThanOrEqual(r.bound);
    // A pixel is far bigger than a world unit is here: a world-unit bound would be the wrong size.
    const world = bracket(teapot, mesh, 'bumps', 0.1, 2);
    expect(r.bound / world.bound).toBeGreaterThan(10);
  });

  it('an analytic field (no slopes) still gets a finite, holding bound from its height range', () => {
    const field = createProceduralField('bumps');
    const patches = getModel('wave').patches;
    const mesh = tessellateUniform(patches, 8, 8, { displacement: { field, amplitude: 0.1 } });
    const surfaces = displacedPatches(patches, field, { amplitude: 0.1 });
    const coarse = measureDisplacedError(surfaces, mesh, { samplesPerEdge: 2 });
    const dense = measureDisplacedError(surfaces, mesh, { samplesPerEdge: 8 });
    expect(Number.isFinite(coarse.maxErrorBound)).toBe(true);
    expect(coarse.maxError).toBeLessThanOrEqual(dense.maxError);
    expect(dense.maxError).toBeLessThanOrEqual(coarse.maxErrorBound);
  });
});

describe('tightening (boundRatio)', () => {
  /** The workbench's default displaced state: teapot, spike, amplitude 0.1, adaptive, tolerance 0.01, mipmap rule. */
  function defaultState(): { mesh: Mesh; surfaces: ReturnType<typeof displacedPatches> } {
    const teapot = getModel('teapot').patches;
    const field = proceduralHeightField('spike');
    const { mesh } = tessellateAdaptive(teapot, {
      tolerance: 0.01,
      displacement: { field, amplitude: 0.1, rule: 'mipmap' },
    });
    return { mesh, surfaces: displacedPatches(teapot, field, { amplitude: 0.1 }) };
  }
  /** The workbench's estimate (workbench-jobs.ts): every 4 texels, tightened to 1.75 × the sampled max. */
  const estimate = { maxParamSpacing: 4 / 256, samplesPerEdge: 1, boundRatio: 1.75 };

  it('on the workbench’s default displaced state the bound ends within 2× the sampled max, so within 2× the truth', () => {
    const { mesh, surfaces } = defaultState();
    const report = measureDisplacedError(surfaces, mesh, estimate);
    expect(report.maxErrorBound).toBeGreaterThanOrEqual(report.maxError);
    expect(report.maxErrorBound).toBeLessThanOrEqual(2 * report.maxError);
    // The spike's slivers hold the largest error: a real one, not the flat mesh's rounding.
    expect(report.maxError).toBeGreaterThan(0.005);
  });

  it(
    'and the dense measurement the workbench used to make (every half texel) lies below the bound, within 2.5× of it',
    { tags: ['slow'] },
    () => {
      const { mesh, surfaces } = defaultState();
      const report = measureDisplacedError(surfaces, mesh, estimate);
      const dense = measureDisplacedError(surfaces, mesh, { maxParamSpacing: 0.5 / 256, samplesPerEdge: 3 });
      expect(dense.maxError).toBeLessThanOrEqual(report.maxErrorBound);
      expect(report.maxErrorBound).toBeLessThanOrEqual(2.5 * dense.maxError);
    },
  );

  it('rejects a ratio below 1 with a message', () => {
    const patches = getModel('flat').patches;
    const mesh = tessellateUniform(patches, 2, 2);
    const surfaces = displacedPatches(patches, proceduralHeightField('spike'), { amplitude: 0.1 });
    expect(() => measureDisplacedError(surfaces, mesh, { boundRatio: 0.5 })).toThrow(/boundRatio must be ≥ 1, got 0.5/);
    expect(() => measureDisplacedError(surfaces, mesh, { boundRatio: 2, boundSampleBudget: -1 })).toThrow(
      /boundSampleBudget must be ≥ 0, got -1/,
    );
  });
});
