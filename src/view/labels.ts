/**
 * Text labels pinned to 3D points, drawn as DOM (crisp at any zoom, readable by screen readers
 * turned off with aria-hidden since the same facts appear in the controls panel).
 * One CSS2DRenderer per view, its element laid over that view's rectangle.
 *
 * After three.js places the labels, a layout pass keeps them apart: each label, most important
 * first, takes the first spot near its anchor that is inside the view and clear of the labels
 * already placed and of the figure's other overlay text (captions, legends, verdicts). A label
 * moved far off its anchor gets a thin leader line back to it (one moved to a neighbouring spot
 * still reads as its anchor's, and a stub of a line only adds clutter); one with no free spot is
 * dropped.
 */
import { CSS2DObject, CSS2DRenderer } from 'three/addons/renderers/CSS2DRenderer.js';
import type { Camera, Object3D, Scene } from 'three';
import type { ViewRect } from './viewports.ts';

export interface LabelLayer {
  render(scene: Scene, camera: Camera, rect: ViewRect): void;
  dispose(): void;
}

/** Box in a layer's own pixels. */
export interface LabelBox {
  x: number;
  y: number;
  width: number;
  height: number;
}

export interface LabelRequest {
  box: LabelBox;
  /** Higher is placed first and dropped last. */
  priority: number;
}

export interface LabelPlacement {
  /** Offset from where three.js put the label; null when it was dropped. */
  offset: { dx: number; dy: number } | null;
}

const GAP = 2;

/**
 * The leader for a label moved by `offset` from `box`: from the anchor (the box's centre, where
 * three.js put the label) to the nearest point of the moved box. Null when that gap is no more
 * than one label height: the label then still sits beside its anchor and needs no line.
 */
export function leaderFor(
  box: LabelBox,
  offset: { dx: number; dy: number },
): { fromX: number; fromY: number; toX: number; toY: number; length: number } | null {
  const fromX = box.x + box.width / 2;
  const fromY = box.y + box.height / 2;
  const toX = Math.min(Math.max(fromX, box.x + offset.dx), box.x + offset.dx + box.width);
  const toY = Math.min(Math.max(fromY, box.y + offset.dy), box.y + offset.dy + box.height);
  const length = Math.hypot(toX - fromX, toY - fromY);
  return length > box.height ? { fromX, fromY, toX, toY, length } : null;
}

function overlaps(a: LabelBox, b: LabelBox): boolean {
  return (
    a.x < b.x + b.width - 0.5 && b.x < a.x + a.width - 0.5 && a.y < b.y + b.height - 0.5 && b.y < a.y + a.height - 0.5
  );
}

/**
 * Pure placement: for each request (in priority order, ties in the given order) try spots around
 * its box (in place, then above, below, right, left, the diagonals, then twice as far) and keep
 * the first inside `bounds` that overlaps neither a placed label nor an obstacle.
 */
export function placeLabels(
  requests: readonly LabelRequest[],
  bounds: LabelBox,
  obstacles: readonly LabelBox[] = [],
): LabelPlacement[] {
  const order = requests.map((_, i) => i).toSorted((a, b) => requests[b]!.priority - requests[a]!.priority || a - b);
  const taken: LabelBox[] = [...obstacles];
  const result: LabelPlacement[] = requests.map(() => ({ offset: null }));
  for (const i of order) {
    const { box } = requests[i]!;
    // A label partly outside the view is first pulled inside it.
    const inX = Math.min(Math.max(box.x, bounds.x), bounds.x + bounds.width - box.width) - box.x;
    const inY = Math.min(Math.max(box.y, bounds.y), bounds.y + bounds.height - box.height) - box.y;
    const h = box.height + GAP;
    const w = box.width / 2 + GAP;
    const steps: [number, number][] = [
      [0, 0],
      [0, -h],
      [0, h],
      [w, 0],
      [-w, 0],
      [w, -h],
      [-w, -h],
      [w, h],
      [-w, h],
      [0, -2 * h],
      [0, 2 * h],
      [2 * w, 0],
      [-2 * w, 0],
      [2 * w, -h],
      [-2 * w, -h],
      [2 * w, h],
      [-2 * w, h],
      [0, -3 * h],
      [0, 3 * h],
    ];
    for (const [sx, sy] of steps) {
      const dx = inX + sx;
      const dy = inY + sy;
      const moved = { x: box.x + dx, y: box.y + dy, width: box.width, height: box.height };
      const inside =
        moved.x >= bounds.x - 0.5 &&
        moved.y >= bounds.y - 0.5 &&
        moved.x + moved.width <= bounds.x + bounds.width + 0.5 &&
        moved.y + moved.height <= bounds.y + bounds.height + 0.5;
      if (!inside || taken.some((t) => overlaps(t, moved))) continue;
      taken.push(moved);
      result[i] = { offset: { dx, dy } };
      break;
    }
  }
  return result;
}

