/**
 * Displacement through the real tessellators (uniform, adaptive, mixed), and the lecture's claims
 * about it:
 *   - the midpoint rule misses a narrow spike (the mesh stays flat where the map has a peak);
 *   - dicing to sub-pixel size catches it, at a large triangle count;
 *   - the min/max-mipmap rule catches it within the tolerance, with far fewer triangles.
 * Errors are measured against the displaced surface D (measureDisplacedError), with samples half a
 * texel apart so that a peak inside a large triangle is measured, not skipped.
 */
import { describe, expect, it } from 'vitest';
import * as fc from 'fast-check';
import type { AdaptiveEvent, MipmapQueryEvent } from '../../../../src/tess/surfaces/adaptive-events.ts';
import { tessellateAdaptive } from '../../../../src/tess/surfaces/adaptive-tessellate.ts';
import type { BezierPatch } from '../../../../src/tess/patches/bezier-patch.ts';
import { makeCamera } from '../../../../src/tess/core/camera.ts';
import { displacedPatches } from '../../../../src/tess/displacement/displaced-patch.ts';
import {
  type SurfaceDisplacement,
  withinCellDeviation,
} from '../../../../src/tess/displacement/displaced-tessellation.ts';
import { displaceMesh } from '../../../../src/tess/displacement/displaced-mesh.ts';
import { measureDisplacedError } from '../../../../src/tess/displacement/displaced-error.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import { type HeightField, createHeightMap } from '../../../../src/tess/displacement/height-map.ts';
import type { Mesh } from '../../../../src/tess/core/mesh.ts';
import { findCracks } from '../../../../src/tess/patches/mesh-topology.ts';
import { heightFieldFromMap } from '../../../../src/tess/displacement/minmax-mipmap.ts';
import { tessellateMixed } from '../../../../src/tess/surfaces/mixed-tessellate.ts';
import { flatPatch, getModel } from '../../../../src/tess/patches/models/index.ts';
import {
  SPIKE_CENTER_S,
  SPIKE_CENTER_T,
  createProceduralField,
  proceduralHeightMap,
} from '../../../../src/tess/displacement/procedural-maps.ts';
import { tessellateUniform } from '../../../../src/tess/surfaces/uniform-tessellate.ts';

/** P(s, t) = (2s − 1, 2t − 1, 0): base error 0 and normal +z, so only the displacement is judged. */
const flat: readonly BezierPatch[] = [flatPatch()];
const spikeField = heightFieldFromMap(proceduralHeightMap('spike', 256), 'spike');
const HALF_TEXEL = 0.5 / 256;

function maxZ(mesh: Mesh): number {
  let z = 0;
  for (let v = 2; v < mesh.positions.length; v += 3) z = Math.max(z, mesh.positions[v]!);
  return z;
}

function measured(
  patches: readonly BezierPatch[],
  field: HeightField,
  d: Omit<SurfaceDisplacement, 'field'>,
  mesh: Mesh,
  spacing = HALF_TEXEL,
): number {
  return measureDisplacedError(displacedPatches(patches, field, d), mesh, {
    maxParamSpacing: spacing,
    samplesPerEdge: 2,
  }).maxError;
}

