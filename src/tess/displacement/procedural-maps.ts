/**
 * Procedural height fields and the maps rasterised from them.
 *
 * Each field is a formula with an analytic gradient and a conservative range over any (s, t)
 * rectangle (so the mipmap-driven splitter works on formulas as well as on images). Each also has a
 * raster form (`proceduralHeightMap`), which is what the PNGs in public/heightmaps are made from.
 *
 *   spike   one narrow peak, 1/256 wide, at a non-dyadic spot: the lecture's "localized area of high
 *           displacement" that a midpoint test misses
 *   spikes  seven such peaks of different heights, sparse over the square (for benchmarks)
 *   bumps   four round bumps of different sizes and heights that do not overlap
 *   ridges  parallel smooth ridges at 30°
 *   noise   seeded value noise, 4 octaves (deterministic: same seed, same heights)
 *   text    the word TESS embossed with bevelled edges (a 5×7 bitmap font, blurred)
 *   waves   ½ + ½·sin(2π·2s)·sin(2π·3t), smooth everywhere (for normal tests and lighting)
 *
 * The CLI names a field as `procedural:NAME`, and noise takes a seed: `procedural:noise:7`.
 *
 * The shared bump profile is f(r) = (1 − r²/R²)² for r < R, else 0: C¹, compact, decreasing in r,
 * so over a rectangle it lies between f(farthest distance) and f(nearest distance), exactly.
 */
import { TessInputError } from '../core/errors.ts';
import {
  type HeightField,
  type HeightMap,
  createHeightMap,
  rasteriseHeights,
  requireHeightMapSize,
} from './height-map.ts';
import { heightFieldFromMap } from './minmax-mipmap.ts';

/** The spike's centre: the middle of texel (150, 95) of a 256² map, far from every k/64. */
export const SPIKE_CENTER_S = 150.5 / 256;
export const SPIKE_CENTER_T = 95.5 / 256;
/** The spike's radius (its support is a disc of this radius; at the centre h = 1). */
export const SPIKE_RADIUS = 1 / 256;

export const PROCEDURAL_HEIGHT_NAMES = ['spike', 'spikes', 'bumps', 'ridges', 'noise', 'text', 'waves'] as const;
export type ProceduralHeightName = (typeof PROCEDURAL_HEIGHT_NAMES)[number];

export const PROCEDURAL_HEIGHT_DESCRIPTIONS: Readonly<Record<ProceduralHeightName, string>> = {
  spike: 'one narrow peak (1/256 wide) at a non-dyadic spot, which a midpoint test misses',
  spikes: 'seven narrow peaks of different heights, sparse',
  bumps: 'four round bumps of different sizes and heights',
  ridges: 'parallel smooth ridges at 30°',
  noise: 'seeded value noise, 4 octaves',
  text: 'the word TESS, embossed',
  waves: 'smooth waves ½ + ½·sin(4πs)·sin(6πt)',
};

export interface ProceduralOptions {
  /** Seed of the noise field (an integer); other fields ignore it. Default 1. */
  seed?: number;
}

// ---------------------------------------------------------------------------------------------
// Bumps with the compact profile f(r) = (1 − r²/R²)².

interface Bump {
  cs: number;
  ct: number;
  radius: number;
  peak: number;
}

/** Non-overlapping (centre distance ≥ sum of radii), so at most one bump is non-zero anywhere. */
const BUMPS: readonly Bump[] = [
  { cs: 0.25, ct: 0.25, radius: 0.18, peak: 1 },
  { cs: 0.7, ct: 0.3, radius: 0.15, peak: 0.8 },
  { cs: 0.35, ct: 0.72, radius: 0.2, peak: 0.9 },
  { cs: 0.75, ct: 0.75, radius: 0.12, peak: 0.6 },
];

const SPIKE: readonly Bump[] = [{ cs: SPIKE_CENTER_S, ct: SPIKE_CENTER_T, radius: SPIKE_RADIUS, peak: 1 }];

