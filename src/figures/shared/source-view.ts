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
    line.className = 'source-line';
    line.dataset.line = String(i + 1);
    line.textContent = `${text}\n`;
    return line;
  });
  code.append(...lines);
  pre.append(code);
  figure.append(caption, pre);
  parent.append(figure);
  let current: readonly number[] = [];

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
      caption.textContent = first === undefined ? (options.idleCaption ?? path) : `${path}, line ${current.map((i) => i + 1).join(' and ')}: ${why}`;
      if (first !== undefined) {
        const line = lines[first]!;
        pre.scrollTop = Math.max(0, line.offsetTop - pre.clientHeight / 2 + line.offsetHeight / 2);
      }
    },
    dispose() {
      figure.remove();
    },
  };
}
