/**
 * Check computations against the core: each answer is what the core computes for the state, a
 * changed state changes the answer where it should, and practice draws are fixed by their seed
 * and never close to a threshold.
 */
import { describe, expect, it } from 'vitest';
import { compileLessons } from '../../../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../../../src/build/vite-plugin-lessons.ts';
import { FIGURE_COMPUTATIONS } from '../../../../src/figures/checks.ts';
import { FIGURE_CATALOG } from '../../../../src/figures/catalog.ts';
import { defaultParams, parseParams, type ParamValues } from '../../../../src/figures/params.ts';
import {
  drawPractice,
  PRACTICE_MARGIN,
  seededRandom,
  type CheckComputation,
  type CheckOutcome,
} from '../../../../src/figures/check-types.ts';
import { makeBezierCurve } from '../../../../src/tess/curves/bezier-curve.ts';
import { tessellateCurve, type CurveTestEvent } from '../../../../src/tess/curves/curve-tessellate.ts';
import { LESSON_CUBICS } from '../../../../src/tess/curves/curve-presets.ts';
import { tessellateUniform } from '../../../../src/tess/surfaces/uniform-tessellate.ts';
import { measureSurfaceError } from '../../../../src/tess/surfaces/surface-error.ts';
import { tessellateAdaptive } from '../../../../src/tess/surfaces/adaptive-tessellate.ts';
import { getModel } from '../../../../src/tess/patches/models/index.ts';
import { findCracks } from '../../../../src/tess/patches/mesh-topology.ts';
import { triangleCount } from '../../../../src/tess/core/mesh.ts';

function check(figure: string, name: string): CheckComputation {
  const computation = FIGURE_COMPUTATIONS[figure]?.[name];
  if (!computation || computation.kind === 'challenge') throw new Error(`no check ${figure}/${name}`);
  return computation;
}
function stateOf(figure: string, changes: ParamValues = {}): ParamValues {
  return { ...defaultParams(FIGURE_CATALOG[figure]!.params), ...changes };
}
function answer(figure: string, name: string, changes: ParamValues = {}): CheckOutcome {
  return check(figure, name).compute(stateOf(figure, changes));
}

describe('every check in the lessons', () => {
  const lessons = compileLessons(readLessonFiles('lessons'));
  const all = lessons.flatMap((l) =>
    l.steps.flatMap((s) => s.checks.map((c) => ({ lesson: l.slug, step: s, check: c }))),
  );
  it('computes on its step, answers one of its options or a number, and reveals valid figure parameters', () => {
    for (const { lesson, step, check: c } of all) {
      if (c.kind === 'challenge') continue;
      const computation = check(step.figure, c.computation);
      const outcome = computation.compute({ ...step.params, ...c.at });
      if (computation.kind === 'choice')
        expect(
          computation.options.map((o) => o.id),
          `${lesson} ${c.computation}`,
        ).toContain(outcome.answer);
      else expect(Number.isFinite(outcome.answer), `${lesson} ${c.computation}`).toBe(true);
      expect(outcome.because).toMatch(/\d/); // the sentence carries the numbers
      const schema = FIGURE_CATALOG[step.figure]!.params;
      const raw = Object.entries(outcome.reveal).map(([k, v]): [string, string] => [
        k,
        Array.isArray(v) ? v.join(',') : String(v === true ? 1 : v === false ? 0 : v),
      ]);
      expect(parseParams(schema, raw).problems, `${lesson} ${c.computation} reveal`).toEqual([]);
    }
  });
});

describe('curve checks equal tessellateCurve', () => {
  it('root-split says whether the whole curve became more than one segment, and flips with the tolerance', () => {
    const points = Array.from(LESSON_CUBICS.gentle!.points);
    for (const tolerance of [0.05, 0.2, 0.9]) {
      const segments = tessellateCurve(makeBezierCurve(2, points), { tolerance, rules: ['midpoint'] }).segments;
      expect(answer('curve-subdivision', 'root-split', { points, tolerance }).answer).toBe(segments > 1 ? 'yes' : 'no');
    }
    expect(answer('curve-subdivision', 'root-split', { points, tolerance: 0.05 }).answer).toBe('yes');
    expect(answer('curve-subdivision', 'root-split', { points, tolerance: 0.9 }).answer).toBe('no');
  });
  it('segment-count is the segment count, and a looser tolerance lowers it', () => {
    const state = stateOf('curve-subdivision');
    const curve = makeBezierCurve(2, state.points as number[]);
    for (const tolerance of [0.05, 0.1, 0.3]) {
      expect(answer('curve-subdivision', 'segment-count', { tolerance }).answer).toBe(
        tessellateCurve(curve, { tolerance, rules: ['midpoint'] }).segments,
      );
    }
    expect(Number(answer('curve-subdivision', 'segment-count', { tolerance: 0.3 }).answer)).toBeLessThan(
      Number(answer('curve-subdivision', 'segment-count', { tolerance: 0.05 }).answer),
    );
  });
  it('which-rule: the S-curve fools M but not Q; the arch is caught by both', () => {
    expect(answer('curve-rules', 'which-rule', { preset: 's-curve' }).answer).toBe('quarter');
    expect(answer('curve-rules', 'which-rule', { preset: 'arch' }).answer).toBe('both');
    expect(answer('curve-rules', 'which-rule', { preset: 'gentle', tolerance: 1 }).answer).toBe('neither');
  });
  it('the pixel checks follow the distance', () => {
    expect(Number(answer('curve-pixels', 'segments-at', { distance: 5 }).answer)).toBeGreaterThan(
      Number(answer('curve-pixels', 'segments-at', { distance: 28 }).answer),
    );
  });
});

