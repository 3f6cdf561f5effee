/**
 * Classroom mode, wired into the shell in one place: the room keys, the projector theme, the
 * presenter window and its synchronisation with the audience window.
 */
import type { LessonSummary } from '../build/lesson-types.ts';
import type { ExportedMesh } from '../figures/figure.ts';
import { formatRoute, type Route } from './route.ts';
import { installExportMenu, type FigureOverlay } from './figure-export.ts';
import { buildHandout } from './handout.ts';
import { installOffline } from './offline.ts';
import { textButton } from './dom.ts';
import { installRoom, type Room } from './room.ts';
import { markScrollableMath, restoreTheme } from './theme.ts';
import { connectWindows, type WindowSync } from './window-sync.ts';
import {
  installPresenterPanel,
  openPresenterWindow,
  viewUrl,
  windowRole,
  type PresenterPanel,
  type WindowRole,
} from './presenter.ts';

export interface ClassroomShell {
  readonly lessons: readonly LessonSummary[];
  /** The HTML of every step of a lesson (lessons load their text lazily). */
  lessonHtml(lessonIndex: number): Promise<readonly string[]>;
  /** The speaker notes of every step of a lesson (HTML, or null). */
  lessonNotes(lessonIndex: number): Promise<readonly (string | null)[]>;
  readonly layout: HTMLElement;
  readonly figure: HTMLElement;
  readonly toolbar: HTMLElement;
  /** The step's prose. */
  readonly text: HTMLElement;
  current(): Route;
  /** The link of what is on screen, figure parameters included. */
  link(): string;
  go(route: Route): void;
  /** Show the other window's state: another step, or this step with other parameters. */
  applyLink(link: string): void;
  applyView(lessonIndex: number, stepIndex: number, key: string, values: readonly number[]): void;
  remountFigure(): void;
  showNotice(lines: string[]): void;
  settled(lessonIndex: number, stepIndex: number, timeoutMs: number): Promise<boolean>;
  capture(scale: number): HTMLCanvasElement | null;
  overlay(): FigureOverlay | null;
  exportMesh(): ExportedMesh | null;
}

export interface Classroom {
  readonly role: WindowRole;
  /** The shell showed a step, or a figure changed its parameters. */
  stateChanged(): void;
  /** State the figure shares outside the link changed under the user's hand (a camera, playback). */
  viewChanged(key: string, values: number[]): void;
  stepShown(route: Route): void;
}

export function installClassroom(shell: ClassroomShell): Classroom {
  const role = windowRole();
  document.body.classList.add(`view-${role}`);
  restoreTheme();
  if (role === 'preview') {
    return { role, stateChanged: () => undefined, viewChanged: () => undefined, stepShown: () => undefined };
  }
  installOffline(shell.toolbar);
  if (role === 'handout') {
    let started = false;
    return {
      role,
      stateChanged: () => undefined,
      viewChanged: () => undefined,
      stepShown: () => {
        if (started) return;
        started = true;
        void buildHandout(shell);
      },
    };
  }

  let panel: PresenterPanel | null = null;
  let sync: WindowSync | null = null;
  sync = connectWindows({
    applyLink: (link) => shell.applyLink(link),
    applyView: (step, key, values) => shell.applyView(step.lessonIndex, step.stepIndex, key, values),
    applyBlank: (on) => room.setBlank(on),
    presenterReplaced: () => {
      if (role !== 'presenter') return;
      sync?.close();
      sync = null;
      panel?.replaced();
    },
  });

  function openPresenter(): void {
    if (role === 'presenter') return;
    const blocked = openPresenterWindow(shell.link());
    if (blocked) shell.showNotice([blocked]);
  }

  const room: Room = installRoom(
    {
      lessons: shell.lessons,
      current: () => shell.current(),
      go: (route) => shell.go(route),
      themeChanged: () => {
        shell.remountFigure();
        markScrollableMath(shell.text);
      },
      openPresenter,
      blanksItself: role !== 'presenter',
      blankChanged: (on) => sync?.sendBlank(on),
    },
    shell.figure,
  );

  if (role === 'presenter') {
    panel = installPresenterPanel(shell.lessons, shell.layout, shell.lessonNotes);
    sync?.presenterOpened();
  } else {
    const button = textButton('open-presenter', 'Presenter view', openPresenter);
    button.title = 'Open the presenter window (S)';
    shell.toolbar.append(button);
  }
  installExportMenu(
    shell.toolbar,
    {
      stepTitle: () => {
        const { lessonIndex, stepIndex } = shell.current();
        return shell.lessons[lessonIndex]!.steps[stepIndex]!.title;
      },
      capture: (scale) => shell.capture(scale),
      overlay: () => shell.overlay(),
      mesh: () => shell.exportMesh(),
      url: () => viewUrl('audience', shell.link()),
      say: (message) => shell.showNotice([message]),
    },
    openHandout,
  );

  function openHandout(): void {
    const lesson = shell.lessons[shell.current().lessonIndex]!;
    const opened = window.open(viewUrl('handout', formatRoute(lesson.slug, 0)), '_blank');
    if (!opened) {
      shell.showNotice([
        'The browser blocked the handout window. Allow pop-ups for this site (the icon at the right end of the address bar), then try again.',
      ]);
    }
  }
  // Ctrl+P (Cmd+P) prints the whole lesson, a section per step, not the one step on screen.
  window.addEventListener('keydown', (event) => {
    if (!(event.ctrlKey || event.metaKey) || event.altKey || event.shiftKey || event.key.toLowerCase() !== 'p') return;
    event.preventDefault();
    openHandout();
  });

  return {
    role,
    stateChanged() {
      sync?.send(shell.link());
    },
    viewChanged(key, values) {
      const { lessonIndex, stepIndex } = shell.current();
      sync?.sendView({ lessonIndex, stepIndex }, key, values);
    },
    stepShown(route) {
      markScrollableMath(shell.text);
      room.stepShown(route);
      panel?.stepShown(route);
      sync?.send(shell.link());
    },
  };
}
