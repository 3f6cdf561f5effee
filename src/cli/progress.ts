/**
 * Progress on stderr for long jobs: silent for the first PROGRESS_AFTER_MS (a quick job prints
 * nothing but its result), then one line per stage change and at most one a second within a stage.
 */
export const PROGRESS_AFTER_MS = 2000;
const PROGRESS_EVERY_MS = 1000;

export interface Progress {
  /** A checkpoint: the stage in words and, when known, how far it is (0..1). */
  report(stage: string, fraction?: number): void;
}

export function createProgress(
  prefix: string,
  write: ((text: string) => void) | undefined,
  now: () => number = () => performance.now(),
): Progress {
  const start = now();
  let lastStage = '';
  let lastAt = -Infinity;
  return {
    report(stage, fraction) {
      if (!write) return;
      const t = now();
      if (t - start < PROGRESS_AFTER_MS) return;
      if (stage === lastStage && t - lastAt < PROGRESS_EVERY_MS) return;
      lastStage = stage;
      lastAt = t;
      const percent = fraction === undefined ? '' : ` ${Math.floor(fraction * 100)} %`;
      write(`${prefix}: ${stage}${percent} (${((t - start) / 1000).toFixed(1)} s)\n`);
    },
  };
}
