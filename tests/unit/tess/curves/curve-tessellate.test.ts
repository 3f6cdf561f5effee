import { readFileSync } from 'node:fs';
import * as fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  type BezierCurve,
  bezierCurveFromPoints,
  chordDeviationBound,
  curveSize,
  makeBezierCurve,
} from '../../../../src/tess/curves/bezier-curve.ts';
import { makeCamera } from '../../../../src/tess/core/camera.ts';
import { measurePolylineError } from '../../../../src/tess/curves/curve-error.ts';
import {
  FOOLED_MIDPOINT_CURVE,
  FOOLED_MIDPOINT_TOLERANCE,
  LESSON_CUBICS,
} from '../../../../src/tess/curves/curve-presets.ts';
import {
  type CurveTestEvent,
  type CurveTraceEvent,
  curveSpanTree,
  replayCurveTrace,
  spanIdOf,
  tessellateCurve,
} from '../../../../src/tess/curves/curve-tessellate.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import {
  MAX_DEPTH_HARD_CAP,
  SUBDIVISION_RULES,
  type SubdivisionOptions,
  type SubdivisionRule,
} from '../../../../src/tess/core/subdivision-rules.ts';
import { FC_PARAMS, arbitraryCurve } from '../../support/curve-arbitraries.ts';

const arbitraryRules = fc.subarray([...SUBDIVISION_RULES], { minLength: 1 });
const arbitraryRelativeTolerance = fc.constantFrom(1e-1, 1e-2, 1e-3, 1e-4);

function traced(
  curve: BezierCurve,
  options: SubdivisionOptions,
): { result: ReturnType<typeof tessellateCurve>; events: CurveTraceEvent[] } {
  const events: CurveTraceEvent[] = [];
  const result = tessellateCurve(curve, options, (e) => events.push(e));
  return { result, events };
}

const quadratic = bezierCurveFromPoints([
  [0, 0],
  [1, 2],
  [2, 0],
]);

describe('tessellateCurve: invalid input', () => {
  const c = quadratic;
  it.each<[string, () => unknown, string | RegExp]>([
    ['tolerance 0', () => tessellateCurve(c, { tolerance: 0 }), 'tolerance must be > 0, got 0'],
    ['tolerance NaN', () => tessellateCurve(c, { tolerance: NaN }), 'tolerance must be > 0, got NaN'],
    ['tolerance < 0', () => tessellateCurve(c, { tolerance: -1 }), 'tolerance must be > 0, got -1'],
    ['tolerance Infinity', () => tessellateCurve(c, { tolerance: Infinity }), 'tolerance must be > 0, got Infinity'],
    [
      'pixel tolerance 0',
      () =>
        tessellateCurve(c, {
          pixelTolerance: 0,
          camera: makeCamera({ eye: [0, 0, 5], target: [0, 0, 0], fovYDeg: 60, heightPx: 100 }),
        }),
      'tolerance must be > 0, got 0',
    ],
    ['no tolerance', () => tessellateCurve(c, {}), /give a tolerance/],
    ['both tolerances', () => tessellateCurve(c, { tolerance: 1, pixelTolerance: 1 }), /not both/],
    ['pixels without camera', () => tessellateCurve(c, { pixelTolerance: 1 }), /needs a camera/],
    [
      'maxDepth above the cap',
      () => tessellateCurve(c, { tolerance: 1, maxDepth: MAX_DEPTH_HARD_CAP + 1 }),
      /maxDepth must be a whole number from 0 to 30, got 31/,
    ],
    [
      'minDepth above maxDepth',
      () => tessellateCurve(c, { tolerance: 1, maxDepth: 3, minDepth: 4 }),
      /minDepth \(at most maxDepth = 3\)/,
    ],
    [
      'unknown rule',
      () => tessellateCurve(c, { tolerance: 1, rules: ['midpiont' as SubdivisionRule] }),
      /unknown rule "midpiont"; choose from midpoint, quarter/,
    ],
    ['no rules', () => tessellateCurve(c, { tolerance: 1, rules: [] }), /at least one of/],
    ['maxAngleDeg 0', () => tessellateCurve(c, { tolerance: 1, maxAngleDeg: 0 }), /maxAngleDeg must be in \(0, 180\]/],
    ['maxRatio NaN', () => tessellateCurve(c, { tolerance: 1, maxRatio: NaN }), /maxRatio must be a finite number > 0/],
    ['maxSegments 0', () => tessellateCurve(c, { tolerance: 1, maxSegments: 0 }), /maxSegments must be a whole number/],
    [
      'hand-built curve with NaN',
      () => tessellateCurve({ dimension: 2, degree: 1, points: new Float64Array([0, 0, NaN, 1]) }, { tolerance: 1 }),
      /control point 1 must have finite coordinates/,
    ],
    [
      'hand-built curve of degree 8',
      () => tessellateCurve({ dimension: 2, degree: 8, points: new Float64Array(18) }, { tolerance: 1 }),
      /at most 8 control points \(degree 7\)/,
    ],
    [
      'hand-built curve with 1 point',
      () => tessellateCurve({ dimension: 3, degree: 0, points: new Float64Array(3) }, { tolerance: 1 }),
      /at least 2 control points, got 1/,
    ],
  ])('%s', (_name, run, message) => {
    expect(run).toThrow(TessInputError);
    expect(run).toThrow(message);
  });
});

