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

export function setTheme(theme: FigureTheme): void {
  applyTheme(theme);
  store(theme);
}
