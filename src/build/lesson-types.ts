import type { ParamValue } from '../figures/params.ts';

/** A lesson as the build hands it to the browser: prose already rendered to HTML. */
export interface CompiledStep {
  title: string;
  html: string;
  /** Speaker notes from the step's ```notes block, rendered like the prose; absent without one. */
  notesHtml?: string;
  figure: string;
  /** The step's figure parameters: defaults with the step's overrides, complete and valid. */
  params: Record<string, ParamValue>;
  /** The step's ```check blocks, in order (often none). */
  checks: CompiledCheck[];
}

export interface CompiledLesson {
  slug: string;
  title: string;
  steps: CompiledStep[];
}

/** A ```check block of a step (lesson-checks.ts): its answer comes from the named computation. */
export interface CompiledCheck {
  kind: 'choice' | 'number' | 'challenge';
  /** A computation of the step's figure (src/figures/checks.ts). */
  computation: string;
  /** Figure parameters the question is about, over the state on screen ({}: the state as it is). */
  at: Record<string, ParamValue>;
  /** number: the allowed difference, when the block gives one. */
  within?: number;
  /** The question, rendered inline. */
  html: string;
}

/** A step without its text and notes: what the shell needs before the lesson's HTML arrives. */
export type StepSummary = Omit<CompiledStep, 'html' | 'notesHtml'>;

/** The contents' entry of a lesson (the first load carries these; the HTML comes with the lesson). */
export interface LessonSummary {
  slug: string;
  title: string;
  steps: StepSummary[];
}
