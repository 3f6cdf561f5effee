/**
 * `import { LESSONS, loadLessonHtml } from 'virtual:lessons'` — the compiled lessons, rendered at
 * build time so the browser ships HTML, not a markdown parser and KaTeX's 80 KB.
 *
 * The index (titles, steps, figure names and parameters) is small and goes into the first load;
 * each lesson's HTML is a module of its own (`virtual:lesson-html/lesson-<k>`) that the shell imports
 * when the lesson is shown, so the first page does not carry every lesson's text.
 * Editing a lesson reloads the page.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import type { Plugin } from 'vite';
import { compileLessons } from './lesson-markdown.ts';
import type { CompiledLesson, LessonSummary } from './lesson-types.ts';

const VIRTUAL_ID = 'virtual:lessons';
const RESOLVED_ID = '\0virtual:lessons';
const HTML_PREFIX = 'virtual:lesson-html/';
const RESOLVED_HTML_PREFIX = '\0virtual:lesson-html/';

export function readLessonFiles(dir: string): { name: string; text: string }[] {
  return readdirSync(dir)
    .filter((name) => name.endsWith('.md'))
    .map((name) => ({ name, text: readFileSync(join(dir, name), 'utf8') }));
}

/** The index module: every lesson without its HTML, and a loader per lesson for the HTML. */
export function lessonIndexModule(lessons: readonly CompiledLesson[]): string {
  const summaries: LessonSummary[] = lessons.map((lesson) => ({
    slug: lesson.slug,
    title: lesson.title,
    steps: lesson.steps.map(({ html: _html, notesHtml: _notes, ...summary }) => summary),
  }));
  const loaders = lessons.map((_, k) => `  () => import(${JSON.stringify(`${HTML_PREFIX}lesson-${k}`)}),`).join('\n');
  return [
    `export const LESSONS = ${JSON.stringify(summaries)};`,
    `const LOADERS = [\n${loaders}\n];`,
    '/** The HTML of each step of lesson k, in order. */',
    'export function loadLessonHtml(k) { return LOADERS[k]().then((m) => m.default); }',
    '/** The speaker notes (HTML, or null) of each step of lesson k, in order. */',
    'export function loadLessonNotes(k) { return LOADERS[k]().then((m) => m.notes); }',
  ].join('\n');
}

export function lessonsPlugin(options: { dir: string }): Plugin {
  let lessonDir = options.dir;
  let compiled: CompiledLesson[] | null = null;
  const lessons = (): CompiledLesson[] => (compiled ??= compileLessons(readLessonFiles(lessonDir)));
  return {
    name: 'tessellation-lab-lessons',
    configResolved(config) {
      lessonDir = resolve(config.root, options.dir);
    },
    buildStart() {
      compiled = null;
    },
    resolveId(id) {
      if (id === VIRTUAL_ID) return RESOLVED_ID;
      if (id.startsWith(HTML_PREFIX)) return `\0${id}`;
      return undefined;
    },
    load(id) {
      if (id === RESOLVED_ID) {
        for (const name of readdirSync(lessonDir)) if (name.endsWith('.md')) this.addWatchFile(join(lessonDir, name));
        return lessonIndexModule(lessons());
      }
      if (id.startsWith(RESOLVED_HTML_PREFIX)) {
        const name = id.slice(RESOLVED_HTML_PREFIX.length);
        const lesson = lessons()[Number(name.replace('lesson-', ''))];
        if (!lesson) throw new Error(`no lesson module ${name}`);
        return [
          `export default ${JSON.stringify(lesson.steps.map((step) => step.html))};`,
          `export const notes = ${JSON.stringify(lesson.steps.map((step) => step.notesHtml ?? null))};`,
        ].join('\n');
      }
      return undefined;
    },
    handleHotUpdate(ctx) {
      if (ctx.file.startsWith(lessonDir) && ctx.file.endsWith('.md')) {
        compiled = null;
        const graph = ctx.server.moduleGraph;
        for (const mod of graph.idToModuleMap.values()) {
          if (mod.id === RESOLVED_ID || mod.id?.startsWith(RESOLVED_HTML_PREFIX)) graph.invalidateModule(mod);
        }
        ctx.server.ws.send({ type: 'full-reload' });
        return [];
      }
      return undefined;
    },
  };
}
