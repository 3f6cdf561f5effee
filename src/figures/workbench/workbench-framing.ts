/**
 * Camera framing for the workbench: stand a model upright at the origin, find the distance at
 * which it just fills the view from a direction, and turn the three.js camera into the core's
 * pinhole camera in the model's own coordinates. No DOM.
 */
import { Matrix4, Vector3, type Object3D, type PerspectiveCamera } from 'three';
import type { BezierPatch } from '../../tess/patches/bezier-patch.ts';
import type { CameraSpec } from '../../tess/core/camera.ts';
import type { UpAxis } from '../../tess/patches/models/index.ts';
import { controlPointBox } from './workbench-bounds.ts';

/** At zoom 1 the model's control points fill this fraction of the view. */
const FRAME_FILL = 0.94;
const MAX_FRAME_POINTS = 4096;
const DEG = Math.PI / 180;

/** Degrees of azimuth and elevation, and the zoom against the framed distance (the link's view). */
export interface ViewAngles {
  azimuth: number;
  elevation: number;
  zoom: number;
}

/**
 * Stands the model upright (y up on screen), centred at the origin and scaled to radius 1, by
 * setting `group`'s transform. Returns control points in the view's coordinates for framing: they
 * hold the surface (convex hull property) and hug it far closer than the bounding box, so framing
 * them fits the model snugly; a big file is sampled, not read whole.
 */
export function standUpright(group: Object3D, patches: readonly BezierPatch[], upAxis: UpAxis): Vector3[] {
  const { lo, hi } = controlPointBox(patches);
  const centre = new Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
  const radius = Math.max(1e-9, Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2);
  group.rotation.set(upAxis === 'z' ? -Math.PI / 2 : 0, 0, 0);
  group.scale.setScalar(1 / radius);
  group.position.set(0, 0, 0);
  group.updateMatrix();
  group.position.copy(centre.clone().applyMatrix4(group.matrix).negate());
  group.updateMatrixWorld(true);
  const points: Vector3[] = [];
  const total = patches.reduce((n, p) => n + p.points.length / 3, 0);
  const stride = Math.max(1, Math.ceil(total / MAX_FRAME_POINTS));
  let k = 0;
  for (const patch of patches) {
    for (let i = 0; i < patch.points.length; i += 3, k++) {
      if (k % stride !== 0) continue;
      points.push(
        new Vector3(patch.points[i]!, patch.points[i + 1]!, patch.points[i + 2]!).applyMatrix4(group.matrixWorld),
      );
    }
  }
  return points;
}

/**
 * The distance at which the points just fit the view from this direction (radians): each point p
 * must satisfy |p·up| ≤ tan(fovY/2)·depth and |p·right| ≤ tan(fovX/2)·depth, depth = d + p·forward.
 */
export function framedDistance(
  points: readonly Vector3[],
  azimuth: number,
  elevation: number,
  fovYDeg: number,
  aspect: number,
): number {
  const toEye = new Vector3(
    Math.cos(elevation) * Math.sin(azimuth),
    Math.sin(elevation),
    Math.cos(elevation) * Math.cos(azimuth),
  );
  const forward = toEye.clone().negate();
  const right = new Vector3().crossVectors(forward, new Vector3(0, 1, 0)).normalize();
  const up = new Vector3().crossVectors(right, forward);
  const tanY = Math.tan((fovYDeg * DEG) / 2) * FRAME_FILL;
  const tanX = tanY * aspect;
  let distance = 0.5;
  for (const p of points) {
    const along = p.dot(forward);
    distance = Math.max(distance, Math.abs(p.dot(up)) / tanY - along, Math.abs(p.dot(right)) / tanX - along);
  }
  return distance;
}

/** Puts the camera at the view's angles and zoom, looking at the origin; returns the framed distance. */
export function placeCamera(camera: PerspectiveCamera, points: readonly Vector3[], view: ViewAngles): number {
  const azimuth = view.azimuth * DEG;
  const elevation = view.elevation * DEG;
  const framed = framedDistance(points, azimuth, elevation, camera.fov, camera.aspect);
  const distance = framed / view.zoom;
  camera.position.set(
    distance * Math.cos(elevation) * Math.sin(azimuth),
    distance * Math.sin(elevation),
    distance * Math.cos(elevation) * Math.cos(azimuth),
  );
  camera.lookAt(0, 0, 0);
  return framed;
}

/** The angles and zoom of a camera that looks at `target` (after the student orbited), rounded for the link. */
export function viewAnglesOf(camera: PerspectiveCamera, target: Vector3, points: readonly Vector3[]): ViewAngles {
  const offset = camera.position.clone().sub(target);
  const distance = offset.length();
  const azimuth = Number(((Math.atan2(offset.x, offset.z) * 180) / Math.PI).toFixed(1));
  const elevation = Number(((Math.asin(offset.y / distance) * 180) / Math.PI).toFixed(1));
  const zoom = Number(
    (framedDistance(points, azimuth * DEG, elevation * DEG, camera.fov, camera.aspect) / distance).toFixed(3),
  );
  return { azimuth, elevation, zoom };
}

/** The three.js camera in the model's own coordinates (inverse of `group`'s transform), as the core's pinhole camera wants it. */
export function cameraSpecOf(
  camera: PerspectiveCamera,
  target: Vector3,
  group: Object3D,
  heightPx: number,
): CameraSpec {
  camera.updateMatrixWorld();
  const toModel = new Matrix4().copy(group.matrixWorld).invert();
  const eye = camera.position.clone().applyMatrix4(toModel);
  const look = target.clone().applyMatrix4(toModel);
  const up = camera.up.clone().transformDirection(toModel);
  const scale = 1 / group.scale.x;
  return {
    eye: [eye.x, eye.y, eye.z],
    target: [look.x, look.y, look.z],
    up: [up.x, up.y, up.z],
    fovYDeg: camera.fov,
    heightPx: Math.max(1, Math.round(heightPx)),
    near: camera.near * scale,
  };
}
