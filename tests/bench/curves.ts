/**
 * Curve tessellation benchmark (printed, never asserted: machines are noisy).
 *
 * 1. Segments per rule set at tolerances 1e-1..1e-4 of each curve's size (bounding-box diagonal of
 *    the control points), beside Wang's uniform count for the same guarantee as the certified rule,
 *    and the measured error as a multiple of the tolerance (above 1 means the rule broke its promise).
 * 2. Where certified recursive halving lands against Wang (the literature says near 0.7x).
 * 3. Throughput in segments per second, with and without the trace.
 */
import { type BezierCurve, curveSize, makeBezierCurve, wangSegmentCount } from '../../src/tess/curves/bezier-curve.ts';
import { measurePolylineError } from '../../src/tess/curves/curve-error.ts';
import { LESSON_CUBICS } from '../../src/tess/curves/curve-presets.ts';
import { type CurveTraceEvent, tessellateCurve } from '../../src/tess/curves/curve-tessellate.ts';
import type { SubdivisionRule } from '../../src/tess/core/subdivision-rules.ts';

const RELATIVE_TOLERANCES = [1e-1, 1e-2, 1e-3, 1e-4] as const;

const RULE_SETS: readonly (readonly SubdivisionRule[])[] = [
  ['midpoint'],
  ['midpoint', 'quarter'],
  ['angle'],
  ['curvature'],
  ['ratio'],
  ['bound'],
  ['midpoint', 'quarter', 'angle', 'curvature', 'ratio', 'bound'],
];

/** Deterministic pseudo-random numbers (mulberry32), so every run benchmarks the same curves. */
function seededRandom(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

function benchmarkCurves(): { name: string; curve: BezierCurve }[] {
  const curves = Object.entries(LESSON_CUBICS).map(([name, curve]) => ({ name, curve }));
  const random = seededRandom(168);
  for (const degree of [2, 3, 5, 7]) {
    for (let k = 0; k < 3; k++) {
      const coords = Array.from({ length: (degree + 1) * 3 }, () => random() * 10 - 5);
      curves.push({ name: `random deg ${degree} #${k}`, curve: makeBezierCurve(3, coords) });
    }
  }
  return curves;
}

function fmt(x: number, digits = 3): string {
  if (!Number.isFinite(x)) return String(x);
  return x >= 1000 ? x.toExponential(2) : x.toPrecision(digits);
}

function geometricMean(values: readonly number[]): number {
  return Math.exp(values.reduce((s, v) => s + Math.log(v), 0) / values.length);
}

export default async function runCurveBenchmarks(): Promise<void> {
  const curves = benchmarkCurves();
  console.log(
    `\nCurve tessellation: ${curves.length} curves (${Object.keys(LESSON_CUBICS).join(', ')}, 12 seeded random of degree 2/3/5/7)`,
  );
  console.log(
    'tolerance = relative x curve size; "err/tol" = worst measured error over the curves / tolerance (<= 1 keeps the promise); ' +
      '"curves over tol" = how many curves broke it',
  );

  // 1. segments per rule set, beside Wang
  for (const relative of RELATIVE_TOLERANCES) {
    let wangTotal = 0;
    for (const { curve } of curves) wangTotal += wangSegmentCount(curve, relative * curveSize(curve));
    const rows: Record<string, Record<string, string | number>> = {};
    for (const rules of RULE_SETS) {
      let segments = 0;
      let worst = 0;
      let depthCapped = 0;
      let broken = 0;
      for (const { curve } of curves) {
        const tolerance = relative * curveSize(curve);
        const r = tessellateCurve(curve, { tolerance, rules });
        segments += r.segments;
        if (r.maxDepthReached) depthCapped++;
        const ratio = measurePolylineError(curve, r.params, r.points, { samplesPerSegment: 32 }).maxError / tolerance;
        if (ratio > 1) broken++;
        worst = Math.max(worst, ratio);
      }
      rows[rules.join('+')] = {
        segments,
        'x Wang': fmt(segments / wangTotal),
        'err/tol': fmt(worst),
        'curves over tol': broken,
        'hit maxDepth': depthCapped,
      };
    }
    rows['Wang uniform (certified)'] = {
      segments: wangTotal,
      'x Wang': '1.00',
      'err/tol': '<= 1',
      'curves over tol': 0,
      'hit maxDepth': 0,
    };
    console.log(`\ntolerance ${relative} x size`);
    console.table(rows);
  }

  // 2. certified recursive halving vs Wang, per curve
  const ratios: Record<string, Record<string, string>> = {};
  const allRatios: number[] = [];
  const ratiosByDegree = new Map<number, number[]>();
  for (const { name, curve } of curves) {
    const row: Record<string, string> = {};
    for (const relative of RELATIVE_TOLERANCES) {
      const tolerance = relative * curveSize(curve);
      const ours = tessellateCurve(curve, { tolerance, rules: ['bound'] }).segments;
      const wang = wangSegmentCount(curve, tolerance);
      allRatios.push(ours / wang);
      ratiosByDegree.set(curve.degree, [...(ratiosByDegree.get(curve.degree) ?? []), ours / wang]);
      row[`${relative}`] = `${ours}/${wang} = ${fmt(ours / wang, 2)}`;
    }
    ratios[name] = row;
  }
  console.log('\ncertified rule (bound) segments / Wang uniform segments, same guarantee:');
  console.table(ratios);
  console.log(
    `bound / Wang: geometric mean ${fmt(geometricMean(allRatios))}, range ${fmt(Math.min(...allRatios))} .. ${fmt(Math.max(...allRatios))} (literature: recursive halving near 0.7x)`,
  );
  const byDegree = [...ratiosByDegree.entries()]
    .toSorted(([a], [b]) => a - b)
    .map(([degree, values]) => `degree ${degree}: ${fmt(geometricMean(values))}`);
  console.log(`bound / Wang by degree (geometric mean): ${byDegree.join(', ')}`);

  // 3. throughput
  const throughput: Record<string, Record<string, string>> = {};
  for (const rules of [
    ['midpoint'],
    ['midpoint', 'quarter'],
    ['bound'],
    RULE_SETS[RULE_SETS.length - 1] ?? [],
  ] as const) {
    const row: Record<string, string> = {};
    for (const traced of [false, true]) {
      let segments = 0;
      let events = 0;
      const listener = traced ? (_e: CurveTraceEvent): void => void events++ : undefined;
      const start = performance.now();
      let elapsed = 0;
      let rounds = 0;
      while (elapsed < 300 || rounds < 3) {
        for (const { curve } of curves) {
          segments += tessellateCurve(curve, { tolerance: 1e-3 * curveSize(curve), rules }, listener).segments;
        }
        rounds++;
        elapsed = performance.now() - start;
      }
      row[traced ? 'traced segments/s' : 'segments/s'] = fmt((segments / elapsed) * 1000);
      if (traced) row['events/s'] = fmt((events / elapsed) * 1000);
    }
    throughput[rules.join('+')] = row;
    await Promise.resolve();
  }
  console.log('\nthroughput at tolerance 1e-3 x size (all curves, >= 300 ms each):');
  console.table(throughput);
}
