/**
 * Point markers for 3D views. Each marker shape carries meaning besides its colour (the lessons'
 * pass/fail markers are a ring and a cross), so a verdict reads in greyscale too.
 */
import {
  BoxGeometry,
  ConeGeometry,
  Group,
  Mesh,
  MeshBasicMaterial,
  SphereGeometry,
  TorusGeometry,
  Vector3,
  type Object3D,
} from 'three';
import { createThickSegments, setThickSegments } from './thick-lines.ts';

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

export interface Arrow {
  readonly group: Group;
  /** From `from` along `vector` (world units); a zero vector hides the arrow. */
  set(from: ArrayLike<number>, vector: ArrayLike<number>, headLength: number): void;
}

const UP = new Vector3(0, 1, 0);

/** A thick shaft with a cone head (ArrowHelper draws 1-pixel lines, too thin for a projector). */
export function createArrow(color: number, options: { width?: number; dashed?: boolean } = {}): Arrow {
  const group = new Group();
  const shaft = createThickSegments([], { color, width: options.width ?? 4, dashed: options.dashed ?? false });
  const head = new Mesh(new ConeGeometry(0.35, 1, 16), new MeshBasicMaterial({ color }));
  group.add(shaft, head);
  const direction = new Vector3();
  return {
    group,
    set(from, vector, headLength) {
      direction.set(vector[0]!, vector[1]!, vector[2]!);
      const length = direction.length();
      group.visible = length > 1e-12;
      if (!group.visible) return;
      const head0 = Math.min(headLength, length * 0.5);
      const tipX = from[0]! + vector[0]!,
        tipY = from[1]! + vector[1]!,
        tipZ = from[2]! + vector[2]!;
      direction.divideScalar(length);
      setThickSegments(shaft, [
        from[0]!,
        from[1]!,
        from[2]!,
        tipX - direction.x * head0 * 0.8,
        tipY - direction.y * head0 * 0.8,
        tipZ - direction.z * head0 * 0.8,
      ]);
      head.scale.set(head0, head0, head0);
      head.quaternion.setFromUnitVectors(UP, direction);
      head.position.set(
        tipX - direction.x * head0 * 0.5,
        tipY - direction.y * head0 * 0.5,
        tipZ - direction.z * head0 * 0.5,
      );
    },
  };
}
