/**
 * A pinhole camera, just enough to turn a distance in world units into a distance in pixels.
 *
 * Pixel error (lecture, "Pixel-Based Error"): a world distance d at view depth z covers
 *
 *     pixels = d / z * (heightPx / 2) / tan(fovY / 2)
 *
 * pixels on screen (the vertical field of view fovY spans heightPx pixels at every depth, and the
 * image of a segment shrinks as 1 / z). Rule for the near plane: a point at or behind it
 * (z <= near) has no finite image, so `worldToPixels` returns Infinity there. A tessellator reading
 * Infinity > tolerance then splits, and its depth cap bounds the recursion.
 */
import { TessInputError, requirePositive } from './errors.ts';
import { cross, dot, length, normalize, subtract, type ReadonlyVec3 } from './vec3.ts';

export type Point3 = readonly [number, number, number];

/** What you give `makeCamera`. Points may be 3-tuples or any array of 3 numbers. */
export interface CameraSpec {
  eye: ReadonlyVec3;
  target: ReadonlyVec3;
  /** Which way is up on screen; default (0, 1, 0). Must not be parallel to target - eye. */
  up?: ReadonlyVec3;
  /** Vertical field of view in degrees, in (0, 180). */
  fovYDeg: number;
  /** Viewport height in pixels, a positive whole number. */
  heightPx: number;
  /** Distance of the near plane in front of the eye, along the view direction; default DEFAULT_NEAR. */
  near?: number;
}

/** A validated camera with its derived frame. Make one with `makeCamera`. */
export interface Camera {
  readonly eye: Point3;
  readonly target: Point3;
  readonly up: Point3;
  readonly fovYDeg: number;
  readonly heightPx: number;
  readonly near: number;
  /** Unit view direction, from eye towards target. `viewDepth` measures along it. */
  readonly forward: Point3;
  /** Unit screen-right and screen-up directions (right-handed: right = forward x up). */
  readonly right: Point3;
  readonly screenUp: Point3;
  /** Pixels covered by one world unit at depth 1: (heightPx / 2) / tan(fovY / 2). */
  readonly focalPx: number;
}

export const DEFAULT_NEAR = 0.01;
export const DEFAULT_UP: Point3 = [0, 1, 0];

/** |forward x up| below this (both unit) means up is parallel to the view direction. */
const PARALLEL_EPSILON = 1e-9;

function toPoint3(name: string, v: ReadonlyVec3): Point3 {
  if (v.length !== 3) {
    throw new TessInputError(`camera ${name} must have 3 coordinates x,y,z, got ${v.length}`);
  }
  const x = v[0] ?? NaN;
  const y = v[1] ?? NaN;
  const z = v[2] ?? NaN;
  if (!(Number.isFinite(x) && Number.isFinite(y) && Number.isFinite(z))) {
    throw new TessInputError(`camera ${name} must be 3 finite numbers, got ${x},${y},${z}`);
  }
  return [x, y, z];
}

/** Validates a camera and derives its frame. Throws TessInputError with the rule that was broken. */
export function makeCamera(spec: CameraSpec): Camera {
  const eye = toPoint3('eye', spec.eye);
  const target = toPoint3('target', spec.target);
  const up = toPoint3('up', spec.up ?? DEFAULT_UP);

  const fovYDeg = spec.fovYDeg;
  if (!(Number.isFinite(fovYDeg) && fovYDeg > 0 && fovYDeg < 180)) {
    throw new TessInputError(`camera fov must be between 0 and 180 degrees (exclusive), got ${String(fovYDeg)}`);
  }
  const heightPx = spec.heightPx;
  if (!(Number.isInteger(heightPx) && heightPx > 0)) {
    throw new TessInputError(`camera height must be a whole number of pixels > 0, got ${String(heightPx)}`);
  }
  const near = requirePositive('camera near', spec.near ?? DEFAULT_NEAR);

  const view: [number, number, number] = [0, 0, 0];
  subtract(view, target, eye);
  if (length(view) === 0) {
    throw new TessInputError(`camera eye and target must differ, both are ${eye.join(',')}`);
  }
  const forward: [number, number, number] = [0, 0, 0];
  normalize(forward, view);
  const upUnit: [number, number, number] = [0, 0, 0];
  if (normalize(upUnit, up) === null) {
    throw new TessInputError(`camera up must not be the zero vector`);
  }
  const right: [number, number, number] = [0, 0, 0];
  cross(right, forward, upUnit);
  if (length(right) < PARALLEL_EPSILON) {
    throw new TessInputError(
      `camera up (${up.join(',')}) is parallel to the view direction from eye to target; give another up, e.g. up=0,0,1`,
    );
  }
  normalize(right, right);
  const screenUp: [number, number, number] = [0, 0, 0];
  cross(screenUp, right, forward);

  const focalPx = heightPx / 2 / Math.tan((fovYDeg * Math.PI) / 360);
  return { eye, target, up, fovYDeg, heightPx, near, forward, right, screenUp, focalPx };
}

/**
 * Depth of p in front of the eye, measured along the view direction (not the Euclidean distance):
 * the z that perspective divides by. A 2D point (2 coordinates) is read with z = 0.
 */
export function viewDepth(camera: Camera, p: ArrayLike<number>): number {
  return viewDepthXYZ(camera, p[0] ?? 0, p[1] ?? 0, p.length > 2 ? (p[2] ?? 0) : 0);
}