describe('displacement rules on the spike map (the lecture’s claim), through tessellateAdaptive', () => {
  const A = 0.2;
  const tolerance = 0.01;
  // Looking straight down at the 2 × 2 square: 80 px high puts a 1/128 cell's diagonal just under 1 px.
  const camera = makeCamera({ eye: [0, 0, 4], target: [0, 0, 0], fovYDeg: 30, heightPx: 80 });
  const run = (rule: 'midpoint' | 'mipmap' | 'subpixel') => {
    const displacement: SurfaceDisplacement = { field: spikeField, amplitude: A, rule };
    const result =
      rule === 'subpixel'
        ? tessellateAdaptive(flat, { pixelTolerance: 1, camera, displacement })
        : tessellateAdaptive(flat, { tolerance, displacement });
    const triangles = result.mesh.indices.length / 3;
    return {
      result,
      triangles,
      error: measured(flat, spikeField, { amplitude: A }, result.mesh),
      top: maxZ(result.mesh),
    };
  };
  const midpoint = run('midpoint');
  const mipmap = run('mipmap');

  it('midpoint: accepts the flat square at once and misses the spike by almost its full height', () => {
    expect(midpoint.triangles).toBe(2);
    expect(midpoint.top).toBe(0);
    expect(midpoint.error).toBeGreaterThan(0.5 * A);
  });

  it('mipmap: within the tolerance everywhere, reaching the peak', () => {
    expect(mipmap.error).toBeLessThanOrEqual(tolerance);
    expect(mipmap.top).toBeGreaterThan(A - tolerance);
    expect(mipmap.result.report.depthCapHits).toBe(0);
  });

  it('subpixel: the mesh rises at the spike, at a triangle count far above the mipmap rule’s (and one pixel is still too coarse for this tolerance)', () => {
    const sub = run('subpixel');
    expect(sub.triangles).toBeGreaterThanOrEqual(2 * 128 * 128);
    expect(sub.top).toBeGreaterThan(0.1 * A);
    expect(sub.triangles).toBeGreaterThan(3 * mipmap.triangles);
    expect(sub.error).toBeGreaterThan(tolerance);
    // Uniform dicing as fine as the mipmap rule's finest leaf would need a hundred times more.
    const leaves = mipmap.result.leaves;
    let finest = 1;
    for (let k = 0; k < leaves.count; k++) finest = Math.min(finest, leaves.data[k * 5 + 2]! - leaves.data[k * 5 + 1]!);
    expect(mipmap.triangles).toBeLessThan(0.01 * (2 / (finest * finest)));
  }, 60_000);

  it('mipmap in pixels through a camera: the measured error in pixels stays within the pixel tolerance', () => {
    const view = makeCamera({ eye: [0.4, -2.5, 2.5], target: [0, 0, 0], fovYDeg: 40, heightPx: 400, up: [0, 0, 1] });
    const displacement: SurfaceDisplacement = { field: spikeField, amplitude: A, rule: 'mipmap' };
    const { mesh } = tessellateAdaptive(flat, { pixelTolerance: 1, camera: view, displacement });
    const error = measureDisplacedError(displacedPatches(flat, spikeField, { amplitude: A }), mesh, {
      maxParamSpacing: HALF_TEXEL,
      samplesPerEdge: 2,
      camera: view,
    });
    expect(error.maxError).toBeLessThanOrEqual(1);
    expect(maxZ(mesh)).toBeGreaterThan(0.5 * A);
  });

  it('the trace carries each mipmap query: level, texel rectangle and bound, and the finest queries sit on the spike', () => {
    const events: AdaptiveEvent[] = [];
    const replay = tessellateAdaptive(flat, {
      tolerance,
      displacement: { field: spikeField, amplitude: A, rule: 'mipmap' },
      onEvent: (e) => events.push(e),
    });
    const queries = events.filter((e): e is MipmapQueryEvent => e.kind === 'mipmap-query');
    expect(queries.length).toBe(replay.report.visits);
    expect(queries[0]!.level).toBeGreaterThan(0);
    expect(queries[0]!.maxHeight).toBe(1);
    const exact = queries.filter((q) => q.exact);
    expect(exact.length).toBeGreaterThan(0);
    for (const q of exact) {
      expect(q.level).toBe(0);
      expect(q.bound).toBeCloseTo(q.baseBound + q.displacementBound, 12);
    }
    const finest = queries.reduce((a, b) => (b.s1 - b.s0 < a.s1 - a.s0 ? b : a));
    expect(Math.abs((finest.s0 + finest.s1) / 2 - SPIKE_CENTER_S)).toBeLessThan(2 / 256);
    expect(Math.abs((finest.t0 + finest.t1) / 2 - SPIKE_CENTER_T)).toBeLessThan(2 / 256);
    // Same result with and without the trace.
    expect(replay.mesh.indices.length).toBe(mipmap.result.mesh.indices.length);
  });

  it('mixed: the mipmap rule keeps its cells within the tolerance; the midpoint rule (the dice alone) misses', () => {
    const d = { amplitude: A } as const;
    const caught = tessellateMixed(flat, {
      subpatchSize: 4,
      dice: 4,
      tolerance,
      displacement: { field: spikeField, ...d, rule: 'mipmap' },
    });
    expect(measured(flat, spikeField, d, caught.mesh)).toBeLessThanOrEqual(tolerance);
    const missed = tessellateMixed(flat, {
      subpatchSize: 4,
      dice: 4,
      tolerance,
      displacement: { field: spikeField, ...d, rule: 'midpoint' },
    });
    expect(missed.mesh.indices.length / 3).toBe(32);
    expect(measured(flat, spikeField, d, missed.mesh)).toBeGreaterThan(0.5 * A);
    expect(() => tessellateMixed(flat, { subpatchSize: 4, displacement: { field: spikeField, ...d } })).toThrow(
      /mipmap displacement rule in mixed mode needs a tolerance/,
    );
  });

  it('mixed subpixel: cells at most one pixel', () => {
    const sub = tessellateMixed(flat, {
      camera,
      subpatchPixels: 20,
      dice: 4,
      displacement: { field: spikeField, amplitude: A, rule: 'subpixel' },
    });
    expect(sub.mesh.indices.length / 3).toBeGreaterThanOrEqual(2 * 64 * 64);
    expect(maxZ(sub.mesh)).toBeGreaterThan(0.1 * A);
  });
});

