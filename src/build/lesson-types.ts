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
