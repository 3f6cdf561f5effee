/**
 * Several views in the one canvas (a 3D view beside its parameter square, a camera beside its
 * overhead view): each view is a rectangle drawn with viewport + scissor.
 */
import type { Camera, OrthographicCamera, Scene, WebGLRenderer } from 'three';

/** In CSS pixels, origin at the top-left of the canvas (the DOM's convention). */
export interface ViewRect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** A view and where its main object lands in it, both in CSS pixels from the canvas's top-left. */
export interface ViewBounds {
  /** The view's name, for messages ("surface", "square", "overhead"...). */
  name: string;
  view: ViewRect;
  bounds: ViewRect;
}

/**
 * Two views of one figure: side by side, the first taking `leftFraction` of the width; on a
 * portrait figure (a phone) one above the other instead, the first taking that share of the
 * height, so neither view is a sliver.
 */
/** A stage this tall stacks two views one above the other; the lesson text's [[wide|stacked]] words follow. */
export function viewsStack(width: number, height: number): boolean {
  return height > width * 1.1;
}

export function splitSideBySide(width: number, height: number, leftFraction: number, gap = 0): [ViewRect, ViewRect] {
  if (viewsStack(width, height)) {
    const topHeight = Math.round(height * leftFraction);
    return [
      { x: 0, y: 0, width, height: topHeight - gap / 2 },
      { x: 0, y: topHeight + gap / 2, width, height: height - topHeight - gap / 2 },
    ];
  }
  const leftWidth = Math.round(width * leftFraction);
  return [
    { x: 0, y: 0, width: leftWidth - gap / 2, height },
    { x: leftWidth + gap / 2, y: 0, width: width - leftWidth - gap / 2, height },
  ];
}

/**
 * Frames at least a span × span square centred at (cx, cy) in an orthographic camera drawn into
 * view, widening the other direction so the square stays square whatever the view's shape.
 */
export function frameSquare(camera: OrthographicCamera, view: ViewRect, cx: number, cy: number, span: number): void {
  const aspect = view.width / Math.max(1, view.height);
  const sx = Math.max(span, span * aspect);
  const sy = sx / aspect;
  camera.left = cx - sx / 2;
  camera.right = cx + sx / 2;
  camera.top = cy + sy / 2;
  camera.bottom = cy - sy / 2;
  camera.updateProjectionMatrix();
}

export function renderView(
  renderer: WebGLRenderer,
  scene: Scene,
  camera: Camera,
  rect: ViewRect,
  canvasHeight: number,
): void {
  // three.js viewports count y from the bottom.
  const y = canvasHeight - rect.y - rect.height;
  renderer.setViewport(rect.x, y, rect.width, rect.height);
  renderer.setScissor(rect.x, y, rect.width, rect.height);
  renderer.setScissorTest(true);
  renderer.clear();
  renderer.render(scene, camera);
  renderer.setScissorTest(false);
}

export function containsPoint(rect: ViewRect, x: number, y: number): boolean {
  return x >= rect.x && x <= rect.x + rect.width && y >= rect.y && y <= rect.y + rect.height;
}
