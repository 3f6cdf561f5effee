/**
 * The lecture's min/max mipmap: a pyramid over a height map where each texel of level k holds the
 * minimum and the maximum of its 2×2 children on level k−1. Level 0 is the map itself.
 *
 * Sizes that are not powers of two: level k has ⌈w/2⌉ × ⌈h/2⌉ texels of level k−1's w × h; the last
 * column (row) of an odd level has only one child in that direction. By induction, texel I of
 * level k covers exactly the level-0 texels [I·2^k, min((I+1)·2^k, w₀) − 1] (same in t), so a query
 * can pick any level and read a few texels.
 *
 * The query bounds the BILINEARLY sampled map (height-map.ts), not just the texels under the
 * rectangle: the height at s mixes the texels ⌊u⌋ and ⌊u⌋+1 with u = s·w − ½, so over [s0, s1] the
 * texels [⌊u0⌋, ⌊u1⌋ + 1] (clamped) take part, and any convex combination of them lies within their
 * min and max. So the bound holds for rectangles far smaller than one texel.
 *
 * Holding is not enough: a splitter must also see the bound SHRINK as it splits, or it would split
 * a rectangle near a one-texel spike forever (its filter footprint always holds the spike texel
 * and a zero neighbour, so the texel range stays [0, 1]). So at the bottom of the pyramid (a
 * footprint of ≤ MAX_QUERY_TEXELS texels) the query is exact instead: the
 * interpolant is bilinear on each cell between neighbouring texel centres, and a bilinear function
 * a + b·u + c·v + d·u·v is linear along every axis-parallel line, so on a rectangle it takes its
 * extremes at the corners. Evaluating it at the grid {s0, centres inside, s1} × {t0, centres
 * inside, t1} (≤ (ni + 1)(nj + 1) ≤ 34 points) gives the exact min and max, which tend to the height at a point as
 * the rectangle shrinks. Above that size the texel min/max of the pyramid is used (looser by at most
 * the texels the filter reaches around the rectangle).
 */
import { TessInputError } from '../core/errors.ts';
import { type HeightField, type HeightMap, sampleHeight, sampleHeightAndGradient } from './height-map.ts';

export interface MipLevel {
  readonly width: number;
  readonly height: number;
  readonly min: Float32Array;
  readonly max: Float32Array;
}

export interface MinMaxMipmap {
  readonly map: HeightMap;
  /** levels[0] is the map (min = max = data); the last level is 1×1. */
  readonly levels: readonly MipLevel[];
}

/**
 * The query answer with its provenance, for the figure that draws the pyramid and highlights the
 * texels read: the level chosen and its texel ranges (inclusive), plus the answer.
 */
export interface HeightRangeQuery {
  min: number;
  max: number;
  /** true: the exact range of the bilinear map (level 0, corner evaluation); false: texel min/max of `level` */
  exact: boolean;
  level: number;
  i0: number;
  i1: number;
  j0: number;
  j1: number;
}

export function createHeightRangeQuery(): HeightRangeQuery {
  return { min: 0, max: 0, exact: false, level: 0, i0: 0, i1: 0, j0: 0, j1: 0 };
}

/**
 * At most this many texels are read per query, from the finest level that allows it. A count (not a
 * square) so long thin rectangles, which splitting in s or t alone makes, stay on fine levels.
 */
export const MAX_QUERY_TEXELS = 16;

