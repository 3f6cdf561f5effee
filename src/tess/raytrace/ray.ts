/**
 * Rays and the two primitive tests every strategy of "Ray tracing curved surfaces" is built on:
 * ray–box (the slab test) and ray–triangle (Möller–Trumbore). Plus what the three strategies share:
 * the hit record, the work counters, and camera rays through pixel centres.
 *
 * A ray is x(d) = origin + d · direction with d ≥ 0; the direction need not be unit length, and
 * every distance reported is in units of it (camera rays are unit, so distances are world units).
 * Nothing here allocates per call: rays and hits are objects the caller makes once and refills.
 */
import type { Camera } from '../core/camera.ts';
import { TessInputError } from '../core/errors.ts';

export interface Ray {
  ox: number;
  oy: number;
  oz: number;
  dx: number;
  dy: number;
  dz: number;
  /** 1 / direction, per axis (±Infinity for a zero component), for the slab test. */
  ix: number;
  iy: number;
  iz: number;
}

export function createRay(): Ray {
  return { ox: 0, oy: 0, oz: 0, dx: 0, dy: 0, dz: 1, ix: Infinity, iy: Infinity, iz: 1 };
}

/** Refills `ray` (returned) with an origin and a direction. */
export function setRay(ray: Ray, ox: number, oy: number, oz: number, dx: number, dy: number, dz: number): Ray {
  ray.ox = ox;
  ray.oy = oy;
  ray.oz = oz;
  ray.dx = dx;
  ray.dy = dy;
  ray.dz = dz;
  ray.ix = 1 / dx;
  ray.iy = 1 / dy;
  ray.iz = 1 / dz;
  return ray;
}

/**
 * The slab test's far bound is widened by this relative amount (pbrt's 1 + 2γ₃ idea, generously):
 * a flat patch has a box of zero thickness, and rounding must not let a ray slip past it.
 */
const SLAB_SLACK = 1 + 1e-12;

/**
 * Entry distance of the ray into the axis-aligned box stored at boxes[offset..offset+5] as
 * (x0, y0, z0, x1, y1, z1), clipped to [dMin, dMax]; Infinity when the ray misses it there.
 * A ray starting inside the box enters at dMin. A zero direction component with the origin exactly
 * on a slab plane gives NaN for that slab, which the comparisons below ignore (the ray lies in it).
 */
export function rayBoxEntry(ray: Ray, boxes: ArrayLike<number>, offset: number, dMin: number, dMax: number): number {
  let near = dMin;
  let far = dMax;
  let a = (boxes[offset]! - ray.ox) * ray.ix;
  let b = (boxes[offset + 3]! - ray.ox) * ray.ix;
  if (a > b) {
    const c = a;
    a = b;
    b = c;
  }
  if (a > near) near = a;
  if (b * SLAB_SLACK < far) far = b * SLAB_SLACK;
  a = (boxes[offset + 1]! - ray.oy) * ray.iy;
  b = (boxes[offset + 4]! - ray.oy) * ray.iy;
  if (a > b) {
    const c = a;
    a = b;
    b = c;
  }
  if (a > near) near = a;
  if (b * SLAB_SLACK < far) far = b * SLAB_SLACK;
  a = (boxes[offset + 2]! - ray.oz) * ray.iz;
  b = (boxes[offset + 5]! - ray.oz) * ray.iz;
  if (a > b) {
    const c = a;
    a = b;
    b = c;
  }
  if (a > near) near = a;
  if (b * SLAB_SLACK < far) far = b * SLAB_SLACK;
  return near <= far ? near : Infinity;
}

/** The box of `count` points (3 numbers each) of `points`, written into out[offset..offset+5]. */
export function boxOfPoints(points: ArrayLike<number>, count: number, out: Float64Array, offset: number): Float64Array {
  let x0 = Infinity,
    y0 = Infinity,
    z0 = Infinity,
    x1 = -Infinity,
    y1 = -Infinity,
    z1 = -Infinity;
  for (let k = 0; k < count * 3; k += 3) {
    const x = points[k]!,
      y = points[k + 1]!,
      z = points[k + 2]!;
    if (x < x0) x0 = x;
    if (x > x1) x1 = x;
    if (y < y0) y0 = y;
    if (y > y1) y1 = y;
    if (z < z0) z0 = z;
    if (z > z1) z1 = z;
  }
  out[offset] = x0;
  out[offset + 1] = y0;
  out[offset + 2] = z0;
  out[offset + 3] = x1;
  out[offset + 4] = y1;
  out[offset + 5] = z1;
  return out;
}

/**
 * Möller–Trumbore: the ray against triangle (a, b, c), both sides (the teapot is open). On a hit
 * with distance in (dMin, dMax) writes [d, u, v] into out (x = a + u(b − a) + v(c − a)) and returns
 * true. Edges are inclusive (u, v ≥ 0, u + v ≤ 1), so a ray through a shared edge hits one of its
 * two triangles. A triangle seen exactly edge-on (det = 0) is missed. With `dMaxInclusive` a hit
 * at exactly dMax counts too (a caller breaking ties between equally near triangles).
 */