function hasText(element: Element): boolean {
  return (element.textContent ?? '').trim() !== '';
}

/** Text in the overlay outside the label layers (captions, legends, verdicts, chart text), in layer pixels. */
function overlayObstacles(overlay: HTMLElement, origin: DOMRect): LabelBox[] {
  const boxes: LabelBox[] = [];
  const walker = document.createTreeWalker(overlay, NodeFilter.SHOW_TEXT, {
    acceptNode: (node) =>
      node.textContent?.trim() &&
      node.parentElement &&
      !node.parentElement.closest('.label-layer') &&
      getComputedStyle(node.parentElement).visibility === 'visible'
        ? NodeFilter.FILTER_ACCEPT
        : NodeFilter.FILTER_REJECT,
  });
  const range = document.createRange();
  for (let node = walker.nextNode(); node; node = walker.nextNode()) {
    range.selectNodeContents(node);
    for (const r of range.getClientRects()) {
      if (r.width > 0 && r.height > 0)
        boxes.push({ x: r.left - origin.left, y: r.top - origin.top, width: r.width, height: r.height });
    }
  }
  return boxes;
}

export function createLabelLayer(overlay: HTMLElement): LabelLayer {
  const labels = new CSS2DRenderer();
  const element = labels.domElement;
  element.classList.add('label-layer');
  element.style.position = 'absolute';
  element.style.pointerEvents = 'none';
  element.setAttribute('aria-hidden', 'true');
  overlay.append(element);
  const leaders: HTMLElement[] = [];

  function layOut(rect: ViewRect): void {
    const shown = [...element.children].filter(
      (child): child is HTMLElement =>
        child instanceof HTMLElement &&
        !child.classList.contains('label-leader') &&
        child.style.display !== 'none' &&
        hasText(child),
    );
    for (const label of shown) label.style.visibility = '';
    if (shown.length === 0) {
      leaders.forEach((l) => (l.hidden = true));
      return;
    }
    const origin = element.getBoundingClientRect();
    const requests: LabelRequest[] = shown.map((label) => {
      const r = label.getBoundingClientRect();
      return {
        box: { x: r.left - origin.left, y: r.top - origin.top, width: r.width, height: r.height },
        priority: Number(label.dataset.priority ?? 0),
      };
    });
    const obstacles = overlayObstacles(overlay, origin);
    const placements = placeLabels(requests, { x: 0, y: 0, width: rect.width, height: rect.height }, obstacles);
    let leaderCount = 0;
    placements.forEach(({ offset }, i) => {
      const label = shown[i]!;
      if (!offset) {
        label.style.visibility = 'hidden';
        return;
      }
      if (offset.dx === 0 && offset.dy === 0) return;
      label.style.transform += ` translate(${offset.dx}px, ${offset.dy}px)`;
      const line = leaderFor(requests[i]!.box, offset);
      if (!line) return;
      const leader =
        leaders[leaderCount] ??
        element.appendChild(Object.assign(document.createElement('div'), { className: 'label-leader' }));
      leaders[leaderCount++] = leader;
      const { fromX, fromY, toX, toY, length } = line;
      Object.assign(leader.style, {
        left: `${fromX}px`,
        top: `${fromY}px`,
        width: `${length}px`,
        transform: `rotate(${Math.atan2(toY - fromY, toX - fromX)}rad)`,
      });
      leader.hidden = false;
    });
    for (let i = leaderCount; i < leaders.length; i++) leaders[i]!.hidden = true;
  }

  return {
    render(scene, camera, rect) {
      element.style.left = `${rect.x}px`;
      element.style.top = `${rect.y}px`;
      labels.setSize(rect.width, rect.height);
      labels.render(scene, camera);
      layOut(rect);
    },
    dispose() {
      element.remove();
    },
  };
}

/** `priority`: higher is placed first and dropped last when labels crowd (default 0). */
export function createLabel(text: string, className = 'label', priority = 0): CSS2DObject {
  const div = document.createElement('div');
  div.className = className;
  div.textContent = text;
  if (priority !== 0) div.dataset.priority = String(priority);
  return new CSS2DObject(div);
}

/**
 * A label for an indexed name such as "p₁₁" or "Q₂": Unicode subscript digits are drawn at about
 * half the letter's size, too small from the back of a room, so the indices get their own larger
 * span (the text stays "p₁₁").
 */
export function createIndexedLabel(name: string, className = 'label'): CSS2DObject {
  const label = createLabel(name, className);
  const indices = Object.assign(document.createElement('span'), {
    className: 'label-indices',
    textContent: name.slice(1),
  });
  label.element.replaceChildren(name[0]!, indices);
  return label;
}

export function setLabelText(label: Object3D, text: string): void {
  const element = (label as CSS2DObject).element;
  if (element.textContent !== text) element.textContent = text;
}
