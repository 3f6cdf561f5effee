/**
 * The projector theme: white background, black text, darker accents, larger text, thicker lines
 * in figures. Remembered per browser in localStorage; when storage is blocked (private windows,
 * strict settings, a sandboxed frame) the theme still switches and simply is not remembered.
 */
import { setFigureTheme, type FigureTheme } from '../view/figure-theme.ts';

const STORAGE_KEY = 'tessellation-lab.theme';

function readStored(): FigureTheme {
  try {
    return window.localStorage.getItem(STORAGE_KEY) === 'projector' ? 'projector' : 'default';
  } catch {
    return 'default';
  }
}

function store(theme: FigureTheme): void {
  try {
    if (theme === 'projector') window.localStorage.setItem(STORAGE_KEY, theme);
    else window.localStorage.removeItem(STORAGE_KEY);
  } catch {
    // Blocked storage: the choice lasts for this page only.
  }
}

export function applyTheme(theme: FigureTheme): void {
  setFigureTheme(theme);
  if (theme === 'projector') document.documentElement.dataset['theme'] = 'projector';
  else delete document.documentElement.dataset['theme'];
}

/** Applies the remembered theme; call before the first figure mounts. */
export function restoreTheme(): FigureTheme {
  const theme = readStored();
  applyTheme(theme);
  return theme;
}

export function currentTheme(): FigureTheme {
  return document.documentElement.dataset['theme'] === 'projector' ? 'projector' : 'default';
}

/**
 * A displayed equation wider than its column scrolls sideways; a keyboard user can only scroll it
 * if it takes focus. Which ones overflow depends on the theme's text size, so this runs after
 * every step shown and every theme change.
 */
export function markScrollableMath(root: HTMLElement): void {
  for (const display of root.querySelectorAll<HTMLElement>('.katex-display')) {
    if (display.scrollWidth > display.clientWidth + 1) {
      display.tabIndex = 0;
      display.setAttribute('role', 'group');
      display.setAttribute('aria-label', 'Equation (scrolls sideways)');
    } else if (display.hasAttribute('tabindex')) {
      display.removeAttribute('tabindex');
      display.removeAttribute('role');
      display.removeAttribute('aria-label');
    }
  }
}

export function setTheme(theme: FigureTheme): void {
  applyTheme(theme);
  store(theme);
}
