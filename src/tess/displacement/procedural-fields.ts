/**
 * The procedural height maps as the figures use them: rasterised at 256 × 256 with their min/max
 * mipmap, built once per map and seed per thread (the page and each worker keep their own).
 * Pure typed-array code, no DOM: workers import it too.
 */
import type { HeightField } from './height-map.ts';
import { type MinMaxMipmap, heightFieldFromMap } from './minmax-mipmap.ts';
import { type ProceduralHeightName, proceduralHeightMap } from './procedural-maps.ts';

/** The side of the rasterised maps: the texel that error sampling must resolve (half of it). */
export const PROCEDURAL_MAP_SIZE = 256;

export type MappedHeightField = HeightField & { readonly mipmap: MinMaxMipmap };

const cache = new Map<string, MappedHeightField>();

/** The map `name` (seed: only the noise map uses it), rasterised and with its mipmap; cached. */
export function proceduralHeightField(name: ProceduralHeightName, seed = 1): MappedHeightField {
  const key = `${name}:${seed}`;
  let field = cache.get(key);
  if (!field) {
    field = heightFieldFromMap(proceduralHeightMap(name, PROCEDURAL_MAP_SIZE, PROCEDURAL_MAP_SIZE, { seed }), name);
    cache.set(key, field);
  }
  return field;
}
