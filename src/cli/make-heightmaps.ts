/**
 * Writes the project's height maps to public/heightmaps/NAME.png: one 256×256 8-bit grey PNG per
 * procedural field (procedural-maps.ts), top row = t = 1, grey value = round(255·h).
 *
 *   npx tsx src/cli/make-heightmaps.ts [OUT_DIR]
 *
 * Deterministic (noise uses seed 1): running it again gives byte-identical files, and a unit test
 * checks that the committed PNGs decode to the rasters this script makes.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import type { HeightMap } from '../tess/displacement/height-map.ts';
import { PROCEDURAL_HEIGHT_NAMES, proceduralHeightMap } from '../tess/displacement/procedural-maps.ts';
import { encodeHeightMapPng } from './height-map-file.ts';

export const HEIGHT_MAP_FILE_SIZE = 256;
export const DEFAULT_HEIGHT_MAP_DIR = 'public/heightmaps';

/** The maps the script writes, by file name. */
export function projectHeightMaps(): Array<{ file: string; map: HeightMap }> {
  return PROCEDURAL_HEIGHT_NAMES.map((name) => ({
    file: `${name}.png`,
    map: proceduralHeightMap(name, HEIGHT_MAP_FILE_SIZE),
  }));
}

export function writeProjectHeightMaps(dir = DEFAULT_HEIGHT_MAP_DIR): string[] {
  mkdirSync(dir, { recursive: true });
  return projectHeightMaps().map(({ file, map }) => {
    const path = join(dir, file);
    writeFileSync(path, encodeHeightMapPng(map, 8));
    return path;
  });
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  for (const path of writeProjectHeightMaps(process.argv[2])) console.log(`wrote ${path}`);
}
