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
import { type BezierPatch, evaluatePatchPointAndNormal, patchExtent } from './bezier-patch.ts';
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

/**
 * Grid lines of one patch: for each t the s values of the vertices on the line t = const (h), and
 * for each s the t values on s = const (v). Built as plain arrays, then sorted into Float64Arrays
 * (native numeric sort). Every vertex is on exactly one h-line, which gives it its index:
 * the line's first index + its position in the line.
 */
interface PatchLines {
  h: Map<number, number[]>;
  v: Map<number, number[]>;
  hSorted: Map<number, Float64Array>;
  vSorted: Map<number, Float64Array>;
  /** h-line t → index of its first vertex in the mesh */
  hBase: Map<number, number>;
}

function addTo(map: Map<number, number[]>, key: number, value: number): void {
  const list = map.get(key);
  if (list) list.push(value);
  else map.set(key, [value]);
}

function sortedUnique(list: number[]): Float64Array {
  const sorted = new Float64Array(list).toSorted();
  let w = 0;
  for (let r = 0; r < sorted.length; r++) if (r === 0 || sorted[r] !== sorted[w - 1]) sorted[w++] = sorted[r]!;
  return sorted.subarray(0, w);
}

/** First index in the sorted list with list[k] >= value. */
function lowerBound(list: Float64Array, value: number): number {
  let a = 0, b = list.length;
  while (a < b) {
    const mid = (a + b) >> 1;
    if (list[mid]! < value) a = mid + 1;
    else b = mid;
  }
  return a;
}

