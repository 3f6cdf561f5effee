/**
 * Text labels pinned to 3D points, drawn as DOM (crisp at any zoom, readable by screen readers
 * turned off with aria-hidden since the same facts appear in the controls panel).
 * One CSS2DRenderer per view, its element laid over that view's rectangle.
 */
import { CSS2DObject, CSS2DRenderer } from 'three/addons/renderers/CSS2DRenderer.js';
import type { Camera, Object3D, Scene } from 'three';
import type { ViewRect } from './viewports.ts';

export interface LabelLayer {
  render(scene: Scene, camera: Camera, rect: ViewRect): void;
  dispose(): void;
}

export function createLabelLayer(overlay: HTMLElement): LabelLayer {
  const labels = new CSS2DRenderer();
  const element = labels.domElement;
  element.style.position = 'absolute';
  element.style.pointerEvents = 'none';
  element.setAttribute('aria-hidden', 'true');
  overlay.append(element);
  return {
    render(scene, camera, rect) {
      element.style.left = `${rect.x}px`;
      element.style.top = `${rect.y}px`;
      labels.setSize(rect.width, rect.height);
      labels.render(scene, camera);
    },
    dispose() {
      element.remove();
    },
  };
}

export function createLabel(text: string, className = 'label'): CSS2DObject {
  const div = document.createElement('div');
  div.className = className;
  div.textContent = text;
  return new CSS2DObject(div);
}

export function setLabelText(label: Object3D, text: string): void {
  const element = (label as CSS2DObject).element;
  if (element.textContent !== text) element.textContent = text;
}