/** Texel centres (i, j) and heights of a 256² map: on one axis at least, no multiple of 4 texels lies within one texel (so no point k/64 is on a spike). */
const SPIKE_TEXELS: ReadonlyArray<readonly [number, number, number]> = [
  [150, 95, 1],
  [37, 201, 0.8],
  [213, 30, 0.6],
  [91, 157, 0.9],
  [198, 222, 0.7],
  [62, 45, 0.5],
  [121, 118, 1],
];
const SPIKES: readonly Bump[] = SPIKE_TEXELS.map(([i, j, peak]) => ({
  cs: (i + 0.5) / 256,
  ct: (j + 0.5) / 256,
  radius: SPIKE_RADIUS,
  peak,
}));

function bumpProfile(r2: number, radius: number): number {
  const q = r2 / (radius * radius);
  return q < 1 ? (1 - q) * (1 - q) : 0;
}

/** Squared distances from (cs, ct) to the nearest and farthest points of the rectangle. */
function nearFar2(cs: number, ct: number, s0: number, s1: number, t0: number, t1: number, out: Float64Array): void {
  const ds = cs < s0 ? s0 - cs : cs > s1 ? cs - s1 : 0;
  const dt = ct < t0 ? t0 - ct : ct > t1 ? ct - t1 : 0;
  const fs = Math.max(Math.abs(cs - s0), Math.abs(cs - s1));
  const ft = Math.max(Math.abs(ct - t0), Math.abs(ct - t1));
  out[0] = ds * ds + dt * dt;
  out[1] = fs * fs + ft * ft;
}

const nf = new Float64Array(2);

function bumpsField(name: string, bumps: readonly Bump[]): HeightField {
  return {
    name,
    heightAt(s, t) {
      let h = 0;
      for (const b of bumps) h += b.peak * bumpProfile((s - b.cs) ** 2 + (t - b.ct) ** 2, b.radius);
      return h;
    },
    heightAndGradientAt(s, t, out) {
      // ∂/∂s (1 − q)² = −2(1 − q)·∂q/∂s with q = ((s−cs)² + (t−ct)²)/R², ∂q/∂s = 2(s − cs)/R².
      let h = 0,
        hs = 0,
        ht = 0;
      for (const b of bumps) {
        const ds = s - b.cs,
          dt = t - b.ct;
        const r2 = b.radius * b.radius;
        const q = (ds * ds + dt * dt) / r2;
        if (q >= 1) continue;
        const k = (-4 * b.peak * (1 - q)) / r2;
        h += b.peak * (1 - q) * (1 - q);
        hs += k * ds;
        ht += k * dt;
      }
      out[0] = h;
      out[1] = hs;
      out[2] = ht;
      return out;
    },
    heightRangeOver(s0, s1, t0, t1, out) {
      // Pointwise h = Σ peak·f_i ≥ Σ peak·f_i(far); the bumps are disjoint, so h ≤ max_i peak·f_i(near).
      let lo = 0,
        hi = 0;
      for (const b of bumps) {
        nearFar2(b.cs, b.ct, s0, s1, t0, t1, nf);
        lo += b.peak * bumpProfile(nf[1]!, b.radius);
        hi = Math.max(hi, b.peak * bumpProfile(nf[0]!, b.radius));
      }
      out[0] = lo;
      out[1] = Math.max(lo, hi);
      return out;
    },
  };
}

// ---------------------------------------------------------------------------------------------
// Ridges: h = ½ − ½·cos(2π·k·w), w = s·cos θ + t·sin θ.

const RIDGE_COUNT = 6;
const RIDGE_COS = Math.cos(Math.PI / 6);
const RIDGE_SIN = Math.sin(Math.PI / 6);

/** Range of ½ − ½cos(2πx) over [x0, x1]: the ends, plus a crest (x ∈ ℤ+½) or trough (x ∈ ℤ) inside. */
function raisedCosineRange(x0: number, x1: number, out: Float64Array): Float64Array {
  const g0 = 0.5 - 0.5 * Math.cos(2 * Math.PI * x0);
  const g1 = 0.5 - 0.5 * Math.cos(2 * Math.PI * x1);
  out[0] = Math.ceil(x0) <= x1 ? 0 : Math.min(g0, g1);
  out[1] = Math.ceil(x0 - 0.5) <= x1 - 0.5 ? 1 : Math.max(g0, g1);
  return out;
}

