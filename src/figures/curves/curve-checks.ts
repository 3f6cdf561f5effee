/**
 * Checks and challenges of the curve lessons (3–5), computed by tessellateCurve on exactly the
 * curve, tolerance and rules the figure shows. See check-types.ts for the contract.
 */
import { makeBezierCurve, type BezierCurve } from '../../tess/curves/bezier-curve.ts';
import { tessellateCurve, type CurveTestEvent, type CurveTraceEvent } from '../../tess/curves/curve-tessellate.ts';
import { measurePolylineError } from '../../tess/curves/curve-error.ts';
import { LESSON_CUBICS } from '../../tess/curves/curve-presets.ts';
import type { SubdivisionRule } from '../../tess/core/subdivision-rules.ts';
import { PIXEL_CAMERA, pixelCurveAt } from './pixel-curve.ts';
import type { ValuesOf } from '../params.ts';
import {
  formatMeasure as f,
  GROWTH_OPTIONS,
  halvingGrowth,
  YES_NO,
  type FigureComputations,
  type Random,
  figureChecks,
} from '../check-types.ts';
import { CURVE_FIGURE_CATALOG } from './curve-catalog.ts';

/** The distance lesson 5's first step shows (curve-pixels distance=14): the question's reference. */
const FIRST_STEP_DISTANCE = 14;

/** A curve figure's curve: its preset (curve-rules), else its control points. */
function figureCurve(params: { readonly preset?: string; readonly points: readonly number[] }): BezierCurve {
  const preset = params.preset === undefined ? undefined : LESSON_CUBICS[params.preset];
  return preset ?? makeBezierCurve(2, params.points);
}

interface Traced {
  events: CurveTraceEvent[];
  segments: number;
  deepest: number;
  maxError: number;
}

function traceCurve(curve: BezierCurve, tolerance: number, rules: readonly SubdivisionRule[]): Traced {
  const events: CurveTraceEvent[] = [];
  const result = tessellateCurve(curve, { tolerance, rules }, (e) => events.push(e));
  const maxError = measurePolylineError(curve, result.params, result.points).maxError;
  return { events, segments: result.segments, deepest: result.deepestDepth, maxError };
}

function rootTest(events: readonly CurveTraceEvent[], rule: SubdivisionRule): CurveTestEvent {
  const test = events.find((e): e is CurveTestEvent => e.kind === 'test' && e.spanId === 0 && e.rule === rule);
  if (!test) throw new Error(`the trace has no ${rule} test of the whole curve`);
  return test;
}

/** Relative distance of a test's value from its threshold: how clear-cut its verdict is. */
function testMargin(test: CurveTestEvent): number {
  return Math.abs(test.value - test.threshold) / test.threshold;
}

/** A random cubic the curve figures can show (|x| <= 3, |y| <= 1.6, ends left and right). */
function randomCubic(random: Random): number[] {
  const y = (): number => Number((random() * 3.2 - 1.6).toFixed(2));
  const x = (lo: number, hi: number): number => Number((lo + random() * (hi - lo)).toFixed(2));
  return [x(-3, -2), y(), x(-2, 0.5), y(), x(-0.5, 2), y(), x(2, 3), y()];
}
function randomTolerance(random: Random): number {
  return Number((0.03 * Math.pow(30, random())).toFixed(3)); // log-uniform in [0.03, 0.9]
}

const ENABLED_RULES: readonly SubdivisionRule[] = ['midpoint', 'quarter', 'angle', 'curvature', 'ratio', 'bound'];
function enabledRules(params: ValuesOf<(typeof CURVE_FIGURE_CATALOG)['curve-rules']['params']>): SubdivisionRule[] {
  return ENABLED_RULES.filter((rule) => params[rule]);
}

function pixelSegments(distance: number, pixels: number): number {
  return tessellateCurve(pixelCurveAt(distance), { pixelTolerance: pixels, camera: PIXEL_CAMERA, rules: ['midpoint'] })
    .segments;
}

