/**
 * Height maps from PNG files, for the CLI (Node only: the browser decodes with createImageBitmap in
 * the UI layer, and src/tess never touches files).
 *
 * Decoding: any PNG that pngjs reads (grey, grey+alpha, RGB, RGBA, palette; 1–16 bits), turned into
 * heights by heightMapFromRgba (height-map.ts; the browser uses the same rule): luminance times
 * alpha, so a transparent pixel means "no height". 16-bit files keep their 16 bits.
 *
 * Sizes are checked from the PNG header before anything is inflated, so a huge (or hostile) file
 * fails fast with a message instead of taking the memory first.
 */
import { readFileSync, statSync } from 'node:fs';
import { PNG } from 'pngjs';
import { type DisplacementOptions, resolveDisplacementOptions } from '../tess/displacement/displaced-surface.ts';
import { type DisplacementRule, parseDisplacementRule } from '../tess/displacement/displaced-tessellation.ts';
import { TessInputError } from '../tess/core/errors.ts';
import {
  type HeightField,
  type HeightMap,
  heightMapFromRgba,
  requireHeightMapSize,
} from '../tess/displacement/height-map.ts';
import { heightFieldFromMap } from '../tess/displacement/minmax-mipmap.ts';
import { createProceduralField, parseHeightSourceSpec } from '../tess/displacement/procedural-maps.ts';
import { COORDINATE_LIMIT, CliUsageError, type FlagSpec, type ParsedArgs, limitText, parseNumberFlag } from './args.ts';
import type { BezierPatch } from '../tess/patches/bezier-patch.ts';

/** Largest height-map file read (bytes). */
export const MAX_HEIGHT_MAP_FILE_BYTES = 64 * 1024 * 1024;

const PNG_SIGNATURE = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a] as const;

export function hasPngSignature(bytes: Uint8Array): boolean {
  return bytes.length >= 8 && PNG_SIGNATURE.every((b, k) => bytes[k] === b);
}

/** Width and height from the IHDR chunk (the first chunk of every PNG), or null if it is not there. */
export function pngHeaderSize(bytes: Uint8Array): { width: number; height: number } | null {
  // signature (8) + chunk length (4) + "IHDR" (4) + width (4) + height (4)
  if (!hasPngSignature(bytes) || bytes.length < 24) return null;
  if (String.fromCharCode(bytes[12]!, bytes[13]!, bytes[14]!, bytes[15]!) !== 'IHDR') return null;
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  return { width: view.getUint32(16), height: view.getUint32(20) };
}

/** Decodes PNG bytes into a height map (see the header). `label` names the source in messages. */
export function decodeHeightMapPng(bytes: Uint8Array, label = 'the image'): HeightMap {
  if (!hasPngSignature(bytes)) {
    throw new TessInputError(
      `${label} is not a PNG image (it does not start with the PNG signature); give a .png height map or procedural:NAME`,
    );
  }
  const size = pngHeaderSize(bytes);
  if (!size) throw new TessInputError(`${label} is a damaged PNG: its header (IHDR) is missing`);
  try {
    requireHeightMapSize(size.width, size.height);
  } catch (error) {
    if (error instanceof TessInputError) throw new TessInputError(`${label}: ${error.message}`);
    throw error;
  }
  let png: { width: number; height: number; depth: number; colorType: number; data: ArrayLike<number> };
  try {
    png = PNG.sync.read(Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength), {
      skipRescale: true,
    }) as unknown as typeof png;
  } catch (error) {
    throw new TessInputError(
      `${label} could not be decoded as a PNG (${error instanceof Error ? error.message : String(error)})`,
    );
  }
  // Palette images come out as 8-bit RGBA; others keep their own bit depth with skipRescale.
  return heightMapFromRgba(png.data, png.width, png.height, png.colorType === 3 ? 255 : 2 ** png.depth - 1);
}

