/**
 * The course wrap-up, after the last step: what the lessons covered, the student's own checks and
 * challenges (from this browser's progress), and where to read further.
 */
import type { LessonSummary } from '../build/lesson-types.ts';
import { formatRoute } from './route.ts';
import type { ProgressStore } from './progress.ts';
import { describeProgress, lessonProgress } from './lesson-progress.ts';

const FURTHER_READING: readonly { title: string; href?: string; note: string }[] = [
  {
    title: 'Physically Based Rendering: From Theory to Implementation (Pharr, Jakob, Humphreys)',
    href: 'https://pbr-book.org/4ed/Shapes',
    note: 'the chapter on shapes: curves, bilinear patches and triangle meshes, and how a renderer intersects rays with them.',
  },
  {
    title: 'A Primer on Bézier Curves (Pomax)',
    href: 'https://pomax.github.io/bezierinfo/',
    note: 'de Casteljau’s algorithm, splitting a curve, bounding boxes, curvature and much more, each with a live figure.',
  },
  {
    title: 'Steve Rotenberg, “Tessellation”, CSE168 Rendering Algorithms, UC San Diego, 2014',
    note: 'the lecture this course follows: parametric and Bézier surfaces, recursive, uniform, adaptive and mixed tessellation, displacement, and ray tracing of patches.',
  },
];

function element<K extends keyof HTMLElementTagNameMap>(tag: K, text?: string): HTMLElementTagNameMap[K] {
  const node = document.createElement(tag);
  if (text !== undefined) node.textContent = text;
  return node;
}

export function renderWrapUp(container: HTMLElement, lessons: readonly LessonSummary[], progress: ProgressStore): void {
  const totals = { checks: 0, answered: 0, firstTry: 0, challenges: 0, met: 0 };
  const covered = element('ol');
  covered.className = 'wrap-up-lessons';
  for (const lesson of lessons) {
    const p = lessonProgress(lesson, progress);
    totals.checks += p.checks;
    totals.answered += p.answered;
    totals.firstTry += p.firstTry;
    if (p.challenge) totals.challenges++;
    const item = element('li');
    const link = element('a', lesson.title);
    link.href = formatRoute(lesson.slug, 0);
    item.append(link, ` — ${describeProgress(p)}`);
    if (p.challenge?.met) {
      totals.met++;
      const record = progress.state.challenges[p.challenge.id]!;
      const met = element('a', 'the state that met the challenge');
      met.href = record.link;
      item.append(' (', met, ')');
    }
    covered.append(item);
  }

  const heading = element('h2', 'What you have done');
  const intro = element(
    'p',
    'The course went from tiling the plane, through curves split until their chords are close enough, to Bézier patches ' +
      'tessellated uniformly, adaptively and by subpatches, cracks closed, heights displaced and rays traced straight into the patches.',
  );
  const tally = element(
    'p',
    `You answered ${totals.answered} of ${totals.checks} checks, ${totals.firstTry} of them right the first time, and met ${totals.met} of ${totals.challenges} challenges.`,
  );
  tally.className = 'wrap-up-tally';
  const readingHeading = element('h3', 'Further reading');
  const reading = element('ul');
  for (const entry of FURTHER_READING) {
    const item = element('li');
    if (entry.href) {
      const link = element('a', entry.title);
      link.href = entry.href;
      link.rel = 'noopener';
      item.append(link);
    } else {
      item.append(element('cite', entry.title));
    }
    item.append(`: ${entry.note}`);
    reading.append(item);
  }
  container.replaceChildren(heading, intro, tally, element('h3', 'Lesson by lesson'), covered, readingHeading, reading);
}
