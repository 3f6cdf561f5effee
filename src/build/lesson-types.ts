import type { ParamValue } from '../figures/params.ts';

/** A lesson as the build hands it to the browser: prose already rendered to HTML. */
export interface CompiledStep {
  title: string;
  html: string;
  figure: string;
  /** The step's figure parameters: defaults with the step's overrides, complete and valid. */
  params: Record<string, ParamValue>;
}

export interface CompiledLesson {
  slug: string;
  title: string;
  steps: CompiledStep[];
}

/** A step without its text: what the shell needs before the lesson's HTML arrives. */
export type StepSummary = Omit<CompiledStep, 'html'>;

/** The contents' entry of a lesson (the first load carries these; the HTML comes with the lesson). */
export interface LessonSummary {
  slug: string;
  title: string;
  steps: StepSummary[];
}