describe('tessellateCurve: the polyline', () => {
  it('keeps the endpoints exactly and strictly increases the parameters (property)', () => {
    fc.assert(
      fc.property(arbitraryCurve(), arbitraryRules, arbitraryRelativeTolerance, (curve, rules, relative) => {
        const tolerance = relative * Math.max(curveSize(curve), 1e-9);
        const r = tessellateCurve(curve, { tolerance, rules });
        const d = curve.dimension;
        const n = curve.degree;
        expect(r.params[0]).toBe(0);
        expect(r.params[r.params.length - 1]).toBe(1);
        for (let i = 1; i < r.params.length; i++) expect(r.params[i]! > r.params[i - 1]!).toBe(true);
        expect(Array.from(r.points.subarray(0, d))).toEqual(Array.from(curve.points.subarray(0, d)));
        expect(Array.from(r.points.subarray(r.points.length - d))).toEqual(Array.from(curve.points.subarray(n * d)));
        expect(r.segments).toBe(r.params.length - 1);
        expect(r.points.length).toBe(r.params.length * d);
      }),
      FC_PARAMS,
    );
  });

  it('with the certified rule the measured error is within the tolerance, 1e-1..1e-4 of size (property)', () => {
    fc.assert(
      fc.property(arbitraryCurve(), arbitraryRelativeTolerance, (curve, relative) => {
        const size = curveSize(curve);
        fc.pre(size > 1e-6);
        const tolerance = relative * size;
        const r = tessellateCurve(curve, { tolerance, rules: ['bound'] });
        expect(r.maxDepthReached).toBe(false);
        expect(r.capped).toBe(false);
        const { maxError } = measurePolylineError(curve, r.params, r.points, { samplesPerSegment: 32 });
        expect(maxError).toBeLessThanOrEqual(tolerance);
      }),
      FC_PARAMS,
    );
  });

  it('with the certified rule in pixels the measured pixel error is within the pixel tolerance (property)', () => {
    const camera = makeCamera({ eye: [3, 2, 40], target: [0, 0, 0], fovYDeg: 50, heightPx: 1080, near: 1 });
    fc.assert(
      fc.property(arbitraryCurve(), fc.constantFrom(2, 0.5, 0.1), (curve, pixels) => {
        const r = tessellateCurve(curve, { pixelTolerance: pixels, camera, rules: ['bound'] });
        expect(r.maxDepthReached).toBe(false);
        const { maxError, unit } = measurePolylineError(curve, r.params, r.points, { samplesPerSegment: 32, camera });
        expect(unit).toBe('pixels');
        expect(maxError).toBeLessThanOrEqual(pixels);
      }),
      { ...FC_PARAMS, numRuns: 100 },
    );
  });

  it('stays bounded at tolerance 1e-12 of size: stops at maxDepth and reports it (property)', () => {
    fc.assert(
      fc.property(arbitraryCurve(2), arbitraryRules, fc.integer({ min: 0, max: 12 }), (curve, rules, maxDepth) => {
        const size = curveSize(curve);
        fc.pre(chordDeviationBound(curve) > 1e-3 * size);
        const r = tessellateCurve(curve, { tolerance: 1e-12 * size, rules: [...rules, 'midpoint'], maxDepth });
        expect(r.maxDepthReached).toBe(true);
        expect(r.segments).toBeLessThanOrEqual(2 ** maxDepth);
        expect(r.deepestDepth).toBeLessThanOrEqual(maxDepth);
      }),
      { ...FC_PARAMS, numRuns: 60 },
    );
  });

  it('at tolerance 1e-12 with the default caps the output is at most 2^16 segments and maxDepthReached', () => {
    const r = tessellateCurve(LESSON_CUBICS.loop!, { tolerance: 1e-12, rules: ['bound'] });
    expect(r.maxDepthReached).toBe(true);
    expect(r.segments).toBe(2 ** 16);
    expect(r.deepestDepth).toBe(16);
  });

  it('the output size cap holds and is reported', () => {
    const r = tessellateCurve(LESSON_CUBICS.loop!, { tolerance: 1e-12, rules: ['midpoint'], maxSegments: 100 });
    expect(r.segments).toBe(100);
    expect(r.capped).toBe(true);
    expect(r.params[r.params.length - 1]).toBe(1);
  });

  it('minDepth splits a straight line evenly; maxDepth 0 gives one segment', () => {
    const line = bezierCurveFromPoints([
      [0, 0, 0],
      [1, 1, 1],
      [2, 2, 2],
      [3, 3, 3],
    ]);
    const { result, events } = traced(line, { tolerance: 0.1, rules: [...SUBDIVISION_RULES], minDepth: 3 });
    expect(result.segments).toBe(8);
    expect(Array.from(result.params)).toEqual([0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1]);
    const splits = events.filter((e) => e.kind === 'split');
    expect(splits).toHaveLength(7);
    expect(splits.every((e) => e.kind === 'split' && e.forcedByMinDepth && e.rules.length === 0)).toBe(true);
    expect(tessellateCurve(LESSON_CUBICS.loop!, { tolerance: 1e-9, maxDepth: 0 }).segments).toBe(1);
  });

  it('no rule fires on a uniformly parametrized straight line', () => {
    const line = makeBezierCurve(2, [0, 0, 1, 2, 2, 4, 3, 6]);
    for (const rule of SUBDIVISION_RULES) {
      expect(tessellateCurve(line, { tolerance: 1e-9, rules: [rule] }).segments, rule).toBe(1);
    }
  });

  it('rules combine with OR: adding rules only adds vertices (property)', () => {
    fc.assert(
      fc.property(
        arbitraryCurve(),
        arbitraryRules,
        arbitraryRules,
        arbitraryRelativeTolerance,
        (curve, a, b, relative) => {
          const tolerance = relative * Math.max(curveSize(curve), 1e-9);
          const fewer = tessellateCurve(curve, { tolerance, rules: a, maxDepth: 10 });
          const more = tessellateCurve(curve, { tolerance, rules: [...new Set([...a, ...b])], maxDepth: 10 });
          const moreParams = new Set(more.params);
          expect(Array.from(fewer.params).every((t) => moreParams.has(t))).toBe(true);
        },
      ),
      { ...FC_PARAMS, numRuns: 100 },
    );
  });

  it('gives the same result with and without a trace, and on a second run (property)', () => {
    fc.assert(
      fc.property(arbitraryCurve(), arbitraryRules, arbitraryRelativeTolerance, (curve, rules, relative) => {
        const options = { tolerance: relative * Math.max(curveSize(curve), 1e-9), rules, maxDepth: 10 };
        const fast = tessellateCurve(curve, options);
        const again = tessellateCurve(curve, options);
        const { result } = traced(curve, options);
        expect(result).toEqual(fast);
        expect(again).toEqual(fast);
      }),
      { ...FC_PARAMS, numRuns: 100 },
    );
  });
});

