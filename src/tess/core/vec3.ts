/**
 * Small 3-vector helpers in the style of gl-matrix: `fn(out, a, b)` writes into `out` and returns it,
 * allocates nothing, and is safe when `out` is also an input (every component of the inputs is read
 * before any component of `out` is written).
 *
 * A Vec3 is anything indexable with 3 numbers: a tuple, a plain array, or a Float64Array / Float32Array.
 */
export type Vec3 = [number, number, number] | Float64Array | Float32Array | number[];
export type ReadonlyVec3 =
  readonly [number, number, number] | Readonly<Float64Array> | Readonly<Float32Array> | readonly number[];

/** Component i of v, with a missing component read as 0 (so a 2D point is the 3D point with z = 0). */
function at(v: ReadonlyVec3, i: 0 | 1 | 2): number {
  return v[i] ?? 0;
}

export function vec3(x = 0, y = 0, z = 0): [number, number, number] {
  return [x, y, z];
}

export function set(out: Vec3, x: number, y: number, z: number): Vec3 {
  out[0] = x;
  out[1] = y;
  out[2] = z;
  return out;
}

export function copy(out: Vec3, a: ReadonlyVec3): Vec3 {
  return set(out, at(a, 0), at(a, 1), at(a, 2));
}

export function add(out: Vec3, a: ReadonlyVec3, b: ReadonlyVec3): Vec3 {
  return set(out, at(a, 0) + at(b, 0), at(a, 1) + at(b, 1), at(a, 2) + at(b, 2));
}

export function subtract(out: Vec3, a: ReadonlyVec3, b: ReadonlyVec3): Vec3 {
  return set(out, at(a, 0) - at(b, 0), at(a, 1) - at(b, 1), at(a, 2) - at(b, 2));
}

export function scale(out: Vec3, a: ReadonlyVec3, s: number): Vec3 {
  return set(out, at(a, 0) * s, at(a, 1) * s, at(a, 2) * s);
}

/** out = a + b * s */
export function scaleAndAdd(out: Vec3, a: ReadonlyVec3, b: ReadonlyVec3, s: number): Vec3 {
  return set(out, at(a, 0) + at(b, 0) * s, at(a, 1) + at(b, 1) * s, at(a, 2) + at(b, 2) * s);
}

/** out = a + (b - a) * u */
export function lerp(out: Vec3, a: ReadonlyVec3, b: ReadonlyVec3, u: number): Vec3 {
  const ax = at(a, 0);
  const ay = at(a, 1);
  const az = at(a, 2);
  return set(out, ax + (at(b, 0) - ax) * u, ay + (at(b, 1) - ay) * u, az + (at(b, 2) - az) * u);
}

export function dot(a: ReadonlyVec3, b: ReadonlyVec3): number {
  return at(a, 0) * at(b, 0) + at(a, 1) * at(b, 1) + at(a, 2) * at(b, 2);
}

export function cross(out: Vec3, a: ReadonlyVec3, b: ReadonlyVec3): Vec3 {
  const ax = at(a, 0);
  const ay = at(a, 1);
  const az = at(a, 2);
  const bx = at(b, 0);
  const by = at(b, 1);
  const bz = at(b, 2);
  return set(out, ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx);
}

export function length(a: ReadonlyVec3): number {
  return Math.hypot(at(a, 0), at(a, 1), at(a, 2));
}

export function distance(a: ReadonlyVec3, b: ReadonlyVec3): number {
  return Math.hypot(at(a, 0) - at(b, 0), at(a, 1) - at(b, 1), at(a, 2) - at(b, 2));
}

/**
 * out = a / |a|. Failure is a value: a zero (or non-finite) vector leaves `out` as (0, 0, 0) and
 * returns null, so callers decide what a missing direction means.
 */
export function normalize(out: Vec3, a: ReadonlyVec3): Vec3 | null {
  const len = length(a);
  if (!(len > 0 && Number.isFinite(len))) {
    set(out, 0, 0, 0);
    return null;
  }
  return set(out, at(a, 0) / len, at(a, 1) / len, at(a, 2) / len);
}

export function isFiniteVec3(a: ReadonlyVec3): boolean {
  return Number.isFinite(at(a, 0)) && Number.isFinite(at(a, 1)) && Number.isFinite(at(a, 2));
}
