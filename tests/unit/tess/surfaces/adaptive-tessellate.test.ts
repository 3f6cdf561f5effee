import { readFileSync } from 'node:fs';
import { describe, expect, it, vi } from 'vitest';
import * as fc from 'fast-check';
import type { AdaptiveEvent, DecisionEvent, VisitEvent } from '../../../../src/tess/surfaces/adaptive-events.ts';
import { tessellateAdaptive } from '../../../../src/tess/surfaces/adaptive-tessellate.ts';
import { certifiedDeviationBound } from '../../../../src/tess/patches/deviation-bound.ts';
import {
  type BezierPatch,
  createPatch,
  evaluatePatch,
  subPatchControlPoints,
} from '../../../../src/tess/patches/bezier-patch.ts';
import { makeCamera } from '../../../../src/tess/core/camera.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import {
  FOUR_OUTCOMES_TOLERANCE,
  fourOutcomesPatch,
  getModel,
  saddlePatch,
} from '../../../../src/tess/patches/models/index.ts';
import { measureSurfaceError } from '../../../../src/tess/surfaces/surface-error.ts';
import { countCracks } from '../../support/crack-check.ts';
import { arbBicubic, curvedSheet } from '../../support/surface-fixtures.ts';

// Heavy property and whole-teapot checks; the machine running them may be shared.
vi.setConfig({ testTimeout: 60_000 });

const SEED = 4242;
const teapot = getModel('teapot').patches;

function collect(
  patches: Parameters<typeof tessellateAdaptive>[0],
  options: Parameters<typeof tessellateAdaptive>[1],
): AdaptiveEvent[] {
  const events: AdaptiveEvent[] = [];
  tessellateAdaptive(patches, { ...options, onEvent: (e) => events.push(e) });
  return events;
}

