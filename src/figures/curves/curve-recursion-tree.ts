/**
 * The recursion as a binary tree of spans, drawn as SVG in a strip of the figure's overlay. A
 * span [t0, t1] sits at x = its mid-parameter and y = its depth, so the tree lines up with the
 * parameter axis: children land left and right of their parent, leaves read left to right in the
 * order their segments join the polyline.
 *
 * Status shows by shape as well as colour: a span still being decided is a hollow circle, a span
 * that split is a small filled circle, an accepted span (a segment) is a filled square, and the
 * current span gets a thick ring and an arrow.
 */
import { cssColor, PALETTE, ROLE } from '../../view/palette.ts';
import type { ViewRect } from '../../view/viewports.ts';

export type SpanStatus = 'open' | 'split' | 'accepted';

export interface TreeSpan {
  id: number;
  parentId: number | null;
  depth: number;
  t0: number;
  t1: number;
  status: SpanStatus;
}

const SVG_NS = 'http://www.w3.org/2000/svg';

export interface RecursionTree {
  setRect(rect: ViewRect): void;
  /** `deepest` fixes the row height, so rows do not jump while the tree grows. */
  draw(spans: readonly TreeSpan[], currentId: number | null, deepest: number): void;
  dispose(): void;
}

export function createRecursionTree(overlay: HTMLElement): RecursionTree {
  const svg = document.createElementNS(SVG_NS, 'svg');
  svg.classList.add('curve-tree');
  svg.setAttribute('role', 'img');
  overlay.append(svg);
  let rect: ViewRect = { x: 0, y: 0, width: 1, height: 1 };

  function element(name: string, attributes: Record<string, string | number>): SVGElement {
    const e = document.createElementNS(SVG_NS, name);
    for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, String(v));
    return e;
  }

  return {
    setRect(next) {
      rect = next;
      Object.assign(svg.style, {
        left: `${rect.x}px`,
        top: `${rect.y}px`,
        width: `${rect.width}px`,
        height: `${rect.height}px`,
      });
      svg.setAttribute('viewBox', `0 0 ${rect.width} ${rect.height}`);
    },
    draw(spans, currentId, deepest) {
      // Room for the depth captions, in the figure's own font size (it grows on a projector).
      const font = parseFloat(getComputedStyle(svg).fontSize) || 14;
      const padLeft = 4.8 * font;
      const padRight = 14;
      const padTop = 1.7 * font; // room for the ▼ over a depth-0 node
      const padBottom = 12;
      const rowHeight = Math.min(34, (rect.height - padTop - padBottom) / Math.max(1, deepest));
      const xOf = (s: TreeSpan): number => padLeft + ((s.t0 + s.t1) / 2) * (rect.width - padLeft - padRight);
      const yOf = (s: TreeSpan): number => padTop + s.depth * rowHeight;
      const byId = new Map(spans.map((s) => [s.id, s]));
      const parts: SVGElement[] = [];
      // Row captions: depth d holds spans of width 2^-d.
      for (let d = 0; d <= deepest; d++) {
        const label = element('text', { x: 4, y: padTop + d * rowHeight + 0.35 * font, class: 'tree-depth' });
        label.textContent = `depth ${d}`;
        parts.push(label);
      }
      for (const s of spans) {
        const parent = s.parentId === null ? undefined : byId.get(s.parentId);
        if (parent) {
          parts.push(
            element('line', {
              x1: xOf(parent),
              y1: yOf(parent),
              x2: xOf(s),
              y2: yOf(s),
              stroke: cssColor(PALETTE.grey),
              'stroke-width': 1.5,
            }),
          );
        }
      }
      const radius = Math.max(3.5, Math.min(7, rowHeight / 4));
      for (const s of spans) {
        const x = xOf(s);
        const y = yOf(s);
        if (s.status === 'accepted') {
          parts.push(
            element('rect', {
              x: x - radius,
              y: y - radius,
              width: 2 * radius,
              height: 2 * radius,
              fill: cssColor(ROLE.approximation),
            }),
          );
        } else if (s.status === 'split') {
          parts.push(element('circle', { cx: x, cy: y, r: radius * 0.7, fill: cssColor(PALETTE.black) }));
        } else {
          parts.push(
            element('circle', {
              cx: x,
              cy: y,
              r: radius,
              fill: 'white',
              stroke: cssColor(PALETTE.black),
              'stroke-width': 1.5,
            }),
          );
        }
        if (s.id === currentId) {
          parts.push(
            element('circle', {
              cx: x,
              cy: y,
              r: radius + 5,
              fill: 'none',
              stroke: cssColor(ROLE.highlight),
              'stroke-width': 3.5,
              class: 'tree-current',
            }),
          );
          const arrow = element('text', { x, y: y - radius - 7, 'text-anchor': 'middle', class: 'tree-arrow' });
          arrow.textContent = '▼';
          parts.push(arrow);
        }
      }
      svg.replaceChildren(...parts);
      const current = currentId === null ? undefined : byId.get(currentId);
      const leaves = spans.filter((s) => s.status === 'accepted').length;
      svg.setAttribute(
        'aria-label',
        `Recursion tree: ${spans.length} spans visited, ${leaves} accepted as segments` +
          (current ? `; current span t from ${current.t0} to ${current.t1} at depth ${current.depth}.` : '.'),
      );
    },
    dispose() {
      svg.remove();
    },
  };
}
