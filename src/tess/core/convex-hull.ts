/**
 * Convex hull of a point set in 3D (the control net of a patch): an incremental hull, O(n²), which
 * is plenty for nets of 16..256 points. Geometry support for the convex hull property, not the
 * subject: kept short and tested ("every surface point lies inside the hull").
 *
 * The hull is returned two ways:
 *  - `triangles`: vertex index triples, counter-clockwise seen from outside (for drawing);
 *  - `planes`: half-spaces n·p ≤ d (n unit) whose intersection is the hull (for inside tests).
 * Degenerate nets are handled: coplanar points give a flat polygon (drawn both sides; planes are the
 * polygon's edges plus the plane from both sides), collinear or coincident points a segment or a
 * point (planes bound it from all sides).
 */
import { TessInputError } from './errors.ts';

export type HullKind = 'solid' | 'flat' | 'segment' | 'point';

export interface ConvexHull {
  kind: HullKind;
  /** 3 indices into the input points per triangle, CCW seen from outside. */
  triangles: Uint32Array;
  /** 4 numbers per plane: nx, ny, nz, d with |n| = 1; inside ⇔ n·p ≤ d for every plane. */
  planes: Float64Array;
}

interface Face {
  a: number;
  b: number;
  c: number;
  nx: number;
  ny: number;
  nz: number;
  d: number;
}

/** The convex hull of `points` (3 numbers per point, at least one point). */
export function convexHull(points: ArrayLike<number>): ConvexHull {
  const count = Math.floor(points.length / 3);
  if (count < 1 || points.length % 3 !== 0) {
    throw new TessInputError(
      `convex hull needs 3 numbers per point and at least one point, got ${points.length} numbers`,
    );
  }
  const P = (k: number, c: number): number => points[k * 3 + c]!;
  let scale = 0;
  for (let k = 0; k < count; k++) scale = Math.max(scale, Math.abs(P(k, 0)), Math.abs(P(k, 1)), Math.abs(P(k, 2)));
  const eps = 1e-9 * Math.max(scale, 1e-300);

  // Initial simplex: extreme point, farthest from it, farthest from that line, farthest from that plane.
  let i0 = 0;
  for (let k = 1; k < count; k++) if (P(k, 0) < P(i0, 0)) i0 = k;
  const dist2 = (a: number, b: number): number =>
    (P(a, 0) - P(b, 0)) ** 2 + (P(a, 1) - P(b, 1)) ** 2 + (P(a, 2) - P(b, 2)) ** 2;
  let i1 = i0;
  for (let k = 0; k < count; k++) if (dist2(k, i0) > dist2(i1, i0)) i1 = k;
  if (Math.sqrt(dist2(i1, i0)) <= eps) return pointHull(P, i0, eps);

  const ux = P(i1, 0) - P(i0, 0),
    uy = P(i1, 1) - P(i0, 1),
    uz = P(i1, 2) - P(i0, 2);
  const lineDist = (k: number): number => {
    const vx = P(k, 0) - P(i0, 0),
      vy = P(k, 1) - P(i0, 1),
      vz = P(k, 2) - P(i0, 2);
    return Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx) / Math.hypot(ux, uy, uz);
  };
  let i2 = i0;
  for (let k = 0; k < count; k++) if (lineDist(k) > lineDist(i2)) i2 = k;
  if (lineDist(i2) <= eps) return segmentHull(P, count, i0, i1, eps);

  const base = makeFace(P, i0, i1, i2);
  let i3 = i0;
  for (let k = 0; k < count; k++) if (Math.abs(signedDist(base, P, k)) > Math.abs(signedDist(base, P, i3))) i3 = k;
  if (Math.abs(signedDist(base, P, i3)) <= eps) return flatHull(P, count, base, eps);

  // Orient the simplex so each face's normal points away from the fourth vertex.
  const faces: Face[] = [];
  const addFace = (a: number, b: number, c: number, opposite: number): void => {
    let f = makeFace(P, a, b, c);
    if (signedDist(f, P, opposite) > 0) f = makeFace(P, a, c, b);
    faces.push(f);
  };
  addFace(i0, i1, i2, i3);
  addFace(i0, i1, i3, i2);
  addFace(i0, i2, i3, i1);
  addFace(i1, i2, i3, i0);

  for (let k = 0; k < count; k++) {
    if (k === i0 || k === i1 || k === i2 || k === i3) continue;
    const visible = faces.map((f) => signedDist(f, P, k) > eps);
    if (!visible.includes(true)) continue;
    // Horizon: directed edges of visible faces whose reverse belongs to no visible face.
    const visibleEdges = new Set<string>();
    faces.forEach((f, fi) => {
      if (!visible[fi]) return;
      visibleEdges.add(`${f.a},${f.b}`).add(`${f.b},${f.c}`).add(`${f.c},${f.a}`);
    });
    const kept: Face[] = [];
    const horizon: [number, number][] = [];
    faces.forEach((f, fi) => {
      if (!visible[fi]) {
        kept.push(f);
        return;
      }
      for (const [a, b] of [
        [f.a, f.b],
        [f.b, f.c],
        [f.c, f.a],
      ] as const) {
        if (!visibleEdges.has(`${b},${a}`)) horizon.push([a, b]);
      }
    });
    faces.length = 0;
    faces.push(...kept);
    for (const [a, b] of horizon) faces.push(makeFace(P, a, b, k));
  }

  const triangles = new Uint32Array(faces.length * 3);
  const planes = new Float64Array(faces.length * 4);
  faces.forEach((f, fi) => {
    triangles.set([f.a, f.b, f.c], fi * 3);
    planes.set([f.nx, f.ny, f.nz, f.d], fi * 4);
  });
  return { kind: 'solid', triangles, planes };
}