describe('the fooled midpoint preset', () => {
  const curve = FOOLED_MIDPOINT_CURVE;
  const tolerance = FOOLED_MIDPOINT_TOLERANCE;

  it('has its curve midpoint exactly on its chord midpoint', () => {
    const { events } = traced(curve, { tolerance, rules: ['midpoint'] });
    const test = events.find((e): e is CurveTestEvent => e.kind === 'test');
    expect(test?.value).toBe(0);
    expect(test?.fired).toBe(false);
  });

  it('fools the midpoint rule alone: one segment, measured error far above the tolerance', () => {
    const r = tessellateCurve(curve, { tolerance, rules: ['midpoint'] });
    expect(r.segments).toBe(1);
    const { maxError } = measurePolylineError(curve, r.params, r.points);
    expect(maxError).toBeGreaterThan(5 * tolerance);
  });

  it('adding the quarter rule brings the measured error within the tolerance', () => {
    const r = tessellateCurve(curve, { tolerance, rules: ['midpoint', 'quarter'] });
    expect(r.segments).toBeGreaterThan(1);
    const { maxError } = measurePolylineError(curve, r.params, r.points, { samplesPerSegment: 256 });
    expect(maxError).toBeLessThanOrEqual(tolerance);
  });

  it('minDepth 1 also defeats the lucky midpoint', () => {
    const r = tessellateCurve(curve, { tolerance, rules: ['midpoint'], minDepth: 1 });
    const { maxError } = measurePolylineError(curve, r.params, r.points, { samplesPerSegment: 256 });
    expect(maxError).toBeLessThanOrEqual(tolerance);
  });
});