const ridgesField: HeightField = {
  name: 'ridges',
  heightAt: (s, t) => 0.5 - 0.5 * Math.cos(2 * Math.PI * RIDGE_COUNT * (s * RIDGE_COS + t * RIDGE_SIN)),
  heightAndGradientAt(s, t, out) {
    const phase = 2 * Math.PI * RIDGE_COUNT * (s * RIDGE_COS + t * RIDGE_SIN);
    const slope = Math.PI * RIDGE_COUNT * Math.sin(phase); // d/dw of ½ − ½cos(2πkw)
    out[0] = 0.5 - 0.5 * Math.cos(phase);
    out[1] = slope * RIDGE_COS;
    out[2] = slope * RIDGE_SIN;
    return out;
  },
  heightRangeOver(s0, s1, t0, t1, out) {
    // w is linear with positive coefficients, so over the rectangle it spans [w(s0,t0), w(s1,t1)].
    return raisedCosineRange(
      RIDGE_COUNT * (s0 * RIDGE_COS + t0 * RIDGE_SIN),
      RIDGE_COUNT * (s1 * RIDGE_COS + t1 * RIDGE_SIN),
      out,
    );
  },
};

// ---------------------------------------------------------------------------------------------
// Waves: h = ½ + ½·sin(2π·a·s)·sin(2π·b·t).

const WAVE_A = 2;
const WAVE_B = 3;

/** Range of sin(x) over [x0, x1], written into out[0..1]. */
function sineRange(x0: number, x1: number, out: Float64Array): Float64Array {
  const a = Math.sin(x0),
    b = Math.sin(x1);
  const twoPi = 2 * Math.PI;
  // A maximum at π/2 + 2πm lies inside iff ⌈(x0 − π/2)/2π⌉ ≤ (x1 − π/2)/2π; minima at −π/2 + 2πm.
  out[1] = Math.ceil((x0 - Math.PI / 2) / twoPi) <= (x1 - Math.PI / 2) / twoPi ? 1 : Math.max(a, b);
  out[0] = Math.ceil((x0 + Math.PI / 2) / twoPi) <= (x1 + Math.PI / 2) / twoPi ? -1 : Math.min(a, b);
  return out;
}

const rs = new Float64Array(2);
const rt = new Float64Array(2);

const wavesField: HeightField = {
  name: 'waves',
  heightAt: (s, t) => 0.5 + 0.5 * Math.sin(2 * Math.PI * WAVE_A * s) * Math.sin(2 * Math.PI * WAVE_B * t),
  heightAndGradientAt(s, t, out) {
    const ws = 2 * Math.PI * WAVE_A,
      wt = 2 * Math.PI * WAVE_B;
    const ss = Math.sin(ws * s),
      cs = Math.cos(ws * s),
      st = Math.sin(wt * t),
      ct = Math.cos(wt * t);
    out[0] = 0.5 + 0.5 * ss * st;
    out[1] = 0.5 * ws * cs * st;
    out[2] = 0.5 * wt * ss * ct;
    return out;
  },
  heightRangeOver(s0, s1, t0, t1, out) {
    sineRange(2 * Math.PI * WAVE_A * s0, 2 * Math.PI * WAVE_A * s1, rs);
    sineRange(2 * Math.PI * WAVE_B * t0, 2 * Math.PI * WAVE_B * t1, rt);
    // The product of two intervals spans the min/max of its four corner products.
    const p1 = rs[0]! * rt[0]!,
      p2 = rs[0]! * rt[1]!,
      p3 = rs[1]! * rt[0]!,
      p4 = rs[1]! * rt[1]!;
    out[0] = 0.5 + 0.5 * Math.min(p1, p2, p3, p4);
    out[1] = 0.5 + 0.5 * Math.max(p1, p2, p3, p4);
    return out;
  },
};

// ---------------------------------------------------------------------------------------------
// Value noise: lattice values in [0, 1] from an integer hash, blended with the quintic fade
// φ(x) = 6x⁵ − 15x⁴ + 10x³ (C², φ' = 30x²(1 − x)²). Octave o has a 4·2^o lattice and weight 2^−o,
// normalised so the weights sum to 1; so h ∈ [0, 1].

const NOISE_OCTAVES = 4;
const NOISE_BASE_CELLS = 4;
const NOISE_WEIGHT_SUM = 2 - 2 ** (1 - NOISE_OCTAVES);
/** Beyond this many lattice points per axis, an octave's range over a rectangle is taken as [0, 1]. */
const NOISE_RANGE_SCAN = 6;