describe('the mipmap rule keeps its promise on smooth maps at several tolerances (adaptive, flat patch)', () => {
  for (const [name, field] of [
    ['bumps (formula)', createProceduralField('bumps')],
    ['noise map 32×32', heightFieldFromMap(proceduralHeightMap('noise', 32, 32, { seed: 8 }))],
    ['text (formula)', createProceduralField('text')],
  ] as const) {
    for (const tolerance of [0.04, 0.02, 0.01]) {
      it(`${name}, tolerance ${tolerance}: measured error ≤ tolerance`, () => {
        const d = { amplitude: 0.1 };
        const { mesh, report } = tessellateAdaptive(flat, { tolerance, displacement: { field, ...d, rule: 'mipmap' } });
        expect(report.sizeCapHits + report.depthCapHits).toBe(0);
        const error = measured(flat, field, d, mesh, 1 / 128);
        expect(error).toBeLessThanOrEqual(tolerance);
        expect(error).toBeGreaterThan(0);
      });
    }
  }
});

describe('recomputed normals match the analytic normals of an analytic height field', () => {
  // waves: h = ½ + ½·sin(4πs)·sin(6πt) on P = (2s − 1, 2t − 1, 0):
  // ∂D/∂s = (2, 0, A·h_s), ∂D/∂t = (0, 2, A·h_t), so N' ∝ (−A·h_s/2, −A·h_t/2, 1).
  const A = 0.05;
  const waves = createProceduralField('waves');
  const analytic = (s: number, t: number): [number, number, number] => {
    const hs = 0.5 * 4 * Math.PI * Math.cos(4 * Math.PI * s) * Math.sin(6 * Math.PI * t);
    const ht = 0.5 * 6 * Math.PI * Math.sin(4 * Math.PI * s) * Math.cos(6 * Math.PI * t);
    const n = [(-A * hs) / 2, (-A * ht) / 2, 1];
    const len = Math.hypot(n[0]!, n[1]!, n[2]!);
    return [n[0]! / len, n[1]! / len, n[2]! / len];
  };
  const displacement: SurfaceDisplacement = { field: waves, amplitude: A, rule: 'mipmap' };
  const meshes: Array<[string, Mesh]> = [
    ['uniform', tessellateUniform(flat, 24, 24, { displacement })],
    ['adaptive', tessellateAdaptive(flat, { tolerance: 0.002, displacement }).mesh],
    ['mixed', tessellateMixed(flat, { subpatchSize: 0.5, dice: 6, tolerance: 0.002, displacement }).mesh],
  ];
  for (const [mode, mesh] of meshes) {
    it(
      `${mode}: every vertex normal is the analytic one, and not the base normal (0, 0, 1) where the map slopes`,
      { tags: ['slow'] },
      () => {
        let sloped = 0;
        let worst = 0;
        for (let v = 0; v < mesh.positions.length / 3; v++) {
          const s = mesh.params[v * 2]!,
            t = mesh.params[v * 2 + 1]!;
          const n = analytic(s, t);
          worst = Math.max(
            worst,
            Math.hypot(mesh.normals[v * 3]! - n[0], mesh.normals[v * 3 + 1]! - n[1], mesh.normals[v * 3 + 2]! - n[2]),
          );
          if (n[2] < 0.99) sloped++;
          // The position is D too: z = A·h.
          expect(mesh.positions[v * 3 + 2]!).toBeCloseTo(A * waves.heightAt(s, t), 5);
        }
        expect(worst).toBeLessThan(2e-6);
        expect(sloped).toBeGreaterThan(10);
      },
    );
  }
});