/** Values of a sorted list strictly between lo and hi, in order. */
function between(list: Float64Array | undefined, lo: number, hi: number, out: number[]): void {
  out.length = 0;
  if (!list) return;
  for (let k = lowerBound(list, lo); k < list.length && list[k]! < hi; k++) if (list[k]! > lo) out.push(list[k]!);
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
  const lines: PatchLines[] = patches.map(() => ({ h: new Map(), v: new Map(), hSorted: new Map(), vSorted: new Map(), hBase: new Map() }));
  const L = leaves.data;
  // 1. Every leaf corner on its two lines.
  for (let k = 0; k < leaves.count; k++) {
    const o = k * 5;
    const pl = lines[L[o]!]!;
    const s0 = L[o + 1]!, s1 = L[o + 2]!, t0 = L[o + 3]!, t1 = L[o + 4]!;
    addTo(pl.h, t0, s0); addTo(pl.h, t0, s1); addTo(pl.h, t1, s0); addTo(pl.h, t1, s1);
    if (stitch) {
      addTo(pl.v, s0, t0); addTo(pl.v, s0, t1); addTo(pl.v, s1, t0); addTo(pl.v, s1, t1);
    }
  }
  if (stitch) {
    // 2. Shared borders: each side gets the other's vertices (u → 1 − u when opposite).
    for (const sb of findSharedBorders(patches)) {
      const la = lines[sb.patchA]!, lb = lines[sb.patchB]!;
      const a = borderLine(la, sb.borderA);
      const b = borderLine(lb, sb.borderB);
      const fromA = a.map((u) => (sb.opposite ? 1 - u : u));
      const fromB = b.map((u) => (sb.opposite ? 1 - u : u));
      a.push(...fromB);
      b.push(...fromA);
      // Vertices on an s-border are also on their h-line (that line numbers them).
      if (sb.borderA === 's0' || sb.borderA === 's1') for (const t of fromB) addTo(la.h, t, sb.borderA === 's0' ? 0 : 1);
      if (sb.borderB === 's0' || sb.borderB === 's1') for (const t of fromA) addTo(lb.h, t, sb.borderB === 's0' ? 0 : 1);
    }
  }

  // 3. Sort the lines and number the vertices: h-line by h-line, patch by patch.
  let vertexTotal = 0;
  lines.forEach((pl) => {
    for (const [t, list] of pl.h) {
      const sorted = sortedUnique(list);
      pl.hSorted.set(t, sorted);
      pl.hBase.set(t, vertexTotal);
      vertexTotal += sorted.length;
    }
    for (const [s, list] of pl.v) pl.vSorted.set(s, sortedUnique(list));
  });
  // Fans add one centre vertex per stitched leaf, at most one per leaf.
  const capacity = vertexTotal + (stitch ? leaves.count : 0);
  const positions = new Float32Array(capacity * 3);
  const normals = new Float32Array(capacity * 3);
  const params = new Float32Array(capacity * 2);
  const patchIds = new Uint32Array(capacity);
  const extents = patches.map((p) => patchExtent(p));

  /** Evaluates vertex `index` at (s, t) of patch p (border points from patch-borders.ts). */
  const writeVertex = (index: number, p: number, s: number, t: number): void => {
    const patch = patches[p]!;
    evaluatePatchPointAndNormal(patch, s, t, point, normal, extents[p]!);
    const border = borderOf(s, t);
    if (border === 's0' || border === 's1') borderPoint(patch, border, t, 1 - t, point);
    else if (border) borderPoint(patch, border, s, 1 - s, point);
    const o = index * 3;
    positions[o] = point[0]!; positions[o + 1] = point[1]!; positions[o + 2] = point[2]!;
    normals[o] = normal[0]!; normals[o + 1] = normal[1]!; normals[o + 2] = normal[2]!;
    params[index * 2] = s;
    params[index * 2 + 1] = t;
    patchIds[index] = p;
  };
  lines.forEach((pl, p) => {
    for (const [t, sorted] of pl.hSorted) {
      const base = pl.hBase.get(t)!;
      for (let k = 0; k < sorted.length; k++) writeVertex(base + k, p, sorted[k]!, t);
    }
  });
  let vertexCount = vertexTotal;

  const indexOf = (pl: PatchLines, s: number, t: number): number => pl.hBase.get(t)! + lowerBound(pl.hSorted.get(t)!, s);
  const indices = new GrowableU32(leaves.count * 6);
  const samePosition = (a: number, b: number): boolean =>
    positions[a * 3] === positions[b * 3] && positions[a * 3 + 1] === positions[b * 3 + 1] && positions[a * 3 + 2] === positions[b * 3 + 2];
  const triangle = (a: number, b: number, c: number): void => {
    if (samePosition(a, b) || samePosition(b, c) || samePosition(c, a)) return;
    indices.push(a); indices.push(b); indices.push(c);
  };

  // 4. Triangulate: two triangles, or a centre fan where neighbours put vertices on the edges.
  const bottom: number[] = [], right: number[] = [], top: number[] = [], left: number[] = [];
  const ring: number[] = [];
  for (let k = 0; k < leaves.count; k++) {
    const o = k * 5;
    const p = L[o]!;
    const pl = lines[p]!;
    const s0 = L[o + 1]!, s1 = L[o + 2]!, t0 = L[o + 3]!, t1 = L[o + 4]!;
    const v00 = indexOf(pl, s0, t0), v10 = indexOf(pl, s1, t0), v11 = indexOf(pl, s1, t1), v01 = indexOf(pl, s0, t1);
    if (stitch) {
      between(pl.hSorted.get(t0), s0, s1, bottom);
      between(pl.vSorted.get(s1), t0, t1, right);
      between(pl.hSorted.get(t1), s0, s1, top);
      between(pl.vSorted.get(s0), t0, t1, left);
    }
    if (!stitch || bottom.length + right.length + top.length + left.length === 0) {
      triangle(v00, v10, v11);
      triangle(v00, v11, v01);
      continue;
    }
    // Boundary polygon, counter-clockwise in (s, t): bottom →, right ↑, top ←, left ↓.
    ring.length = 0;
    ring.push(v00);
    for (const s of bottom) ring.push(indexOf(pl, s, t0));
    ring.push(v10);
    for (const t of right) ring.push(indexOf(pl, s1, t));
    ring.push(v11);
    for (let q = top.length - 1; q >= 0; q--) ring.push(indexOf(pl, top[q]!, t1));
    ring.push(v01);
    for (let q = left.length - 1; q >= 0; q--) ring.push(indexOf(pl, s0, left[q]!));
    const centre = vertexCount++;
    writeVertex(centre, p, snapParam((s0 + s1) / 2), snapParam((t0 + t1) / 2));
    for (let q = 0; q < ring.length; q++) triangle(centre, ring[q]!, ring[(q + 1) % ring.length]!);
  }

  return {
    positions: positions.slice(0, vertexCount * 3),
    normals: normals.slice(0, vertexCount * 3),
    params: params.slice(0, vertexCount * 2),
    patchIds: patchIds.slice(0, vertexCount),
    indices: indices.result(),
  };
}
