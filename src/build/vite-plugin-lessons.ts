/**
 * `import { LESSONS } from 'virtual:lessons'` — the compiled lessons, rendered at build time so the
 * browser ships HTML, not a markdown parser and KaTeX's 80 KB. Editing a lesson reloads the page.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import type { Plugin } from 'vite';
import { compileLessons } from './lesson-markdown.ts';

const VIRTUAL_ID = 'virtual:lessons';
const RESOLVED_ID = '\0virtual:lessons';

export function readLessonFiles(dir: string): { name: string; text: string }[] {
  return readdirSync(dir)
    .filter((name) => name.endsWith('.md'))
    .map((name) => ({ name, text: readFileSync(join(dir, name), 'utf8') }));
}

export function lessonsPlugin(options: { dir: string }): Plugin {
  let lessonDir = options.dir;
  return {
    name: 'tessellation-lab-lessons',
    configResolved(config) {
      lessonDir = resolve(config.root, options.dir);
    },
    resolveId(id) {
      return id === VIRTUAL_ID ? RESOLVED_ID : undefined;
    },
    load(id) {
      if (id !== RESOLVED_ID) return undefined;
      const files = readLessonFiles(lessonDir);
      for (const file of files) this.addWatchFile(join(lessonDir, file.name));
      const lessons = compileLessons(files);
      return `export const LESSONS = ${JSON.stringify(lessons)};`;
    },
    handleHotUpdate(ctx) {
      if (ctx.file.startsWith(lessonDir) && ctx.file.endsWith('.md')) {
        const mod = ctx.server.moduleGraph.getModuleById(RESOLVED_ID);
        if (mod) ctx.server.moduleGraph.invalidateModule(mod);
        ctx.server.ws.send({ type: 'full-reload' });
        return [];
      }
      return undefined;
    },
  };
}