describe('crack-free with displacement on the teapot (procedural bumps)', () => {
  const teapot = getModel('teapot').patches;
  const displacement: SurfaceDisplacement = {
    field: createProceduralField('bumps'),
    amplitude: 0.15,
    rule: 'midpoint',
  };
  const cases: Array<[string, () => Mesh]> = [
    ['uniform', () => tessellateUniform(teapot, 8, 8, { displacement })],
    ['adaptive (midpoint rule)', () => tessellateAdaptive(teapot, { tolerance: 0.02, displacement }).mesh],
    [
      'adaptive (mipmap rule)',
      () => tessellateAdaptive(teapot, { tolerance: 0.05, displacement: { ...displacement, rule: 'mipmap' } }).mesh,
    ],
    ['mixed', () => tessellateMixed(teapot, { subpatchSize: 0.6, dice: 4, displacement }).mesh],
  ];
  for (const [mode, make] of cases) {
    it(`${mode}: no cracks, only the natural openings, and the surface really moved`, { tags: ['slow'] }, () => {
      const mesh = make();
      expect(findCracks(teapot, mesh).cracks).toBe(0);
      const plain = tessellateUniform(teapot, 2);
      expect(mesh.positions.length).toBeGreaterThan(plain.positions.length);
      for (let k = 0; k < mesh.normals.length; k += 3) {
        expect(Math.hypot(mesh.normals[k]!, mesh.normals[k + 1]!, mesh.normals[k + 2]!)).toBeCloseTo(1, 5);
      }
    });
  }

  it(
    'the mipmap rule keeps its promise on a curved base too: the teapot within the tolerance (border welds included)',
    { tags: ['slow'] },
    () => {
      const d = { amplitude: 0.15 };
      const field = createProceduralField('bumps');
      const { mesh, report } = tessellateAdaptive(teapot, {
        tolerance: 0.05,
        displacement: { field, ...d, rule: 'mipmap' },
      });
      expect(report.depthCapHits + report.sizeCapHits).toBe(0);
      const error = measured(teapot, field, d, mesh, 1 / 64);
      expect(error).toBeLessThanOrEqual(0.05);
      expect(error).toBeGreaterThan(0.005);
    },
  );

  it('without the weld the displaced borders would open (each patch samples the map in its own (s, t))', () => {
    const waves: SurfaceDisplacement = { field: createProceduralField('waves'), amplitude: 0.1 };
    const base = tessellateUniform(teapot, 6);
    const surfaces = displacedPatches(teapot, waves.field, waves);
    expect(findCracks(teapot, displaceMesh(base, surfaces, { weldBorders: false })).cracks).toBeGreaterThan(10);
    expect(findCracks(teapot, tessellateUniform(teapot, 6, 6, { displacement: waves })).cracks).toBe(0);
  });
});

describe('displacement option checks', () => {
  it('an unknown rule, a missing field and subpixel without camera or tolerance are refused with the fix', () => {
    expect(() =>
      tessellateAdaptive(flat, {
        tolerance: 0.1,
        displacement: { field: spikeField, amplitude: 1, rule: 'sideways' as 'mipmap' },
      }),
    ).toThrow(/choose one of midpoint, mipmap, subpixel/);
    expect(() =>
      tessellateUniform(flat, 4, 4, { displacement: { field: undefined as unknown as HeightField, amplitude: 1 } }),
    ).toThrow(TessInputError);
    expect(() =>
      tessellateMixed(flat, { subpatchSize: 1, displacement: { field: spikeField, amplitude: 1, rule: 'subpixel' } }),
    ).toThrow(/subpixel rule needs a camera/);
    expect(() => tessellateUniform(flat, 4, 4, { displacement: { field: spikeField, amplitude: NaN } })).toThrow(
      /amplitude must be a finite number/,
    );
  });

  it('without displacement every mode gives exactly the mesh it gave before (the fast path)', () => {
    const a = tessellateAdaptive(flat, { tolerance: 0.01 }).mesh;
    expect(a.indices.length).toBe(6);
    expect(maxZ(tessellateUniform(flat, 4))).toBe(0);
  });
});