/** viewDepth of the point (x, y, z), for loops over flat coordinate arrays. */
export function viewDepthXYZ(camera: Camera, x: number, y: number, z: number): number {
  const f = camera.forward;
  const e = camera.eye;
  return (x - e[0]) * f[0] + (y - e[1]) * f[1] + (z - e[2]) * f[2];
}

/**
 * How many pixels a world distance covers at the depth of p:
 * distance / depth * (heightPx / 2) / tan(fovY / 2). Infinity when p is at or behind the near plane,
 * which a tessellator reads as "split".
 */
export function worldToPixels(camera: Camera, distance: number, p: ArrayLike<number>): number {
  const depth = viewDepth(camera, p);
  if (!(depth > camera.near)) return Infinity;
  return (distance / depth) * camera.focalPx;
}

/**
 * The world distance that covers `pixels` pixels at the depth of p (the inverse of worldToPixels);
 * 0 at or behind the near plane. Figures use it for the radius of a tolerance circle.
 */
export function pixelsToWorld(camera: Camera, pixels: number, p: ArrayLike<number>): number {
  const depth = viewDepth(camera, p);
  if (!(depth > camera.near)) return 0;
  return (pixels * depth) / camera.focalPx;
}

/**
 * Projects p to pixel offsets from the image centre (x right, y up) into out[0], out[1].
 * Returns false (and leaves out untouched) when p is at or behind the near plane.
 */
export function projectToPixels(camera: Camera, p: ArrayLike<number>, out: [number, number] | Float64Array): boolean {
  const depth = viewDepth(camera, p);
  if (!(depth > camera.near)) return false;
  const rel: [number, number, number] = [
    (p[0] ?? 0) - camera.eye[0],
    (p[1] ?? 0) - camera.eye[1],
    (p.length > 2 ? (p[2] ?? 0) : 0) - camera.eye[2],
  ];
  const k = camera.focalPx / depth;
  out[0] = dot(rel, camera.right) * k;
  out[1] = dot(rel, camera.screenUp) * k;
  return true;
}

/**
 * The four corners of the frustum's cross-section at view depth `depth`, for an image of the given
 * aspect (width / height): bottom-left, bottom-right, top-right, top-left. Figures draw the
 * frustum from the near-plane and a far cross-section.
 */
export function frustumCorners(camera: Camera, aspect: number, depth: number): [Point3, Point3, Point3, Point3] {
  requirePositive('aspect', aspect);
  requirePositive('depth', depth);
  const halfHeight = depth * Math.tan((camera.fovYDeg * Math.PI) / 360);
  const halfWidth = halfHeight * aspect;
  const { eye, forward: f, right: r, screenUp: u } = camera;
  const corner = (sx: number, sy: number): Point3 => [
    eye[0] + f[0] * depth + r[0] * sx * halfWidth + u[0] * sy * halfHeight,
    eye[1] + f[1] * depth + r[1] * sx * halfWidth + u[1] * sy * halfHeight,
    eye[2] + f[2] * depth + r[2] * sx * halfWidth + u[2] * sy * halfHeight,
  ];
  return [corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1)];
}

const CAMERA_SPEC_USAGE = 'eye=x,y,z target=x,y,z fov=DEG height=PX [up=x,y,z] [near=N]';

function parseNumberList(key: string, text: string, count: number): number[] {
  const parts = text.split(',');
  const values = parts.map((s) => (s.trim() === '' ? NaN : Number(s)));
  if (parts.length !== count || values.some((v) => !Number.isFinite(v))) {
    throw new TessInputError(
      `camera ${key} must be ${count === 3 ? 'x,y,z' : 'a number'} (finite numbers), got "${text}"`,
    );
  }
  return values;
}

/**
 * Parses a camera written as "eye=x,y,z target=x,y,z fov=DEG height=PX [up=x,y,z] [near=N]"
 * (keys in any order, separated by spaces) and validates it with makeCamera.
 */
export function parseCameraSpec(text: string): Camera {
  const fields = new Map<string, string>();
  for (const token of text
    .trim()
    .split(/\s+/)
    .filter((s) => s !== '')) {
    const eq = token.indexOf('=');
    if (eq <= 0) {
      throw new TessInputError(`camera: expected key=value, got "${token}" (write ${CAMERA_SPEC_USAGE})`);
    }
    const key = token.slice(0, eq);
    if (!['eye', 'target', 'up', 'fov', 'height', 'near'].includes(key)) {
      throw new TessInputError(`camera: unknown key "${key}" (write ${CAMERA_SPEC_USAGE})`);
    }
    if (fields.has(key)) throw new TessInputError(`camera: ${key} is given twice`);
    fields.set(key, token.slice(eq + 1));
  }
  for (const key of ['eye', 'target', 'fov', 'height']) {
    if (!fields.has(key)) {
      throw new TessInputError(`camera: missing ${key}= (write ${CAMERA_SPEC_USAGE})`);
    }
  }
  const eye = parseNumberList('eye', fields.get('eye') ?? '', 3);
  const target = parseNumberList('target', fields.get('target') ?? '', 3);
  const fov = parseNumberList('fov', fields.get('fov') ?? '', 1)[0] ?? NaN;
  const height = parseNumberList('height', fields.get('height') ?? '', 1)[0] ?? NaN;
  const upText = fields.get('up');
  const nearText = fields.get('near');
  const spec: CameraSpec = { eye, target, fovYDeg: fov, heightPx: height };
  if (upText !== undefined) spec.up = parseNumberList('up', upText, 3);
  if (nearText !== undefined) spec.near = parseNumberList('near', nearText, 1)[0] ?? NaN;
  return makeCamera(spec);
}
