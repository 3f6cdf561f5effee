import { describe, expect, it } from 'vitest';
import { compileLesson, compileLessons, LessonError } from '../../../src/build/lesson-markdown.ts';
import { lessonIndexModule, readLessonFiles } from '../../../src/build/vite-plugin-lessons.ts';
import { FIGURE_CATALOG } from '../../../src/figures/catalog.ts';
import { FIGURE_LOADERS } from '../../../src/figures/registry.ts';
import { parseParams } from '../../../src/figures/params.ts';

const files = readLessonFiles('lessons');

describe('the lessons in lessons/', () => {
  const lessons = compileLessons(files);

  it('all parse, in file order, each with a title and steps', () => {
    expect(lessons.length).toBe(files.length);
    expect(lessons[0]!.slug).toBe('what-is-tessellation');
    for (const lesson of lessons) {
      expect(lesson.title.length).toBeGreaterThan(3);
      expect(lesson.steps.length).toBeGreaterThan(0);
    }
  });

  it('every step names a registered figure with valid, complete parameters', () => {
    for (const lesson of lessons) {
      for (const step of lesson.steps) {
        const entry = FIGURE_CATALOG[step.figure];
        expect(entry, `${lesson.slug}: ${step.title}`).toBeDefined();
        expect(FIGURE_LOADERS[step.figure]).toBeTypeOf('function');
        expect(Object.keys(step.params).toSorted()).toEqual(Object.keys(entry!.params).toSorted());
        const reparsed = parseParams(
          entry!.params,
          Object.entries(step.params).map(([k, v]) => [
            k,
            Array.isArray(v) ? v.join(',') : String(v === true ? 1 : v === false ? 0 : v),
          ]),
        );
        expect(reparsed.problems).toEqual([]);
      }
    }
  });

  it("the first load carries the contents only: each lesson's HTML is a module of its own", () => {
    const index = lessonIndexModule(lessons);
    const summaries = JSON.parse(/^export const LESSONS = (.*);$/m.exec(index)![1]!) as {
      slug: string;
      steps: { title: string; html?: string }[];
    }[];
    expect(summaries.map((l) => l.slug)).toEqual(lessons.map((l) => l.slug));
    expect(summaries.flatMap((l) => l.steps.map((s) => s.title))).toEqual(
      lessons.flatMap((l) => l.steps.map((s) => s.title)),
    );
    expect(summaries.every((l) => l.steps.every((s) => s.html === undefined))).toBe(true);
    expect(index).not.toContain('katex');
    lessons.forEach((_, k) => expect(index).toContain(`import("virtual:lesson-html/lesson-${k}")`));
  });

  it('renders math to KaTeX HTML at build time, and raw HTML stays text', () => {
    const html = lessons.flatMap((l) => l.steps.map((s) => s.html)).join('\n');
    expect(html).toContain('class="katex"');
    const lesson = compileLesson(
      '07-raw.md',
      '# T\n\n## S\n\n```figure\ntiling\n```\n\n<script>alert(1)</script> and $x^2$\n',
    );
    expect(lesson.steps[0]!.html).not.toContain('<script>');
    expect(lesson.steps[0]!.html).toContain('&lt;script&gt;');
  });
});

describe('speaker notes', () => {
  it('a ```notes block becomes notesHtml, rendered like the prose and kept out of it', () => {
    const lesson = compileLesson(
      '01-n.md',
      '# T\n## S\n```notes\nAsk the room about $x^2$ and **wait**.\n```\n```figure\ntiling\n```\nProse.\n## U\n```figure\ntiling\n```\n',
    );
    const [first, second] = lesson.steps;
    expect(first!.notesHtml).toContain('<strong>wait</strong>');
    expect(first!.notesHtml).toContain('class="katex"');
    expect(first!.html).not.toContain('Ask the room');
    expect(first!.html).toContain('Prose.');
    expect(second!.notesHtml).toBeUndefined();
  });
});

