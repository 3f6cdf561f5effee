/**
 * Build-time lesson compiler: lessons/NN-slug.md -> { slug, title, steps[] } with each step's prose
 * rendered to HTML (markdown-it, raw HTML off, math by KaTeX) and its figure block parsed.
 *
 * A lesson file looks like
 *
 *     # Parametric surfaces
 *
 *     ## A surface is a function of two numbers
 *
 *     ```figure
 *     parametric-surface resolution=4
 *     ```
 *
 *     Prose with $x = f(s, t)$ ...
 *
 * One `#` title, then one `##` per step, each with exactly one ```figure block whose first word is a
 * registered figure and whose other words are key=value parameters (the same syntax as a link),
 * and at most one ```notes block: speaker notes in markdown, for the presenter window only.
 * Runs in Node (Vite plugin, unit tests), never in the browser.
 */
import MarkdownIt from 'markdown-it';
import katex from 'katex';
import markdownItKatex from '@vscode/markdown-it-katex';
import { parseParams, type ParamValue } from '../figures/params.ts';
import { FIGURE_CATALOG } from '../figures/catalog.ts';
import type { CompiledLesson } from './lesson-types.ts';
import { compileCheckBlock, type RawCheckBlock } from './lesson-checks.ts';

export type { CompiledLesson, CompiledStep } from './lesson-types.ts';

export class LessonError extends Error {
  override readonly name = 'LessonError';
}

const FILE_PATTERN = /^(\d{2})-([a-z0-9]+(?:-[a-z0-9]+)*)\.md$/;

export function lessonSlugFromFile(fileName: string): { order: number; slug: string } {
  const match = FILE_PATTERN.exec(fileName);
  if (!match) {
    throw new LessonError(`${fileName}: lesson files are named NN-slug.md (two digits, lowercase words joined by -)`);
  }
  return { order: Number(match[1]), slug: match[2] as string };
}

type Markdown = InstanceType<typeof MarkdownIt>;
type KatexPluginOptions = NonNullable<Parameters<typeof markdownItKatex>[1]>;

function createMarkdown(): Markdown {
  const md = new MarkdownIt({ html: false, linkify: false, typographer: true });
  // The plugin bundles an older KaTeX; hand it ours (0.19), whose option types only add error codes.
  md.use(katexPlugin, { katex: katex as unknown as KatexPluginOptions['katex'], throwOnError: false, output: 'html' });
  return md;
}

let sharedMarkdown: Markdown | undefined;

// The package is CommonJS with `exports.default`: Node's ESM loader hands us the exports object.
const katexPlugin: typeof markdownItKatex =
  (markdownItKatex as unknown as { default?: typeof markdownItKatex }).default ?? markdownItKatex;

function parseFigureBlock(source: string, where: string): { figure: string; params: Record<string, ParamValue> } {
  const words = source
    .trim()
    .split(/\s+/)
    .filter((w) => w !== '');
  const figure = words[0];
  if (figure === undefined) throw new LessonError(`${where}: the figure block is empty; name a figure`);
  const entry = FIGURE_CATALOG[figure];
  if (!entry) {
    throw new LessonError(
      `${where}: unknown figure "${figure}"; registered figures are ${Object.keys(FIGURE_CATALOG).join(', ')}`,
    );
  }
  const pairs: [string, string][] = [];
  for (const word of words.slice(1)) {
    const eq = word.indexOf('=');
    if (eq <= 0) throw new LessonError(`${where}: "${word}" should be key=value`);
    pairs.push([word.slice(0, eq), word.slice(eq + 1)]);
  }
  const { values, problems } = parseParams(entry.params, pairs);
  if (problems.length > 0) throw new LessonError(`${where}: figure ${figure}: ${problems.join('; ')}`);
  return { figure, params: values };
}

/**
 * `[[on the left|above]]`: words for where a view is, as the figure lays its two views out side by
 * side (wide stage) or one above the other (tall stage, a phone). Both go into the page; the shell
 * shows the pair's half that matches the figure (body.figure-stacked, see stage.ts).
 */
const LAYOUT_WORDS = /\[\[([^|\]\n]+)\|([^|\]\n]+)\]\]/g;
const WIDE_MARK = '\uE000',
  STACKED_MARK = '\uE001',
  END_MARK = '\uE002';
function markLayoutWords(markdown: string): string {
  return markdown.replace(LAYOUT_WORDS, `${WIDE_MARK}$1${STACKED_MARK}$2${END_MARK}`);
}
function layoutWordsToHtml(html: string): string {
  return html.replace(
    new RegExp(`${WIDE_MARK}([^${STACKED_MARK}]*)${STACKED_MARK}([^${END_MARK}]*)${END_MARK}`, 'g'),
    '<span class="layout-wide">$1</span><span class="layout-stacked">$2</span>',
  );
}

/** Markdown to HTML; math KaTeX cannot render is an error naming `where`, not a red span in class. */
function renderChecked(md: Markdown, markdown: string, where: string): string {
  const html = layoutWordsToHtml(md.render(markLayoutWords(markdown)));
  if (/[\uE000-\uE002]|\[\[[^\]]*\|/.test(html)) {
    throw new LessonError(`${where} has a [[wide|stacked]] pair that is not closed on its line`);
  }
  if (html.includes('katex-error')) {
    const detail = /title="([^"]*)"/.exec(html.slice(html.indexOf('katex-error')))?.[1] ?? '';
    throw new LessonError(`${where} has math KaTeX cannot render: ${detail}`);
  }
  return html;
}

