/**
 * Classroom mode, wired into the shell in one place: the room keys, the projector theme, the
 * presenter window and its synchronisation with the audience window.
 */
import type { CompiledLesson } from '../build/lesson-types.ts';
import type { Route } from './route.ts';
import { installRoom, type Room } from './room.ts';
import { restoreTheme } from './theme.ts';
import { connectWindows, type WindowSync } from './window-sync.ts';
import { installPresenterPanel, openPresenterWindow, windowRole, type PresenterPanel, type WindowRole } from './presenter.ts';

export interface ClassroomShell {
  readonly lessons: readonly CompiledLesson[];
  readonly layout: HTMLElement;
  readonly figure: HTMLElement;
  readonly toolbar: HTMLElement;
  current(): Route;
  /** The link of what is on screen, figure parameters included. */
  link(): string;
  go(route: Route): void;
  /** Show the other window's state: another step, or this step with other parameters. */
  applyLink(link: string): void;
  remountFigure(): void;
  showNotice(lines: string[]): void;
}

export interface Classroom {
  readonly role: WindowRole;
  /** The shell showed a step, or a figure changed its parameters. */
  stateChanged(): void;
  stepShown(route: Route): void;
}

export function installClassroom(shell: ClassroomShell): Classroom {
  const role = windowRole();
  document.body.classList.add(`view-${role}`);
  restoreTheme();
  if (role === 'preview') {
    return { role, stateChanged: () => undefined, stepShown: () => undefined };
  }

  let panel: PresenterPanel | null = null;
  let sync: WindowSync | null = null;
  sync = connectWindows({
    applyLink: (link) => shell.applyLink(link),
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
      themeChanged: () => shell.remountFigure(),
      openPresenter,
    },
    shell.figure,
  );

  if (role === 'presenter') {
    panel = installPresenterPanel(shell.lessons, shell.layout);
    sync?.presenterOpened();
  } else {
    const button = document.createElement('button');
    button.type = 'button';
    button.className = 'open-presenter';
    button.textContent = 'Presenter view';
    button.title = 'Open the presenter window (S)';
    button.addEventListener('click', openPresenter);
    shell.toolbar.append(button);
  }

  return {
    role,
    stateChanged() {
      sync?.send(shell.link());
    },
    stepShown(route) {
      room.stepShown(route);
      panel?.stepShown(route);
      sync?.send(shell.link());
    },
  };
}
