/**
 * What the room keys do to the page: stage mode, the black screen, the overview of steps, the
 * key map, and the "go to step" read-out. The key rules themselves are in room-keys.ts.
 */
import type { LessonSummary } from '../build/lesson-types.ts';
import { formatRoute, type Route } from './route.ts';
import { readGotoKey, roomCommandForKey, ROOM_KEYS, type GotoState, type RoomCommand } from './room-keys.ts';
import { currentTheme, setTheme } from './theme.ts';
import { element, textButton } from './dom.ts';

export interface RoomHost {
  readonly lessons: readonly LessonSummary[];
  current(): Route;
  go(route: Route): void;
  /** The theme changed: figures read it when they build, so the shell mounts the figure again. */
  themeChanged(): void;
  openPresenter(): void;
  /**
   * The presenter does not blank itself (the instructor still reads the notes): B there blanks the
   * audience and shows a reminder instead. The audience blanks itself.
   */
  readonly blanksItself: boolean;
  /** B was pressed here: tell the other window. */
  blankChanged(on: boolean): void;
}

export interface Room {
  /** Called by the shell on every step shown. */
  stepShown(route: Route): void;
  run(command: RoomCommand): void;
  /** The other window blanked the audience screen or showed it again. */
  setBlank(on: boolean): void;
}

export function installRoom(host: RoomHost, figure: HTMLElement): Room {
  const stageTitle = element('p', 'stage-title');
  stageTitle.setAttribute('aria-hidden', 'true'); // the step's h2 says it already for screen readers
  figure.prepend(stageTitle);

  const blank = element('div', 'blank-screen');
  blank.hidden = true;
  blank.setAttribute('aria-label', 'Screen blanked; press B to show it again');
  blank.setAttribute('role', 'img');
  const blankReminder = element('p', 'blank-reminder', 'The audience screen is blank. Press B to show it again.');
  blankReminder.setAttribute('role', 'status');
  blankReminder.hidden = true;
  let blanked = false;
  function setBlank(on: boolean): void {
    blanked = on;
    if (host.blanksItself) blank.hidden = !on;
    else blankReminder.hidden = !on;
  }
  function toggleBlank(): void {
    setBlank(!blanked);
    host.blankChanged(blanked);
  }

  const gotoReadout = element('p', 'goto-readout');
  gotoReadout.setAttribute('role', 'status');
  gotoReadout.hidden = true;

  const overview = element('dialog', 'room-dialog overview');
  overview.setAttribute('aria-labelledby', 'overview-title');
  const help = element('dialog', 'room-dialog key-map');
  help.setAttribute('aria-labelledby', 'key-map-title');
  document.body.append(blank, blankReminder, gotoReadout, overview, help);

  let courseWide = false;
  let gotoState: GotoState = { reading: false };

  function closeButton(dialog: HTMLDialogElement): HTMLButtonElement {
    return textButton('dialog-close', 'Close', () => dialog.close());
  }

  function fillOverview(): void {
    const route = host.current();
    const lesson = host.lessons[route.lessonIndex]!;
    const title = element('h2', '', courseWide ? 'All lessons' : `Steps of “${lesson.title}”`);
    title.id = 'overview-title';
    const scope = textButton('overview-scope', courseWide ? 'Only this lesson' : 'Whole course', () => {
      courseWide = !courseWide;
      fillOverview();
    });
    const lists = element('div', 'overview-lessons');
    host.lessons.forEach((each, li) => {
      if (!courseWide && li !== route.lessonIndex) return;
      const block = element('section', 'overview-lesson');
      if (courseWide) block.append(element('h3', '', `${li + 1}. ${each.title}`));
      const list = element('ol', 'overview-steps');
      each.steps.forEach((step, si) => {
        const item = document.createElement('li');
        const link = element('a', '', step.title);
        link.href = formatRoute(each.slug, si);
        if (li === route.lessonIndex && si === route.stepIndex) link.setAttribute('aria-current', 'step');
        link.addEventListener('click', () => overview.close());
        item.append(link);
        list.append(item);
      });
      block.append(list);
      lists.append(block);
    });
    overview.replaceChildren(title, scope, lists, closeButton(overview));
  }

  function fillHelp(): void {
    const title = element('h2', '', 'Keys');
    title.id = 'key-map-title';
    const table = element('table', 'key-table');
    for (const { keys, does } of ROOM_KEYS) {
      const row = document.createElement('tr');
      row.append(element('th', '', keys), element('td', '', does));
      table.append(row);
    }
    help.replaceChildren(title, table, closeButton(help));
  }

  function openDialog(dialog: HTMLDialogElement, fill: () => void): void {
    for (const other of [overview, help]) if (other !== dialog && other.open) other.close();
    if (dialog.open) {
      dialog.close();
      return;
    }
    fill();
    dialog.showModal();
    dialog.querySelector<HTMLElement>('[aria-current], a, button')?.focus();
  }

  function setStage(on: boolean): void {
    document.body.classList.toggle('stage-mode', on);
    if (on && !document.fullscreenElement) {
      // Full screen needs a user gesture and may be refused (an iframe, a kiosk): the stage layout works without it.
      document.documentElement.requestFullscreen?.().catch(() => undefined);
    } else if (!on && document.fullscreenElement) {
      void document.exitFullscreen().catch(() => undefined);
    }
  }
  document.addEventListener('fullscreenchange', () => {
    // Esc in full screen is eaten by the browser: leaving full screen leaves stage mode too.
    if (!document.fullscreenElement) document.body.classList.remove('stage-mode');
  });

  function run(command: RoomCommand): void {
    switch (command) {
      case 'stage':
        setStage(!document.body.classList.contains('stage-mode'));
        break;
      case 'blank':
        toggleBlank();
        break;
      case 'overview':
        openDialog(overview, fillOverview);
        break;
      case 'help':
        openDialog(help, fillHelp);
        break;
      case 'theme':
        setTheme(currentTheme() === 'projector' ? 'default' : 'projector');
        host.themeChanged();
        break;
      case 'presenter':
        host.openPresenter();
        break;
    }
  }

  function showGoto(): void {
    gotoReadout.hidden = !gotoState.reading;
    if (gotoState.reading) gotoReadout.textContent = `Go to step: ${gotoState.digits}▏ (Enter to go, Esc to cancel)`;
  }

  window.addEventListener('keydown', (event) => {
    const target = event.target instanceof HTMLElement ? event.target : null;
    if (target?.closest('dialog')) return; // a dialog keeps its keys; Esc closes it natively
    const wasReading = gotoState.reading;
    const result = readGotoKey(gotoState, event, target);
    gotoState = result.state;
    if (wasReading || result.handled) {
      showGoto();
      if (result.handled) event.preventDefault();
      if (result.step !== undefined) {
        const route = host.current();
        const count = host.lessons[route.lessonIndex]!.steps.length;
        const stepIndex = Math.max(1, Math.min(count, result.step)) - 1;
        host.go({ lessonIndex: route.lessonIndex, stepIndex, query: [] });
      }
      if (result.handled) return;
    }
    if (event.key === 'Escape' && !event.defaultPrevented) {
      if (blanked) toggleBlank();
      else if (document.body.classList.contains('stage-mode')) setStage(false);
      return;
    }
    const command = roomCommandForKey(event, target);
    if (!command) return;
    event.preventDefault();
    run(command);
  });

  return {
    stepShown(route) {
      stageTitle.textContent = host.lessons[route.lessonIndex]!.steps[route.stepIndex]!.title;
      if (overview.open) fillOverview();
    },
    run,
    setBlank,
  };
}