/** Builds the pyramid: O(texels) time, about 4/3 · 2 floats per texel of memory. */
export function buildMinMaxMipmap(map: HeightMap): MinMaxMipmap {
  const levels: MipLevel[] = [{ width: map.width, height: map.height, min: map.data, max: map.data }];
  // Each level halves both sides (rounding up), so there are at most log2(MAX side) + 1 ≈ 13 levels.
  for (let guard = 0; guard < 32; guard++) {
    const prev = levels[levels.length - 1]!;
    if (prev.width === 1 && prev.height === 1) break;
    const w = Math.ceil(prev.width / 2);
    const h = Math.ceil(prev.height / 2);
    const min = new Float32Array(w * h);
    const max = new Float32Array(w * h);
    for (let j = 0; j < h; j++) {
      const ja = 2 * j;
      const jb = Math.min(ja + 1, prev.height - 1); // odd height: the last row has one child row
      for (let i = 0; i < w; i++) {
        const ia = 2 * i;
        const ib = Math.min(ia + 1, prev.width - 1);
        const a = ja * prev.width,
          b = jb * prev.width;
        min[j * w + i] = Math.min(prev.min[a + ia]!, prev.min[a + ib]!, prev.min[b + ia]!, prev.min[b + ib]!);
        max[j * w + i] = Math.max(prev.max[a + ia]!, prev.max[a + ib]!, prev.max[b + ia]!, prev.max[b + ib]!);
      }
    }
    levels.push({ width: w, height: h, min, max });
  }
  return { map, levels };
}

function clampIndex(k: number, size: number): number {
  return k < 0 ? 0 : k >= size ? size - 1 : k;
}

/** A texel rectangle [i0, i1] × [j0, j1] on a pyramid level. */
interface TexelRange {
  level: number;
  i0: number;
  i1: number;
  j0: number;
  j1: number;
}

/**
 * Coarsens a level-0 texel range until a few texels per axis cover it; a parent covers all of its
 * children, so the range on level k is [i0 >> k, i1 >> k].
 */
function coarsenRange(range: TexelRange, levelCount: number): void {
  range.level = 0;
  while (range.level < levelCount - 1 && (range.i1 - range.i0 + 1) * (range.j1 - range.j0 + 1) > MAX_QUERY_TEXELS) {
    range.level++;
    range.i0 >>= 1;
    range.i1 >>= 1;
    range.j0 >>= 1;
    range.j1 >>= 1;
  }
}

/**
 * The height range of the bilinearly sampled map over [s0, s1] × [t0, t1], with the level and
 * texels it read (see HeightRangeQuery). Conservative: every sampleHeight(map, s, t) with (s, t) in
 * the rectangle lies in [out.min, out.max]. Small rectangles (level 0) get the exact range of the
 * interpolant (out.exact); larger ones the exact min/max of the level-0 texels covered by the
 * texels read. Cost: O(levels) to pick the level, then ≤ 16 texel reads or ≤ 34 bilinear samples;
 * no allocation.
 *
 * The rectangle may reach outside [0, 1]² (the map clamps to its edge there); s0 ≤ s1 and t0 ≤ t1.
 */
export function queryHeightRange(
  mipmap: MinMaxMipmap,
  s0: number,
  s1: number,
  t0: number,
  t1: number,
  out: HeightRangeQuery,
): HeightRangeQuery {
  if (!(s0 <= s1 && t0 <= t1) || !Number.isFinite(s0 + s1 + t0 + t1)) {
    throw new TessInputError(
      `a height range needs finite s0 ≤ s1 and t0 ≤ t1, got s ${String(s0)}..${String(s1)}, t ${String(t0)}..${String(t1)}`,
    );
  }
  const { width: w, height: h } = mipmap.map;
  // Level-0 texels the bilinear filter reaches from the rectangle (header): [⌊u0⌋, ⌊u1⌋ + 1].
  out.i0 = clampIndex(Math.floor(s0 * w - 0.5), w);
  out.i1 = clampIndex(Math.floor(s1 * w - 0.5) + 1, w);
  out.j0 = clampIndex(Math.floor(t0 * h - 0.5), h);
  out.j1 = clampIndex(Math.floor(t1 * h - 0.5) + 1, h);
  const levels = mipmap.levels;
  coarsenRange(out, levels.length);
  const { level, i0, i1, j0, j1 } = out;
  if (level === 0) {
    exactBilinearRange(mipmap.map, s0, s1, t0, t1, i0, i1, j0, j1, out);
    return out;
  }
  const lv = levels[level]!;
  let lo = Infinity;
  let hi = -Infinity;
  for (let j = j0; j <= j1; j++) {
    const row = j * lv.width;
    for (let i = i0; i <= i1; i++) {
      const a = lv.min[row + i]!;
      const b = lv.max[row + i]!;
      if (a < lo) lo = a;
      if (b > hi) hi = b;
    }
  }
  out.min = lo;
  out.max = hi;
  out.exact = false;
  return out;
}