export function rayTriangle(
  ray: Ray,
  ax: number,
  ay: number,
  az: number,
  bx: number,
  by: number,
  bz: number,
  cx: number,
  cy: number,
  cz: number,
  dMin: number,
  dMax: number,
  out: Float64Array,
  dMaxInclusive = false,
): boolean {
  const e1x = bx - ax,
    e1y = by - ay,
    e1z = bz - az;
  const e2x = cx - ax,
    e2y = cy - ay,
    e2z = cz - az;
  // p = direction × e2; det = e1 · p
  const px = ray.dy * e2z - ray.dz * e2y;
  const py = ray.dz * e2x - ray.dx * e2z;
  const pz = ray.dx * e2y - ray.dy * e2x;
  const det = e1x * px + e1y * py + e1z * pz;
  if (det === 0 || !Number.isFinite(det)) return false;
  const inv = 1 / det;
  const tx = ray.ox - ax,
    ty = ray.oy - ay,
    tz = ray.oz - az;
  const u = (tx * px + ty * py + tz * pz) * inv;
  if (u < 0 || u > 1) return false;
  // q = t × e1
  const qx = ty * e1z - tz * e1y;
  const qy = tz * e1x - tx * e1z;
  const qz = tx * e1y - ty * e1x;
  const v = (ray.dx * qx + ray.dy * qy + ray.dz * qz) * inv;
  if (v < 0 || u + v > 1) return false;
  const d = (e2x * qx + e2y * qy + e2z * qz) * inv;
  if (!(d > dMin && (d < dMax || (dMaxInclusive && d === dMax)))) return false;
  out[0] = d;
  out[1] = u;
  out[2] = v;
  return true;
}

/** The nearest hit of a ray, filled in by every strategy the same way. */
export interface RayHit {
  hit: boolean;
  /** Distance along the ray (in units of its direction). */
  distance: number;
  /** Which patch (model order), and where on it. */
  patch: number;
  s: number;
  t: number;
  /** Unit normal at the hit (the surface's for lazy and direct, the mesh's interpolated for pre-tessellation). */
  normal: Float64Array;
}

export function createRayHit(): RayHit {
  return { hit: false, distance: Infinity, patch: -1, s: 0, t: 0, normal: new Float64Array(3) };
}

export function clearRayHit(hit: RayHit): RayHit {
  hit.hit = false;
  hit.distance = Infinity;
  hit.patch = -1;
  hit.s = 0;
  hit.t = 0;
  return hit;
}

/** Work done so far, summed over every ray a tracer answered (reset with resetRayCounters). */
export interface RayCounters {
  rays: number;
  hits: number;
  boxTests: number;
  triangleTests: number;
  /** Box-tree nodes made (pre-tessellation: BVH nodes at build; lazy: including rebuilt ones; direct: temporary). */
  nodesBuilt: number;
  /** Triangles made (pre-tessellation: the mesh; lazy: two per flat leaf made). */
  trianglesBuilt: number;
  /** Newton iterations (direct only). */
  newtonSteps: number;
  /** Direct: leaves where Newton stalled or left the patch and the leaf's triangle hit became the nearest so far. */
  newtonFallbacks: number;
  /** Subdivisions stopped by the depth cap (the leaf is then two triangles that may exceed the tolerance). */
  depthCapHits: number;
  /** Nodes not made because a structure reached its size cap (lazy: the node budget could not be met). */
  sizeCapHits: number;
  /** Lazy with a node budget: nodes freed by evicting least recently used subtrees. */
  nodesEvicted: number;
}

export function createRayCounters(): RayCounters {
  return {
    rays: 0,
    hits: 0,
    boxTests: 0,
    triangleTests: 0,
    nodesBuilt: 0,
    trianglesBuilt: 0,
    newtonSteps: 0,
    newtonFallbacks: 0,
    depthCapHits: 0,
    sizeCapHits: 0,
    nodesEvicted: 0,
  };
}

export function resetRayCounters(c: RayCounters): void {
  Object.assign(c, createRayCounters());
}

/** What every strategy offers: the nearest hit of a ray, its running counters and its memory. */
export interface RayTracer {
  readonly strategy: RayStrategy;
  /** Nearest hit with distance in (0, dMax); fills `hit` and returns hit.hit. */
  intersect(ray: Ray, hit: RayHit, dMax?: number): boolean;
  readonly counters: RayCounters;
  /** Bytes of the structures the tracer keeps between rays now (typed arrays as allocated live). */
  retainedBytes(): number;
  /** Nodes of the box tree kept between rays now (0 for direct). */
  retainedNodes(): number;
  /** Triangles kept between rays now (0 for direct). */
  retainedTriangles(): number;
}

