/**
 * A planar cubic the student can reshape: an orthographic view of the world box the curve lessons
 * use, the control polygon, the curve itself, and one DOM handle per control point. A handle can
 * be dragged (mouse, pen, touch: pointer events) or focused and moved with the arrow keys (Shift
 * for fine steps); it carries data-owns-keys so the arrows do not turn the lesson's page.
 *
 * Shared by the curve-subdivision and curve-rules figures; each adds its own layers to `scene`.
 */
import { OrthographicCamera, Scene, Vector3 } from 'three';
import { pointBounds } from '../../view/framing.ts';
import type { FigureContext } from '../figure.ts';
import { makeBezierCurve, evaluateCurve, type BezierCurve } from '../../tess/curves/bezier-curve.ts';
import { createThickSegments, polylineToPairs, setThickSegments } from '../../view/thick-lines.ts';
import { containsPoint, type ViewBounds, type ViewRect } from '../../view/viewports.ts';
import { ROLE } from '../../view/palette.ts';

/** Control points stay inside |x| <= X_LIMIT, |y| <= Y_LIMIT (world units), so they never leave the view. */
export const X_LIMIT = 3.5;
export const Y_LIMIT = 2.5;
/** Half the height of the world shown (the limit plus room for a handle); the width follows the view's shape. */
const VIEW_HALF_HEIGHT = Y_LIMIT + 0.3;
const VIEW_MIN_HALF_WIDTH = X_LIMIT + 0.3;
const KEY_STEP = 0.1;
const FINE_KEY_STEP = 0.02;
/** Dense enough that a close-up of a 1/64 span still looks smooth. */
const CURVE_SAMPLES = 1024;

export interface CurveEditor {
  readonly scene: Scene;
  readonly camera: OrthographicCamera;
  /** The current curve (a fresh object after every change). */
  curve(): BezierCurve;
  /** Flat x0, y0, x1, y1, ... */
  points(): number[];
  setPoints(points: readonly number[]): void;
  /** Where the view sits in the canvas; fits the camera to it. */
  setView(rect: ViewRect): void;
  /**
   * Shows a smaller part of the plane (a close-up centred on (cx, cy), halfHeight world units
   * above and below), or the whole box again with null.
   */
  setWindow(window: { cx: number; cy: number; halfHeight: number } | null): void;
  /** World units per CSS pixel at the current zoom (markers use it to keep one size on screen). */
  worldPerPixel(): number;
  /** World (x, y) to CSS pixels from the canvas's top-left. */
  toCanvas(x: number, y: number): [number, number];
  /** Where these x, y points (default: the whole curve) land in the view, for FigureInstance.mainBounds. */
  bounds(name: string, xy?: readonly number[]): ViewBounds;
  /** Draw the curve fainter (when a figure's own layers should stand out). */
  setCurveStyle(style: { width: number; opacity: number }): void;
  dispose(): void;
}

export interface CurveEditorOptions {
  /** The student moved a control point (every pointer move and key press). */
  onChange(points: number[]): void;
}

/** Clamps coordinate k (0 = x, 1 = y) into the box, rounded to 3 decimals so links stay short. */
function clampToLimit(v: number, k: number): number {
  const limit = k % 2 === 0 ? X_LIMIT : Y_LIMIT;
  return Math.min(limit, Math.max(-limit, Math.round(v * 1000) / 1000));
}

/** Samples a planar curve densely, as a 3D polyline in the plane z. */
export function sampleCurve2D(curve: BezierCurve, t0 = 0, t1 = 1, samples = CURVE_SAMPLES, z = 0): Float32Array {
  const out = new Float32Array((samples + 1) * 3);
  const p = new Float64Array(2);
  for (let i = 0; i <= samples; i++) {
    evaluateCurve(curve, t0 + ((t1 - t0) * i) / samples, p);
    out[i * 3] = p[0]!;
    out[i * 3 + 1] = p[1]!;
    out[i * 3 + 2] = z;
  }
  return out;
}