const breaksS = new Float64Array(MAX_QUERY_TEXELS + 2);
const breaksT = new Float64Array(MAX_QUERY_TEXELS + 2);

/** [u0, centres of texels i0..i1 strictly inside (u0, u1), u1] into out; returns the count. */
function breakpoints(u0: number, u1: number, i0: number, i1: number, size: number, out: Float64Array): number {
  let n = 0;
  out[n++] = u0;
  for (let i = i0; i <= i1; i++) {
    const c = (i + 0.5) / size;
    if (c > u0 && c < u1) out[n++] = c;
  }
  if (u1 > u0) out[n++] = u1;
  return n;
}

/** Exact range of the piecewise-bilinear map over the rectangle: its values at the cell-corner grid (header). */
function exactBilinearRange(
  map: HeightMap,
  s0: number,
  s1: number,
  t0: number,
  t1: number,
  i0: number,
  i1: number,
  j0: number,
  j1: number,
  out: HeightRangeQuery,
): void {
  const ns = breakpoints(s0, s1, i0, i1, map.width, breaksS);
  const nt = breakpoints(t0, t1, j0, j1, map.height, breaksT);
  let lo = Infinity;
  let hi = -Infinity;
  for (let b = 0; b < nt; b++) {
    for (let a = 0; a < ns; a++) {
      const h = sampleHeight(map, breaksS[a]!, breaksT[b]!);
      if (h < lo) lo = h;
      if (h > hi) hi = h;
    }
  }
  out.min = lo;
  out.max = hi;
  out.exact = true;
}

const scratchQuery = createHeightRangeQuery();

/** [min, max] of the bilinearly sampled map over the rectangle, written into out[0..1] (see queryHeightRange). */
export function heightRangeOver(
  mipmap: MinMaxMipmap,
  s0: number,
  s1: number,
  t0: number,
  t1: number,
  out: Float64Array,
): Float64Array {
  queryHeightRange(mipmap, s0, s1, t0, t1, scratchQuery);
  out[0] = scratchQuery.min;
  out[1] = scratchQuery.max;
  return out;
}

/** The level-0 texel range [i0, i1] × [j0, j1] covered by a query's texels (for tests and figures). */
export function level0TexelsOf(
  mipmap: MinMaxMipmap,
  q: HeightRangeQuery,
): { i0: number; i1: number; j0: number; j1: number } {
  const { width: w, height: h } = mipmap.map;
  const k = q.level;
  return {
    i0: q.i0 << k,
    i1: Math.min(((q.i1 + 1) << k) - 1, w - 1),
    j0: q.j0 << k,
    j1: Math.min(((q.j1 + 1) << k) - 1, h - 1),
  };
}

// ---------------------------------------------------------------------------------------------
// Slopes.

/**
 * A certified bound on the steepness of a bilinearly sampled height map over a rectangle: the
 * Lipschitz constant in (s, t) that the sampled error estimate (displaced-error.ts) needs.
 *
 * Between four neighbouring texel centres (a cell, texel-centre coordinates u ∈ [i, i+1],
 * v ∈ [j, j+1]) the interpolant is bilinear, and its gradient (height-map.ts) is
 *     ∂h/∂s = width · [(1−fv)·Δs(i, j) + fv·Δs(i, j+1)],   Δs(i, j) = h(i+1, j) − h(i, j),
 * a convex combination of the cell's two s-differences (likewise t), so on the cell
 *     |∇h| ≤ √((width·max|Δs|)² + (height·max|Δt|)²) =: slope(i, j).
 * The map is continuous (and constant across the clamped border band, whose t-derivative is the
 * border cell's), so along any segment inside a rectangle, |h(p) − h(q)| ≤ max slope · |p − q|
 * over the cells the rectangle touches. Those cells' maximum comes from a max pyramid over the
 * slopes (the min/max mipmap's construction, its max half), read on the finest level that covers
 * the rectangle with at most MAX_QUERY_TEXELS cells.
 */

