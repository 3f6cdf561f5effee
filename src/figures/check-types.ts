/**
 * The contract between a lesson's ```check blocks and the figures: named computations on a
 * figure's state. A check never holds its answer; it names a computation here, and the app runs
 * it on the figure's parameters (the same core code the figure replays), so a check stays true
 * when the figure or the core changes. Pure: no DOM, no three.js, so the lesson build runs every
 * check once and the unit tests compare each answer with the core.
 */
import { uniformFloat64 } from 'pure-rand/distribution/uniformFloat64';
import { mersenne } from 'pure-rand/generator/mersenne';
import { type ParamSchema, type ParamValue, type ParamValues, valuesOf, type ValuesOf } from './params.ts';

export type FigureParamChanges = Record<string, ParamValue>;

/** What a computation says of one state. */
export interface CheckOutcome {
  /** choice: the id of the right option; number: the value. */
  answer: string | number;
  /** One sentence: why, with the numbers. */
  because: string;
  /** Figure parameters that move the figure to the state that shows why. */
  reveal: FigureParamChanges;
}

/** Uniform in [0, 1): the only randomness a practice generator may use, so a seed fixes the draw. */
export type Random = () => number;

/**
 * The computation types take the values they read as `V`: the raw ParamValues the app and the build
 * pass, or, in a topic's check module, its figure's values typed from the catalog (figureChecks).
 */

/** "Try another": draws a new state and says whether its answer is clear-cut. */
export interface PracticeGenerator<V = ParamValues> {
  /** Figure parameters for a new exercise. */
  draw(random: Random): FigureParamChanges;
  /**
   * The relative margin of the state's deciding comparison (|distance - tolerance| / tolerance);
   * draws under PRACTICE_MARGIN are thrown away as too close to call.
   */
  margin(params: V): number;
}

interface ComputationBase<V> {
  /** What it computes, in a few words (listed in build errors). */
  summary: string;
  compute(params: V): CheckOutcome;
  practice?: PracticeGenerator<V>;
}

export interface CheckOption {
  id: string;
  label: string;
}

export interface ChoiceComputation<V = ParamValues> extends ComputationBase<V> {
  kind: 'choice';
  options: readonly CheckOption[];
}

export interface NumberComputation<V = ParamValues> extends ComputationBase<V> {
  kind: 'number';
  /** Default allowed difference from the answer (a block may give its own `within=`). */
  within: number;
}

/** Live measurements a figure publishes (ctx.report): plain named numbers. */
export type FigureReport = Readonly<Record<string, number>>;

export interface ChallengeStatus {
  met: boolean;
  /** The measured numbers, in one line. */
  measured: string;
}

/** An open task checked live on every change of the figure's state. */
export interface ChallengeComputation<V = ParamValues> {
  kind: 'challenge';
  summary: string;
  /** null: nothing measured yet (a report-driven figure that has not reported). */
  evaluate(params: V, report: FigureReport | null): ChallengeStatus | null;
}

export type CheckComputation<V = ParamValues> = ChoiceComputation<V> | NumberComputation<V>;
export type FigureComputation<V = ParamValues> = CheckComputation<V> | ChallengeComputation<V>;
export type FigureComputations<V = ParamValues> = Readonly<Record<string, FigureComputation<V>>>;

/** One computation over raw values, reading them typed (`read`) on every call. */
function readingTyped<V>(computation: FigureComputation<V>, read: (params: ParamValues) => V): FigureComputation {
  if (computation.kind === 'challenge')
    return { ...computation, evaluate: (params, report) => computation.evaluate(read(params), report) };
  const { practice, ...rest } = computation;
  return {
    ...rest,
    compute: (params) => computation.compute(read(params)),
    ...(practice && {
      practice: { draw: (random) => practice.draw(random), margin: (params) => practice.margin(read(params)) },
    }),
  };
}

/**
 * A figure's computations written against its values typed from the catalog schema, so no check
 * casts a parameter: each call reads the raw values once with valuesOf, which throws on a value
 * that does not fit (the app and the build pass a whole, parsed state; anything else is a bug).
 */
export function figureChecks<S extends ParamSchema>(
  schema: S,
  computations: FigureComputations<ValuesOf<S>>,
): FigureComputations {
  const read = (params: ParamValues): ValuesOf<S> => valuesOf(schema, params);
  return Object.fromEntries(Object.entries(computations).map(([name, c]) => [name, readingTyped(c, read)]));
}

export const CHECK_KINDS = ['choice', 'number', 'challenge'] as const;
export type CheckKind = (typeof CHECK_KINDS)[number];

/** A drawn case closer than this (relative) to its threshold is not asked. */
export const PRACTICE_MARGIN = 0.02;
const MAX_PRACTICE_DRAWS = 200;

/** A seeded uniform generator (pure-rand's Mersenne Twister, whose seeding spreads nearby seeds apart): the same seed, the same sequence. */
export function seededRandom(seed: number): Random {
  const rng = mersenne(seed | 0);
  return () => uniformFloat64(rng);
}

/**
 * The exercise a seed stands for: the first draw whose margin is at least PRACTICE_MARGIN.
 * Deterministic; null when no clear-cut draw turns up (never expected, but bounded).
 */
export function drawPractice(generator: PracticeGenerator, base: ParamValues, seed: number): FigureParamChanges | null {
  const random = seededRandom(seed);
  for (let i = 0; i < MAX_PRACTICE_DRAWS; i++) {
    const changes = generator.draw(random);
    if (generator.margin({ ...base, ...changes }) >= PRACTICE_MARGIN) return changes;
  }
  return null;
}

/** A number as the feedback shows it: at most 3 significant decimals, no trailing zeros. */
export function formatMeasure(value: number): string {
  if (!Number.isFinite(value)) return String(value);
  const abs = Math.abs(value);
  const digits = abs >= 100 ? 0 : abs >= 1 ? 2 : 3;
  return String(Number(value.toFixed(digits)));
}

/** "How does the count grow?": the three answers a halved tolerance can give. */
export const GROWTH_OPTIONS: readonly CheckOption[] = [
  { id: 'x1.4', label: 'About × 1.4' },
  { id: 'x2', label: 'About × 2' },
  { id: 'x4', label: 'About × 4' },
];

/** The GROWTH_OPTIONS answer nearest (on a log scale) to a measured ratio of counts. */
function growthAnswer(ratio: number): string {
  return ratio < 1.7 ? 'x1.4' : ratio < 2.8 ? 'x2' : 'x4';
}

/** A count at a tolerance and at half of it, their ratio, and the GROWTH_OPTIONS answer it gives. */
export function halvingGrowth(
  count: (tolerance: number) => number,
  tolerance: number,
): { before: number; after: number; ratio: number; answer: string } {
  const before = count(tolerance);
  const after = count(tolerance / 2);
  const ratio = after / before;
  return { before, after, ratio, answer: growthAnswer(ratio) };
}

export const YES_NO: readonly CheckOption[] = [
  { id: 'yes', label: 'Yes' },
  { id: 'no', label: 'No' },
];
