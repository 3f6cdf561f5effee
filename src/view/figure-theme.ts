/**
 * The theme figures draw in. The shell sets it (src/app/theme.ts) and remounts the figure, so a
 * figure reads it once when it builds its lines: the projector theme draws them thicker, because
 * a projector blurs and washes out a 2 px line at the back of a hall.
 */
export type FigureTheme = 'default' | 'projector';

let theme: FigureTheme = 'default';

export function setFigureTheme(next: FigureTheme): void {
  theme = next;
}

export function figureTheme(): FigureTheme {
  return theme;
}

/** Multiplies every thick line's CSS width. */
export function lineWidthScale(): number {
  return theme === 'projector' ? 1.75 : 1;
}