export interface SlopePyramid {
  /** Level 0 holds slope(i, j) of every cell (max(1, w − 1) × max(1, h − 1) of them). */
  readonly pyramid: MinMaxMipmap;
  readonly width: number;
  readonly height: number;
}

/** Rounds a slope up past float32 storage (so the stored value never undercuts the exact one). */
function storedUp(x: number): number {
  const f = Math.fround(x);
  return f >= x ? f : Math.fround(x * (1 + 2 ** -22));
}

/** O(texels) time and about 4/3 · 2 floats per texel. */
export function buildSlopePyramid(map: HeightMap): SlopePyramid {
  const { width: w, height: h, data } = map;
  const cw = Math.max(1, w - 1),
    ch = Math.max(1, h - 1);
  const slopes = new Float32Array(cw * ch);
  const at = (i: number, j: number): number => data[Math.min(j, h - 1) * w + Math.min(i, w - 1)]!;
  for (let j = 0; j < ch; j++) {
    for (let i = 0; i < cw; i++) {
      const ds = w > 1 ? w * Math.max(Math.abs(at(i + 1, j) - at(i, j)), Math.abs(at(i + 1, j + 1) - at(i, j + 1))) : 0;
      const dt = h > 1 ? h * Math.max(Math.abs(at(i, j + 1) - at(i, j)), Math.abs(at(i + 1, j + 1) - at(i + 1, j))) : 0;
      slopes[j * cw + i] = storedUp(Math.hypot(ds, dt));
    }
  }
  return { pyramid: buildMinMaxMipmap({ width: cw, height: ch, data: slopes }), width: w, height: h };
}

/** Index of the cell holding texel-centre coordinate u (clamped to the cells there are). */
function cellIndex(u: number, cells: number): number {
  const i = Math.floor(u);
  return i < 0 ? 0 : i >= cells ? cells - 1 : i;
}

const slopeRange: TexelRange = { level: 0, i0: 0, i1: 0, j0: 0, j1: 0 };

/** An upper bound on |∇h| over [s0, s1] × [t0, t1] (see the header); no allocation. */
export function slopeOver(slopes: SlopePyramid, s0: number, s1: number, t0: number, t1: number): number {
  const { pyramid, width: w, height: h } = slopes;
  const cw = pyramid.map.width,
    ch = pyramid.map.height;
  const range = slopeRange;
  range.i0 = cellIndex(s0 * w - 0.5, cw);
  range.i1 = cellIndex(s1 * w - 0.5, cw);
  range.j0 = cellIndex(t0 * h - 0.5, ch);
  range.j1 = cellIndex(t1 * h - 0.5, ch);
  const levels = pyramid.levels;
  coarsenRange(range, levels.length);
  const { level, i0, i1, j0, j1 } = range;
  const lv = levels[level]!;
  let hi = 0;
  for (let j = j0; j <= j1; j++) {
    for (let i = i0; i <= i1; i++) {
      const v = lv.max[j * lv.width + i]!;
      if (v > hi) hi = v;
    }
  }
  return hi;
}

/**
 * A height map as a HeightField: bilinear heights and gradients, ranges from its min/max mipmap
 * (built once here).
 */
export function heightFieldFromMap(map: HeightMap, name = 'map'): HeightField & { readonly mipmap: MinMaxMipmap } {
  const mipmap = buildMinMaxMipmap(map);
  // Built on first use: only the error estimate asks for slopes.
  let slopes: SlopePyramid | null = null;
  return {
    name,
    mipmap,
    heightAt: (s, t) => sampleHeight(map, s, t),
    heightAndGradientAt: (s, t, out) => sampleHeightAndGradient(map, s, t, out),
    heightRangeOver: (s0, s1, t0, t1, out) => heightRangeOver(mipmap, s0, s1, t0, t1, out),
    slopeOver: (s0, s1, t0, t1) => slopeOver((slopes ??= buildSlopePyramid(map)), s0, s1, t0, t1),
  };
}
