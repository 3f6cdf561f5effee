/**
 * three.js frees nothing by itself: every geometry, material and texture a figure made must be
 * disposed when the figure goes, or renderer.info.memory climbs as a student clicks through.
 */
import type { Material, Object3D, Texture } from 'three';

function disposeMaterial(material: Material): void {
  for (const value of Object.values(material)) {
    if (value && typeof value === 'object' && (value as Texture).isTexture) (value as Texture).dispose();
  }
  material.dispose();
}

/** Disposes the geometry, materials and material textures of `root` and all its descendants. */
export function disposeObject(root: Object3D): void {
  root.traverse((object) => {
    const withGeometry = object as Object3D & { geometry?: { dispose(): void }; material?: Material | Material[] };
    withGeometry.geometry?.dispose();
    const material = withGeometry.material;
    if (Array.isArray(material)) material.forEach(disposeMaterial);
    else if (material) disposeMaterial(material);
  });
  root.clear();
}
