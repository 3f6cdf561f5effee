/**
 * Colours for "colour by attribute" displays: a sequential ramp (viridis: ordered light to dark,
 * readable with the common colour-vision deficiencies and in greyscale) for ordered values such
 * as error or depth, and the Okabe–Ito set for categories such as patches. Written as linear RGB
 * floats for a BufferGeometry's color attribute (three.js converts hex from sRGB on input).
 * A legend with words and numbers always goes with them.
 */
import { Color } from 'three';
import { PALETTE } from './palette.ts';

/** viridis at 0, 0.2, …, 1 (sRGB hex). */
export const SEQUENTIAL_HEX = [0x440154, 0x414487, 0x2a788e, 0x22a884, 0x7ad151, 0xfde725] as const;
export const CATEGORY_HEX = [
  PALETTE.skyBlue,
  PALETTE.orange,
  PALETTE.green,
  PALETTE.yellow,
  PALETTE.blue,
  PALETTE.vermillion,
  PALETTE.purple,
  PALETTE.grey,
] as const;

/** How much of viridis the ramp spans, from its yellow end. */
const RAMP_SPAN = 0.8;
const sequential = SEQUENTIAL_HEX.map((hex) => new Color(hex));
const categories = CATEGORY_HEX.map((hex) => new Color(hex));

/**
 * The ramp for an amount u in [0, 1] (clamped) into out[offset..offset+2]: light for little, dark
 * for much (viridis from yellow down to its blue; the darkest purple would turn black under shading).
 */
export function sequentialColour(u: number, out: Float32Array, offset: number): void {
  const amount = Math.min(1, Math.max(0, Number.isFinite(u) ? u : 1));
  const x = (1 - RAMP_SPAN * amount) * (sequential.length - 1);
  const k = Math.min(sequential.length - 2, Math.floor(x));
  const f = x - k;
  const a = sequential[k]!,
    b = sequential[k + 1]!;
  out[offset] = a.r + (b.r - a.r) * f;
  out[offset + 1] = a.g + (b.g - a.g) * f;
  out[offset + 2] = a.b + (b.b - a.b) * f;
}

/**
 * Where an ordered level (a subdivision depth, say) sits on the ramp: the shallowest level present
 * at the light end, the deepest at the dark end, evenly between. Spreading the levels actually
 * present over the whole ramp keeps neighbouring levels apart (depth / deepest put the common
 * depths of a mesh all in the ramp's dark half, where teal and blue are hard to tell apart).
 */
export function levelAmount(level: number, shallowest: number, deepest: number): number {
  return deepest > shallowest ? (level - shallowest) / (deepest - shallowest) : 0;
}

/** Category k (cycling) into out[offset..offset+2]. */
export function categoryColour(k: number, out: Float32Array, offset: number): void {
  const c = categories[k % categories.length]!;
  out[offset] = c.r;
  out[offset + 1] = c.g;
  out[offset + 2] = c.b;
}

/** CSS for the ramp at u, for legends. */
export function sequentialCss(u: number): string {
  const rgb = new Float32Array(3);
  sequentialColour(u, rgb, 0);
  return `#${new Color(rgb[0]!, rgb[1]!, rgb[2]!).getHexString()}`;
}
