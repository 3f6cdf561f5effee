import { mkdtempSync, readFileSync, rmSync, truncateSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import * as fc from 'fast-check';
import { PNG } from 'pngjs';
import { CliUsageError, parseFlags } from '../../../src/cli/args.ts';
import {
  DISPLACEMENT_FLAGS,
  MAX_HEIGHT_MAP_FILE_BYTES,
  displacementFromFlags,
  decodeHeightMapPng,
  encodeHeightMapPng,
  loadHeightField,
  pngHeaderSize,
  readHeightMapFile,
} from '../../../src/cli/height-map-file.ts';
import { projectHeightMaps } from '../../../src/cli/make-heightmaps.ts';
import { TessInputError } from '../../../src/tess/core/errors.ts';
import { sampleHeight } from '../../../src/tess/displacement/height-map.ts';
import { arbHeightMap } from '../support/height-map-fixtures.ts';

const dir = mkdtempSync(join(tmpdir(), 'tess-heightmap-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('PNG height maps', () => {
  it('round-trips through 8- and 16-bit grey PNGs within half a grey level', () => {
    fc.assert(
      fc.property(arbHeightMap(12), fc.constantFrom(8 as const, 16 as const), (map, bits) => {
        const back = decodeHeightMapPng(encodeHeightMapPng(map, bits));
        expect([back.width, back.height]).toEqual([map.width, map.height]);
        let worst = 0;
        for (let k = 0; k < map.data.length; k++) worst = Math.max(worst, Math.abs(back.data[k]! - map.data[k]!));
        expect(worst).toBeLessThanOrEqual(0.5 / (2 ** bits - 1) + 1e-7);
      }),
      { seed: 31, numRuns: 60 },
    );
  });

  it('puts the image top row at t = 1, and reads colour as luminance times alpha', () => {
    const png = new PNG({ width: 2, height: 2 });
    // top row: white opaque, white half-transparent; bottom row: pure red, pure green (opaque)
    png.data = Buffer.from([255, 255, 255, 255, 255, 255, 255, 0, 255, 0, 0, 255, 0, 255, 0, 255]);
    const map = decodeHeightMapPng(PNG.sync.write(png));
    expect(map.data[2]).toBeCloseTo(1, 6); // texel (0, 1): the image's top-left
    expect(map.data[3]).toBe(0); // transparent
    expect(map.data[0]).toBeCloseTo(0.2126, 6);
    expect(map.data[1]).toBeCloseTo(0.7152, 6);
    expect(sampleHeight(map, 0.25, 1)).toBeCloseTo(1, 6);
  });

  it('rejects a file that is not a PNG, a damaged PNG and one that is too large, naming the file', () => {
    expect(() => decodeHeightMapPng(new TextEncoder().encode('GIF89a not a png'), 'x.gif')).toThrow(
      /x.gif is not a PNG image.*procedural:NAME/,
    );
    const good = encodeHeightMapPng(projectHeightMaps()[1]!.map);
    expect(() => decodeHeightMapPng(good.subarray(0, 60), 'cut.png')).toThrow(/cut.png could not be decoded as a PNG/);
    // A header that claims 5000×5000: refused from the header alone, before inflating anything.
    const huge = Buffer.from(good.subarray(0, 33));
    huge.writeUInt32BE(5000, 16);
    huge.writeUInt32BE(5000, 20);
    expect(pngHeaderSize(huge)).toEqual({ width: 5000, height: 5000 });
    expect(() => decodeHeightMapPng(huge, 'huge.png')).toThrow(
      /huge.png: height map width must be a whole number from 1 to 4096, got 5000/,
    );
    huge.writeUInt32BE(3000, 16);
    huge.writeUInt32BE(3000, 20);
    expect(() => decodeHeightMapPng(huge, 'big.png')).toThrow(
      /big.png: height map 3000×3000 has 9000000 texels.*scale the image down/,
    );
  });

  it('reads files with messages for missing, oversized and non-image files', () => {
    expect(() => readHeightMapFile(join(dir, 'nope.png'))).toThrow(/cannot read height map ".*nope.png": no such file/);
    const text = join(dir, 'notes.png');
    writeFileSync(text, 'hello');
    expect(() => readHeightMapFile(text)).toThrow(TessInputError);
    expect(() => readHeightMapFile(text)).toThrow(/notes.png" is not a PNG image/);
    const sparse = join(dir, 'sparse.png');
    writeFileSync(sparse, '');
    truncateSync(sparse, MAX_HEIGHT_MAP_FILE_BYTES + 1);
    expect(() => readHeightMapFile(sparse)).toThrow(/more than the 67108864 allowed/);
    expect(() => readHeightMapFile(dir)).toThrow(/is not a file/);
  });

  it('loadHeightField takes procedural:NAME or a PNG path', () => {
    expect(loadHeightField('procedural:noise:9').name).toBe('noise');
    const path = join(dir, 'spike.png');
    writeFileSync(path, readFileSync('public/heightmaps/spike.png'));
    const field = loadHeightField(path);
    expect(field.heightRangeOver(0, 1, 0, 1, new Float64Array(2))[1]).toBe(1);
    expect(() => loadHeightField('procedural:nope')).toThrow(/choose one of/);
  });
});

describe('public/heightmaps', () => {
  it('holds one PNG per procedural field, each decoding to the raster make-heightmaps.ts makes', () => {
    for (const { file, map } of projectHeightMaps()) {
      const committed = readHeightMapFile(join('public/heightmaps', file));
      expect([committed.width, committed.height]).toEqual([map.width, map.height]);
      let worst = 0;
      for (let k = 0; k < map.data.length; k++) worst = Math.max(worst, Math.abs(committed.data[k]! - map.data[k]!));
      expect(worst, file).toBeLessThanOrEqual(0.5 / 255 + 1e-7);
    }
  });
});

describe('displacementFromFlags', () => {
  const parse = (argv: string[]) => displacementFromFlags(parseFlags(argv, DISPLACEMENT_FLAGS));
  it('reads the field, amplitude, offset, tangents and rule; null without --displace', () => {
    expect(parse([])).toBeNull();
    const d = parse([
      '--displace',
      'procedural:spike',
      '--amplitude',
      '0.5',
      '--displace-offset=0.25',
      '--displace-tangents',
      '0.1,-0.2',
      '--displace-rule',
      'subpixel',
    ])!;
    expect(d.field.name).toBe('spike');
    expect(d.options).toEqual({ amplitude: 0.5, offset: 0.25, tangentS: 0.1, tangentT: -0.2 });
    expect(d.rule).toBe('subpixel');
    expect(parse(['--displace', 'public/heightmaps/bumps.png', '--amplitude', '1'])!.rule).toBe('mipmap');
  });
  it('says what is missing or wrong, in one line', () => {
    expect(() => parse(['--amplitude', '1'])).toThrow(CliUsageError);
    expect(() => parse(['--amplitude', '1'])).toThrow(/--amplitude needs --displace/);
    expect(() => parse(['--displace', 'procedural:bumps'])).toThrow(/--displace needs --amplitude A/);
    expect(() => parse(['--displace', 'procedural:bumps', '--amplitude', 'x'])).toThrow(
      /--amplitude must be a number, got "x"/,
    );
    expect(() => parse(['--displace', 'procedural:bumps', '--amplitude', '1', '--displace-tangents', '1'])).toThrow(
      /AS,AT/,
    );
    expect(() => parse(['--displace', 'procedural:bumps', '--amplitude', '1', '--displace-rule', 'fast'])).toThrow(
      /choose one of midpoint, mipmap, subpixel/,
    );
    expect(() => parse(['--displace', join(dir, 'missing.png'), '--amplitude', '1'])).toThrow(/no such file/);
  });
});