/** A lattice value in [0, 1]: a 32-bit integer hash (murmur3-style finaliser) of seed, octave, i, j. */
function latticeValue(seed: number, octave: number, i: number, j: number): number {
  let h = Math.imul(seed ^ 0x9e3779b9, 0x85ebca6b) ^ Math.imul(octave + 1, 0xc2b2ae35);
  h = Math.imul(h ^ Math.imul(i, 0x27d4eb2f), 0x165667b1);
  h = Math.imul(h ^ Math.imul(j, 0x2f5a3c1d) ^ (h >>> 15), 0x85ebca6b);
  h ^= h >>> 13;
  h = Math.imul(h, 0xc2b2ae35);
  h ^= h >>> 16;
  return (h >>> 0) / 4294967295;
}

function fade(x: number): number {
  return x * x * x * (x * (x * 6 - 15) + 10);
}

function fadeSlope(x: number): number {
  return 30 * x * x * (1 - x) * (1 - x);
}

function noiseField(seed: number): HeightField {
  /** Octave o's weighted term at (s, t); with `out`, also adds its gradient into out[1..2]. */
  const octave = (o: number, s: number, t: number, out: Float64Array | null): number => {
    const cells = NOISE_BASE_CELLS << o;
    const weight = 2 ** -o / NOISE_WEIGHT_SUM;
    const x = s * cells,
      y = t * cells;
    const i = Math.floor(x),
      j = Math.floor(y);
    const fx = x - i,
      fy = y - j;
    const v00 = latticeValue(seed, o, i, j),
      v10 = latticeValue(seed, o, i + 1, j);
    const v01 = latticeValue(seed, o, i, j + 1),
      v11 = latticeValue(seed, o, i + 1, j + 1);
    const u = fade(fx),
      v = fade(fy);
    if (out) {
      out[1] = out[1]! + weight * cells * fadeSlope(fx) * ((1 - v) * (v10 - v00) + v * (v11 - v01));
      out[2] = out[2]! + weight * cells * fadeSlope(fy) * ((1 - u) * (v01 - v00) + u * (v11 - v10));
    }
    return weight * ((1 - v) * ((1 - u) * v00 + u * v10) + v * ((1 - u) * v01 + u * v11));
  };
  return {
    name: 'noise',
    heightAt(s, t) {
      let h = 0;
      for (let o = 0; o < NOISE_OCTAVES; o++) h += octave(o, s, t, null);
      return h;
    },
    heightAndGradientAt(s, t, out) {
      out[1] = 0;
      out[2] = 0;
      let h = 0;
      for (let o = 0; o < NOISE_OCTAVES; o++) h += octave(o, s, t, out);
      out[0] = h;
      return out;
    },
    heightRangeOver(s0, s1, t0, t1, out) {
      // Two bounds per octave, intersected:
      //  - hull: fade weights are in [0, 1], so the octave is a convex combination of the lattice
      //    values at the corners of the cells the rectangle touches (lattice points ⌊x0⌋ … ⌊x1⌋ + 1);
      //  - Lipschitz: |∂/∂s| ≤ weight·cells·max φ' (= 15/8) since lattice values differ by ≤ 1, so
      //    within the rectangle the octave is within L·(half width + half height) of its centre value.
      // The hull is tight for large rectangles; the Lipschitz bound makes the range shrink to a point
      // value as a rectangle shrinks, so a splitter driven by it terminates.
      const sc = 0.5 * (s0 + s1),
        tc = 0.5 * (t0 + t1);
      const reach = 0.5 * (s1 - s0) + 0.5 * (t1 - t0);
      let lo = 0,
        hi = 0;
      for (let o = 0; o < NOISE_OCTAVES; o++) {
        const cells = NOISE_BASE_CELLS << o;
        const weight = 2 ** -o / NOISE_WEIGHT_SUM;
        const centre = octave(o, sc, tc, null);
        const lip = weight * cells * 1.875 * reach;
        let olo = 0,
          ohi = weight;
        const i0 = Math.floor(s0 * cells),
          i1 = Math.floor(s1 * cells) + 1;
        const j0 = Math.floor(t0 * cells),
          j1 = Math.floor(t1 * cells) + 1;
        if (i1 - i0 <= NOISE_RANGE_SCAN && j1 - j0 <= NOISE_RANGE_SCAN) {
          let vlo = 1,
            vhi = 0;
          for (let j = j0; j <= j1; j++) {
            for (let i = i0; i <= i1; i++) {
              const v = latticeValue(seed, o, i, j);
              vlo = Math.min(vlo, v);
              vhi = Math.max(vhi, v);
            }
          }
          olo = weight * vlo;
          ohi = weight * vhi;
        }
        lo += Math.max(olo, centre - lip);
        hi += Math.min(ohi, centre + lip);
      }
      out[0] = Math.max(0, lo);
      out[1] = Math.min(1, hi);
      return out;
    },
  };
}

