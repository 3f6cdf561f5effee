/**
 * Patch borders, evaluated so that two patches sharing a border get bit-identical points.
 *
 * Why: a crack-free mesh needs the two sides of a shared border to put their vertices at exactly
 * the same floats, so welding by position joins them. Evaluating the border through the whole
 * patch (s-curves then t-curve) on one side and the other gives points that differ in the last
 * bits. So every vertex on a border is computed here, from the border's own control points only,
 * in one canonical direction (the lexicographically smaller of the two orders of its control
 * points), with the parameter flipped exactly by the caller (1 − u for dyadic u, (N − k)/N on a grid).
 * de Casteljau lerps as a + u(b − a), so a collapsed border (a pole) returns exactly its point, and
 * u = 0 and u = 1 return the end control points themselves.
 */
import type { BezierPatch } from './bezier-patch.ts';

/** The four borders: t0 is t = 0 (runs along s), t1 is t = 1, s0 is s = 0 (runs along t), s1 is s = 1. */
export type PatchBorder = 't0' | 't1' | 's0' | 's1';
export const PATCH_BORDERS: readonly PatchBorder[] = ['t0', 's1', 't1', 's0'];

/** Border curve control points in patch direction (s increasing for t0/t1, t increasing for s0/s1). */
export function borderControlPoints(patch: BezierPatch, border: PatchBorder): Float64Array {
  const { degreeS: m, degreeT: n, points } = patch;
  const alongS = border === 't0' || border === 't1';
  const count = alongS ? m + 1 : n + 1;
  const out = new Float64Array(count * 3);
  for (let k = 0; k < count; k++) {
    const i = alongS ? k : border === 's0' ? 0 : m;
    const j = alongS ? (border === 't0' ? 0 : n) : k;
    const o = (j * (m + 1) + i) * 3;
    out[k * 3] = points[o]!;
    out[k * 3 + 1] = points[o + 1]!;
    out[k * 3 + 2] = points[o + 2]!;
  }
  return out;
}

/** True when the reversed order of the control points is lexicographically smaller. */
function isReversedCanonical(pts: Float64Array): boolean {
  const count = pts.length / 3;
  for (let k = 0; k < count; k++) {
    for (let c = 0; c < 3; c++) {
      const a = pts[k * 3 + c]!;
      const b = pts[(count - 1 - k) * 3 + c]!;
      if (a !== b) return b < a;
    }
  }
  return false;
}

/** Per patch: each border's control points in canonical order, and whether that order is reversed. */
export interface CanonicalBorders {
  points: Record<PatchBorder, Float64Array>;
  reversed: Record<PatchBorder, boolean>;
  /** True when all the border's control points coincide (a pole). */
  collapsed: Record<PatchBorder, boolean>;
}

const cache = new WeakMap<BezierPatch, CanonicalBorders>();

export function canonicalBorders(patch: BezierPatch): CanonicalBorders {
  const hit = cache.get(patch);
  if (hit) return hit;
  const points = {} as Record<PatchBorder, Float64Array>;
  const reversed = {} as Record<PatchBorder, boolean>;
  const collapsed = {} as Record<PatchBorder, boolean>;
  for (const border of PATCH_BORDERS) {
    const pts = borderControlPoints(patch, border);
    const rev = isReversedCanonical(pts);
    const count = pts.length / 3;
    const canon = new Float64Array(pts.length);
    for (let k = 0; k < count; k++) {
      const src = rev ? count - 1 - k : k;
      canon[k * 3] = pts[src * 3]!;
      canon[k * 3 + 1] = pts[src * 3 + 1]!;
      canon[k * 3 + 2] = pts[src * 3 + 2]!;
    }
    let same = true;
    for (let k = 3; k < pts.length && same; k++) same = pts[k] === pts[k % 3];
    points[border] = canon;
    reversed[border] = rev;
    collapsed[border] = same;
  }
  const result = { points, reversed, collapsed };
  cache.set(patch, result);
  return result;
}

const work = new Float64Array(64 * 3);

/**
 * The border point at patch-direction parameter u; `uFlipped` must be the exact value of 1 − u
 * (the caller knows how to compute it without rounding). Writes out[offset..+2] as doubles.
 */
export function borderPoint(
  patch: BezierPatch,
  border: PatchBorder,
  u: number,
  uFlipped: number,
  out: Float64Array | Float32Array,
  offset = 0,
): void {
  const cb = canonicalBorders(patch);
  canonicalCurvePoint(cb.points[border], cb.reversed[border] ? uFlipped : u, out, offset);
}

/**
 * The point at canonical parameter v of a border curve given in canonical order (see
 * canonicalBorders): exact end points at v = 0 and 1, de Casteljau in between.
 */
export function canonicalCurvePoint(pts: Float64Array, v: number, out: Float64Array | Float32Array, offset = 0): void {
  const count = pts.length / 3;
  if (v === 0 || v === 1) {
    const o = v === 0 ? 0 : (count - 1) * 3;
    out[offset] = pts[o]!;
    out[offset + 1] = pts[o + 1]!;
    out[offset + 2] = pts[o + 2]!;
    return;
  }
  for (let k = 0; k < pts.length; k++) work[k] = pts[k]!;
  for (let level = count - 1; level >= 1; level--) {
    for (let k = 0; k < level; k++) {
      const a = k * 3;
      work[a] = work[a]! + v * (work[a + 3]! - work[a]!);
      work[a + 1] = work[a + 1]! + v * (work[a + 4]! - work[a + 1]!);
      work[a + 2] = work[a + 2]! + v * (work[a + 5]! - work[a + 2]!);
    }
  }
  out[offset] = work[0]!;
  out[offset + 1] = work[1]!;
  out[offset + 2] = work[2]!;
}

/**
 * Which border a parameter point (s, t) lies on, if any (s first: corners report s0/s1, which is
 * fine because corners evaluate to the exact corner control point from every border).
 */
export function borderOf(s: number, t: number): PatchBorder | null {
  if (s === 0) return 's0';
  if (s === 1) return 's1';
  if (t === 0) return 't0';
  if (t === 1) return 't1';
  return null;
}

/**
 * Pairs of borders shared by two patches (identical control points, same or opposite direction),
 * found by exact comparison of coordinates, as in the teapot where neighbours index the same
 * vertices. Collapsed borders (poles) are skipped: they have no length to crack along.
 */
export interface SharedBorder {
  patchA: number;
  borderA: PatchBorder;
  patchB: number;
  borderB: PatchBorder;
  /** True when B runs opposite to A (A's u is B's 1 − u). */
  opposite: boolean;
}

export function findSharedBorders(patches: readonly BezierPatch[]): SharedBorder[] {
  const byKey = new Map<string, { patch: number; border: PatchBorder; reversed: boolean }[]>();
  patches.forEach((patch, index) => {
    const cb = canonicalBorders(patch);
    for (const border of PATCH_BORDERS) {
      if (cb.collapsed[border]) continue;
      const key = Array.from(cb.points[border]).join(',');
      const list = byKey.get(key) ?? [];
      list.push({ patch: index, border, reversed: cb.reversed[border] });
      byKey.set(key, list);
    }
  });
  const shared: SharedBorder[] = [];
  for (const list of byKey.values()) {
    for (let a = 0; a < list.length; a++) {
      for (let b = a + 1; b < list.length; b++) {
        const A = list[a]!,
          B = list[b]!;
        shared.push({
          patchA: A.patch,
          borderA: A.border,
          patchB: B.patch,
          borderB: B.border,
          opposite: A.reversed !== B.reversed,
        });
      }
    }
  }
  return shared;
}