describe('adaptive splitting decisions (the lecture table)', () => {
  it('the four-outcomes preset makes all four decisions: split s, split t, split both, accept', () => {
    const events = collect([fourOutcomesPatch()], { tolerance: FOUR_OUTCOMES_TOLERANCE });
    const decisions = new Set(events.filter((e): e is DecisionEvent => e.kind === 'decision').map((e) => e.decision));
    expect([...decisions].toSorted()).toEqual(['accept', 'split-both', 'split-s', 'split-t']);
  });

  it('each decision follows from its tests: s-edge → split s, t-edge → split t, only centre → both', () => {
    const events = collect([fourOutcomesPatch()], { tolerance: FOUR_OUTCOMES_TOLERANCE });
    const failed = new Map<number, Set<string>>();
    let decisions = 0;
    for (const e of events) {
      if (e.kind === 'test' && !e.pass) failed.set(e.id, (failed.get(e.id) ?? new Set()).add(e.which));
      if (e.kind !== 'decision') continue;
      decisions++;
      const f = failed.get(e.id) ?? new Set();
      const s = f.has('s-edge-bottom') || f.has('s-edge-top');
      const t = f.has('t-edge-left') || f.has('t-edge-right');
      const expected =
        s && t ? 'split-both' : s ? 'split-s' : t ? 'split-t' : f.has('centre') ? 'split-both' : 'accept';
      expect(e.decision).toBe(expected);
    }
    // The loop must have judged something: the four-outcomes preset makes a tree of decisions.
    expect(decisions).toBeGreaterThan(4);
  });

  it('the saddle (straight edges) fails only its centre at the root and splits both ways', () => {
    const events = collect([saddlePatch()], { tolerance: 0.1 });
    const rootTests = events.filter((e) => e.kind === 'test' && e.id === 0);
    expect(rootTests.map((e) => (e.kind === 'test' ? `${e.which}:${e.pass}` : ''))).toEqual([
      's-edge-bottom:true',
      's-edge-top:true',
      't-edge-left:true',
      't-edge-right:true',
      'centre:false',
    ]);
    const rootDecision = events.find((e) => e.kind === 'decision' && e.id === 0);
    expect(rootDecision).toMatchObject({ decision: 'split-both', centreFailed: true, sFailed: false, tFailed: false });
  });

  it('test events carry the surface point, the approximation and their distance', () => {
    const events = collect([fourOutcomesPatch()], { tolerance: FOUR_OUTCOMES_TOLERANCE });
    const patch = fourOutcomesPatch();
    const p = new Float64Array(3);
    let tests = 0;
    for (const e of events) {
      if (e.kind !== 'test') continue;
      tests++;
      evaluatePatch(patch, e.s, e.t, p);
      expect(Math.hypot(p[0]! - e.surface[0], p[1]! - e.surface[1], p[2]! - e.surface[2])).toBeLessThan(1e-12);
      const d = Math.hypot(
        e.surface[0] - e.approximation[0],
        e.surface[1] - e.approximation[1],
        e.surface[2] - e.approximation[2],
      );
      expect(e.distance).toBeCloseTo(d, 12);
      expect(e.pass).toBe(e.distance <= e.tolerance);
    }
    // Five tests (four edge midpoints and the centre) per visited rectangle, several rectangles.
    expect(tests).toBeGreaterThanOrEqual(5 * 4);
  });

  it('replaying the trace reproduces the leaves: accepted visits are exactly the output rectangles', () => {
    const events: AdaptiveEvent[] = [];
    const result = tessellateAdaptive(teapot.slice(0, 4), { tolerance: 0.02, onEvent: (e) => events.push(e) });
    const visits = new Map<number, VisitEvent>();
    const accepted: string[] = [];
    for (const e of events) {
      if (e.kind === 'visit') {
        if (e.parentId !== null) expect(visits.has(e.parentId)).toBe(true);
        visits.set(e.id, e);
      }
      if (e.kind === 'decision' && e.decision === 'accept') {
        const v = visits.get(e.id)!;
        accepted.push([v.patchIndex, v.s0, v.s1, v.t0, v.t1].join(','));
      }
    }
    const leaves: string[] = [];
    for (let k = 0; k < result.leaves.count; k++)
      leaves.push(Array.from(result.leaves.data.slice(k * 5, k * 5 + 5)).join(','));
    expect(accepted).toEqual(leaves);
    expect(visits.size).toBe(result.report.visits);
  });

  it('each event kind literal appears exactly once in the algorithm source, on an emitting line', () => {
    const source = readFileSync(
      new URL('../../../../src/tess/surfaces/adaptive-tessellate.ts', import.meta.url),
      'utf8',
    );
    for (const kind of ['visit', 'test', 'decision', 'depth-cap', 'size-cap']) {
      const lines = source.split('\n').filter((l) => l.includes(`kind: '${kind}'`));
      expect(lines.length, kind).toBe(1);
      expect(lines[0]).toMatch(/trace\(\{ kind:/);
    }
  });
});

describe('certified bound', () => {
  it('certifiedDeviationBound covers the sampled deviation from the two triangles (random nets)', () => {
    fc.assert(
      fc.property(arbBicubic, (patch) => {
        const bound = certifiedDeviationBound(patch.points, 3, 3);
        expect(twoTriangleDeviation(patch, 12)).toBeLessThanOrEqual(bound + 1e-12);
      }),
      { seed: SEED, numRuns: 200 },
    );
  });

  it('certifiedDeviationBound covers smooth sub-patches of the teapot and mixed degrees, where the second-difference form is the tighter', () => {
    const net = new Float64Array(16 * 16 * 3);
    const rect = fc.tuple(
      fc.double({ min: 0, max: 0.9, noNaN: true }),
      fc.double({ min: 0.02, max: 0.5, noNaN: true }),
    );
    let tighter = 0;
    fc.assert(
      fc.property(fc.integer({ min: 0, max: teapot.length - 1 }), rect, rect, (index, [s0, ds], [t0, dt]) => {
        const s1 = Math.min(1, s0 + ds),
          t1 = Math.min(1, t0 + dt);
        subPatchControlPoints(teapot[index]!, s0, s1, t0, t1, net);
        const sub = createPatch(3, 3, net.slice(0, 48));
        const bound = certifiedDeviationBound(sub.points, 3, 3);
        // Count where the second-difference form beat the control-point form alone.
        if (bound < coefficientFormBound(sub.points)) tighter++;
        expect(twoTriangleDeviation(sub, 10)).toBeLessThanOrEqual(bound * (1 + 1e-9) + 1e-12);
      }),
      { seed: SEED, numRuns: 150 },
    );
    expect(tighter).toBeGreaterThan(75);
    // Mixed degrees (2 × 4): the rows and columns of the second differences are not swapped.
    fc.assert(
      fc.property(fc.array(fc.double({ min: -1, max: 1, noNaN: true }), { minLength: 45, maxLength: 45 }), (values) => {
        const patch = createPatch(2, 4, Float64Array.from(values));
        const bound = certifiedDeviationBound(patch.points, 2, 4);
        expect(twoTriangleDeviation(patch, 10)).toBeLessThanOrEqual(bound + 1e-12);
      }),
      { seed: SEED, numRuns: 100 },
    );
  });

  for (const tolerance of [0.1, 0.01, 0.002]) {
    it(`keeps the measured error of the teapot within tolerance ${tolerance} (stitched output)`, () => {
      const { mesh } = tessellateAdaptive(teapot, { tolerance, rules: ['bound'] });
      const measured = measureSurfaceError(teapot, mesh, { samplesPerEdge: 4 });
      expect(measured.maxError).toBeLessThanOrEqual(tolerance * (1 + 1e-4) + 1e-6);
    });
  }

  it('keeps the measured error within tolerance on random patches and the curved sheet', () => {
    fc.assert(
      fc.property(arbBicubic, fc.constantFrom(0.05, 0.01, 0.003), (patch, tolerance) => {
        const { mesh } = tessellateAdaptive([patch], { tolerance, rules: ['bound'] });
        expect(measureSurfaceError([patch], mesh).maxError).toBeLessThanOrEqual(tolerance + 1e-6);
      }),
      { seed: SEED, numRuns: 40 },
    );
    const sheet = curvedSheet();
    const { mesh } = tessellateAdaptive(sheet, { tolerance: 0.01, rules: ['bound'] });
    expect(measureSurfaceError(sheet, mesh).maxError).toBeLessThanOrEqual(0.01 + 1e-6);
  });

  it('the midpoint rule alone can exceed the tolerance somewhere (the bound is not redundant)', () => {
    const { mesh } = tessellateAdaptive(teapot, { tolerance: 0.05 });
    const strict = measureSurfaceError(teapot, mesh);
    const { mesh: certified } = tessellateAdaptive(teapot, { tolerance: 0.05, rules: ['bound'] });
    expect(measureSurfaceError(teapot, certified).maxError).toBeLessThanOrEqual(0.05 + 1e-6);
    expect(strict.maxError).toBeGreaterThan(0.5 * 0.05);
  });
});

describe('crack-free output', () => {
  for (const rules of [['midpoint'], ['bound'], ['midpoint', 'quarter']] as const) {
    it(`teapot (${rules.join('+')}): every open edge lies on an unshared patch border; stitch off shows cracks`, () => {
      const stitched = tessellateAdaptive(teapot, { tolerance: 0.01, rules });
      expect(countCracks(teapot, stitched.mesh).cracks).toBe(0);
      const cracked = tessellateAdaptive(teapot, { tolerance: 0.01, rules, stitch: false });
      expect(countCracks(teapot, cracked.mesh).cracks).toBeGreaterThan(100);
    });
  }

  it('C0-joined 2×2 curved sheet (one patch reversed): no cracks inside or across patches', () => {
    const sheet = curvedSheet();
    for (const tolerance of [0.05, 0.01, 0.002]) {
      const { mesh } = tessellateAdaptive(sheet, { tolerance });
      const { open, cracks } = countCracks(sheet, mesh);
      expect(cracks).toBe(0);
      expect(open).toBeGreaterThan(0); // the sheet's outer rim
    }
    expect(
      countCracks(sheet, tessellateAdaptive(sheet, { tolerance: 0.01, stitch: false }).mesh).cracks,
    ).toBeGreaterThan(0);
  });
});

describe('centreOnly option', () => {
  it("'larger-edge' splits one way when only the centre fails: fewer triangles, still crack-free", () => {
    const lecture = tessellateAdaptive(teapot, { tolerance: 0.01 });
    const events: AdaptiveEvent[] = [];
    const oneWay = tessellateAdaptive(teapot, {
      tolerance: 0.01,
      centreOnly: 'larger-edge',
      onEvent: (e) => events.push(e),
    });
    expect(oneWay.mesh.indices.length).toBeLessThan(0.8 * lecture.mesh.indices.length);
    expect(countCracks(teapot, oneWay.mesh).cracks).toBe(0);
    // No decision splits both ways on a centre-only failure (unless the edges tie).
    const centreOnlyBoth = events.filter(
      (e) => e.kind === 'decision' && e.decision === 'split-both' && !e.sFailed && !e.tFailed,
    );
    expect(centreOnlyBoth.length).toBeLessThan(5);
    expect(() => tessellateAdaptive(teapot, { tolerance: 0.01, centreOnly: 'sideways' as 'both' })).toThrow(
      /centreOnly must be/,
    );
  });

  it("the saddle (equal edge deviations) still splits both ways with 'larger-edge'", () => {
    const events = collect([saddlePatch()], { tolerance: 0.1, centreOnly: 'larger-edge' });
    expect(events.find((e) => e.kind === 'decision' && e.id === 0)).toMatchObject({ decision: 'split-both' });
  });
});

describe('caps and bad input', () => {
  it('tolerance 1e-12 terminates: the depth and size caps are hit and reported', () => {
    const events: AdaptiveEvent[] = [];
    const result = tessellateAdaptive([fourOutcomesPatch()], {
      tolerance: 1e-12,
      maxDepth: 6,
      onEvent: (e) => events.push(e),
    });
    expect(result.report.depthCapHits).toBeGreaterThan(0);
    expect(result.report.deepest).toBeLessThanOrEqual(6);
    expect(events.some((e) => e.kind === 'depth-cap')).toBe(true);
    const capped = tessellateAdaptive(teapot, { tolerance: 1e-12, maxLeaves: 5000 });
    expect(capped.report.sizeCapHits).toBeGreaterThan(0);
    expect(capped.report.leaves).toBeLessThanOrEqual(5000);
    expect(countCracks(teapot, capped.mesh).cracks).toBe(0);
  });

  it('rejects zero, NaN and curve-only rules with actionable messages', () => {
    expect(() => tessellateAdaptive(teapot, { tolerance: 0 })).toThrow(/tolerance must be > 0, got 0/);
    expect(() => tessellateAdaptive(teapot, { tolerance: NaN })).toThrow(TessInputError);
    expect(() => tessellateAdaptive(teapot, { tolerance: 0.1, rules: ['curvature'] })).toThrow(/for curves only/);
    expect(() => tessellateAdaptive(teapot, { tolerance: 0.1, maxDepth: 30 })).toThrow(/at most 24/);
  });

  it(
    'other rules work and refine: ratio and angle make more triangles as thresholds shrink',
    { tags: ['slow'] },
    () => {
      const count = (o: Parameters<typeof tessellateAdaptive>[1]): number =>
        tessellateAdaptive(teapot, o).mesh.indices.length;
      expect(count({ tolerance: 1, rules: ['angle'], maxAngleDeg: 5 })).toBeGreaterThan(
        count({ tolerance: 1, rules: ['angle'], maxAngleDeg: 20 }),
      );
      expect(count({ tolerance: 1, rules: ['ratio'], maxRatio: 0.01 })).toBeGreaterThan(
        count({ tolerance: 1, rules: ['ratio'], maxRatio: 0.05 }),
      );
    },
  );
});

describe('pixel tolerance', () => {
  const camera = (distance: number) =>
    makeCamera({ eye: [distance, -distance, 3], target: [0, 0, 1.5], up: [0, 0, 1], fovYDeg: 45, heightPx: 720 });

  it('a nearer camera makes more triangles; the bound in pixels holds against measured pixels', () => {
    const near = tessellateAdaptive(teapot, { pixelTolerance: 1, camera: camera(5), rules: ['bound'] });
    const far = tessellateAdaptive(teapot, { pixelTolerance: 1, camera: camera(20), rules: ['bound'] });
    expect(near.mesh.indices.length).toBeGreaterThan(far.mesh.indices.length);
    expect(measureSurfaceError(teapot, far.mesh, { camera: camera(20) }).maxError).toBeLessThanOrEqual(1 + 1e-6);
  });

  it('geometry behind the near plane forces splits down to the depth cap, and terminates', () => {
    const inside = makeCamera({ eye: [0, 0, 1.5], target: [1, 0, 1.5], up: [0, 0, 1], fovYDeg: 60, heightPx: 100 });
    const result = tessellateAdaptive(teapot, { pixelTolerance: 1, camera: inside, maxDepth: 5 });
    expect(result.report.depthCapHits).toBeGreaterThan(0);
  });
});

describe('bilinear example', () => {
  it('a flat net is accepted at once (two triangles)', () => {
    const flat = createPatch(1, 1, [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0]);
    const r = tessellateAdaptive([flat], { tolerance: 1e-6, rules: ['midpoint', 'bound'] });
    expect(r.mesh.indices.length).toBe(6);
  });
});

/** The bound from the control points' distance to the bilinear net alone (certifiedDeviationBound before its second-difference forms). */
function coefficientFormBound(q: Float64Array): number {
  let eps = 0;
  let w2 = 0;
  const at = (i: number, j: number, c: number): number => q[(j * 4 + i) * 3 + c]!;
  for (let c = 0; c < 3; c++) w2 += (at(0, 0, c) - at(3, 0, c) - at(0, 3, c) + at(3, 3, c)) ** 2;
  for (let j = 0; j <= 3; j++) {
    for (let i = 0; i <= 3; i++) {
      let d2 = 0;
      for (let c = 0; c < 3; c++) {
        const u = i / 3,
          v = j / 3;
        d2 +=
          (at(i, j, c) -
            ((1 - u) * (1 - v) * at(0, 0, c) +
              u * (1 - v) * at(3, 0, c) +
              (1 - u) * v * at(0, 3, c) +
              u * v * at(3, 3, c))) **
          2;
      }
      eps = Math.max(eps, Math.sqrt(d2));
    }
  }
  const w = Math.sqrt(w2);
  return Math.max(eps + w / 4, 2 * eps + w / 16);
}

/** Largest sampled distance ((n+1)² points) between a patch and its two triangles on the diagonal (0,0)-(1,1). */
function twoTriangleDeviation(patch: BezierPatch, n: number): number {
  const p = new Float64Array(3);
  const c = [
    [0, 0],
    [1, 0],
    [0, 1],
    [1, 1],
  ].map(([s, t]) => Array.from(evaluatePatch(patch, s!, t!, new Float64Array(3))));
  let worst = 0;
  for (let a = 0; a <= n; a++) {
    for (let b = 0; b <= n; b++) {
      const u = a / n,
        v = b / n;
      evaluatePatch(patch, u, v, p);
      const tri =
        u >= v
          ? [0, 1, 2].map((k) => c[0]![k]! + u * (c[1]![k]! - c[0]![k]!) + v * (c[3]![k]! - c[1]![k]!))
          : [0, 1, 2].map((k) => c[0]![k]! + v * (c[2]![k]! - c[0]![k]!) + u * (c[3]![k]! - c[2]![k]!));
      worst = Math.max(worst, Math.hypot(p[0]! - tri[0]!, p[1]! - tri[1]!, p[2]! - tri[2]!));
    }
  }
  return worst;
}
