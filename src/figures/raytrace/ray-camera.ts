/**
 * The ray tracing figure's camera, in its own module so the lesson's claim tests trace through the
 * very camera the figure uses.
 */
import { PerspectiveCamera, Vector3 } from 'three';
import { boxOfPoints, fitCameraToBox } from '../../view/framing.ts';
import { getModel } from '../../tess/patches/models/index.ts';
import { TEAPOT_RAY_VIEW } from './ray-protocol.ts';

/** The teapot's control points: the surface lies inside their box, so framing them frames it. */
export const TEAPOT_POINTS = getModel('teapot').patches.flatMap((p) => [...p.points]);

/**
 * The tracer's camera: the lesson's viewing direction and field of view, moved to where the whole
 * teapot (spout and handle included) fits a 4:3 picture.
 */
function framedRayCamera(): { eye: number[]; target: number[]; up: number[]; fovYDeg: number } {
  const camera = new PerspectiveCamera(TEAPOT_RAY_VIEW.fovYDeg, 4 / 3);
  camera.up.set(...TEAPOT_RAY_VIEW.up);
  const [ex, ey, ez] = TEAPOT_RAY_VIEW.eye,
    [tx, ty, tz] = TEAPOT_RAY_VIEW.target;
  const target = fitCameraToBox(camera, boxOfPoints(TEAPOT_POINTS), new Vector3(ex - tx, ey - ty, ez - tz), 0.05);
  return {
    eye: camera.position.toArray(),
    target: target.toArray(),
    up: [...TEAPOT_RAY_VIEW.up],
    fovYDeg: TEAPOT_RAY_VIEW.fovYDeg,
  };
}
export const RAY_CAMERA = framedRayCamera();