export const CURVE_CHECKS: Readonly<Record<string, FigureComputations>> = {
  'curve-subdivision': figureChecks(CURVE_FIGURE_CATALOG['curve-subdivision'].params, {
    'root-split': {
      kind: 'choice',
      summary: 'whether the first span, the whole curve, is split',
      options: YES_NO,
      compute(params) {
        const tolerance = params.tolerance;
        const { events } = traceCurve(figureCurve(params), tolerance, ['midpoint']);
        const test = rootTest(events, 'midpoint');
        const verdict = events.findIndex((e) => (e.kind === 'split' || e.kind === 'emit') && e.spanId === 0);
        return {
          answer: test.fired ? 'yes' : 'no',
          because: test.fired
            ? `The curve's midpoint is ${f(test.value)} from the chord's midpoint, more than the tolerance ${f(tolerance)}, so the whole curve splits at t = 0.5.`
            : `The curve's midpoint is only ${f(test.value)} from the chord's midpoint, within the tolerance ${f(tolerance)}, so one chord stands for the whole curve.`,
          reveal: { event: verdict },
        };
      },
      practice: {
        draw: (random) => ({ points: randomCubic(random), tolerance: randomTolerance(random), event: 0 }),
        margin: (params) =>
          testMargin(rootTest(traceCurve(figureCurve(params), params.tolerance, ['midpoint']).events, 'midpoint')),
      },
    },
    'segment-count': {
      kind: 'number',
      summary: 'how many segments tessellateCurve emits',
      within: 0,
      compute(params) {
        const tolerance = params.tolerance;
        const traced = traceCurve(figureCurve(params), tolerance, ['midpoint']);
        return {
          answer: traced.segments,
          because: `At tolerance ${f(tolerance)} tessellateCurve emits ${traced.segments} segments, the deepest at depth ${traced.deepest}; the measured largest error is ${f(traced.maxError)}.`,
          reveal: { event: traced.events.length - 1 },
        };
      },
      practice: {
        draw: (random) => ({ points: randomCubic(random), tolerance: randomTolerance(random), event: 0 }),
        // Every test of the trace must be clear-cut, not only the first: each one adds or saves segments.
        margin: (params) =>
          Math.min(
            ...traceCurve(figureCurve(params), params.tolerance, ['midpoint'])
              .events.filter((e): e is CurveTestEvent => e.kind === 'test')
              .map(testMargin),
          ),
      },
    },
    'three-segments': {
      kind: 'challenge',
      summary: 'a curve cut into exactly three segments',
      evaluate(params) {
        const traced = traceCurve(figureCurve(params), params.tolerance, ['midpoint']);
        return {
          met: traced.segments === 3,
          measured: `${traced.segments} segments at tolerance ${f(params.tolerance)}`,
        };
      },
    },
  }),
  'curve-rules': figureChecks(CURVE_FIGURE_CATALOG['curve-rules'].params, {
    'which-rule': {
      kind: 'choice',
      summary: 'which of rules M and Q split the whole curve',
      options: [
        { id: 'midpoint', label: 'Only M (midpoint)' },
        { id: 'quarter', label: 'Only Q (¼ and ¾ points)' },
        { id: 'both', label: 'Both M and Q' },
        { id: 'neither', label: 'Neither' },
      ],
      compute(params) {
        const curve = figureCurve(params);
        const tolerance = params.tolerance;
        const m = rootTest(traceCurve(curve, tolerance, ['midpoint']).events, 'midpoint');
        const q = rootTest(traceCurve(curve, tolerance, ['quarter']).events, 'quarter');
        const answer = m.fired && q.fired ? 'both' : m.fired ? 'midpoint' : q.fired ? 'quarter' : 'neither';
        return {
          answer,
          because: `On the whole curve M measures ${f(m.value)} at the midpoint and Q measures ${f(q.value)} at the ¼ and ¾ points, against a tolerance of ${f(tolerance)}.`,
          reveal: { midpoint: true, quarter: true },
        };
      },
    },
    'midpoint-error': {
      kind: 'number',
      summary: 'the measured error of the midpoint rule alone, in tolerances',
      within: 0.5,
      compute(params) {
        const tolerance = params.tolerance;
        const traced = traceCurve(figureCurve(params), tolerance, ['midpoint']);
        const ratio = traced.maxError / tolerance;
        return {
          answer: Number(ratio.toFixed(1)),
          because: `With M alone the polyline has ${traced.segments} segment${traced.segments === 1 ? '' : 's'} and its measured largest error is ${f(traced.maxError)}, ${f(ratio)} × the tolerance ${f(tolerance)}.`,
          reveal: { midpoint: true, quarter: false, angle: false, curvature: false, ratio: false, bound: false },
        };
      },
    },
    'fool-the-midpoint': {
      kind: 'challenge',
      summary: 'a curve of your own that the midpoint rule accepts with an error over 5 × the tolerance',
      evaluate(params) {
        const tolerance = params.tolerance;
        const traced = traceCurve(figureCurve(params), tolerance, ['midpoint']);
        const ratio = traced.maxError / tolerance;
        const own = params.preset === 'custom';
        return {
          met: own && ratio > 5,
          measured: `M alone: error ${f(traced.maxError)} = ${f(ratio)} × the tolerance${own ? '' : ' (drag a point to make the curve your own)'}`,
        };
      },
    },
    'rules-segments': {
      kind: 'number',
      summary: 'how many segments the rules that are on emit',
      within: 0,
      compute(params) {
        const rules = enabledRules(params);
        const tolerance = params.tolerance;
        const traced = rules.length === 0 ? null : traceCurve(figureCurve(params), tolerance, rules);
        const segments = traced?.segments ?? 1;
        return {
          answer: segments,
          because: traced
            ? `With ${rules.join(', ')} on, tessellateCurve emits ${segments} segments, measured error ${f(traced.maxError)} at tolerance ${f(tolerance)}.`
            : 'With no rule on nothing asks for a split, so the curve stays one chord.',
          reveal: {},
        };
      },
    },
  }),
  'curve-pixels': figureChecks(CURVE_FIGURE_CATALOG['curve-pixels'].params, {
    'segments-at': {
      kind: 'number',
      summary: 'how many segments the curve needs at this distance and pixel tolerance',
      within: 0,
      compute(params) {
        const distance = params.distance;
        const pixels = params.pixels;
        const segments = pixelSegments(distance, pixels);
        return {
          answer: segments,
          because: `At distance ${f(distance)} with a tolerance of ${f(pixels)} px the curve needs ${segments} segments; at distance ${FIRST_STEP_DISTANCE}, as the lesson opens, it needs ${pixelSegments(FIRST_STEP_DISTANCE, pixels)}.`,
          reveal: { distance },
        };
      },
    },
    'halve-pixels': {
      kind: 'choice',
      summary: 'how the segment count grows when the pixel tolerance is halved',
      options: GROWTH_OPTIONS,
      compute(params) {
        const pixels = params.pixels;
        const { before, after, ratio, answer } = halvingGrowth((px) => pixelSegments(params.distance, px), pixels);
        return {
          answer,
          because: `At ${f(pixels)} px the curve takes ${before} segments and at ${f(pixels / 2)} px ${after}, × ${f(ratio)}: a chord's error shrinks with the square of its length, so half the error takes about √2 times the segments (the recursion rounds that to whole halvings).`,
          reveal: { pixels: pixels / 2 },
        };
      },
    },
    'sharp-and-cheap': {
      kind: 'challenge',
      summary: 'a pixel tolerance of 2 px or less with at most 5 segments',
      evaluate(params) {
        const distance = params.distance;
        const pixels = params.pixels;
        const segments = pixelSegments(distance, pixels);
        return {
          met: pixels <= 2 && segments <= 5,
          measured: `${segments} segments at ${f(pixels)} px, distance ${f(distance)}`,
        };
      },
    },
  }),
};
