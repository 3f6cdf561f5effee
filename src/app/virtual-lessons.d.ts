declare module 'virtual:lessons' {
  import type { LessonSummary } from '../build/lesson-types.ts';
  export const LESSONS: LessonSummary[];
  /** The HTML of each step of lesson k (0-based, in the contents' order), loaded with the lesson. */
  export function loadLessonHtml(k: number): Promise<string[]>;
  /** The speaker notes of each step of lesson k (HTML, or null), loaded with the lesson. */
  export function loadLessonNotes(k: number): Promise<(string | null)[]>;
}
