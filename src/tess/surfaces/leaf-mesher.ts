/**
 * Leaf rectangles → one crack-free Mesh. Shared by adaptive and mixed tessellation.
 *
 * A leaf is a rectangle [s0,s1]×[t0,t1] of one patch that was accepted as flat enough. Leaves of
 * different sizes meet in T-junctions; triangulating each leaf from its own four corners leaves gaps
 * there (cracks). The design here is "stitching" (docs/architecture.md, "Crack-free output"):
 *  1. Every leaf corner is registered on the grid lines it lies on (the line t = t0, the line
 *     s = s0, …): its h-line numbers it, its v-line is where a neighbour's edge looks for it.
 *  2. Across patches, the corners on a shared border (found by identical control points,
 *     patch-borders.ts) are copied onto the neighbour's border line, with u → 1 − u if it runs the
 *     other way.
 *  3. A leaf whose edges carry no foreign vertices becomes the two triangles the tests judged
 *     (diagonal (s0,t0)-(s1,t1)). A leaf with vertices on its edges is cut into ears through its
 *     boundary polygon: V − 2 triangles and no new vertex, each cut where the surface bulges
 *     least at the new diagonal's midpoint, so no vertex of a neighbour is left hanging. Under a
 *     certified bound it is fanned from its centre (a surface point) instead, the one other form
 *     the bound's proof covers.
 *  4. Border vertices are evaluated from the border's control points in canonical order
 *     (patch-borders.ts), so both sides produce identical floats and welding by position joins them.
 * All parameters are snapped to multiples of 2^-44 (see snapParam), so 1 − u is exact and the same
 * point reached from two leaves is the same float. With stitch = false step 3 always makes two
 * triangles: the cracks the lessons show.
 * Triangles whose corners coincide in space (at a pole) are dropped.
 *
 * Dicing (mixed mode): with dice = K > 1 every leaf is a K × K grid of cells. Only the leaf's
 * boundary points (K + 1 per edge) go on the lines; its inner grid vertices are private, and only
 * its boundary cells can receive a neighbour's vertices (a point strictly inside the leaf cannot
 * belong to another leaf). With K = 1 a leaf is one cell, the adaptive case. Mixed mode itself dices
 * with the faster subpatch-dicer.ts; the tests hold its output to this general path's.
 */
import { type BezierPatch, evaluatePatch, evaluatePatchPointAndNormal, patchExtent } from '../patches/bezier-patch.ts';
import type { Mesh } from '../core/mesh.ts';
import { type PatchBorder, borderOf, borderPoint, findSharedBorders } from '../patches/patch-borders.ts';

const SNAP = 2 ** 44;
/** Rounds a parameter to a multiple of 2^-44 (exact for dyadic splits; makes 1 − u exact). */
export function snapParam(u: number): number {
  return Math.round(u * SNAP) / SNAP;
}