describe('rule measures (on the parabola P = (0,0), (1,2), (2,0))', () => {
  // C(t) = (2t, 4t(1 - t)): C(1/2) = (1, 1), chord midpoint (1, 0); C' = (2, 4 - 8t), C'' = (0, -8).
  function firstTest(rule: SubdivisionRule, options: Partial<SubdivisionOptions> = {}): CurveTestEvent {
    const { events } = traced(quadratic, { tolerance: 10, rules: [rule], ...options });
    const e = events.find((x): x is CurveTestEvent => x.kind === 'test');
    if (e === undefined) throw new Error('no test event');
    return e;
  }

  it('midpoint: distance 1 between (1, 1) and (1, 0)', () => {
    const e = firstTest('midpoint');
    expect(e).toMatchObject({
      tParams: [0.5],
      curvePoints: [[1, 1]],
      chordPoints: [[1, 0]],
      distances: [1],
      value: 1,
      threshold: 10,
      unit: 'world',
      toleranceRadii: [10],
      fired: false,
    });
  });

  it('quarter: distance 3/4 at t = 1/4 and t = 3/4', () => {
    const e = firstTest('quarter');
    expect(e.tParams).toEqual([0.25, 0.75]);
    expect(e.curvePoints).toEqual([
      [0.5, 0.75],
      [1.5, 0.75],
    ]);
    expect(e.chordPoints).toEqual([
      [0.5, 0],
      [1.5, 0],
    ]);
    expect(e.value).toBe(0.75);
  });

  it('angle: between (2, 4) and (2, -4) is 2 atan(2)', () => {
    const e = firstTest('angle');
    expect(e.vectors).toEqual([
      [2, 4],
      [2, -4],
    ]);
    expect(e.value).toBeCloseTo((2 * Math.atan(2) * 180) / Math.PI, 10);
    expect(e.unit).toBe('degrees');
    expect(e.fired).toBe(true); // default maxAngleDeg 10
  });

  it("curvature: kappa = |C' x C''| / |C'|^3 = 16 / 8 = 2, bulge kappa L^2 / 8 = 1", () => {
    const e = firstTest('curvature');
    expect(e.vectors).toEqual([
      [2, 0],
      [0, -8],
    ]);
    expect(e.value).toBe(1);
  });

  it('ratio: 1 / 2', () => {
    const e = firstTest('ratio', { maxRatio: 0.4 });
    expect(e).toMatchObject({ value: 0.5, threshold: 0.4, unit: 'ratio', fired: true, toleranceRadii: [] });
  });

  it('bound: 2 * 1 / 8 * |(0,0) - 2 (1,2) + (2,0)| = 1, with the hull', () => {
    const e = firstTest('bound');
    expect(e.value).toBe(1);
    expect(e.hull).toEqual([
      [0, 0],
      [1, 2],
      [2, 0],
    ]);
  });

  it('asks every rule when tracing and labels the split with all that fired', () => {
    const { events } = traced(quadratic, { tolerance: 0.8, rules: [...SUBDIVISION_RULES] });
    const firstSplit = events.find((e) => e.kind === 'split');
    expect(firstSplit).toMatchObject({
      spanId: 0,
      rules: ['midpoint', 'angle', 'curvature', 'ratio', 'bound'],
      childIds: [1, 2],
    });
    const rootTests = events.filter((e): e is CurveTestEvent => e.kind === 'test' && e.spanId === 0);
    expect(rootTests.map((e) => e.rule)).toEqual([...SUBDIVISION_RULES]);
    expect(rootTests.find((e) => e.rule === 'quarter')?.fired).toBe(false);
  });
});

