/**
 * A height map: a width × height grid of heights in [0, 1], sampled bilinearly at (s, t) ∈ [0, 1]².
 *
 * Conventions (the same as a GPU texture with LINEAR filtering and CLAMP_TO_EDGE, so a shader that
 * samples the same texels sees the same surface):
 *  - data[j·width + i] is texel (i, j); i runs along s, j along t.
 *  - Texel (i, j) sits at its centre ((i + ½)/width, (j + ½)/height) and covers the square
 *    [i/width, (i+1)/width] × [j/height, (j+1)/height].
 *  - Row j = 0 is t = 0. Image files store their top row first; the loaders flip rows so that an
 *    image looks upright on a patch whose s runs right and t runs up.
 *  - Outside the texel centres the map clamps to the edge texels (constant within half a texel of
 *    the border), so every (s, t) — even outside [0, 1]² — has a height.
 *
 * The bilinear interpolant at u = s·width − ½, v = t·height − ½ (i = ⌊u⌋, fu = u − i, likewise j, fv):
 *     h = (1−fu)(1−fv)·h(i,j) + fu(1−fv)·h(i+1,j) + (1−fu)fv·h(i,j+1) + fu·fv·h(i+1,j+1)
 * is a convex combination of at most 4 texels, which is why a min/max mipmap bounds it.
 * Its gradient, where it exists, is
 *     ∂h/∂s = width  · [(1−fv)(h(i+1,j) − h(i,j)) + fv(h(i+1,j+1) − h(i,j+1))]
 *     ∂h/∂t = height · [(1−fu)(h(i,j+1) − h(i,j)) + fu(h(i+1,j+1) − h(i+1,j))]
 * On the lines through texel centres the interpolant has a kink; there we return the one-sided
 * derivative from the cell above/right (fu = 0, fv = 0), and 0 in the clamped border band.
 */
import { TessInputError, requireIntegerIn } from '../core/errors.ts';

/** Largest width or height of a map. */
export const MAX_HEIGHT_MAP_SIDE = 4096;
/** Largest number of texels (2048²): the map plus its min/max mipmap stay under ~50 MB. */
export const MAX_HEIGHT_MAP_TEXELS = 1 << 22;

export interface HeightMap {
  readonly width: number;
  readonly height: number;
  /** width·height heights in [0, 1], row-major, row 0 at t = 0. */
  readonly data: Float32Array;
}

/**
 * A source of heights, whatever it is made of (a sampled map, a formula): the one interface the
 * displacement code and the adaptive splitter talk to.
 */
export interface HeightField {
  readonly name: string;
  /** h(s, t) in [0, 1]. */
  heightAt(s: number, t: number): number;
  /** Writes (h, ∂h/∂s, ∂h/∂t) at (s, t) into out[0..2] and returns out. */
  heightAndGradientAt(s: number, t: number, out: Float64Array): Float64Array;
  /**
   * A conservative [min, max] of h over the closed rectangle [s0, s1] × [t0, t1], written into
   * out[0..1]: every h(s, t) in the rectangle lies inside it. Returns out.
   */
  heightRangeOver(s0: number, s1: number, t0: number, t1: number, out: Float64Array): Float64Array;
  /**
   * Optional: an upper bound on |∇h| over the closed rectangle (a Lipschitz constant of h there, in
   * (s, t)). A sampled map has one (minmax-mipmap.ts); without it the error estimate falls back on
   * the height range.
   */
  slopeOver?(s0: number, s1: number, t0: number, t1: number): number;
}

/** Throws unless width and height are valid map sizes; returns the texel count. */
export function requireHeightMapSize(width: number, height: number): number {
  requireIntegerIn('height map width', width, 1, MAX_HEIGHT_MAP_SIDE);
  requireIntegerIn('height map height', height, 1, MAX_HEIGHT_MAP_SIDE);
  const texels = width * height;
  if (texels > MAX_HEIGHT_MAP_TEXELS) {
    throw new TessInputError(
      `height map ${width}×${height} has ${texels} texels, more than the ${MAX_HEIGHT_MAP_TEXELS} allowed (2048×2048); scale the image down`,
    );
  }
  return texels;
}

/**
 * A validated height map. `data` (taken as is, not copied) must hold width·height finite values in
 * [0, 1]; without it the map is all zeros.
 */
export function createHeightMap(width: number, height: number, data?: Float32Array): HeightMap {
  const texels = requireHeightMapSize(width, height);
  const values = data ?? new Float32Array(texels);
  if (values.length !== texels) {
    throw new TessInputError(`a ${width}×${height} height map needs ${texels} values, got ${values.length}`);
  }
  for (let k = 0; k < texels; k++) {
    const h = values[k]!;
    // Written as a negated range test so NaN fails too.
    if (!(h >= 0 && h <= 1)) {
      throw new TessInputError(
        `height map texel (${k % width}, ${Math.floor(k / width)}) is ${String(h)}; heights must be finite numbers in [0, 1]`,
      );
    }
  }
  return { width, height, data: values };
}

/** u (in texel-centre units, u = s·size − ½) clamped to [0, size − 1]: clamp-to-edge. */
function clampAxis(u: number, size: number): number {
  return u < 0 ? 0 : u > size - 1 ? size - 1 : u;
}

/** h(s, t), bilinear with clamp-to-edge; s and t must be finite (a hot path: not checked). Allocates nothing. */
export function sampleHeight(map: HeightMap, s: number, t: number): number {
  loadCell(map, s * map.width - 0.5, t * map.height - 0.5);
  const { fu, fv, h00, h10, h01, h11 } = cell;
  return (1 - fv) * ((1 - fu) * h00 + fu * h10) + fv * ((1 - fu) * h01 + fu * h11);
}