describe('withinCellDeviation (the mipmap rule inside one bilinear cell)', () => {
  it('bounds |h(p) − Σ w_i h(q_i)| for random maps, rectangles inside a cell and interpolation weights (seeded)', () => {
    fc.assert(
      fc.property(
        fc.array(fc.double({ min: 0, max: 1, noNaN: true }), { minLength: 16, maxLength: 16 }),
        fc.tuple(fc.integer({ min: 0, max: 2 }), fc.integer({ min: 0, max: 2 })),
        fc.array(fc.double({ min: 0, max: 1, noNaN: true }), { minLength: 10, maxLength: 10 }),
        (heights, [ci, cj], r) => {
          const field = heightFieldFromMap(createHeightMap(4, 4, Float32Array.from(heights)));
          // A rectangle inside the cell between texel centres ci, ci + 1 (and cj, cj + 1).
          const ua = ci + r[0]!,
            ub = ci + r[0]! + (1 - r[0]!) * r[1]!,
            va = cj + r[2]!,
            vb = cj + r[2]! + (1 - r[2]!) * r[3]!;
          const s0 = (ua + 0.5) / 4,
            s1 = (ub + 0.5) / 4,
            t0 = (va + 0.5) / 4,
            t1 = (vb + 0.5) / 4;
          const bound = withinCellDeviation(field.mipmap, s0, s1, t0, t1);
          // Three points of the rectangle and convex weights; p is their weighted (s, t).
          const q = [
            [r[4]!, r[5]!],
            [r[6]!, r[7]!],
            [r[8]!, r[9]!],
          ].map(([a, b]) => [s0 + (s1 - s0) * a!, t0 + (t1 - t0) * b!] as const);
          const w = [r[1]! + 0.1, r[5]! + 0.1, r[9]! + 0.1];
          const sum = w[0]! + w[1]! + w[2]!;
          let ps = 0,
            pt = 0,
            hi = 0;
          q.forEach(([s, t], k) => {
            ps += (w[k]! / sum) * s;
            pt += (w[k]! / sum) * t;
            hi += (w[k]! / sum) * field.heightAt(s, t);
          });
          expect(Math.abs(field.heightAt(ps, pt) - hi)).toBeLessThanOrEqual(bound + 1e-6);
        },
      ),
      { seed: 9002, numRuns: 500 },
    );
  });

  it('is Infinity for a rectangle that crosses a line of texel centres (the kink), where the range applies', () => {
    const field = heightFieldFromMap(proceduralHeightMap('spike', 256));
    expect(withinCellDeviation(field.mipmap, 0.5, 0.6, 0.3, 0.31)).toBe(Infinity);
    expect(withinCellDeviation(field.mipmap, 150.6 / 256, 150.9 / 256, 95.6 / 256, 95.9 / 256)).toBeGreaterThan(0);
  });
});

describe('measureDisplacedError per triangle (for colour-by-error)', () => {
  it('fills one largest error per triangle, whose maximum is the report’s', () => {
    const d = { amplitude: 0.2 };
    const { mesh } = tessellateAdaptive(flat, {
      tolerance: 0.02,
      displacement: { field: spikeField, ...d, rule: 'mipmap' },
    });
    const triangleMax = new Float32Array(mesh.indices.length / 3);
    const report = measureDisplacedError(displacedPatches(flat, spikeField, d), mesh, {
      samplesPerEdge: 3,
      triangleMax,
    });
    expect(Math.max(...triangleMax)).toBeCloseTo(report.maxError, 6);
    expect(() =>
      measureDisplacedError(displacedPatches(flat, spikeField, d), mesh, { triangleMax: new Float32Array(1) }),
    ).toThrow(/one entry per triangle/);
  });

  it('mixed ignores displacement.camera and measures sub-pixel cells through its own camera', () => {
    const mixedCamera = makeCamera({ eye: [0, 0, 4], target: [0, 0, 0], fovYDeg: 30, heightPx: 80 });
    const other = makeCamera({ eye: [0, 0, 4], target: [0, 0, 0], fovYDeg: 30, heightPx: 800 });
    const a = tessellateMixed(flat, {
      camera: mixedCamera,
      subpatchPixels: 20,
      dice: 4,
      displacement: { field: spikeField, amplitude: 0.2, rule: 'subpixel', camera: other },
    });
    const b = tessellateMixed(flat, {
      camera: mixedCamera,
      subpatchPixels: 20,
      dice: 4,
      displacement: { field: spikeField, amplitude: 0.2, rule: 'subpixel' },
    });
    expect(a.mesh.indices.length).toBe(b.mesh.indices.length);
  });
});