describe('pixel-based error', () => {
  const camera = makeCamera({ eye: [0, 0, 10], target: [0, 0, 0], fovYDeg: 60, heightPx: 600, near: 0.5 });
  const shifted = (curve: BezierCurve, dz: number): BezierCurve => {
    const pts = Float64Array.from(curve.points);
    for (let i = 2; i < pts.length; i += 3) pts[i]! += dz;
    return makeBezierCurve(3, pts);
  };
  const arch3d = makeBezierCurve(3, [-2, -1, 0, -1.5, 2, 0, 1.8, 2.2, 0, 2.5, -1.2, 0]);

  it('moving the curve closer adds segments, moving it away removes them', () => {
    const counts = [-40, -10, 0, 5, 8].map(
      (dz) =>
        tessellateCurve(shifted(arch3d, dz), { pixelTolerance: 0.5, camera, rules: ['midpoint', 'quarter'] }).segments,
    );
    for (let i = 1; i < counts.length; i++) expect(counts[i]!).toBeGreaterThan(counts[i - 1]!);
  });

  it('treats a 2D curve as lying in the plane z = 0', () => {
    const flat = bezierCurveFromPoints([
      [-2, -1],
      [-1.5, 2],
      [1.8, 2.2],
      [2.5, -1.2],
    ]);
    const a = tessellateCurve(flat, { pixelTolerance: 0.5, camera });
    const b = tessellateCurve(arch3d, { pixelTolerance: 0.5, camera });
    expect(Array.from(a.params)).toEqual(Array.from(b.params));
  });

  it('a curve crossing the near plane splits there until maxDepth and reports it', () => {
    // runs from in front of the camera to behind the eye
    const through = makeBezierCurve(3, [0, -1, 0, 0, 0, 8, 0, 1, 12, 0.5, 1, 20]);
    const { result, events } = traced(through, { pixelTolerance: 1, camera, rules: ['midpoint'], maxDepth: 10 });
    expect(result.maxDepthReached).toBe(true);
    expect(result.segments).toBeLessThanOrEqual(2 ** 10);
    const infinite = events.filter((e) => e.kind === 'test' && e.value === Infinity);
    expect(infinite.length).toBeGreaterThan(0);
    // the tolerance circle has no world radius behind the near plane
    expect(infinite.every((e) => e.kind === 'test' && e.toleranceRadii[0] === 0)).toBe(true);
    expect(events.some((e) => e.kind === 'max-depth')).toBe(true);
  });

  it('reports pixel units and the tolerance circle radius tolerance * depth / focal', () => {
    const { events } = traced(arch3d, { pixelTolerance: 2, camera, rules: ['midpoint'] });
    const e = events.find((x): x is CurveTestEvent => x.kind === 'test');
    expect(e?.unit).toBe('pixels');
    const focal = 300 / Math.tan(Math.PI / 6);
    expect(e?.toleranceRadii[0]).toBeCloseTo((2 * 10) / focal, 12);
    expect(e?.value).toBeCloseTo(((e?.distances[0] ?? 0) / 10) * focal, 9);
  });
});