/** Reads and decodes a PNG height-map file; every failure is a TessInputError naming the file. */
export function readHeightMapFile(path: string): HeightMap {
  let bytes: Buffer;
  try {
    const stat = statSync(path);
    if (!stat.isFile()) throw new TessInputError(`height map "${path}" is not a file`);
    if (stat.size > MAX_HEIGHT_MAP_FILE_BYTES) {
      throw new TessInputError(
        `height map "${path}" is ${stat.size} bytes, more than the ${MAX_HEIGHT_MAP_FILE_BYTES} allowed; scale the image down`,
      );
    }
    bytes = readFileSync(path);
  } catch (error) {
    if (error instanceof TessInputError) throw error;
    const code = (error as NodeJS.ErrnoException).code;
    throw new TessInputError(
      `cannot read height map "${path}"${code === 'ENOENT' ? ': no such file' : code ? ` (${code})` : ''}`,
    );
  }
  return decodeHeightMapPng(bytes, `height map "${path}"`);
}

/**
 * The CLI's `--displace` value as a HeightField: `procedural:NAME[:SEED]` (the analytic field, with
 * its exact range bounds) or a PNG file path (bilinear map with its min/max mipmap).
 */
export function loadHeightField(spec: string): HeightField {
  const source = parseHeightSourceSpec(spec);
  if (source.kind === 'procedural') return createProceduralField(source.name, { seed: source.seed });
  return heightFieldFromMap(readHeightMapFile(source.path), source.path);
}

/**
 * A grey PNG (8 or 16 bits) of the map, top row = t = 1, rounding each height to the nearest level:
 * decodeHeightMapPng(encodeHeightMapPng(m)) gives m back to within half a level.
 */
export function encodeHeightMapPng(map: HeightMap, bitDepth: 8 | 16 = 8): Buffer {
  const { width, height, data } = map;
  const max = 2 ** bitDepth - 1;
  const png = new PNG({ width, height, colorType: 0, inputColorType: 0, bitDepth, inputHasAlpha: false });
  // pngjs reads grey input as one sample per pixel: bytes for 8 bits, native-endian uint16 for 16.
  const samples = bitDepth === 8 ? new Uint8Array(width * height) : new Uint16Array(width * height);
  for (let row = 0; row < height; row++) {
    const j = height - 1 - row;
    for (let i = 0; i < width; i++) samples[row * width + i] = Math.round(data[j * width + i]! * max);
  }
  png.data = Buffer.from(samples.buffer);
  return PNG.sync.write(png, { colorType: 0, inputColorType: 0, bitDepth, inputHasAlpha: false });
}

// ---------------------------------------------------------------------------------------------
// The displacement flags of `surface`, ready to merge into its FlagSpec.

export const DISPLACEMENT_FLAGS: FlagSpec = {
  displace: 'value',
  amplitude: 'value',
  'displace-offset': 'value',
  'displace-tangents': 'value',
  'displace-rule': 'value',
};

export const DISPLACEMENT_USAGE =
  '[--displace FILE.png|procedural:NAME --amplitude A [--displace-offset C] [--displace-tangents AS,AT] [--displace-rule midpoint|mipmap|subpixel]]';

export interface DisplacementFromFlags {
  field: HeightField;
  options: DisplacementOptions;
  rule: DisplacementRule;
}

/**
 * The displacement a command line asks for, or null without --displace. --amplitude is required
 * with --displace; the other displacement flags need --displace. Default rule: mipmap. Bad values
 * throw CliUsageError / TessInputError (both exit 2 with one line).
 */
