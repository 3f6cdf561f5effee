/** A lesson's progress as counts (steps seen, checks answered, its challenge), for the contents and the wrap-up. */
import type { LessonSummary } from '../build/lesson-types.ts';
import type { ProgressStore } from './progress.ts';
import { checkId } from './checks-panel.ts';

export interface LessonProgress {
  visited: number;
  steps: number;
  checks: number;
  answered: number;
  firstTry: number;
  challenge: { id: string; met: boolean } | null;
}

/** A lesson's progress from the store: counts only, for the contents and the wrap-up. */
export function lessonProgress(lesson: LessonSummary, progress: ProgressStore): LessonProgress {
  const state = progress.state;
  const out: LessonProgress = {
    visited: 0,
    steps: lesson.steps.length,
    checks: 0,
    answered: 0,
    firstTry: 0,
    challenge: null,
  };
  lesson.steps.forEach((step, si) => {
    if (state.visited.includes(`${lesson.slug}/${si}`)) out.visited++;
    step.checks.forEach((check, k) => {
      const id = checkId(lesson.slug, si, k);
      if (check.kind === 'challenge') {
        out.challenge = { id, met: state.challenges[id] !== undefined };
        return;
      }
      out.checks++;
      const record = state.checks[id];
      if (record) {
        out.answered++;
        if (record.firstTry) out.firstTry++;
      }
    });
  });
  return out;
}

export function describeProgress(p: LessonProgress): string {
  const parts = [`${p.visited} of ${p.steps} steps`, `${p.answered} of ${p.checks} checks`];
  if (p.challenge) parts.push(p.challenge.met ? 'challenge met' : 'challenge open');
  return parts.join(', ');
}