// ---------------------------------------------------------------------------------------------
// Embossed text: a 5×7 bitmap font, rasterised at TEXT_PIXEL texels per font pixel into a square
// map, then box-blurred twice (≈ a tent of 2·TEXT_BEVEL + 1 texels) so the letters get sloped edges.

/** Rows top to bottom, '#' = ink. Enough letters for TESS, LAB and a few more. */
const FONT_5X7: Readonly<Record<string, readonly string[]>> = {
  T: ['#####', '..#..', '..#..', '..#..', '..#..', '..#..', '..#..'],
  E: ['#####', '#....', '#....', '####.', '#....', '#....', '#####'],
  S: ['.####', '#....', '#....', '.###.', '....#', '....#', '####.'],
  L: ['#....', '#....', '#....', '#....', '#....', '#....', '#####'],
  A: ['.###.', '#...#', '#...#', '#####', '#...#', '#...#', '#...#'],
  B: ['####.', '#...#', '#...#', '####.', '#...#', '#...#', '####.'],
  ' ': ['.....', '.....', '.....', '.....', '.....', '.....', '.....'],
};

export const EMBOSSED_TEXT = 'TESS';
const TEXT_MAP_SIZE = 256;
const TEXT_BEVEL = 2;

/** Binary raster of `text` (letters of FONT_5X7) centred in a size×size map, row 0 at t = 0. */
function textInk(text: string, size: number): Float32Array {
  const glyphs = [...text].map((c) => {
    const g = FONT_5X7[c];
    if (!g)
      throw new TessInputError(
        `embossed text can use only the letters "${Object.keys(FONT_5X7).join('')}", got "${c}"`,
      );
    return g;
  });
  const cols = glyphs.length * 6 - 1; // 5 columns per glyph, 1 between glyphs
  const pixel = Math.max(1, Math.floor((size * 0.84) / cols));
  const x0 = Math.floor((size - cols * pixel) / 2);
  const y0 = Math.floor((size - 7 * pixel) / 2);
  const ink = new Float32Array(size * size);
  glyphs.forEach((g, k) => {
    for (let row = 0; row < 7; row++) {
      for (let col = 0; col < 5; col++) {
        if (g[row]![col] !== '#') continue;
        for (let dy = 0; dy < pixel; dy++) {
          // Font rows run top to bottom; map rows run up in t.
          const y = size - 1 - (y0 + row * pixel + dy);
          for (let dx = 0; dx < pixel; dx++) ink[y * size + x0 + (k * 6 + col) * pixel + dx] = 1;
        }
      }
    }
  });
  return ink;
}

/** One pass of a (2r+1)-wide box blur along x then y, clamp-to-edge; writes into a new array. */
function boxBlur(src: Float32Array, size: number, r: number): Float32Array {
  const tmp = new Float32Array(size * size);
  const dst = new Float32Array(size * size);
  const n = 2 * r + 1;
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      let sum = 0;
      for (let d = -r; d <= r; d++) sum += src[y * size + Math.min(size - 1, Math.max(0, x + d))]!;
      tmp[y * size + x] = sum / n;
    }
  }
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      let sum = 0;
      for (let d = -r; d <= r; d++) sum += tmp[Math.min(size - 1, Math.max(0, y + d)) * size + x]!;
      dst[y * size + x] = Math.min(1, sum / n);
    }
  }
  return dst;
}