/**
 * True when p lies in the hull, allowing `tolerance` (world units) outside every plane; the
 * default is relative to the coordinates' size, for float round-off.
 */
export function isInsideHull(hull: ConvexHull, x: number, y: number, z: number, tolerance?: number): boolean {
  const tol = tolerance ?? 1e-9 * Math.max(1, Math.abs(x), Math.abs(y), Math.abs(z));
  const pl = hull.planes;
  for (let k = 0; k < pl.length; k += 4) {
    if (pl[k]! * x + pl[k + 1]! * y + pl[k + 2]! * z > pl[k + 3]! + tol) return false;
  }
  return true;
}

/**
 * The volume the hull encloses (0 unless it is a solid): the sum of the tetrahedra from the
 * origin to each outward face (divergence theorem). The hull lesson uses it as "the room" a
 * patch has inside its hull, before and after a split.
 */
export function hullVolume(hull: ConvexHull, points: ArrayLike<number>): number {
  if (hull.kind !== 'solid') return 0;
  const t = hull.triangles;
  let sixTimes = 0;
  for (let k = 0; k < t.length; k += 3) {
    const a = t[k]! * 3,
      b = t[k + 1]! * 3,
      c = t[k + 2]! * 3;
    const ax = points[a]!,
      ay = points[a + 1]!,
      az = points[a + 2]!;
    const bx = points[b]!,
      by = points[b + 1]!,
      bz = points[b + 2]!;
    const cx = points[c]!,
      cy = points[c + 1]!,
      cz = points[c + 2]!;
    sixTimes += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
  }
  return Math.abs(sixTimes) / 6;
}

function makeFace(P: (k: number, c: number) => number, a: number, b: number, c: number): Face {
  const ex = P(b, 0) - P(a, 0),
    ey = P(b, 1) - P(a, 1),
    ez = P(b, 2) - P(a, 2);
  const fx = P(c, 0) - P(a, 0),
    fy = P(c, 1) - P(a, 1),
    fz = P(c, 2) - P(a, 2);
  let nx = ey * fz - ez * fy,
    ny = ez * fx - ex * fz,
    nz = ex * fy - ey * fx;
  const len = Math.hypot(nx, ny, nz) || 1;
  nx /= len;
  ny /= len;
  nz /= len;
  return { a, b, c, nx, ny, nz, d: nx * P(a, 0) + ny * P(a, 1) + nz * P(a, 2) };
}

function signedDist(f: Face, P: (k: number, c: number) => number, k: number): number {
  return f.nx * P(k, 0) + f.ny * P(k, 1) + f.nz * P(k, 2) - f.d;
}

/** Planes n·p ≤ d and −n·p ≤ −d + slack (both sides of a plane through p with normal n). */
function slab(nx: number, ny: number, nz: number, px: number, py: number, pz: number, slack: number): number[] {
  const d = nx * px + ny * py + nz * pz;
  return [nx, ny, nz, d + slack, -nx, -ny, -nz, -d + slack];
}

function pointHull(P: (k: number, c: number) => number, i0: number, eps: number): ConvexHull {
  const x = P(i0, 0),
    y = P(i0, 1),
    z = P(i0, 2);
  return {
    kind: 'point',
    triangles: new Uint32Array(0),
    planes: Float64Array.from([
      ...slab(1, 0, 0, x, y, z, eps),
      ...slab(0, 1, 0, x, y, z, eps),
      ...slab(0, 0, 1, x, y, z, eps),
    ]),
  };
}