describe('surface checks equal the core', () => {
  it('grid-passes is the measured error against the tolerance, and a finer grid passes', () => {
    const patch = getModel('bump').patches[0]!;
    for (const n of [4, 12, 40]) {
      const error = measureSurfaceError([patch], tessellateUniform([patch], n), { samplesPerEdge: 8 }).maxError;
      expect(answer('surface-uniform', 'grid-passes', { preset: 'bump', n, tolerance: 0.02 }).answer).toBe(
        error <= 0.02 ? 'yes' : 'no',
      );
    }
    expect(answer('surface-uniform', 'grid-passes', { preset: 'bump', n: 4 }).answer).toBe('no');
    expect(answer('surface-uniform', 'grid-passes', { preset: 'bump', n: 40 }).answer).toBe('yes');
  });
  it('grid-triangles is tessellateUniform’s count, 2n²', () => {
    for (const n of [1, 5, 8])
      expect(answer('surface-uniform', 'grid-triangles', { n }).answer).toBe(
        triangleCount(tessellateUniform([getModel('bump').patches[0]!], n)),
      );
    expect(answer('parametric-surface', 'grid-triangles', { resolution: 8 }).answer).toBe(128);
  });
  it('first-decision: a flat patch is accepted, the saddle splits both ways, four-outcomes splits in t', () => {
    expect(answer('surface-adaptive', 'first-decision', { preset: 'flat' }).answer).toBe('accept');
    expect(answer('surface-adaptive', 'first-decision', { preset: 'saddle' }).answer).toBe('split-both');
    expect(answer('surface-adaptive', 'first-decision', { preset: 'four-outcomes' }).answer).toBe('split-t');
    // Accepted at the root means one leaf.
    expect(tessellateAdaptive([getModel('flat').patches[0]!], { tolerance: 0.05 }).report.leaves).toBe(1);
  });
  it('leaf-count is tessellateAdaptive’s leaves', () => {
    const leaves = tessellateAdaptive([getModel('four-outcomes').patches[0]!], { tolerance: 0.05 }).report.leaves;
    expect(answer('surface-adaptive', 'leaf-count', { preset: 'four-outcomes', tolerance: 0.05 }).answer).toBe(leaves);
    expect(answer('surface-adaptive', 'leaf-count', { preset: 'four-outcomes', tolerance: 0.01 }).answer).not.toBe(
      leaves,
    );
  });
  it('touches-selected: corners yes, an inner point of the bump no, every point of the flat square yes', () => {
    expect(answer('surface-control-mesh', 'touches-selected', { preset: 'bump', selected: 0 }).answer).toBe('yes');
    expect(answer('surface-control-mesh', 'touches-selected', { preset: 'bump', selected: 5 }).answer).toBe('no');
    expect(answer('surface-control-mesh', 'touches-selected', { preset: 'flat', selected: 5 }).answer).toBe('yes');
  });
  it('normal-method: the lid’s pole falls back, inside it is the cross product', () => {
    expect(answer('surface-normals', 'normal-method', { model: 'teapot', patch: 20, s: 0.4, t: 0 }).answer).not.toBe(
      'cross',
    );
    expect(answer('surface-normals', 'normal-method', { model: 'teapot', patch: 20, s: 0.4, t: 0.5 }).answer).toBe(
      'cross',
    );
  });
  it('crack checks count findCracks on tessellateAdaptive’s meshes', () => {
    const patches = getModel('bump').patches;
    const cracks = findCracks(patches, tessellateAdaptive(patches, { tolerance: 0.2, stitch: false }).mesh).cracks;
    expect(answer('surface-cracks', 'crack-count', { model: 'bump', tolerance: 0.2 }).answer).toBe(cracks);
    expect(cracks).toBeGreaterThan(0);
    expect(answer('surface-cracks', 'cracks-after-stitching', { model: 'bump', tolerance: 0.2 }).answer).toBe('no');
  });
  it('orders-agree is zero and outside-count is zero on every preset (the properties the lessons teach)', () => {
    for (const preset of ['bump', 'saddle', 'wave', 'four-outcomes']) {
      expect(Number(answer('surface-evaluation', 'orders-agree', { preset, s: 0.7, t: 0.2 }).answer)).toBeLessThan(
        1e-9,
      );
      expect(answer('surface-hull', 'outside-count', { preset }).answer).toBe(0);
    }
  });
});