/** The embossed-text map (TESS by default). */
export function embossedTextMap(text = EMBOSSED_TEXT, size = TEXT_MAP_SIZE): HeightMap {
  requireHeightMapSize(size, size);
  const bevelled = boxBlur(boxBlur(textInk(text, size), size, TEXT_BEVEL), size, TEXT_BEVEL);
  // Thin strokes (small maps) never reach 1 under the blur; rescale so the letters' tops are at 1.
  let top = 0;
  for (const v of bevelled) top = Math.max(top, v);
  if (top > 0) for (let k = 0; k < bevelled.length; k++) bevelled[k] = Math.min(1, bevelled[k]! / top);
  return createHeightMap(size, size, bevelled);
}

// ---------------------------------------------------------------------------------------------
// Registry.

function requireName(name: string): ProceduralHeightName {
  if (!(PROCEDURAL_HEIGHT_NAMES as readonly string[]).includes(name)) {
    throw new TessInputError(
      `unknown procedural height "${name}"; choose one of ${PROCEDURAL_HEIGHT_NAMES.join(', ')}`,
    );
  }
  return name as ProceduralHeightName;
}

function requireSeed(seed: number): number {
  if (!Number.isSafeInteger(seed)) throw new TessInputError(`noise seed must be a whole number, got ${String(seed)}`);
  return seed;
}

/** The procedural field called `name` (one of PROCEDURAL_HEIGHT_NAMES). */
export function createProceduralField(name: string, options: ProceduralOptions = {}): HeightField {
  switch (requireName(name)) {
    case 'spike':
      return bumpsField('spike', SPIKE);
    case 'spikes':
      return bumpsField('spikes', SPIKES);
    case 'bumps':
      return bumpsField('bumps', BUMPS);
    case 'ridges':
      return ridgesField;
    case 'noise':
      return noiseField(requireSeed(options.seed ?? 1));
    case 'text':
      return heightFieldFromMap(embossedTextMap(), 'text');
    case 'waves':
      return wavesField;
  }
}

/**
 * The raster form of a procedural field: heights at texel centres, except the spikes, each put
 * whole into the one texel that contains its centre (point sampling at a coarser size would miss
 * it, which is the very effect the spike exists to show on the tessellation, not in the image).
 */
export function proceduralHeightMap(
  name: string,
  width = 256,
  height = width,
  options: ProceduralOptions = {},
): HeightMap {
  const kind = requireName(name);
  const texels = requireHeightMapSize(width, height);
  if (kind === 'spike' || kind === 'spikes') {
    const data = new Float32Array(texels);
    for (const b of kind === 'spike' ? SPIKE : SPIKES) {
      const k = Math.floor(b.ct * height) * width + Math.floor(b.cs * width);
      data[k] = Math.max(data[k]!, b.peak);
    }
    return createHeightMap(width, height, data);
  }
  if (kind === 'text' && width === height) return embossedTextMap(EMBOSSED_TEXT, width);
  const field = createProceduralField(kind, options);
  return rasteriseHeights(width, height, (s, t) => field.heightAt(s, t));
}

/** A height source as the CLI names it: `procedural:NAME[:SEED]`, or anything else as a file path. */
export type HeightSourceSpec =
  { kind: 'procedural'; name: ProceduralHeightName; seed: number } | { kind: 'file'; path: string };

/** Parses `procedural:NAME`, `procedural:noise:SEED` or a file path. Unknown names throw with the list. */
export function parseHeightSourceSpec(spec: string): HeightSourceSpec {
  const text = spec.trim();
  if (text === '') throw new TessInputError('a height source is needed: a PNG file or procedural:NAME');
  if (!text.startsWith('procedural:')) return { kind: 'file', path: text };
  const [name = '', seedText, ...rest] = text.slice('procedural:'.length).split(':');
  const kind = requireName(name);
  if (rest.length > 0 || (seedText !== undefined && kind !== 'noise')) {
    throw new TessInputError(`"${text}" has too many parts; write procedural:NAME (or procedural:noise:SEED)`);
  }
  const seed = seedText === undefined ? 1 : Number(seedText);
  if (seedText !== undefined && (seedText.trim() === '' || !Number.isSafeInteger(seed))) {
    throw new TessInputError(`noise seed must be a whole number, got "${seedText}"`);
  }
  return { kind: 'procedural', name: kind, seed };
}