describe('the figure registry', () => {
  it('lists exactly the figures of the catalog', () => {
    expect(Object.keys(FIGURE_LOADERS).toSorted()).toEqual(Object.keys(FIGURE_CATALOG).toSorted());
  });
});

describe('lesson errors name the file, the line and the rule', () => {
  const cases: [string, string, RegExp][] = [
    ['bad name', '# T\n', /named NN-slug\.md/],
    ['01-x.md', '## S\n```figure\ntiling\n```\n', /title comes before/],
    ['01-x.md', '# T\n\n## S\nno figure\n', /01-x\.md:3: step "S" needs a ```figure block/],
    ['01-x.md', '# T\n## S\n```figure\nnope\n```\n', /01-x\.md:3: unknown figure "nope"/],
    ['01-x.md', '# T\n## S\n```figure\ntiling pattern=circles\n```\n', /not one of triangles/],
    ['01-x.md', '# T\n## S\n```figure\ntiling colour=red\n```\n', /unknown parameter "colour"/],
    ['01-x.md', '# T\n## S\n```figure\ntiling\n```\n```figure\ntiling\n```\n', /already has a figure/],
    ['01-x.md', '# T\n## S\n```figure\ntiling\n', /never closed/],
    ['01-x.md', '# T\n## S\n```figure\ntiling\n```\n$\\frac{1}{$\n', /KaTeX cannot render/],
    ['01-x.md', '# T\nstray text\n## S\n', /no step to belong to/],
    [
      '01-x.md',
      '# T\n```notes\nsay hi\n```\n## S\n```figure\ntiling\n```\n',
      /01-x\.md:2: a notes block must sit inside a ## step/,
    ],
    [
      '01-x.md',
      '# T\n## S\n```figure\ntiling\n```\n```notes\na\n```\n```notes\nb\n```\n',
      /01-x\.md:9: step "S" already has a notes block/,
    ],
    ['01-x.md', '# T\n## S\n```figure\ntiling\n```\n```notes\n\n```\n', /01-x\.md:6: the notes block is empty/],
    [
      '01-x.md',
      '# T\n## S\n```figure\ntiling\n```\n```notes\n$\\frac{1}{$\n```\n',
      /01-x\.md:6: the notes of step "S" has math KaTeX cannot render/,
    ],
  ];
  for (const [name, text, pattern] of cases) {
    it(`${name}: ${pattern.source}`, () => {
      expect(() => compileLesson(name, text)).toThrow(LessonError);
      expect(() => compileLesson(name, text)).toThrow(pattern);
    });
  }
  it('two lessons may not share an order or a slug', () => {
    const ok = '# T\n## S\n```figure\ntiling\n```\n';
    expect(() =>
      compileLessons([
        { name: '01-a.md', text: ok },
        { name: '01-b.md', text: ok },
      ]),
    ).toThrow(/same order 1/);
    expect(() =>
      compileLessons([
        { name: '01-a.md', text: ok },
        { name: '02-a.md', text: ok },
      ]),
    ).toThrow(/same slug a/);
  });
});

describe('words for where a view is', () => {
  const lesson = (body: string) =>
    compileLesson('99-where.md', `# Where\n\n## One\n\n\`\`\`figure\nparametric-surface\n\`\`\`\n\n${body}\n`);

  it('[[wide|stacked]] becomes a pair of spans, one shown per layout', () => {
    const html = lesson('The square [[on the left|at the top]] is the input.').steps[0]!.html;
    expect(html).toContain(
      'The square <span class="layout-wide">on the left</span><span class="layout-stacked">at the top</span> is the input.',
    );
  });

  it('markup inside a pair is kept; a pair not closed on its line is a build error naming the step', () => {
    expect(lesson('The [[*left*|top]] one.').steps[0]!.html).toContain(
      '<span class="layout-wide"><em>left</em></span>',
    );
    expect(() => lesson('The square [[on the left|above\n]] is the input.')).toThrow(LessonError);
    expect(() => lesson('The square [[on the left|above\n]] is the input.')).toThrow(
      /99-where\.md.*\[\[wide\|stacked\]\] pair that is not closed/,
    );
  });
});