/** The a-th of K dicing parameters of [lo, hi]: the ends exact, the inner ones snapped. */
export function diceParam(lo: number, hi: number, a: number, K: number): number {
  return a === 0 ? lo : a === K ? hi : snapParam(lo + ((hi - lo) * a) / K);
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
 * A grid line of one patch: the line t = key (an h-line, values are s) or s = key (a v-line, values
 * are t). Values are collected, then sorted in place. Every vertex is on exactly one h-line, which
 * numbers it: its index is the line's base + its position in the line.
 */
interface Line {
  values: number[];
  base: number;
}

interface PatchLines {
  h: Map<number, Line>;
  v: Map<number, Line>;
}

/** The line for key, created on first use (float keys: looked up per leaf once, not per cell). */
function lineOf(map: Map<number, Line>, key: number): Line {
  let line = map.get(key);
  if (!line) {
    line = { values: [], base: 0 };
    map.set(key, line);
  }
  return line;
}

/** Sorts a line's values in place and drops repeats (insertion sort for the many short lines). */
function sortUnique(list: number[]): void {
  const n = list.length;
  if (n < 48) {
    for (let i = 1; i < n; i++) {
      const v = list[i]!;
      let j = i - 1;
      while (j >= 0 && list[j]! > v) {
        list[j + 1] = list[j]!;
        j--;
      }
      list[j + 1] = v;
    }
  } else {
    // A typed array sorts numerically without a comparator call per pair.
    const sorted = Float64Array.from(list).toSorted();
    for (let k = 0; k < n; k++) list[k] = sorted[k]!;
  }
  let w = 0;
  for (let r = 0; r < n; r++) if (r === 0 || list[r] !== list[w - 1]) list[w++] = list[r]!;
  list.length = w;
}

/** First index in the sorted list with list[k] >= value. */
function lowerBound(list: readonly number[], value: number): number {
  let a = 0,
    b = list.length;
  while (a < b) {
    const mid = (a + b) >> 1;
    if (list[mid]! < value) a = mid + 1;
    else b = mid;
  }
  return a;
}

/** Writes [first, end) of the sorted values strictly between lo and hi into range; returns the count. */
function betweenRange(list: readonly number[], lo: number, hi: number, range: Int32Array): number {
  let first = lowerBound(list, lo);
  if (first < list.length && list[first] === lo) first++;
  let end = first;
  while (end < list.length && list[end]! < hi) end++;
  range[0] = first;
  range[1] = end;
  return end - first;
}

function borderLine(lines: PatchLines, border: PatchBorder): Line {
  return border === 't0'
    ? lineOf(lines.h, 0)
    : border === 't1'
      ? lineOf(lines.h, 1)
      : border === 's0'
        ? lineOf(lines.v, 0)
        : lineOf(lines.v, 1);
}

const point = new Float64Array(3);
const normal = new Float64Array(3);

/**
 * How a cell with neighbours' vertices on its edges is triangulated: 'centre-fan' adds a surface
 * point at its centre (V triangles for V boundary vertices; the certified bound covers it);
 * 'ears' clips ears of the boundary polygon, V − 2 triangles and no new vertex.
 */
export type StitchStyle = 'centre-fan' | 'ears';

const cellParams = new Float64Array(2);

/**
 * The boundary polygon of one stitched cell: vertex ids with their (s, t) scaled to the unit
 * cell (so a point on a side has exactly 0 or 1 there). Reused for every cell.
 */
export class CellRing {
  ids = new Uint32Array(64);
  s = new Float64Array(64);
  t = new Float64Array(64);
  n = 0;
  private s0 = 0;
  private ds = 1;
  private t0 = 0;
  private dt = 1;

  start(s0: number, s1: number, t0: number, t1: number): void {
    this.n = 0;
    this.s0 = s0;
    this.ds = s1 - s0;
    this.t0 = t0;
    this.dt = t1 - t0;
  }

  add(id: number, s: number, t: number): void {
    if (this.n === this.ids.length) {
      const grow = <T extends Uint32Array | Float64Array>(a: T, b: T): T => (b.set(a), b);
      this.ids = grow(this.ids, new Uint32Array(this.n * 2));
      this.s = grow(this.s, new Float64Array(this.n * 2));
      this.t = grow(this.t, new Float64Array(this.n * 2));
    }
    this.ids[this.n] = id;
    this.s[this.n] = (s - this.s0) / this.ds;
    this.t[this.n++] = (t - this.t0) / this.dt;
  }

  /** The patch parameters of unit-cell point (u, v) into out. */
  paramsAt(u: number, v: number, out: Float64Array): void {
    out[0] = this.s0 + u * this.ds;
    out[1] = this.t0 + v * this.dt;
  }

  /**
   * Triangulates the polygon (convex, counter-clockwise, collinear points allowed) by clipping,
   * each time, the strictly convex vertex whose new diagonal costs least. Flat vertices are never
   * clipped and no diagonal runs along a side, so no triangle is flat in (s, t). Leaves n = 0, or
   * the vertices still unclipped if no ear was allowed (the caller fans them from the centre).
   */
  clipEars(triangle: (a: number, b: number, c: number) => void, diagonalCost: (a: number, b: number) => number): void {
    const { ids, s, t } = this;
    let n = this.n;
    while (n > 3) {
      let best = -1,
        bestCost = Infinity;
      for (let i = 0; i < n; i++) {
        const a = i === 0 ? n - 1 : i - 1,
          b = i === n - 1 ? 0 : i + 1;
        const turn = (s[i]! - s[a]!) * (t[b]! - t[i]!) - (t[i]! - t[a]!) * (s[b]! - s[i]!);
        if (turn <= 0 || this.alongOneSide(a, b)) continue;
        const cost = diagonalCost(a, b);
        if (cost < bestCost) {
          bestCost = cost;
          best = i;
        }
      }
      if (best < 0) break;
      const a = best === 0 ? n - 1 : best - 1,
        b = best === n - 1 ? 0 : best + 1;
      triangle(ids[a]!, ids[best]!, ids[b]!);
      ids.copyWithin(best, best + 1, n);
      s.copyWithin(best, best + 1, n);
      t.copyWithin(best, best + 1, n);
      n--;
    }
    if (n === 3) {
      triangle(ids[0]!, ids[1]!, ids[2]!);
      n = 0;
    }
    this.n = n;
  }

  /** Whether vertices a and b lie on one side of the cell (a diagonal between them is flat). */
  private alongOneSide(a: number, b: number): boolean {
    const sa = this.s[a]!,
      ta = this.t[a]!;
    return (sa === this.s[b]! && (sa === 0 || sa === 1)) || (ta === this.t[b]! && (ta === 0 || ta === 1));
  }
}

/** Builds the mesh of the leaves, each diced into dice × dice cells (see the module comment). */
export function meshLeaves(
  patches: readonly BezierPatch[],
  leaves: LeafList,
  stitch: boolean,
  dice = 1,
  stitchStyle: StitchStyle = 'centre-fan',
): Mesh {
  const K = dice;
  const lines: PatchLines[] = patches.map(() => ({ h: new Map(), v: new Map() }));
  const L = leaves.data;
  const sa = new Float64Array(K + 1);
  const tb = new Float64Array(K + 1);
  const diceInto = (out: Float64Array, lo: number, hi: number): void => {
    for (let a = 0; a <= K; a++) out[a] = diceParam(lo, hi, a, K);
  };
  // Per leaf, its lines: h-lines of rows b = 0..K (t0 … t1), then the v-lines of s0 and s1.
  const perLeaf = K + 3;
  const leafLines: Line[] = []; // filled in order: leaf k at k·perLeaf

  // 1. Every leaf's boundary points on their lines (each point on its h-line; on v-lines where
  //    stitching needs them).
  for (let k = 0; k < leaves.count; k++) {
    const o = k * 5;
    const pl = lines[L[o]!]!;
    const s0 = L[o + 1]!,
      s1 = L[o + 2]!,
      t0 = L[o + 3]!,
      t1 = L[o + 4]!;
    diceInto(sa, s0, s1);
    diceInto(tb, t0, t1);
    const base = k * perLeaf;
    for (let b = 0; b <= K; b++) leafLines[base + b] = lineOf(pl.h, tb[b]!);
    const left = (leafLines[base + K + 1] = lineOf(pl.v, s0));
    const right = (leafLines[base + K + 2] = lineOf(pl.v, s1));
    const bottom = leafLines[base]!.values,
      top = leafLines[base + K]!.values;
    for (let a = 0; a <= K; a++) {
      bottom.push(sa[a]!);
      top.push(sa[a]!);
    }
    for (let b = 1; b < K; b++) leafLines[base + b]!.values.push(s0, s1);
    if (stitch) {
      for (let b = 0; b <= K; b++) {
        left.values.push(tb[b]!);
        right.values.push(tb[b]!);
      }
      // Inner points of the bottom and top edges need no v-line: a leaf whose left or right edge
      // lay on the same s with such a point strictly inside it would overlap this leaf.
    }
  }
  if (stitch) {
    // 2. Shared borders: each side gets the other's vertices (u → 1 − u when opposite).
    for (const sb of findSharedBorders(patches)) {
      const la = lines[sb.patchA]!,
        lb = lines[sb.patchB]!;
      const a = borderLine(la, sb.borderA).values;
      const b = borderLine(lb, sb.borderB).values;
      const fromA = a.map((u) => (sb.opposite ? 1 - u : u));
      const fromB = b.map((u) => (sb.opposite ? 1 - u : u));
      a.push(...fromB);
      b.push(...fromA);
      // Vertices on an s-border are also on their h-line (that line numbers them).
      if (sb.borderA === 's0' || sb.borderA === 's1')
        for (const t of fromB) lineOf(la.h, t).values.push(sb.borderA === 's0' ? 0 : 1);
      if (sb.borderB === 's0' || sb.borderB === 's1')
        for (const t of fromA) lineOf(lb.h, t).values.push(sb.borderB === 's0' ? 0 : 1);
    }
  }

  // 3. Sort the lines and number their vertices: h-line by h-line, patch by patch.
  let lineVertices = 0;
  for (const pl of lines) {
    for (const line of pl.h.values()) {
      sortUnique(line.values);
      line.base = lineVertices;
      lineVertices += line.values.length;
    }
    for (const line of pl.v.values()) sortUnique(line.values);
  }
  // Private inner grid vertices per leaf, and at most one fan centre per stitched boundary cell.
  const capacity = lineVertices + leaves.count * ((K - 1) * (K - 1) + (stitch ? Math.max(1, 4 * K - 4) : 0));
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
    positions[o] = point[0]!;
    positions[o + 1] = point[1]!;
    positions[o + 2] = point[2]!;
    normals[o] = normal[0]!;
    normals[o + 1] = normal[1]!;
    normals[o + 2] = normal[2]!;
    params[index * 2] = s;
    params[index * 2 + 1] = t;
    patchIds[index] = p;
  };
  lines.forEach((pl, p) => {
    for (const [t, line] of pl.h) {
      const values = line.values;
      for (let k = 0; k < values.length; k++) writeVertex(line.base + k, p, values[k]!, t);
    }
  });
  let vertexCount = lineVertices;

  const indexOn = (line: Line, value: number): number => line.base + lowerBound(line.values, value);
  const indices = new GrowableU32(leaves.count * 6 * K * K);
  const samePosition = (a: number, b: number): boolean =>
    positions[a * 3] === positions[b * 3] &&
    positions[a * 3 + 1] === positions[b * 3 + 1] &&
    positions[a * 3 + 2] === positions[b * 3 + 2];
  const triangle = (a: number, b: number, c: number): void => {
    if (samePosition(a, b) || samePosition(b, c) || samePosition(c, a)) return;
    indices.push(a);
    indices.push(b);
    indices.push(c);
  };

  // 4. Triangulate each cell: two triangles, or a centre fan where neighbours put vertices on the
  //    cell's outer edges.
  const rb = new Int32Array(2),
    rr = new Int32Array(2),
    rt = new Int32Array(2),
    rl = new Int32Array(2);
  const ring = new CellRing();
  // Ears are chosen by how far the surface lies from each candidate diagonal's midpoint.
  let cellPatch = patches[0]!;
  const diagonalDeviation = (a: number, b: number): number => {
    ring.paramsAt((ring.s[a]! + ring.s[b]!) / 2, (ring.t[a]! + ring.t[b]!) / 2, cellParams);
    evaluatePatch(cellPatch, cellParams[0]!, cellParams[1]!, point);
    const ia = ring.ids[a]! * 3,
      ib = ring.ids[b]! * 3;
    let d2 = 0;
    for (let c = 0; c < 3; c++) d2 += (point[c]! - (positions[ia + c]! + positions[ib + c]!) / 2) ** 2;
    return d2;
  };
  const grid = new Uint32Array((K + 1) * (K + 1));
  for (let k = 0; k < leaves.count; k++) {
    const o = k * 5;
    const p = L[o]!;
    const pl = lines[p]!;
    const s0 = L[o + 1]!,
      s1 = L[o + 2]!,
      t0 = L[o + 3]!,
      t1 = L[o + 4]!;
    diceInto(sa, s0, s1);
    diceInto(tb, t0, t1);
    const base = k * perLeaf;
    const hBottom = leafLines[base]!,
      hTop = leafLines[base + K]!;
    const vLeft = leafLines[base + K + 1]!,
      vRight = leafLines[base + K + 2]!;
    // Vertex ids of the leaf's (K+1)² grid: boundary from the lines, inner ones new.
    for (let b = 0; b <= K; b++) {
      const row = leafLines[base + b]!;
      for (let a = 0; a <= K; a++) {
        let id: number;
        if (a === 0 || a === K || b === 0 || b === K) id = indexOn(row, sa[a]!);
        else {
          id = vertexCount++;
          writeVertex(id, p, sa[a]!, tb[b]!);
        }
        grid[b * (K + 1) + a] = id;
      }
    }
    for (let b = 0; b < K; b++) {
      for (let a = 0; a < K; a++) {
        const cs0 = sa[a]!,
          cs1 = sa[a + 1]!,
          ct0 = tb[b]!,
          ct1 = tb[b + 1]!;
        const v00 = grid[b * (K + 1) + a]!,
          v10 = grid[b * (K + 1) + a + 1]!;
        const v01 = grid[(b + 1) * (K + 1) + a]!,
          v11 = grid[(b + 1) * (K + 1) + a + 1]!;
        let extras = 0;
        rb[0] = rb[1] = rr[0] = rr[1] = rt[0] = rt[1] = rl[0] = rl[1] = 0;
        if (stitch) {
          if (b === 0) extras += betweenRange(hBottom.values, cs0, cs1, rb);
          if (a === K - 1) extras += betweenRange(vRight.values, ct0, ct1, rr);
          if (b === K - 1) extras += betweenRange(hTop.values, cs0, cs1, rt);
          if (a === 0) extras += betweenRange(vLeft.values, ct0, ct1, rl);
        }
        if (extras === 0) {
          triangle(v00, v10, v11);
          triangle(v00, v11, v01);
          continue;
        }
        // Boundary polygon, counter-clockwise in (s, t): bottom →, right ↑, top ←, left ↓.
        // (Extras on the left and right edges are numbered by their own h-lines.)
        ring.start(cs0, cs1, ct0, ct1);
        ring.add(v00, cs0, ct0);
        for (let q = rb[0]!; q < rb[1]!; q++) ring.add(hBottom.base + q, hBottom.values[q]!, ct0);
        ring.add(v10, cs1, ct0);
        for (let q = rr[0]!; q < rr[1]!; q++)
          ring.add(indexOn(pl.h.get(vRight.values[q]!)!, cs1), cs1, vRight.values[q]!);
        ring.add(v11, cs1, ct1);
        for (let q = rt[1]! - 1; q >= rt[0]!; q--) ring.add(hTop.base + q, hTop.values[q]!, ct1);
        ring.add(v01, cs0, ct1);
        for (let q = rl[1]! - 1; q >= rl[0]!; q--)
          ring.add(indexOn(pl.h.get(vLeft.values[q]!)!, cs0), cs0, vLeft.values[q]!);
        if (stitchStyle === 'ears') {
          cellPatch = patches[p]!;
          ring.clipEars(triangle, diagonalDeviation);
          if (ring.n === 0) continue;
        }
        const centre = vertexCount++;
        writeVertex(centre, p, snapParam((cs0 + cs1) / 2), snapParam((ct0 + ct1) / 2));
        const { ids, n } = ring;
        for (let q = 0; q < n; q++) triangle(centre, ids[q]!, ids[(q + 1) % n]!);
      }
    }
  }

  return {
    positions: positions.slice(0, vertexCount * 3),
    normals: normals.slice(0, vertexCount * 3),
    params: params.slice(0, vertexCount * 2),
    patchIds: patchIds.slice(0, vertexCount),
    indices: indices.result(),
  };
}
