/**
 * Framing: put a perspective camera where the whole of the main object fits its view, for that
 * view's aspect, and measure where an object lands on screen (for the figures' mainBounds, which
 * the browser tests check against the view).
 */
import { Box3, Vector3, type BufferGeometry, type Camera, type Object3D, type PerspectiveCamera } from 'three';
import type { ViewBounds, ViewRect } from './viewports.ts';

const corner = new Vector3();
const right = new Vector3();
const up = new Vector3();

/** The box around x, y, z triples. */
export function boxOfPoints(points: ArrayLike<number>, into = new Box3()): Box3 {
  into.makeEmpty();
  for (let k = 0; k + 2 < points.length; k += 3)
    into.expandByPoint(corner.set(points[k]!, points[k + 1]!, points[k + 2]!));
  return into;
}

/**
 * Moves `camera` along `direction` (from the target towards the eye) to the nearest distance at
 * which every corner of `box` lies inside the view with `margin` (a fraction of the half-size
 * kept free on each side), aimed at the box's centre. Uses camera.aspect, so call it after the
 * view's size is known, and again when it changes. Aims at `aimAt` when given (a point of
 * interest off the box's centre), else at the centre. Returns the target.
 */
export function fitCameraToBox(
  camera: PerspectiveCamera,
  box: Box3,
  direction: Vector3,
  margin = 0.08,
  aimAt?: Vector3,
): Vector3 {
  const target = aimAt ? aimAt.clone() : box.getCenter(new Vector3());
  const back = direction.clone().normalize();
  // The camera's axes for this direction (its up kept as close to camera.up as possible).
  right.crossVectors(camera.up, back);
  if (right.lengthSq() < 1e-12) right.set(1, 0, 0).cross(back);
  right.normalize();
  up.crossVectors(back, right).normalize();
  const tanY = Math.tan((camera.fov * Math.PI) / 180 / 2) * (1 - margin);
  const tanX = tanY * camera.aspect;
  let distance = 0;
  const size = box.getSize(new Vector3());
  for (let i = 0; i < 8; i++) {
    corner.set(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z).sub(target);
    const depth = corner.dot(back); // towards the camera
    distance = Math.max(distance, depth + Math.abs(corner.dot(right)) / tanX, depth + Math.abs(corner.dot(up)) / tanY);
  }
  distance = Math.max(distance, size.length() * 0.05, 1e-3);
  camera.position.copy(target).addScaledVector(back, distance);
  camera.near = distance / 100;
  camera.far = distance + size.length() * 4;
  camera.lookAt(target);
  camera.updateProjectionMatrix();
  return target;
}

const projected = new Vector3();

/** Screen rectangle (CSS pixels, canvas origin) of world points seen by camera in view. */
export function projectPoints(points: Iterable<Vector3>, camera: Camera, view: ViewRect): ViewRect {
  camera.updateMatrixWorld();
  let x0 = Infinity,
    y0 = Infinity,
    x1 = -Infinity,
    y1 = -Infinity;
  for (const p of points) {
    projected.copy(p).applyMatrix4(camera.matrixWorldInverse);
    // Behind a perspective camera the projection flips: report it as unbounded.
    if ((camera as PerspectiveCamera).isPerspectiveCamera && projected.z >= 0)
      return { x: -Infinity, y: -Infinity, width: Infinity, height: Infinity };
    projected.applyMatrix4(camera.projectionMatrix);
    const sx = view.x + ((projected.x + 1) / 2) * view.width;
    const sy = view.y + ((1 - projected.y) / 2) * view.height;
    x0 = Math.min(x0, sx);
    y0 = Math.min(y0, sy);
    x1 = Math.max(x1, sx);
    y1 = Math.max(y1, sy);
  }
  if (x0 > x1) return { x: view.x + view.width / 2, y: view.y + view.height / 2, width: 0, height: 0 };
  return { x: x0, y: y0, width: x1 - x0, height: y1 - y0 };
}

function* vertices(object: Object3D): Generator<Vector3> {
  object.updateWorldMatrix(true, true);
  const v = new Vector3();
  const stack: Object3D[] = [object];
  while (stack.length > 0) {
    const o = stack.pop()!;
    if (!o.visible) continue;
    stack.push(...o.children);
    const geometry = (o as { geometry?: BufferGeometry }).geometry;
    const position = geometry?.getAttribute?.('position');
    if (!position) continue;
    // Instanced thick lines keep their points in instanceStart / instanceEnd.
    const start = geometry!.getAttribute('instanceStart') ?? position;
    const end = geometry!.getAttribute('instanceEnd');
    for (const attribute of end ? [start, end] : [position]) {
      for (let i = 0; i < attribute.count; i++) yield v.fromBufferAttribute(attribute, i).applyMatrix4(o.matrixWorld);
    }
  }
}

/** Where an object's visible geometry lands in a view, named for test messages. */
export function objectBounds(name: string, object: Object3D, camera: Camera, view: ViewRect): ViewBounds {
  return { name, view, bounds: projectPoints(vertices(object), camera, view) };
}

/** Where world points land in a view (for content that is not one object, e.g. a curve's samples). */
export function pointBounds(name: string, points: Iterable<Vector3>, camera: Camera, view: ViewRect): ViewBounds {
  return { name, view, bounds: projectPoints(points, camera, view) };
}
