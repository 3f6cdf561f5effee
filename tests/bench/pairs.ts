/**
 * Side-by-side timing of two functions that do the same job (printed, never asserted).
 *
 * Both functions are first called WARM_UP_CALLS times untimed. Each round then times both, in
 * alternating order, each sample preceded by one untimed call of the same function, so that
 * neither one's garbage collection or cache misses are billed to the other; the round's ratio is reference time / subject time (above 1: the subject is faster). Reported:
 * the median of the per-round ratios and their spread (interquartile range, and min–max), plus
 * the median times. A sample repeats its function until it takes at least `minSampleMs`, so a
 * short call is not drowned by the clock. Time is the process's CPU time (user + system): the
 * machine is shared, and wall time under load measures the neighbours.
 */

export interface PairTiming {
  /** Median per-round ratio reference / subject, and its spread. */
  ratio: number;
  q1: number;
  q3: number;
  min: number;
  max: number;
  /** Median ms per call. */
  subjectMs: number;
  referenceMs: number;
  rounds: number;
}

export interface PairOptions {
  rounds?: number;
  minSampleMs?: number;
  /** Wall time instead of CPU time (for work spread over worker threads). */
  wall?: boolean;
}

function quantile(sorted: readonly number[], q: number): number {
  const x = (sorted.length - 1) * q;
  const k = Math.floor(x);
  const f = x - k;
  return k + 1 < sorted.length ? sorted[k]! * (1 - f) + sorted[k + 1]! * f : sorted[k]!;
}

function clockMs(wall: boolean): number {
  if (wall) return performance.now();
  const c = process.cpuUsage();
  return (c.user + c.system) / 1000;
}

/** Calls fn `calls` times and returns ms per call. */
function sample(fn: () => unknown, calls: number, wall: boolean): number {
  fn();
  const start = clockMs(wall);
  for (let k = 0; k < calls; k++) fn();
  return (clockMs(wall) - start) / calls;
}

/** Untimed calls before any sample, so that the JIT has settled (fewer if they take over WARM_UP_MS). */
const WARM_UP_CALLS = 10;
const WARM_UP_MS = 2000;

/** Warms fn up, then counts how many calls make a sample of at least minSampleMs (from wall-clock trial calls). */
function callsPerSample(fn: () => unknown, minSampleMs: number): number {
  const warmStart = performance.now();
  for (let k = 0; k < WARM_UP_CALLS && performance.now() - warmStart < WARM_UP_MS; k++) fn();
  const start = performance.now();
  let calls = 0;
  while (calls < 1 || (performance.now() - start < minSampleMs && calls < 10_000)) {
    fn();
    calls++;
  }
  return calls;
}

export function timePair(subject: () => unknown, reference: () => unknown, options: PairOptions = {}): PairTiming {
  const rounds = options.rounds ?? 9;
  const minSampleMs = options.minSampleMs ?? 20;
  const wall = options.wall ?? false;
  const subjectCalls = callsPerSample(subject, minSampleMs);
  const referenceCalls = callsPerSample(reference, minSampleMs);
  const ratios: number[] = [],
    subjectTimes: number[] = [],
    referenceTimes: number[] = [];
  for (let round = 0; round < rounds; round++) {
    let s: number, r: number;
    if (round % 2 === 0) {
      s = sample(subject, subjectCalls, wall);
      r = sample(reference, referenceCalls, wall);
    } else {
      r = sample(reference, referenceCalls, wall);
      s = sample(subject, subjectCalls, wall);
    }
    subjectTimes.push(s);
    referenceTimes.push(r);
    ratios.push(r / Math.max(s, 1e-9));
  }
  const sorted = ratios.toSorted((a, b) => a - b);
  const median = (xs: number[]): number =>
    quantile(
      xs.toSorted((a, b) => a - b),
      0.5,
    );
  return {
    ratio: quantile(sorted, 0.5),
    q1: quantile(sorted, 0.25),
    q3: quantile(sorted, 0.75),
    min: sorted[0]!,
    max: sorted.at(-1)!,
    subjectMs: median(subjectTimes),
    referenceMs: median(referenceTimes),
    rounds,
  };
}

/** "1.23× (IQR 1.20–1.26, range 1.10–1.31)"; `per` scales every ratio (e.g. to work per second when the two make different amounts). */
export function formatRatio(p: PairTiming, per = 1): string {
  const f = (x: number): string => (x * per).toFixed(2);
  return `${f(p.ratio)}× (IQR ${f(p.q1)}–${f(p.q3)}, range ${f(p.min)}–${f(p.max)})`;
}

export function pad(text: string | number, width: number): string {
  return String(text).padStart(width);
}
