/**
 * A panel with the real source of a core file (imported with Vite's ?raw, so it is the code that
 * ran) and some of its lines highlighted: the lines the current trace event came from. Scrolls
 * the panel, never the page. Any file and any set of lines: the curve lessons' panel
 * (curve-source-panel.ts) is this view fixed to curve-tessellate.ts.
 */

export interface SourceViewOptions {
  /** Classes of the panel's <figure> (the CSS styles `.curve-source`). */
  className?: string;
  /** The caption while no line is highlighted; the path by default. */
  idleCaption?: string;
  /** Class of each line's element ('source-line' by default). */
  lineClassName?: string;
  /**
   * Show only these 0-based lines (first, last inclusive), and with `expanded` a button that shows
   * the wider range instead, in full, without a scroll bar of its own.
   */
  range?: { first: number; last: number };
  expanded?: { first: number; last: number; label: string };
}

export interface SourceView {
  /** Highlights these 0-based lines (first one centred) and says why in the caption. */
  highlight(lines: readonly number[], why: string): void;
  dispose(): void;
}

/** 0-based index of the one line containing `needle`, or -1 (a missing line means the core changed). */
export function lineContaining(sourceLines: readonly string[], needle: string): number {
  return sourceLines.findIndex((line) => line.includes(needle));
}

export function createSourceView(
  parent: HTMLElement,
  path: string,
  source: string,
  options: SourceViewOptions = {},
): SourceView {
  const figure = document.createElement('figure');
  figure.className = options.className ?? 'curve-source surface-source';
  const caption = document.createElement('figcaption');
  caption.setAttribute('aria-live', 'polite');
  const pre = document.createElement('pre');
  pre.tabIndex = 0; // a scrollable region must be reachable by keyboard
  pre.setAttribute('aria-label', `Source code of ${path}`);
  const code = document.createElement('code');
  const lines = source.split('\n').map((text, i) => {
    const line = document.createElement('span');
    line.className = options.lineClassName ?? 'source-line';
    line.dataset.line = String(i + 1);
    line.textContent = `${text}\n`;
    return line;
  });
  code.append(...lines);
  pre.append(code);
  figure.append(caption, pre);
  parent.append(figure);
  let current: readonly number[] = [];

  const { range, expanded } = options;
  const showRange = (shown: { first: number; last: number } | undefined): void => {
    lines.forEach((line, i) => (line.hidden = shown !== undefined && (i < shown.first || i > shown.last)));
  };
  showRange(range);
  if (expanded) {
    const toggle = document.createElement('button');
    toggle.type = 'button';
    toggle.className = 'source-expand';
    toggle.setAttribute('aria-expanded', 'false');
    toggle.textContent = expanded.label;
    toggle.addEventListener('click', () => {
      const open = !figure.classList.contains('expanded');
      figure.classList.toggle('expanded', open);
      toggle.setAttribute('aria-expanded', String(open));
      toggle.textContent = open ? 'Show less' : expanded.label;
      showRange(open ? expanded : range);
      centreOn(current[0]);
    });
    figure.append(toggle);
  }

  /** Scrolls the panel (never the page) so this line sits in its middle. */
  function centreOn(index: number | undefined): void {
    if (index === undefined) return;
    const line = lines[index]!;
    pre.scrollTop = Math.max(0, line.offsetTop - pre.clientHeight / 2 + line.offsetHeight / 2);
  }

  return {
    highlight(next, why) {
      for (const i of current) {
        lines[i]?.classList.remove('current');
        lines[i]?.removeAttribute('aria-current');
      }
      current = next.filter((i) => i >= 0 && i < lines.length);
      for (const i of current) {
        lines[i]!.classList.add('current');
        lines[i]!.setAttribute('aria-current', 'true');
      }
      const first = current[0];
      caption.textContent =
        first === undefined
          ? (options.idleCaption ?? path)
          : `${path}, ${current.length > 1 ? 'lines' : 'line'} ${current.map((i) => i + 1).join(' and ')}: ${why}`;
      centreOn(first);
    },
    dispose() {
      figure.remove();
    },
  };
}
