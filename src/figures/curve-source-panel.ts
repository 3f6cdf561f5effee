/**
 * The real source of src/tess/curve-tessellate.ts (imported as text, so it can never drift from
 * the code that ran), with the line that emitted the current trace event highlighted. Each event
 * kind is written exactly once in that file, as `kind: '<kind>'` on the emitting line, so finding
 * that text finds the line.
 */
// Vite turns `?raw` into a module whose default export is the file's text; the linter cannot see it.
// oxlint-disable-next-line import/default
import source from '../tess/curve-tessellate.ts?raw';
import type { CurveTraceEvent } from '../tess/curve-trace.ts';

export const SOURCE_PATH = 'src/tess/curve-tessellate.ts';
const SOURCE_LINES = source.split('\n');

/** 0-based line index of the line that emits events of this kind, or -1. */
export function emittingLineOf(kind: CurveTraceEvent['kind']): number {
  return SOURCE_LINES.findIndex((line) => line.includes(`kind: '${kind}'`));
}

export interface SourcePanel {
  /** Highlights the line that emitted `kind` and scrolls it to the middle of the panel. */
  show(kind: CurveTraceEvent['kind'] | null): void;
  dispose(): void;
}

export function createSourcePanel(parent: HTMLElement): SourcePanel {
  const figure = document.createElement('figure');
  figure.className = 'curve-source';
  const caption = document.createElement('figcaption');
  const pre = document.createElement('pre');
  // A scrollable region must be reachable by keyboard; its name says what it holds.
  pre.tabIndex = 0;
  pre.setAttribute('aria-label', `Source code of ${SOURCE_PATH}`);
  const code = document.createElement('code');
  const lines = SOURCE_LINES.map((text, i) => {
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
  let current = -1;

  return {
    show(kind) {
      const index = kind === null ? -1 : emittingLineOf(kind);
      if (index === current) return;
      if (current >= 0) {
        lines[current]!.classList.remove('current');
        lines[current]!.removeAttribute('aria-current');
      }
      current = index;
      if (index < 0) {
        caption.textContent = `${SOURCE_PATH}: the code that produced the trace`;
        return;
      }
      const line = lines[index]!;
      line.classList.add('current');
      line.setAttribute('aria-current', 'true');
      caption.textContent = `${SOURCE_PATH}, line ${index + 1}: emits the "${kind}" event`;
      // Scroll the panel, not the page: the page must stay where the student is reading.
      pre.scrollTop = Math.max(0, line.offsetTop - pre.clientHeight / 2 + line.offsetHeight / 2);
    },
    dispose() {
      figure.remove();
    },
  };
}
