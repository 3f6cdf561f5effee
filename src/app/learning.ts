/**
 * The shell's learning parts around the steps: per-lesson progress in the contents, "continue
 * where you left off" and the reset control, glossary links in the step text, and the pages that
 * are not steps (the course wrap-up and the glossary). app.ts calls in at a few points.
 */
import type { LessonSummary } from '../build/lesson-types.ts';
import { formatRoute, type Route } from './route.ts';
import type { ProgressStore } from './progress.ts';
import { describeProgress, lessonProgress } from './lesson-progress.ts';
import { firstUsesInLesson, linkTerms, renderGlossary } from './glossary.ts';
import { renderWrapUp } from './wrap-up.ts';

export const PAGE_ROUTES = { 'wrap-up': '#/wrap-up', glossary: '#/glossary' } as const;
export type PageName = keyof typeof PAGE_ROUTES;

/** The page a hash names (its part before `?`), or null for a step address. */
export function pageOfHash(hash: string): PageName | null {
  const path = hash.split('?')[0];
  return (Object.keys(PAGE_ROUTES) as PageName[]).find((name) => PAGE_ROUTES[name] === path) ?? null;
}

export interface LearningShellOptions {
  lessons: readonly LessonSummary[];
  progress: ProgressStore;
  toc: HTMLElement;
  text: HTMLElement;
  figure: HTMLElement;
  lessonTitle: HTMLElement;
  counter: HTMLElement;
  /** The start page (`#/`): a returning student finds "continue where you left off" at its top. */
  start: HTMLElement;
}

export interface LearningShell {
  /** The page on screen instead of a step, or null. */
  readonly page: PageName | null;
  /** After a step's text is in place: the element its checks go into (glossary links are added too). */
  /** Where the step's checks go, once the lesson's HTML (`stepHtml`, every step's) is in the text. */
  checksContainer(route: Route, stepHtml: readonly string[]): HTMLElement;
  stepShown(route: Route): void;
  showPage(page: PageName): void;
  /** A step is about to show: undo what a page changed. */
  leavePage(): void;
}

export function createLearningShell(options: LearningShellOptions): LearningShell {
  const { lessons, progress, toc, text } = options;
  // Terms' first uses per lesson, found once its HTML has arrived (lessons load their text lazily).
  const uses: (string[][] | undefined)[] = [];
  let page: PageName | null = null;

  // ---- contents: tools at the top, a progress line under each lesson's title
  const tools = document.createElement('div');
  tools.className = 'progress-tools';
  const resume = document.createElement('a');
  resume.className = 'progress-resume';
  const wrapLink = document.createElement('a');
  wrapLink.href = PAGE_ROUTES['wrap-up'];
  wrapLink.textContent = 'Your progress and what comes next';
  const glossaryLink = document.createElement('a');
  glossaryLink.href = PAGE_ROUTES.glossary;
  glossaryLink.textContent = 'Glossary';
  const reset = document.createElement('button');
  reset.type = 'button';
  reset.className = 'progress-reset';
  reset.textContent = 'Reset progress';
  reset.addEventListener('click', () => {
    if (window.confirm('Forget every visited step, answered check and met challenge in this browser?'))
      progress.reset();
  });
  const kept = document.createElement('p');
  kept.className = 'progress-kept';
  tools.append(resume, wrapLink, glossaryLink, reset, kept);
  toc.prepend(tools);
  // The same link on the start page, under its title: the first thing a returning student sees.
  const startResume = document.createElement('p');
  startResume.className = 'course-resume';
  const startResumeLink = document.createElement('a');
  startResume.append(startResumeLink);
  options.start.querySelector('h1')?.after(startResume);

  const lessonLines = lessons.map((_, li) => {
    const line = document.createElement('span');
    line.className = 'toc-progress';
    toc.querySelectorAll('.toc-lesson')[li]?.after(line);
    return line;
  });

  function refreshContents(): void {
    lessons.forEach((lesson, li) => {
      const p = lessonProgress(lesson, progress);
      const line = lessonLines[li]!;
      line.textContent = p.visited === 0 ? '' : describeProgress(p);
      line.hidden = p.visited === 0;
    });
    const last = progress.state.last;
    resume.hidden = last === null;
    startResume.hidden = last === null;
    if (last !== null) {
      resume.href = startResumeLink.href = last;
      resume.textContent = startResumeLink.textContent = `Continue where you left off: ${titleOfLink(last)}`;
    }
    kept.textContent = progress.persistent
      ? 'Progress is kept in this browser only; nothing is sent anywhere.'
      : 'This browser does not let the page keep anything, so progress lasts until you close it.';
  }

  function titleOfLink(hash: string): string {
    const [, slug, step] = hash.split('?')[0]!.split('/');
    const lesson = lessons.find((l) => l.slug === slug);
    const stepTitle = lesson?.steps[Number(step) - 1]?.title;
    return lesson ? `${lesson.title}${stepTitle ? `, “${stepTitle}”` : ''}` : 'your last step';
  }

  progress.onChange(() => {
    refreshContents();
    if (page === 'wrap-up') renderWrapUp(text, lessons, progress);
  });
  refreshContents();

  return {
    get page() {
      return page;
    },
    checksContainer(route, stepHtml) {
      const lessonUses = (uses[route.lessonIndex] ??= firstUsesInLesson(stepHtml));
      linkTerms(text, lessonUses[route.stepIndex] ?? []);
      const container = document.createElement('div');
      container.className = 'step-checks';
      text.append(container);
      return container;
    },
    stepShown(route) {
      const lesson = lessons[route.lessonIndex]!;
      progress.visit(`${lesson.slug}/${route.stepIndex}`, formatRoute(lesson.slug, route.stepIndex));
    },
    showPage(name) {
      page = name;
      options.figure.hidden = true;
      options.counter.textContent = '';
      if (name === 'glossary') {
        options.lessonTitle.textContent = 'Glossary';
        document.title = 'Glossary · Tessellation Lab';
        renderGlossary(text);
        const wanted = /[?&]term=([a-z0-9-]+)/.exec(location.hash)?.[1];
        const target = wanted ? document.getElementById(`term-${wanted}`) : null;
        target?.scrollIntoView({ block: 'center' });
        target?.focus();
      } else {
        options.lessonTitle.textContent = 'Wrap-up';
        document.title = 'Wrap-up · Tessellation Lab';
        renderWrapUp(text, lessons, progress);
      }
    },
    leavePage() {
      page = null;
      options.figure.hidden = false;
    },
  };
}