function segmentHull(
  P: (k: number, c: number) => number,
  count: number,
  i0: number,
  i1: number,
  eps: number,
): ConvexHull {
  // Direction u; two normals v, w perpendicular to it; the segment's extent along u.
  let ux = P(i1, 0) - P(i0, 0),
    uy = P(i1, 1) - P(i0, 1),
    uz = P(i1, 2) - P(i0, 2);
  const ul = Math.hypot(ux, uy, uz);
  ux /= ul;
  uy /= ul;
  uz /= ul;
  const ax = Math.abs(ux) < 0.9 ? 1 : 0,
    ay = ax === 1 ? 0 : 1;
  // v = u × a with a = (ax, ay, 0), an axis not parallel to u.
  let vx = -uz * ay,
    vy = uz * ax,
    vz = ux * ay - uy * ax;
  const vl = Math.hypot(vx, vy, vz);
  vx /= vl;
  vy /= vl;
  vz /= vl;
  const wx = uy * vz - uz * vy,
    wy = uz * vx - ux * vz,
    wz = ux * vy - uy * vx;
  let lo = 0,
    hi = 0,
    ilo = i0,
    ihi = i0;
  for (let k = 0; k < count; k++) {
    const a = (P(k, 0) - P(i0, 0)) * ux + (P(k, 1) - P(i0, 1)) * uy + (P(k, 2) - P(i0, 2)) * uz;
    if (a < lo) {
      lo = a;
      ilo = k;
    }
    if (a > hi) {
      hi = a;
      ihi = k;
    }
  }
  const x = P(i0, 0),
    y = P(i0, 1),
    z = P(i0, 2);
  return {
    kind: 'segment',
    triangles: new Uint32Array(0),
    planes: Float64Array.from([
      ...slab(vx, vy, vz, x, y, z, eps),
      ...slab(wx, wy, wz, x, y, z, eps),
      ux,
      uy,
      uz,
      ux * P(ihi, 0) + uy * P(ihi, 1) + uz * P(ihi, 2) + eps,
      -ux,
      -uy,
      -uz,
      -(ux * P(ilo, 0) + uy * P(ilo, 1) + uz * P(ilo, 2)) + eps,
    ]),
  };
}

/** Coplanar points: 2D hull (monotone chain) in the plane, drawn both sides. */
function flatHull(P: (k: number, c: number) => number, count: number, base: Face, eps: number): ConvexHull {
  const { nx, ny, nz } = base;
  // In-plane axes e1, e2.
  let e1x = P(base.b, 0) - P(base.a, 0),
    e1y = P(base.b, 1) - P(base.a, 1),
    e1z = P(base.b, 2) - P(base.a, 2);
  const l1 = Math.hypot(e1x, e1y, e1z);
  e1x /= l1;
  e1y /= l1;
  e1z /= l1;
  const e2x = ny * e1z - nz * e1y,
    e2y = nz * e1x - nx * e1z,
    e2z = nx * e1y - ny * e1x;
  const uv = Array.from({ length: count }, (_, k) => {
    const x = P(k, 0),
      y = P(k, 1),
      z = P(k, 2);
    return { k, u: x * e1x + y * e1y + z * e1z, v: x * e2x + y * e2y + z * e2z };
  });
  uv.sort((p, q) => p.u - q.u || p.v - q.v);
  const cross = (o: (typeof uv)[0], a: (typeof uv)[0], b: (typeof uv)[0]): number =>
    (a.u - o.u) * (b.v - o.v) - (a.v - o.v) * (b.u - o.u);
  const lower: typeof uv = [];
  for (const p of uv) {
    while (lower.length >= 2 && cross(lower[lower.length - 2]!, lower[lower.length - 1]!, p) <= eps * eps) lower.pop();
    lower.push(p);
  }
  const upper: typeof uv = [];
  for (let q = uv.length - 1; q >= 0; q--) {
    const p = uv[q]!;
    while (upper.length >= 2 && cross(upper[upper.length - 2]!, upper[upper.length - 1]!, p) <= eps * eps) upper.pop();
    upper.push(p);
  }
  const ring = [...lower.slice(0, -1), ...upper.slice(0, -1)]; // CCW around +n
  const tris: number[] = [];
  for (let q = 1; q + 1 < ring.length; q++) {
    const a = ring[0]!.k,
      b = ring[q]!.k,
      c = ring[q + 1]!.k;
    tris.push(a, b, c, a, c, b);
  }
  const planes: number[] = [...slab(nx, ny, nz, P(base.a, 0), P(base.a, 1), P(base.a, 2), eps)];
  for (let q = 0; q < ring.length; q++) {
    const a = ring[q]!,
      b = ring[(q + 1) % ring.length]!;
    // Outward in-plane normal of edge a→b (ring is CCW around n): (b − a) × n.
    const dx = P(b.k, 0) - P(a.k, 0),
      dy = P(b.k, 1) - P(a.k, 1),
      dz = P(b.k, 2) - P(a.k, 2);
    let ox = dy * nz - dz * ny,
      oy = dz * nx - dx * nz,
      oz = dx * ny - dy * nx;
    const ol = Math.hypot(ox, oy, oz) || 1;
    ox /= ol;
    oy /= ol;
    oz /= ol;
    planes.push(ox, oy, oz, ox * P(a.k, 0) + oy * P(a.k, 1) + oz * P(a.k, 2));
  }
  return { kind: 'flat', triangles: Uint32Array.from(tris), planes: Float64Array.from(planes) };
}