export const RAY_STRATEGIES = ['pretessellate', 'lazy', 'direct'] as const;
export type RayStrategy = (typeof RAY_STRATEGIES)[number];

/** Lazy evaluation's smallest node budget: room for the roots of a big model and one deep path. */
export const MIN_NODE_BUDGET = 64;

/** Largest image side traced by traceImageRows (a size cap: 2048² rays). */
export const MAX_IMAGE_SIDE = 2048;

/**
 * The ray through the centre of pixel (px, py) of a width × height image seen by `camera`
 * (its vertical field of view spans the image height; row 0 is the top). Unit direction.
 */
export function cameraRay(camera: Camera, width: number, height: number, px: number, py: number, ray: Ray): Ray {
  const tanHalf = Math.tan((camera.fovYDeg * Math.PI) / 360);
  const sx = ((2 * (px + 0.5)) / width - 1) * tanHalf * (width / height);
  const sy = (1 - (2 * (py + 0.5)) / height) * tanHalf;
  const f = camera.forward,
    r = camera.right,
    u = camera.screenUp;
  let dx = f[0] + sx * r[0] + sy * u[0];
  let dy = f[1] + sx * r[1] + sy * u[1];
  let dz = f[2] + sx * r[2] + sy * u[2];
  const len = Math.hypot(dx, dy, dz);
  dx /= len;
  dy /= len;
  dz /= len;
  return setRay(ray, camera.eye[0], camera.eye[1], camera.eye[2], dx, dy, dz);
}

/** Per-pixel results of traceImageRows, row-major from the top; distance Infinity and patch −1 where the ray missed. */
export interface PixelHits {
  readonly width: number;
  readonly height: number;
  distance: Float64Array;
  s: Float32Array;
  t: Float32Array;
  patch: Int32Array;
  /** 3 per pixel. */
  normal: Float32Array;
  /** Newton steps for this pixel's ray (direct; 0 otherwise), at most 255. */
  newtonSteps: Uint8Array;
  /** Ray–box tests for this pixel's ray, at most 65535. */
  boxTests: Uint16Array;
}

export function createPixelHits(width: number, height: number): PixelHits {
  requireImageSize(width, height);
  const n = width * height;
  return {
    width,
    height,
    distance: new Float64Array(n).fill(Infinity),
    s: new Float32Array(n),
    t: new Float32Array(n),
    patch: new Int32Array(n).fill(-1),
    normal: new Float32Array(n * 3),
    newtonSteps: new Uint8Array(n),
    boxTests: new Uint16Array(n),
  };
}

export function requireImageSize(width: number, height: number): void {
  if (!(
    Number.isInteger(width) &&
    width >= 1 &&
    width <= MAX_IMAGE_SIDE &&
    Number.isInteger(height) &&
    height >= 1 &&
    height <= MAX_IMAGE_SIDE
  )) {
    throw new TessInputError(
      `image size must be whole numbers from 1 to ${MAX_IMAGE_SIDE} pixels a side, got ${width} × ${height}`,
    );
  }
}

const rowRay = createRay();
const rowHit = createRayHit();

/**
 * Traces rows [rowStart, rowEnd) of the image through `camera` with `tracer`, writing into `out`
 * (every rowStep-th row from rowStart: a share of the rows for one of rowStep workers).
 * Rows are independent, so a caller can trace a few at a time and show them as they come.
 */
export function traceImageRows(
  tracer: RayTracer,
  camera: Camera,
  out: PixelHits,
  rowStart: number,
  rowEnd: number,
  rowStep = 1,
): void {
  const { width, height } = out;
  if (!(Number.isInteger(rowStep) && rowStep >= 1))
    throw new TessInputError(`row step must be a whole number from 1, got ${rowStep}`);
  for (let py = Math.max(0, rowStart); py < Math.min(height, rowEnd); py += rowStep) {
    for (let px = 0; px < width; px++) {
      const k = py * width + px;
      const stepsBefore = tracer.counters.newtonSteps,
        boxesBefore = tracer.counters.boxTests;
      cameraRay(camera, width, height, px, py, rowRay);
      tracer.intersect(rowRay, rowHit);
      out.newtonSteps[k] = Math.min(255, tracer.counters.newtonSteps - stepsBefore);
      out.boxTests[k] = Math.min(65535, tracer.counters.boxTests - boxesBefore);
      if (!rowHit.hit) {
        out.distance[k] = Infinity;
        out.patch[k] = -1;
        continue;
      }
      out.distance[k] = rowHit.distance;
      out.s[k] = rowHit.s;
      out.t[k] = rowHit.t;
      out.patch[k] = rowHit.patch;
      out.normal[k * 3] = rowHit.normal[0]!;
      out.normal[k * 3 + 1] = rowHit.normal[1]!;
      out.normal[k * 3 + 2] = rowHit.normal[2]!;
    }
  }
}
