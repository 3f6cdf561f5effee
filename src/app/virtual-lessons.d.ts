declare module 'virtual:lessons' {
  import type { CompiledLesson } from './lesson-types.ts';
  export const LESSONS: CompiledLesson[];
}
