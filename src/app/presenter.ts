/**
 * The presenter window: the same shell (figure, text, step buttons) plus the current step's
 * speaker notes, a live preview of the next step, the elapsed time and the clock. It is this page
 * opened with ?view=presenter; the preview is this page again in a frame with ?view=preview,
 * which shows only the figure and joins no channel.
 */
import type { LessonSummary } from '../build/lesson-types.ts';
import { formatRoute, type Route } from './route.ts';
import { element, textButton } from './dom.ts';

export type WindowRole = 'audience' | 'presenter' | 'preview' | 'handout';

const PRESENTER_WINDOW_NAME = 'tessellation-lab-presenter';

export function windowRole(): WindowRole {
  const view = new URLSearchParams(location.search).get('view');
  return view === 'presenter' || view === 'preview' || view === 'handout' ? view : 'audience';
}

/** This page with another ?view=, keeping the path so a sub-path deployment works. */
export function viewUrl(view: WindowRole, hash: string): string {
  const url = new URL(location.href);
  if (view === 'audience') url.searchParams.delete('view');
  else url.searchParams.set('view', view);
  url.hash = hash;
  return url.href;
}

/** Opens (or takes over) the presenter window. Returns a sentence for the room when the browser blocks it. */
export function openPresenterWindow(link: string): string | null {
  const opened = window.open(viewUrl('presenter', link), PRESENTER_WINDOW_NAME, 'popup,width=1280,height=800');
  if (opened) {
    opened.focus();
    return null;
  }
  return (
    'The browser blocked the presenter window. Allow pop-ups for this site (the blocked-pop-up ' +
    'icon at the right end of the address bar, or the site settings), then press S again.'
  );
}

function pad(n: number): string {
  return String(n).padStart(2, '0');
}

export function formatElapsed(ms: number): string {
  const seconds = Math.max(0, Math.floor(ms / 1000));
  const h = Math.floor(seconds / 3600);
  const m = Math.floor((seconds % 3600) / 60);
  return h > 0 ? `${h}:${pad(m)}:${pad(seconds % 60)}` : `${pad(m)}:${pad(seconds % 60)}`;
}

export interface PresenterPanel {
  stepShown(route: Route): void;
  replaced(): void;
}

export function installPresenterPanel(
  lessons: readonly LessonSummary[],
  layout: HTMLElement,
  loadNotes: (lessonIndex: number) => Promise<readonly (string | null)[]>,
): PresenterPanel {
  const panel = element('aside', 'presenter-panel');
  panel.setAttribute('aria-label', 'Presenter');

  let start = Date.now();
  const elapsed = element('p', 'presenter-elapsed');
  const reset = textButton('', 'Reset timer', () => {
    start = Date.now();
    tick();
  });
  const clock = element('p', 'presenter-clock');
  const clocks = element('div', 'presenter-clocks');
  clocks.append(elapsed, reset, clock);

  const notes = element('div', 'presenter-notes');
  const nextHeading = element('h2', '');
  const preview = element('iframe', 'presenter-preview');
  preview.title = 'Preview of the next step';
  preview.tabIndex = -1;
  const lastStep = element('p', 'presenter-last', 'This is the last step of the course.');

  panel.append(clocks, element('h2', '', 'Notes'), notes, nextHeading, preview, lastStep);
  layout.append(panel);

  function tick(): void {
    elapsed.textContent = `Elapsed ${formatElapsed(Date.now() - start)}`;
    const now = new Date();
    clock.textContent = `Clock ${pad(now.getHours())}:${pad(now.getMinutes())}`;
  }
  tick();
  setInterval(tick, 1000);

  function nextRoute(route: Route): { lesson: LessonSummary; stepIndex: number } | null {
    const lesson = lessons[route.lessonIndex]!;
    if (route.stepIndex + 1 < lesson.steps.length) return { lesson, stepIndex: route.stepIndex + 1 };
    const following = lessons[route.lessonIndex + 1];
    return following ? { lesson: following, stepIndex: 0 } : null;
  }

  return {
    stepShown(route) {
      document.title = `Presenter: ${document.title}`; // tells the two windows apart in the taskbar
      // The notes come with the lesson's text, on demand.
      notes.textContent = 'Loading the notes…';
      loadNotes(route.lessonIndex).then(
        (lessonNotes) => {
          const html = lessonNotes[route.stepIndex];
          // Trusted: built from our own markdown with raw HTML turned off.
          if (html) notes.innerHTML = html;
          else notes.textContent = 'No notes for this step.';
        },
        () => {
          notes.textContent = 'The notes failed to load; reload the presenter window.';
        },
      );
      const next = nextRoute(route);
      preview.hidden = next === null;
      lastStep.hidden = next !== null;
      if (!next) {
        nextHeading.textContent = 'Next';
        return;
      }
      nextHeading.textContent = `Next: ${next.lesson.steps[next.stepIndex]!.title}`;
      const hash = formatRoute(next.lesson.slug, next.stepIndex);
      // Same origin: move the loaded preview by its hash instead of loading the whole app again.
      const framed = preview.contentWindow;
      if (preview.src !== '' && framed && framed.location.href !== 'about:blank') framed.location.hash = hash;
      else preview.src = viewUrl('preview', hash);
    },
    replaced() {
      panel.replaceChildren(
        element('p', 'presenter-replaced', 'A newer presenter window took over; this one can be closed.'),
      );
      window.close();
    },
  };
}
