declare module 'virtual:lessons' {
  import type { CompiledLesson } from '../build/lesson-types.ts';
  export const LESSONS: CompiledLesson[];
}
