/**
 * The printable handout: this page opened with ?view=handout walks the lesson's steps once, each
 * in its default state, waits for its figure to settle (no aria-busy), keeps a still of it, and
 * lays out one section per step: title, the prose as built (KaTeX HTML) and the still.
 */
import type { LessonSummary } from '../build/lesson-types.ts';
import type { Route } from './route.ts';
import { composeFigure, type FigureOverlay } from './figure-export.ts';

export interface HandoutShell {
  readonly lessons: readonly LessonSummary[];
  /** The HTML of every step of a lesson (lessons load their text lazily). */
  lessonHtml(lessonIndex: number): Promise<readonly string[]>;
  current(): Route;
  go(route: Route): void;
  /** Resolves once the step's figure is mounted and not busy, or after `timeoutMs`. */
  settled(lessonIndex: number, stepIndex: number, timeoutMs: number): Promise<boolean>;
  capture(scale: number): HTMLCanvasElement | null;
  overlay(): FigureOverlay | null;
}

const SETTLE_TIMEOUT_MS = 20_000;

export async function buildHandout(shell: HandoutShell): Promise<void> {
  const { lessonIndex } = shell.current();
  const lesson = shell.lessons[lessonIndex]!;
  const handout = document.createElement('main');
  handout.className = 'handout';
  const heading = document.createElement('h1');
  heading.textContent = lesson.title;
  const status = document.createElement('p');
  status.className = 'handout-status';
  status.setAttribute('role', 'status');
  const print = document.createElement('button');
  print.type = 'button';
  print.className = 'handout-print';
  print.textContent = 'Print';
  print.disabled = true;
  print.addEventListener('click', () => window.print());
  handout.append(heading, status, print);
  document.body.append(handout);
  document.body.setAttribute('aria-busy', 'true');

  const stepHtml = await shell.lessonHtml(lessonIndex);
  for (const [stepIndex, step] of lesson.steps.entries()) {
    status.textContent = `Drawing step ${stepIndex + 1} of ${lesson.steps.length}…`;
    shell.go({ lessonIndex, stepIndex, query: [] });
    await shell.settled(lessonIndex, stepIndex, SETTLE_TIMEOUT_MS);
    const section = document.createElement('section');
    section.className = 'handout-step';
    const title = document.createElement('h2');
    title.textContent = `${stepIndex + 1}. ${step.title}`;
    const text = document.createElement('div');
    text.className = 'handout-text';
    // Trusted: built from our own markdown with raw HTML turned off.
    text.innerHTML = stepHtml[stepIndex] ?? '';
    section.append(title, text);
    const shot = shell.capture(1);
    if (shot) {
      const still = composeFigure(shot, shell.overlay(), 1);
      const image = document.createElement('img');
      image.className = 'handout-figure';
      image.src = still.toDataURL('image/png');
      image.alt = `Figure of the step “${step.title}” in its starting state`;
      image.width = still.width;
      image.height = still.height;
      section.append(image);
    } else {
      const missing = document.createElement('p');
      missing.textContent = 'This browser could not draw the figure (WebGL is off), so the handout has its text only.';
      section.append(missing);
    }
    handout.append(section);
  }
  status.textContent = `${lesson.steps.length} steps, ready to print.`;
  print.disabled = false;
  document.body.classList.add('handout-ready');
  document.body.removeAttribute('aria-busy');
}