export function createCurveEditor(
  ctx: FigureContext,
  initial: readonly number[],
  options: CurveEditorOptions,
): CurveEditor {
  let coords = [...initial];
  let curve = makeBezierCurve(2, coords);
  let view: ViewRect = { x: 0, y: 0, width: 1, height: 1 };
  let closeUp: { cx: number; cy: number; halfHeight: number } | null = null;

  const scene = new Scene();
  const camera = new OrthographicCamera(-3, 3, 3, -3, -10, 10);
  camera.position.z = 5;
  const polygon = createThickSegments([], { color: ROLE.control, width: 1.5, dashed: true });
  const curveLine = createThickSegments([], { color: ROLE.curve, width: 3 });
  curveLine.renderOrder = 1;
  scene.add(polygon, curveLine);

  // One handle per control point: a round button over the point, named for screen readers.
  const handles = Array.from({ length: coords.length / 2 }, (_, i) => {
    const handle = document.createElement('button');
    handle.type = 'button';
    handle.className = 'curve-handle';
    handle.dataset.ownsKeys = '';
    handle.dataset.point = String(i);
    handle.textContent = `P${i}`;
    ctx.overlay.append(handle);
    handle.addEventListener('keydown', (event) => onKey(i, event), { signal: ctx.signal });
    handle.addEventListener('pointerdown', (event) => startDrag(i, handle, event), { signal: ctx.signal });
    handle.addEventListener('pointermove', (event) => moveDrag(i, event), { signal: ctx.signal });
    handle.addEventListener('pointerup', () => (dragging = -1), { signal: ctx.signal });
    handle.addEventListener('pointercancel', () => (dragging = -1), { signal: ctx.signal });
    return handle;
  });

  let dragging = -1;
  function startDrag(i: number, handle: HTMLElement, event: PointerEvent): void {
    dragging = i;
    handle.setPointerCapture(event.pointerId);
    event.preventDefault();
    handle.focus();
  }
  function moveDrag(i: number, event: PointerEvent): void {
    if (dragging !== i) return;
    const rect = ctx.canvas.getBoundingClientRect();
    const x = event.clientX - rect.left;
    const y = event.clientY - rect.top;
    if (!containsPoint(view, x, y)) return;
    const [wx, wy] = toWorld(x, y);
    movePoint(i, wx, wy);
  }
  function onKey(i: number, event: KeyboardEvent): void {
    const step = event.shiftKey ? FINE_KEY_STEP : KEY_STEP;
    const moves: Record<string, [number, number]> = {
      ArrowLeft: [-step, 0],
      ArrowRight: [step, 0],
      ArrowUp: [0, step],
      ArrowDown: [0, -step],
    };
    const move = moves[event.key];
    if (!move) return;
    event.preventDefault();
    movePoint(i, coords[i * 2]! + move[0], coords[i * 2 + 1]! + move[1]);
  }
  function movePoint(i: number, x: number, y: number): void {
    const next = [...coords];
    next[i * 2] = clampToLimit(x, 0);
    next[i * 2 + 1] = clampToLimit(y, 1);
    if (next[i * 2] === coords[i * 2] && next[i * 2 + 1] === coords[i * 2 + 1]) return;
    apply(next);
    options.onChange([...coords]);
  }

  function toWorld(x: number, y: number): [number, number] {
    const u = (x - view.x) / view.width;
    const v = (y - view.y) / view.height;
    return [camera.left + u * (camera.right - camera.left), camera.top - v * (camera.top - camera.bottom)];
  }
  function toCanvas(x: number, y: number): [number, number] {
    const u = (x - camera.left) / (camera.right - camera.left);
    const v = (camera.top - y) / (camera.top - camera.bottom);
    return [view.x + u * view.width, view.y + v * view.height];
  }

  function placeHandles(): void {
    handles.forEach((handle, i) => {
      const x = coords[i * 2]!;
      const y = coords[i * 2 + 1]!;
      const [cx, cy] = toCanvas(x, y);
      handle.style.left = `${cx}px`;
      handle.style.top = `${cy}px`;
      // A close-up can leave a point outside the view: hide its handle rather than cover other panels.
      handle.hidden = !containsPoint(view, cx, cy);
      handle.setAttribute(
        'aria-label',
        `Control point P${i} at x ${x.toFixed(2)}, y ${y.toFixed(2)}. Drag it, or use the arrow keys; Shift moves it less.`,
      );
    });
  }

  function apply(next: readonly number[]): void {
    coords = [...next];
    curve = makeBezierCurve(2, coords);
    setThickSegments(polygon, polylineToPairs(coords, 2));
    setThickSegments(curveLine, polylineToPairs(sampleCurve2D(curve)));
    placeHandles();
    ctx.requestRender();
  }

  function fitCamera(): void {
    const aspect = view.width / Math.max(1, view.height);
    let cx = 0;
    let cy = 0;
    let halfWidth = Math.max(VIEW_MIN_HALF_WIDTH, VIEW_HALF_HEIGHT * aspect);
    let halfHeight = halfWidth / aspect;
    if (closeUp !== null) {
      cx = closeUp.cx;
      cy = closeUp.cy;
      halfHeight = closeUp.halfHeight;
      halfWidth = halfHeight * aspect;
    }
    camera.left = cx - halfWidth;
    camera.right = cx + halfWidth;
    camera.top = cy + halfHeight;
    camera.bottom = cy - halfHeight;
    camera.updateProjectionMatrix();
    placeHandles();
  }

  apply(coords);

  return {
    scene,
    camera,
    curve: () => curve,
    points: () => [...coords],
    setPoints(next) {
      if (next.length === coords.length && next.every((v, k) => clampToLimit(v, k) === coords[k])) return;
      apply(next.map((v, k) => clampToLimit(v, k)));
    },
    setView(rect) {
      view = rect;
      fitCamera();
    },
    setWindow(next) {
      closeUp = next;
      fitCamera();
    },
    worldPerPixel: () => (camera.top - camera.bottom) / Math.max(1, view.height),
    toCanvas,
    bounds(name, xy) {
      const points: Vector3[] = [];
      if (xy) for (let k = 0; k + 1 < xy.length; k += 2) points.push(new Vector3(xy[k], xy[k + 1], 0));
      else {
        const samples = sampleCurve2D(curve, 0, 1, 64);
        for (let k = 0; k < samples.length; k += 3) points.push(new Vector3(samples[k], samples[k + 1], 0));
      }
      return pointBounds(name, points, camera, view);
    },
    setCurveStyle({ width, opacity }) {
      const material = curveLine.material;
      material.linewidth = width;
      material.opacity = opacity;
      material.transparent = opacity < 1;
    },
    dispose() {
      handles.forEach((h) => h.remove());
    },
  };
}
