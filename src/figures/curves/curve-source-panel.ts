/**
 * The real source of src/tess/curves/curve-tessellate.ts (imported as text, so it can never drift
 * from the code that ran), with the line that emitted the current trace event highlighted. Each
 * event kind is written exactly once in that file, as `kind: '<kind>'` on the emitting line, so
 * finding that text finds the line. The panel itself is the general source view of the surface
 * lessons, showing the recursive step and, on request, the whole function.
 *
 * Beside it, optionally, the same recursion as ten lines of pseudocode (the lecture's idea, in our
 * own words); each pseudocode line names the trace events it stands for, so the two highlights
 * always point at the same moment.
 */
// Vite turns `?raw` into a module whose default export is the file's text; the linter cannot see it.
// oxlint-disable-next-line import/default
import source from '../../tess/curves/curve-tessellate.ts?raw';
import type { CurveTraceEvent } from '../../tess/curves/curve-trace.ts';
import { createSourceView, lineContaining } from '../shared/source-view.ts';

export const SOURCE_PATH = 'src/tess/curves/curve-tessellate.ts';
const SOURCE_LINES = source.split('\n');

type EventKind = CurveTraceEvent['kind'];

/**
 * The recursion as a student would write it on a board. The real code passes the curve point at
 * the middle parameter on as the halves' shared end, as here; the caps and the trace are its
 * bookkeeping, which the pseudocode leaves out (so 'max-depth' and 'max-segments' have no line).
 */
export const PSEUDOCODE: readonly { text: string; kinds: readonly EventKind[] }[] = [
  { text: 'tessellate(t0, t1, p0, p1):', kinds: ['visit'] },
  { text: '  tm = (t0 + t1) / 2', kinds: [] },
  { text: '  c = C(tm)          -- curve point', kinds: [] },
  { text: '  h = (p0 + p1) / 2  -- chord middle', kinds: [] },
  { text: '  if distance(c, h) > tolerance:', kinds: ['test'] },
  { text: '    tessellate(t0, tm, p0, c)', kinds: ['split'] },
  { text: '    tessellate(tm, t1, c, p1)', kinds: ['split'] },
  { text: '  else:', kinds: [] },
  { text: '    draw the segment p0 → p1', kinds: ['emit'] },
  { text: 'tessellate(0, 1, C(0), C(1))', kinds: [] },
];

/** 0-based line index of the line that emits events of this kind, or -1. */
export function emittingLineOf(kind: EventKind): number {
  return lineContaining(SOURCE_LINES, `kind: '${kind}'`);
}

/** 0-based pseudocode lines that stand for events of this kind (none for the caps). */
export function pseudocodeLinesOf(kind: EventKind): number[] {
  return PSEUDOCODE.flatMap((line, i) => (line.kinds.includes(kind) ? [i] : []));
}

/** First and last 0-based line of the block that starts at the line containing `opening` and ends at `closing`. */
function blockOf(opening: string, closing: string, leadingCommentLines = 0): { first: number; last: number } {
  const start = lineContaining(SOURCE_LINES, opening);
  const end = SOURCE_LINES.findIndex((line, i) => i > start && line === closing);
  if (start < 0 || end < 0) throw new Error(`${SOURCE_PATH} no longer has the block "${opening}"`);
  return { first: start - leadingCommentLines, last: end };
}

/** The recursive step (with its one-line doc comment), and the whole exported function. */
export const RECURSIVE_STEP = blockOf('function tessellateSpan(', '  }', 1);
export const WHOLE_FUNCTION = blockOf('export function tessellateCurve(', '}');
/** The recursive step's line that asks the rules (their helper emits the 'test' events). */
export const ASKS_THE_RULES = lineContaining(SOURCE_LINES, 'rulesThatFire(t0, t1, t05');

export interface SourcePanel {
  /** Highlights the line that emitted `kind` and scrolls it to the middle of the panel. */
  show(kind: EventKind | null): void;
  dispose(): void;
}

export function createSourcePanel(parent: HTMLElement, options: { pseudocode?: boolean } = {}): SourcePanel {
  const pair = document.createElement('div');
  pair.className = 'curve-code';
  parent.append(pair);
  const pseudo = options.pseudocode
    ? createSourceView(pair, 'pseudocode', PSEUDOCODE.map((line) => line.text).join('\n'), {
        className: 'curve-pseudocode',
        lineClassName: 'pseudo-line',
        idleCaption: 'The idea, in pseudocode',
      })
    : null;
  const view = createSourceView(pair, SOURCE_PATH, source, {
    className: 'curve-source',
    idleCaption: `${SOURCE_PATH}: the code that produced the trace`,
    range: RECURSIVE_STEP,
    expanded: { ...WHOLE_FUNCTION, label: 'Show the whole function' },
  });
  let current: EventKind | null | undefined;
  return {
    show(kind) {
      if (kind === current) return; // same line: leave the panel's scroll where the student put it
      current = kind;
      const index = kind === null ? -1 : emittingLineOf(kind);
      if (kind === 'test') {
        // The test is emitted in the rules' helper, outside the recursive step: mark the step's
        // call of it first (always in view), then the emitting line (in view in the whole function).
        view.highlight([ASKS_THE_RULES, index], `the step asks the rules, which emit the "test" event`);
      } else {
        view.highlight(index < 0 ? [] : [index], `emits the "${kind}" event`);
      }
      if (pseudo) {
        const lines = kind === null ? [] : pseudocodeLinesOf(kind);
        const why =
          lines.length > 0 ? `the "${kind}" event` : `the "${kind}" event is bookkeeping the pseudocode leaves out`;
        pseudo.highlight(lines, why);
      }
    },
    dispose() {
      pseudo?.dispose();
      view.dispose();
      pair.remove();
    },
  };
}