describe('challenges', () => {
  it('fool-the-midpoint is met by a custom S-curve and not by the preset or a gentle curve', () => {
    const challenge = FIGURE_COMPUTATIONS['curve-rules']!['fool-the-midpoint']!;
    if (challenge.kind !== 'challenge') throw new Error('not a challenge');
    const sCurve = Array.from(LESSON_CUBICS['s-curve']!.points);
    expect(challenge.evaluate(stateOf('curve-rules', { preset: 'custom', points: sCurve }), null)?.met).toBe(true);
    expect(challenge.evaluate(stateOf('curve-rules', { preset: 's-curve' }), null)?.met).toBe(false);
    expect(
      challenge.evaluate(
        stateOf('curve-rules', { preset: 'custom', points: Array.from(LESSON_CUBICS.gentle!.points) }),
        null,
      )?.met,
    ).toBe(false);
  });
  it('report-driven challenges wait for a report, then judge its numbers', () => {
    const challenge = FIGURE_COMPUTATIONS['surface-workbench']!['teapot-budget']!;
    if (challenge.kind !== 'challenge') throw new Error('not a challenge');
    const state = stateOf('surface-workbench');
    expect(challenge.evaluate(state, null)).toBeNull();
    expect(challenge.evaluate(state, { triangles: 6024, maxError: 0.00997 })?.met).toBe(true);
    expect(challenge.evaluate(state, { triangles: 9627, maxError: 0.00997 })?.met).toBe(false);
    expect(challenge.evaluate(state, { triangles: 4096, maxError: 0.031 })?.met).toBe(false);
  });
});

describe('practice variants', () => {
  const cases = [
    ['curve-subdivision', 'root-split'],
    ['curve-subdivision', 'segment-count'],
    ['surface-adaptive', 'first-decision'],
  ] as const;
  for (const [figure, name] of cases) {
    const computation = check(figure, name);
    const practice = computation.practice!;
    const base = stateOf(figure);
    it(`${figure}/${name}: the same seed draws the same case, other seeds other cases`, () => {
      expect(drawPractice(practice, base, 42)).toEqual(drawPractice(practice, base, 42));
      expect(drawPractice(practice, base, 42)).not.toEqual(drawPractice(practice, base, 43));
    });
    it(`${figure}/${name}: draws are valid figure states, never within 2 % of a threshold, and both answers occur`, () => {
      const schema = FIGURE_CATALOG[figure]!.params;
      const answers = new Set<string | number>();
      for (let seed = 1; seed <= 40; seed++) {
        const changes = drawPractice(practice, base, seed)!;
        expect(changes).not.toBeNull();
        const raw = Object.entries(changes).map(([k, v]): [string, string] => [
          k,
          Array.isArray(v) ? v.join(',') : String(v),
        ]);
        expect(parseParams(schema, raw).problems).toEqual([]);
        const state = { ...base, ...changes };
        expect(practice.margin(state)).toBeGreaterThanOrEqual(PRACTICE_MARGIN);
        answers.add(computation.compute(state).answer);
      }
      expect(answers.size).toBeGreaterThan(1);
    });
  }
  it('root-split’s margin is the root test’s distance from the tolerance', () => {
    const state = stateOf('curve-subdivision', { tolerance: 0.1 });
    const events: CurveTestEvent[] = [];
    tessellateCurve(makeBezierCurve(2, state.points as number[]), { tolerance: 0.1, rules: ['midpoint'] }, (e) => {
      if (e.kind === 'test') events.push(e);
    });
    expect(check('curve-subdivision', 'root-split').practice!.margin(state)).toBeCloseTo(
      Math.abs(events[0]!.value - 0.1) / 0.1,
      12,
    );
  });
  it('the seeded generator repeats by seed', () => {
    const a = seededRandom(7),
      b = seededRandom(7);
    const xs = [a(), a(), a()];
    expect([b(), b(), b()]).toEqual(xs);
    for (const x of xs) expect(x >= 0 && x < 1).toBe(true);
  });
});
