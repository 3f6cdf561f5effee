import { describe, expect, it } from 'vitest';
import { compileLesson, compileLessons, LessonError } from '../../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../../src/build/vite-plugin-lessons.ts';

function lessonWithCheck(check: string, figure = 'curve-subdivision'): string {
  return [
    '# A lesson',
    '',
    '## A step',
    '',
    '```figure',
    figure,
    '```',
    '',
    'Text.',
    '',
    '```check',
    ...check.split('\n'),
    '```',
    '',
  ].join('\n');
}

function errorOf(markdown: string): string {
  try {
    compileLesson('07-a-lesson.md', markdown);
  } catch (error) {
    expect(error).toBeInstanceOf(LessonError);
    return (error as Error).message;
  }
  throw new Error('expected the lesson to fail');
}

describe('```check blocks', () => {
  it('compile to the step with kind, computation, the question and the state it is about', () => {
    const lesson = compileLesson(
      '07-a-lesson.md',
      lessonWithCheck('number segment-count within=1 tolerance=0.3\nHow many *segments*?'),
    );
    expect(lesson.steps[0]!.checks).toEqual([
      {
        kind: 'number',
        computation: 'segment-count',
        at: { tolerance: 0.3 },
        within: 1,
        html: 'How many <em>segments</em>?',
      },
    ]);
    // The check's lines are not prose.
    expect(lesson.steps[0]!.html).not.toContain('segment-count');
  });

  it('an unknown kind fails with file and line', () => {
    expect(errorOf(lessonWithCheck('quiz root-split\nWill it split?'))).toMatch(
      /^07-a-lesson\.md:11: unknown check kind "quiz"; kinds are choice, number, challenge/,
    );
  });

  it('a computation the figure lacks fails with file and line, listing what it has', () => {
    expect(errorOf(lessonWithCheck('choice leaf-count\nHow many?'))).toMatch(
      /^07-a-lesson\.md:11: figure curve-subdivision has no choice computation "leaf-count"; it has: root-split/,
    );
    // The name exists, but for another figure.
    expect(errorOf(lessonWithCheck('number leaf-count\nHow many?'))).toMatch(
      /07-a-lesson\.md:11: figure curve-subdivision has no number computation "leaf-count"/,
    );
    // The name exists for this figure, but with another kind.
    expect(errorOf(lessonWithCheck('number root-split\nWill it?'))).toMatch(/has no number computation "root-split"/);
  });

  it('bad words, parameters, a missing question and a wrong within= fail with the line', () => {
    expect(errorOf(lessonWithCheck('choice root-split zoom\nQ?'))).toMatch(/:11: "zoom" should be key=value/);
    expect(errorOf(lessonWithCheck('choice root-split colour=1\nQ?'))).toMatch(
      /:11: figure curve-subdivision has no parameter "colour"/,
    );
    expect(errorOf(lessonWithCheck('choice root-split tolerance=7\nQ?'))).toMatch(/:11: check root-split: tolerance/);
    expect(errorOf(lessonWithCheck('choice root-split'))).toMatch(/:11: check root-split needs a question/);
    expect(errorOf(lessonWithCheck('choice root-split within=2\nQ?'))).toMatch(/:11: within= is for number checks/);
    expect(errorOf(lessonWithCheck(''))).toMatch(/:11: the check block is empty/);
  });

  it('a check outside a step fails', () => {
    expect(
      errorOf('# T\n\n```check\nchoice root-split\nQ?\n```\n\n## S\n\n```figure\ncurve-subdivision\n```\n'),
    ).toMatch(/07-a-lesson\.md:3: a check block must sit inside a ## step/);
  });
});

describe('the course’s checks', () => {
  const lessons = compileLessons(readLessonFiles('lessons'));
  it('every lesson has at least one check and one challenge; most have two checks or more', () => {
    let withTwo = 0;
    for (const lesson of lessons) {
      const checks = lesson.steps.flatMap((s) => s.checks);
      expect(checks.filter((c) => c.kind !== 'challenge').length, lesson.slug).toBeGreaterThanOrEqual(1);
      expect(checks.filter((c) => c.kind === 'challenge').length, lesson.slug).toBe(1);
      if (checks.filter((c) => c.kind !== 'challenge').length >= 2) withTwo++;
    }
    expect(withTwo).toBeGreaterThan(lessons.length / 2);
  });
});
