/**
 * Several views in the one canvas (a 3D view beside its parameter square, a camera beside its
 * overhead view): each view is a rectangle drawn with viewport + scissor.
 */
import type { Camera, Scene, WebGLRenderer } from 'three';

/** In CSS pixels, origin at the top-left of the canvas (the DOM's convention). */
export interface ViewRect {
  x: number;
  y: number;
  width: number;
  height: number;
}

export function splitSideBySide(width: number, height: number, leftFraction: number, gap = 0): [ViewRect, ViewRect] {
  const leftWidth = Math.round(width * leftFraction);
  return [
    { x: 0, y: 0, width: leftWidth - gap / 2, height },
    { x: leftWidth + gap / 2, y: 0, width: width - leftWidth - gap / 2, height },
  ];
}

export function renderView(renderer: WebGLRenderer, scene: Scene, camera: Camera, rect: ViewRect, canvasHeight: number): void {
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