describe('the trace', () => {
  it('replaying the emit events gives the same polyline (property)', () => {
    fc.assert(
      fc.property(
        arbitraryCurve(),
        arbitraryRules,
        arbitraryRelativeTolerance,
        fc.integer({ min: 0, max: 3 }),
        (curve, rules, relative, minDepth) => {
          const { result, events } = traced(curve, {
            tolerance: relative * Math.max(curveSize(curve), 1e-9),
            rules,
            minDepth,
            maxDepth: 10,
          });
          const replay = replayCurveTrace(events);
          expect(replay.params).toEqual(result.params);
          expect(replay.points).toEqual(result.points);
          expect(replay.segments).toBe(result.segments);
          expect(replay.dimension).toBe(result.dimension);
        },
      ),
      { ...FC_PARAMS, numRuns: 100 },
    );
  });

  it('forms a binary tree of spans, each visited once and ended by one split or emit (property)', () => {
    fc.assert(
      fc.property(arbitraryCurve(), arbitraryRules, arbitraryRelativeTolerance, (curve, rules, relative) => {
        const { result, events } = traced(curve, {
          tolerance: relative * Math.max(curveSize(curve), 1e-9),
          rules,
          maxDepth: 10,
        });
        // Collect broken promises as text (one expect per event would be slow on big traces).
        const broken: string[] = [];
        const check = (ok: boolean, what: string): void => {
          if (!ok && broken.length < 5) broken.push(what);
        };
        const visits = new Map<number, { t0: number; t1: number }>();
        const ended = new Set<number>();
        const parentOf = new Map<number, number>();
        let current = -1;
        for (const e of events) {
          switch (e.kind) {
            case 'visit':
              check(!visits.has(e.id), `span ${e.id} visited twice`);
              check(
                e.parentId === null ? e.id === 0 : parentOf.get(e.id) === e.parentId,
                `span ${e.id} has the wrong parent`,
              );
              visits.set(e.id, e);
              current = e.id;
              break;
            case 'test':
              check(e.spanId === current, 'test outside its span');
              check(rules.includes(e.rule), `rule ${e.rule} not enabled`);
              check(e.fired === !(e.value <= e.threshold), 'verdict disagrees with value > threshold');
              break;
            case 'split': {
              const span = visits.get(e.spanId);
              check(e.spanId === current, 'split outside its span');
              check(e.tMid === 0.5 * ((span?.t0 ?? NaN) + (span?.t1 ?? NaN)), 'tMid is not the mid-parameter');
              check(e.rules.length > 0 || e.forcedByMinDepth, 'split without a reason');
              e.childIds.forEach((c) => parentOf.set(c, e.spanId));
              check(!ended.has(e.spanId), `span ${e.spanId} ended twice`);
              ended.add(e.spanId);
              break;
            }
            case 'emit':
              check(e.spanId === current, 'emit outside its span');
              check(!ended.has(e.spanId), `span ${e.spanId} ended twice`);
              ended.add(e.spanId);
              break;
            case 'max-depth':
            case 'max-segments':
              check(e.spanId === current && e.rules.length > 0, 'cap event outside its span or without rules');
              break;
          }
        }
        check(ended.size === visits.size, 'a span was never ended');
        check(
          [...parentOf.keys()].every((id) => visits.has(id)),
          'a child was never visited',
        );
        check(visits.size === 2 * result.segments - 1, 'a binary tree with k leaves has 2k - 1 nodes');
        expect(broken).toEqual([]);
      }),
      { ...FC_PARAMS, numRuns: 100 },
    );
  });

  it('curveSpanTree rebuilds the recursion tree: leaves are the segments, in order', () => {
    const { result, events } = traced(FOOLED_MIDPOINT_CURVE, {
      tolerance: 0.1,
      rules: ['midpoint', 'quarter'],
      maxDepth: 2,
    });
    const tree = curveSpanTree(events);
    expect(tree).toHaveLength(2 * result.segments - 1);
    const root = tree[0];
    expect(root).toMatchObject({
      id: 0,
      parentId: null,
      depth: 0,
      t0: 0,
      t1: 1,
      outcome: 'split',
      rules: ['quarter'],
      childIds: [1, 2],
    });
    // walk the leaves left to right: they are the output segments
    const leaves: [number, number][] = [];
    const walk = (id: number): void => {
      const node = tree[id];
      if (node === undefined) throw new Error(`missing node ${id}`);
      if (node.childIds === null) leaves.push([node.t0, node.t1]);
      else node.childIds.forEach(walk);
    };
    walk(0);
    expect(leaves.map(([t0]) => t0).concat([1])).toEqual(Array.from(result.params));
    // at maxDepth 2 the quarter rule still fires on the leaves
    expect(tree.filter((n) => n.outcome === 'max-depth').length).toBeGreaterThan(0);
    for (const node of tree) {
      expect(events[node.firstEvent]?.kind).toBe('visit');
      expect(spanIdOf(events[node.firstEvent]!)).toBe(node.id);
      expect(spanIdOf(events[node.lastEvent]!)).toBe(node.id);
    }
  });

  it('a listener may run a tessellation itself without disturbing the outer one', () => {
    const curve = LESSON_CUBICS.loop!;
    const options = { tolerance: 0.01, rules: ['midpoint', 'quarter', 'bound'] as SubdivisionRule[] };
    const plain = tessellateCurve(curve, options);
    const nested = tessellateCurve(curve, options, () => {
      tessellateCurve(FOOLED_MIDPOINT_CURVE, { tolerance: 0.3, rules: ['bound', 'curvature'] });
    });
    expect(nested).toEqual(plain);
  });

  it('names each event kind exactly once in curve-tessellate.ts, on the line that emits it (source panel)', () => {
    const source = readFileSync(new URL('../../../../src/tess/curves/curve-tessellate.ts', import.meta.url), 'utf8');
    const lines = source.split('\n');
    for (const kind of ['visit', 'test', 'split', 'emit', 'max-depth', 'max-segments']) {
      const literal = `kind: '${kind}'`;
      const hits = lines.filter((line) => line.includes(literal));
      expect(hits, literal).toHaveLength(1);
      expect(hits[0], literal).toMatch(/(trace\?\.|listener)\(\{ kind:/);
    }
  });
});
