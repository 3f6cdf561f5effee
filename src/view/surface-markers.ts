/**
 * Point markers for 3D views. Each marker shape carries meaning besides its colour (the lessons'
 * pass/fail markers are a ring and a cross), so a verdict reads in greyscale too.
 */
import { BoxGeometry, Group, Mesh, MeshBasicMaterial, SphereGeometry, TorusGeometry, type Object3D } from 'three';

/** A solid ball of the given radius (world units). */
export function createDot(color: number, radius: number): Mesh {
  const dot = new Mesh(new SphereGeometry(1, 18, 12), new MeshBasicMaterial({ color }));
  dot.scale.setScalar(radius);
  return dot;
}

/** A ring that always faces the camera: "pass". */
export function createRingMarker(color: number): Mesh {
  return new Mesh(new TorusGeometry(1, 0.28, 8, 24), new MeshBasicMaterial({ color }));
}

/** Two crossed bars that always face the camera: "fail". */
export function createCrossMarker(color: number): Group {
  const group = new Group();
  const material = new MeshBasicMaterial({ color });
  for (const angle of [Math.PI / 4, -Math.PI / 4]) {
    const bar = new Mesh(new BoxGeometry(2.4, 0.55, 0.2), material);
    bar.rotation.z = angle;
    group.add(bar);
  }
  return group;
}

/** Turns a flat marker to face the camera (call before rendering). */
export function faceCamera(marker: Object3D, camera: Object3D): void {
  marker.quaternion.copy(camera.quaternion);
}