/** Compiles one lesson's markdown. Throws LessonError with file and line for anything malformed. */
export function compileLesson(fileName: string, markdown: string): CompiledLesson {
  const { slug } = lessonSlugFromFile(fileName);
  const md = (sharedMarkdown ??= createMarkdown());
  const lines = markdown.split(/\r?\n/);

  let title: string | undefined;
  interface RawStep {
    title: string;
    line: number;
    body: string[];
    figure?: { figure: string; params: Record<string, ParamValue> };
    checks: RawCheckBlock[];
    notes?: { line: number; markdown: string };
  }
  const steps: RawStep[] = [];
  let fence: { kind: 'figure' | 'notes' | 'check' | 'other'; start: number; lines: string[] } | undefined;

  lines.forEach((line, i) => {
    const lineNo = i + 1;
    const where = `${fileName}:${lineNo}`;
    const fenceMatch = /^(```|~~~)\s*(\S*)/.exec(line);
    if (fenceMatch) {
      if (!fence) {
        const info = fenceMatch[2];
        const kind = info === 'figure' || info === 'notes' || info === 'check' ? info : 'other';
        fence = { kind, start: lineNo, lines: [] };
        if (kind === 'other') steps.at(-1)?.body.push(line);
        return;
      }
      const closed = fence;
      fence = undefined;
      if (closed.kind === 'other') {
        steps.at(-1)?.body.push(line);
        return;
      }
      const at = `${fileName}:${closed.start}`;
      const step = steps.at(-1);
      if (!step) throw new LessonError(`${at}: a ${closed.kind} block must sit inside a ## step`);
      if (closed.kind === 'figure') {
        if (step.figure) throw new LessonError(`${at}: step "${step.title}" already has a figure`);
        step.figure = parseFigureBlock(closed.lines.join(' '), at);
      } else if (closed.kind === 'check') {
        step.checks.push({ line: closed.start, lines: closed.lines });
      } else {
        if (step.notes) throw new LessonError(`${at}: step "${step.title}" already has a notes block`);
        if (closed.lines.every((l) => l.trim() === '')) throw new LessonError(`${at}: the notes block is empty`);
        step.notes = { line: closed.start, markdown: closed.lines.join('\n') };
      }
      return;
    }
    if (fence) {
      if (fence.kind === 'other') steps.at(-1)?.body.push(line);
      else fence.lines.push(line);
      return;
    }
    const heading = /^(#{1,6})\s+(.*?)\s*#*\s*$/.exec(line);
    if (heading && heading[1] === '#') {
      if (title !== undefined) throw new LessonError(`${where}: a lesson has one # title; use ## for steps`);
      title = heading[2] as string;
      return;
    }
    if (heading && heading[1] === '##') {
      if (title === undefined) throw new LessonError(`${where}: the # title comes before the first ## step`);
      steps.push({ title: heading[2] as string, line: lineNo, body: [], checks: [] });
      return;
    }
    const step = steps.at(-1);
    if (!step) {
      if (line.trim() !== '') throw new LessonError(`${where}: text before the first ## step has no step to belong to`);
      return;
    }
    step.body.push(line);
  });

  if (fence) throw new LessonError(`${fileName}:${fence.start}: this code block is never closed`);
  if (title === undefined || title === '') throw new LessonError(`${fileName}: the lesson needs a # title`);
  if (steps.length === 0) throw new LessonError(`${fileName}: the lesson needs at least one ## step`);

  return {
    slug,
    title,
    steps: steps.map((step) => {
      if (!step.figure) {
        throw new LessonError(`${fileName}:${step.line}: step "${step.title}" needs a \`\`\`figure block`);
      }
      const html = renderChecked(md, step.body.join('\n'), `${fileName}:${step.line}: step "${step.title}"`);
      const notesHtml = step.notes
        ? renderChecked(md, step.notes.markdown, `${fileName}:${step.notes.line}: the notes of step "${step.title}"`)
        : undefined;
      const { figure, params } = step.figure;
      const fail = (line: number, message: string): LessonError => new LessonError(`${fileName}:${line}: ${message}`);
      const checks = step.checks.map((block) => compileCheckBlock(block, figure, params, md, fail));
      return { title: step.title, html, ...(notesHtml === undefined ? {} : { notesHtml }), figure, params, checks };
    }),
  };
}

/** Compiles a set of lesson files, ordered by their NN prefix; slugs and orders must be unique. */
export function compileLessons(files: readonly { name: string; text: string }[]): CompiledLesson[] {
  const seen = new Map<string, string>();
  const ordered = files.map((f) => ({ ...f, ...lessonSlugFromFile(f.name) })).toSorted((a, b) => a.order - b.order);
  for (const f of ordered) {
    for (const key of [`order ${f.order}`, `slug ${f.slug}`]) {
      const other = seen.get(key);
      if (other) throw new LessonError(`${f.name} and ${other} share the same ${key}`);
      seen.set(key, f.name);
    }
  }
  return ordered.map((f) => compileLesson(f.name, f.text));
}
