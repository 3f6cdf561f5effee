/**
 * Leaf rectangles → one crack-free Mesh. Shared by adaptive and mixed tessellation.
 *
 * A leaf is a rectangle [s0,s1]×[t0,t1] of one patch that was accepted as flat enough. Leaves of
 * different sizes meet in T-junctions; triangulating each leaf from its own four corners leaves gaps
 * there (cracks). The design here is "stitching" (see GUIDE.md, crack-free designs):
 *  1. Every leaf corner is registered on the two grid lines it lies on (t = t0 line, s = s0 line, …).
 *  2. Across patches, the corners on a shared border (found by identical control points,
 *     patch-borders.ts) are copied onto the neighbour's border line, with u → 1 − u if it runs the
 *     other way.
 *  3. A leaf whose edges carry no foreign vertices becomes the two triangles the tests judged
 *     (diagonal (s0,t0)-(s1,t1)). A leaf with vertices on its edges becomes a fan from its centre
 *     (a surface point) over its boundary polygon, so no vertex of a neighbour is left hanging.
 *  4. Border vertices are evaluated from the border's control points in canonical order
 *     (patch-borders.ts), so both sides produce identical floats and welding by position joins them.
 * All parameters are snapped to multiples of 2^-44 (see snapParam), so 1 − u is exact and the same
 * point reached from two leaves is the same float. With stitch = false step 3 always makes two
 * triangles: the cracks the lessons show.
 * Triangles whose corners coincide in space (at a pole) are dropped.
 */
import { type BezierPatch, evaluatePatch, patchExtent, patchNormal } from './bezier-patch.ts';
import type { Mesh } from './mesh.ts';
import { type PatchBorder, borderOf, borderPoint, findSharedBorders } from './patch-borders.ts';

const SNAP = 2 ** 44;
/** Rounds a parameter to a multiple of 2^-44 (exact for dyadic splits; makes 1 − u exact). */
export function snapParam(u: number): number {
  return Math.round(u * SNAP) / SNAP;
}

/** Leaf rectangles of all patches: 5 numbers each (patchIndex, s0, s1, t0, t1). */
export class LeafList {
  data = new Float64Array(5 * 256);
  count = 0;

  push(patchIndex: number, s0: number, s1: number, t0: number, t1: number): void {
    if ((this.count + 1) * 5 > this.data.length) {
      const grown = new Float64Array(this.data.length * 2);
      grown.set(this.data);
      this.data = grown;
    }
    const o = this.count * 5;
    this.data[o] = patchIndex;
    this.data[o + 1] = s0;
    this.data[o + 2] = s1;
    this.data[o + 3] = t0;
    this.data[o + 4] = t1;
    this.count++;
  }
}

class GrowableF32 {
  data: Float32Array;
  length = 0;
  constructor(capacity: number) {
    this.data = new Float32Array(Math.max(capacity, 16));
  }
  ensure(extra: number): void {
    if (this.length + extra <= this.data.length) return;
    let size = this.data.length * 2;
    while (size < this.length + extra) size *= 2;
    const grown = new Float32Array(size);
    grown.set(this.data.subarray(0, this.length));
    this.data = grown;
  }
  result(): Float32Array {
    return this.data.slice(0, this.length);
  }
}

class GrowableU32 {
  data: Uint32Array;
  length = 0;
  constructor(capacity: number) {
    this.data = new Uint32Array(Math.max(capacity, 16));
  }
  push(v: number): void {
    if (this.length === this.data.length) {
      const grown = new Uint32Array(this.data.length * 2);
      grown.set(this.data);
      this.data = grown;
    }
    this.data[this.length++] = v;
  }
  result(): Uint32Array {
    return this.data.slice(0, this.length);
  }
}

/** Grid lines of one patch: for each t value the s values of vertices on it, and vice versa. */
interface PatchLines {
  /** t → s values on the line t = const */
  h: Map<number, number[]>;
  /** s → t values on the line s = const */
  v: Map<number, number[]>;
}

function addTo(map: Map<number, number[]>, key: number, value: number): void {
  const list = map.get(key);
  if (list) list.push(value);
  else map.set(key, [value]);
}

function sortUnique(list: number[]): number[] {
  list.sort((a, b) => a - b);
  let w = 0;
  for (let r = 0; r < list.length; r++) if (r === 0 || list[r] !== list[w - 1]) list[w++] = list[r]!;
  list.length = w;
  return list;
}

/** Values of a sorted list strictly between lo and hi, in order (binary search for lo). */
function between(list: number[] | undefined, lo: number, hi: number, out: number[]): void {
  out.length = 0;
  if (!list) return;
  let a = 0, b = list.length;
  while (a < b) {
    const mid = (a + b) >> 1;
    if (list[mid]! <= lo) a = mid + 1;
    else b = mid;
  }
  for (let k = a; k < list.length && list[k]! < hi; k++) out.push(list[k]!);
}

function borderLine(lines: PatchLines, border: PatchBorder): number[] {
  const [map, key] = border === 't0' ? [lines.h, 0] : border === 't1' ? [lines.h, 1] : border === 's0' ? [lines.v, 0] : [lines.v, 1];
  let list = map.get(key);
  if (!list) {
    list = [];
    map.set(key, list);
  }
  return list;
}

const point = new Float64Array(3);
const normal = new Float64Array(3);