export function displacementFromFlags(args: ParsedArgs): DisplacementFromFlags | null {
  const flags = args.flags;
  const spec = flags.get('displace');
  if (spec === undefined) {
    for (const name of ['amplitude', 'displace-offset', 'displace-tangents', 'displace-rule']) {
      if (flags.has(name)) throw new CliUsageError(`--${name} needs --displace FILE.png|procedural:NAME`);
    }
    return null;
  }
  const amplitudeText = flags.get('amplitude');
  if (amplitudeText === undefined)
    throw new CliUsageError('--displace needs --amplitude A (world units per unit of height)');
  const options: DisplacementOptions = { amplitude: parseNumberFlag('amplitude', amplitudeText, COORDINATE_LIMIT) };
  const offset = flags.get('displace-offset');
  if (offset !== undefined) options.offset = parseNumberFlag('displace-offset', offset, COORDINATE_LIMIT);
  const tangents = flags.get('displace-tangents');
  if (tangents !== undefined) {
    const parts = tangents.split(',');
    if (parts.length !== 2) throw new CliUsageError(`--displace-tangents takes AS,AT (two numbers), got "${tangents}"`);
    options.tangentS = parseNumberFlag('displace-tangents', parts[0]!, COORDINATE_LIMIT);
    options.tangentT = parseNumberFlag('displace-tangents', parts[1]!, COORDINATE_LIMIT);
  }
  resolveDisplacementOptions(options);
  const rule = parseDisplacementRule(flags.get('displace-rule') ?? 'mipmap');
  return { field: loadHeightField(spec), options, rule };
}

/** The size of a model: the diagonal of the box around all its control points. */
export function modelSize(patches: readonly BezierPatch[]): number {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (const { points } of patches) {
    for (let k = 0; k < points.length; k++) {
      const c = k % 3;
      lo[c] = Math.min(lo[c]!, points[k]!);
      hi[c] = Math.max(hi[c]!, points[k]!);
    }
  }
  return Math.hypot(hi[0]! - lo[0]!, hi[1]! - lo[1]!, hi[2]! - lo[2]!);
}

/**
 * How far the displacement can move a point of these patches: |h − c| ≤ 1 + |c| (heights are in
 * [0, 1]) times |A| + (|a_s| + |a_t|) × the largest derivative (degree × the largest step of the
 * control net bounds it). Refused beyond COORDINATE_LIMIT, so the displaced mesh stays finite, and
 * beyond the model's own size: a bump taller than the object is no longer a surface detail, and
 * splitting for it only runs into the leaf cap (the browser's amplitudes all stay within it).
 */
export function requireDisplacementReach(patches: readonly BezierPatch[], options: DisplacementOptions): void {
  let derivative = 0;
  for (const { degreeS: m, degreeT: n, points: P } of patches) {
    for (let j = 0; j <= n; j++) {
      for (let i = 0; i <= m; i++) {
        for (let c = 0; c < 3; c++) {
          const here = P[(j * (m + 1) + i) * 3 + c]!;
          if (i < m) derivative = Math.max(derivative, m * Math.abs(P[(j * (m + 1) + i + 1) * 3 + c]! - here));
          if (j < n) derivative = Math.max(derivative, n * Math.abs(P[((j + 1) * (m + 1) + i) * 3 + c]! - here));
        }
      }
    }
  }
  const factor =
    Math.abs(options.amplitude) +
    (Math.abs(options.tangentS ?? 0) + Math.abs(options.tangentT ?? 0)) * derivative * Math.sqrt(3);
  const reach = (1 + Math.abs(options.offset ?? 0)) * factor;
  if (!(reach <= COORDINATE_LIMIT)) {
    throw new CliUsageError(
      `the displacement can move points by up to ${reach.toPrecision(3)} ((1 + |offset|) × (|amplitude| + (|AS| + |AT|) × the patches' derivative)); it must be within ${limitText(COORDINATE_LIMIT)}`,
    );
  }
  const size = modelSize(patches);
  if (reach > size) {
    throw new CliUsageError(
      `the displacement can move points by up to ${reach.toPrecision(3)} ((1 + |offset|) × (|amplitude| + (|AS| + |AT|) × the patches' derivative)), more than the model's size ${size.toPrecision(3)} (its control points' box diagonal); give at most that`,
    );
  }
}