/** The four texels around a sample and its fractions within them (one scratch: allocates nothing). */
const cell = { fu: 0, fv: 0, h00: 0, h10: 0, h01: 0, h11: 0 };

/** Fills cell for the sample at texel coordinates (uRaw, vRaw) (texel centres at integers). */
function loadCell(map: HeightMap, uRaw: number, vRaw: number): void {
  const { width: w, height: hgt, data } = map;
  const u = clampAxis(uRaw, w);
  const v = clampAxis(vRaw, hgt);
  const i = Math.min(Math.floor(u), w - 1);
  const j = Math.min(Math.floor(v), hgt - 1);
  cell.fu = u - i;
  cell.fv = v - j;
  // At the last texel fu = 0, so the neighbour index may be clamped without changing the value.
  const i1 = i + 1 < w ? i + 1 : i;
  const j1 = j + 1 < hgt ? j + 1 : j;
  const r0 = j * w;
  const r1 = j1 * w;
  cell.h00 = data[r0 + i]!;
  cell.h10 = data[r0 + i1]!;
  cell.h01 = data[r1 + i]!;
  cell.h11 = data[r1 + i1]!;
}

/**
 * Writes (h, ∂h/∂s, ∂h/∂t) of the bilinear interpolant at (s, t) into out[0..2] (formulas in the
 * header). In the clamped border band the derivative across it is 0. Allocates nothing.
 */
export function sampleHeightAndGradient(map: HeightMap, s: number, t: number, out: Float64Array): Float64Array {
  const { width: w, height: hgt } = map;
  const uRaw = s * w - 0.5;
  const vRaw = t * hgt - 0.5;
  // Strictly inside the centre range the interpolant varies; on the clamped band it is constant.
  const uInside = uRaw >= 0 && uRaw < w - 1;
  const vInside = vRaw >= 0 && vRaw < hgt - 1;
  loadCell(map, uRaw, vRaw);
  const { fu, fv, h00, h10, h01, h11 } = cell;
  out[0] = (1 - fv) * ((1 - fu) * h00 + fu * h10) + fv * ((1 - fu) * h01 + fu * h11);
  out[1] = uInside ? w * ((1 - fv) * (h10 - h00) + fv * (h11 - h01)) : 0;
  out[2] = vInside ? hgt * ((1 - fu) * (h01 - h00) + fu * (h11 - h10)) : 0;
  return out;
}

/** Texel (i, j) of the map (indices clamped to the edge). */
export function texelAt(map: HeightMap, i: number, j: number): number {
  const ci = i < 0 ? 0 : i >= map.width ? map.width - 1 : i;
  const cj = j < 0 ? 0 : j >= map.height ? map.height - 1 : j;
  return map.data[cj * map.width + ci]!;
}

/**
 * A height map sampled at texel centres from any function h(s, t): the way procedural maps become
 * images. Values are clamped to [0, 1]; a non-finite value is an error that names the texel.
 */
export function rasteriseHeights(width: number, height: number, heightAt: (s: number, t: number) => number): HeightMap {
  const texels = requireHeightMapSize(width, height);
  const data = new Float32Array(texels);
  for (let j = 0; j < height; j++) {
    const t = (j + 0.5) / height;
    for (let i = 0; i < width; i++) {
      const h = heightAt((i + 0.5) / width, t);
      if (!Number.isFinite(h)) {
        throw new TessInputError(
          `height function gave ${String(h)} at texel (${i}, ${j}); it must return finite numbers`,
        );
      }
      data[j * width + i] = h < 0 ? 0 : h > 1 ? 1 : h;
    }
  }
  return { width, height, data };
}

/**
 * A height map from RGBA pixels stored top row first (canvas ImageData, or a decoded PNG): height =
 * Rec. 709 luminance (0.2126 R + 0.7152 G + 0.0722 B; the grey value for grey pixels) × alpha, over
 * maxSample² (255 for 8-bit data), with rows flipped so the image's top row is t = 1. The browser
 * (createImageBitmap → ImageData) and the CLI (pngjs) share this rule. Checks the size first.
 */
export function heightMapFromRgba(rgba: ArrayLike<number>, width: number, height: number, maxSample = 255): HeightMap {
  const texels = requireHeightMapSize(width, height);
  if (rgba.length !== texels * 4) {
    throw new TessInputError(`a ${width}×${height} RGBA image has ${texels * 4} samples, got ${rgba.length}`);
  }
  if (!(maxSample > 0 && Number.isFinite(maxSample)))
    throw new TessInputError(`maxSample must be > 0, got ${String(maxSample)}`);
  const heights = new Float32Array(texels);
  const scale = 1 / (maxSample * maxSample);
  for (let row = 0; row < height; row++) {
    const j = height - 1 - row;
    for (let i = 0; i < width; i++) {
      const k = (row * width + i) * 4;
      const h = (0.2126 * rgba[k]! + 0.7152 * rgba[k + 1]! + 0.0722 * rgba[k + 2]!) * rgba[k + 3]! * scale;
      // NaN and out-of-range samples fall to the validation in createHeightMap; rounding above 1 is clamped.
      heights[j * width + i] = h > 1 && h < 1 + 1e-6 ? 1 : h;
    }
  }
  return createHeightMap(width, height, heights);
}
