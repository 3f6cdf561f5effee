/**
 * The real source of src/tess/curve-tessellate.ts (imported as text, so it can never drift from
 * the code that ran), with the line that emitted the current trace event highlighted. Each event
 * kind is written exactly once in that file, as `kind: '<kind>'` on the emitting line, so finding
 * that text finds the line. The panel itself is the general source view of the surface lessons.
 */
// Vite turns `?raw` into a module whose default export is the file's text; the linter cannot see it.
// oxlint-disable-next-line import/default
import source from '../../tess/curves/curve-tessellate.ts?raw';
import type { CurveTraceEvent } from '../../tess/curves/curve-trace.ts';
import { createSourceView, lineContaining } from '../shared/source-view.ts';

export const SOURCE_PATH = 'src/tess/curve-tessellate.ts';
const SOURCE_LINES = source.split('\n');

/** 0-based line index of the line that emits events of this kind, or -1. */
export function emittingLineOf(kind: CurveTraceEvent['kind']): number {
  return lineContaining(SOURCE_LINES, `kind: '${kind}'`);
}

export interface SourcePanel {
  /** Highlights the line that emitted `kind` and scrolls it to the middle of the panel. */
  show(kind: CurveTraceEvent['kind'] | null): void;
  dispose(): void;
}

export function createSourcePanel(parent: HTMLElement): SourcePanel {
  const view = createSourceView(parent, SOURCE_PATH, source, {
    className: 'curve-source',
    idleCaption: `${SOURCE_PATH}: the code that produced the trace`,
  });
  let current: number | undefined;
  return {
    show(kind) {
      const index = kind === null ? -1 : emittingLineOf(kind);
      if (index === current) return; // same line: leave the panel's scroll where the student put it
      current = index;
      view.highlight(index < 0 ? [] : [index], `emits the "${kind}" event`);
    },
    dispose: () => view.dispose(),
  };
}