/** Builds the mesh of the leaves (see the module comment). */
export function meshLeaves(patches: readonly BezierPatch[], leaves: LeafList, stitch: boolean): Mesh {
  const lines: PatchLines[] = patches.map(() => ({ h: new Map(), v: new Map() }));
  const L = leaves.data;
  if (stitch) {
    for (let k = 0; k < leaves.count; k++) {
      const o = k * 5;
      const pl = lines[L[o]!]!;
      const s0 = L[o + 1]!, s1 = L[o + 2]!, t0 = L[o + 3]!, t1 = L[o + 4]!;
      addTo(pl.h, t0, s0); addTo(pl.h, t0, s1); addTo(pl.h, t1, s0); addTo(pl.h, t1, s1);
      addTo(pl.v, s0, t0); addTo(pl.v, s0, t1); addTo(pl.v, s1, t0); addTo(pl.v, s1, t1);
    }
    // Shared borders: each side gets the other's vertices (u → 1 − u when opposite).
    for (const sb of findSharedBorders(patches)) {
      const a = borderLine(lines[sb.patchA]!, sb.borderA);
      const b = borderLine(lines[sb.patchB]!, sb.borderB);
      const fromA = a.map((u) => (sb.opposite ? 1 - u : u));
      const fromB = b.map((u) => (sb.opposite ? 1 - u : u));
      a.push(...fromB);
      b.push(...fromA);
    }
    for (const pl of lines) {
      for (const list of pl.h.values()) sortUnique(list);
      for (const list of pl.v.values()) sortUnique(list);
    }
  }

  const positions = new GrowableF32(leaves.count * 12);
  const normals = new GrowableF32(leaves.count * 12);
  const params = new GrowableF32(leaves.count * 8);
  const patchIds = new GrowableU32(leaves.count * 4);
  const indices = new GrowableU32(leaves.count * 6);
  const extents = patches.map((p) => patchExtent(p));
  // Vertex cache per patch: s → (t → index).
  const caches: Map<number, Map<number, number>>[] = patches.map(() => new Map());

  const vertexAt = (p: number, s: number, t: number): number => {
    const cache = caches[p]!;
    let row = cache.get(s);
    if (!row) {
      row = new Map();
      cache.set(s, row);
    }
    const hit = row.get(t);
    if (hit !== undefined) return hit;
    const patch = patches[p]!;
    const border = borderOf(s, t);
    if (border === 's0' || border === 's1') borderPoint(patch, border, t, 1 - t, point);
    else if (border) borderPoint(patch, border, s, 1 - s, point);
    else evaluatePatch(patch, s, t, point);
    patchNormal(patch, s, t, normal, extents[p]);
    const index = patchIds.length;
    positions.ensure(3);
    normals.ensure(3);
    params.ensure(2);
    const po = positions.length;
    positions.data[po] = point[0]!; positions.data[po + 1] = point[1]!; positions.data[po + 2] = point[2]!;
    normals.data[po] = normal[0]!; normals.data[po + 1] = normal[1]!; normals.data[po + 2] = normal[2]!;
    positions.length += 3;
    normals.length += 3;
    params.data[params.length] = s;
    params.data[params.length + 1] = t;
    params.length += 2;
    patchIds.push(p);
    row.set(t, index);
    return index;
  };

  const samePosition = (a: number, b: number): boolean => {
    const P = positions.data;
    return P[a * 3] === P[b * 3] && P[a * 3 + 1] === P[b * 3 + 1] && P[a * 3 + 2] === P[b * 3 + 2];
  };
  const triangle = (a: number, b: number, c: number): void => {
    if (samePosition(a, b) || samePosition(b, c) || samePosition(c, a)) return;
    indices.push(a); indices.push(b); indices.push(c);
  };

  const bottom: number[] = [], right: number[] = [], top: number[] = [], left: number[] = [];
  const ring: number[] = [];
  for (let k = 0; k < leaves.count; k++) {
    const o = k * 5;
    const p = L[o]!;
    const s0 = L[o + 1]!, s1 = L[o + 2]!, t0 = L[o + 3]!, t1 = L[o + 4]!;
    const v00 = vertexAt(p, s0, t0), v10 = vertexAt(p, s1, t0), v11 = vertexAt(p, s1, t1), v01 = vertexAt(p, s0, t1);
    if (stitch) {
      const pl = lines[p]!;
      between(pl.h.get(t0), s0, s1, bottom);
      between(pl.v.get(s1), t0, t1, right);
      between(pl.h.get(t1), s0, s1, top);
      between(pl.v.get(s0), t0, t1, left);
    }
    if (!stitch || bottom.length + right.length + top.length + left.length === 0) {
      triangle(v00, v10, v11);
      triangle(v00, v11, v01);
      continue;
    }
    // Boundary polygon, counter-clockwise in (s, t): bottom →, right ↑, top ←, left ↓.
    ring.length = 0;
    ring.push(v00);
    for (const s of bottom) ring.push(vertexAt(p, s, t0));
    ring.push(v10);
    for (const t of right) ring.push(vertexAt(p, s1, t));
    ring.push(v11);
    for (let q = top.length - 1; q >= 0; q--) ring.push(vertexAt(p, top[q]!, t1));
    ring.push(v01);
    for (let q = left.length - 1; q >= 0; q--) ring.push(vertexAt(p, s0, left[q]!));
    const centre = vertexAt(p, snapParam((s0 + s1) / 2), snapParam((t0 + t1) / 2));
    for (let q = 0; q < ring.length; q++) triangle(centre, ring[q]!, ring[(q + 1) % ring.length]!);
  }

  return {
    positions: positions.result(),
    normals: normals.result(),
    params: params.result(),
    patchIds: patchIds.result(),
    indices: indices.result(),
  };
}
