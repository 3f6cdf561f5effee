/**
 * Parsers for the two patch file formats a student may bring. Errors are TessInputError with the
 * 1-based line number: "line 17: expected 3 numbers x y z, got 2".
 *
 * Teaset format (Newell's teaset archive, shared/data/README.md):
 *   <patch count>
 *   <16 one-based vertex indices per line, a 4×4 net row by row>   × patch count
 *   <vertex count>
 *   <x,y,z per line>                                               × vertex count
 * Index k of a row maps to P[k >> 2][k & 3], i.e. i along s and j along t (see bezier-patch.ts).
 *
 * .bpt format:
 *   <patch count>
 *   per patch: a line "m n" (degrees), then (m+1)(n+1) lines "x y z"
 * The points are in row-major order, the first degree's index slowest.
 * The first number is the degree of the slow index, which in our layout is t: "m n" gives
 * degreeT = m, degreeS = n, and point k is P[k mod (n+1)][floor(k / (n+1))] (i along s, j along t),
 * the same order as the teaset rows (bicubic files read identically in both formats).
 *
 * Separators may be commas and/or whitespace; blank lines and lines starting with '#' are skipped
 * (and still counted for line numbers).
 *
 * Limits (each refused with its line number): MAX_FILE_PATCHES patches, MAX_FILE_CONTROL_POINTS
 * points, coordinates within ±MAX_FILE_COORDINATE, lines of MAX_LINE_CHARS, MAX_PATCH_FILE_BYTES
 * in all. Lines are read lazily and parsing stops at the first error.
 */
import { TessInputError } from '../../core/errors.ts';
import { createPatch, MAX_PATCH_DEGREE, type BezierPatch } from '../bezier-patch.ts';

/** Largest patch count accepted from a file (an output-size guard, not a format rule). */
export const MAX_FILE_PATCHES = 65_536;
/** Largest number of control points (bpt) or vertices (teaset) in a file: the largest legal model. */
export const MAX_FILE_CONTROL_POINTS = 1 << 20;
/**
 * Largest coordinate magnitude: products and squares of such numbers (normals, distances) stay far
 * from overflow, and the float32 meshes (up to 3.4e38) hold every point of the surface.
 */
export const MAX_FILE_COORDINATE = 1e30;
/** No line of either format needs more (16 indices, or 3 numbers in full precision). */
export const MAX_LINE_CHARS = 4096;
/**
 * A file bigger than this is refused before it is parsed: the largest legal model (1 048 576
 * points of three 17-digit numbers, plus the patch lines) fits in it.
 */
export const MAX_PATCH_FILE_BYTES = 64 * 1024 * 1024;

interface Line {
  number: number;
  fields: string[];
}

/**
 * Meaningful lines one at a time, split only when asked for: a file is read as far as its first
 * error, so a huge file with a bad line 1 is refused at once.
 */
class Reader {
  private position = 0;
  private lineNumber = 0;
  constructor(private readonly text: string) {}

  next(): Line | null {
    const text = this.text;
    while (this.position < text.length) {
      let end = text.indexOf('\n', this.position);
      if (end < 0) end = text.length;
      const start = this.position;
      this.position = end + 1;
      this.lineNumber++;
      if (end - start > MAX_LINE_CHARS) {
        throw new TessInputError(
          `line ${this.lineNumber}: longer than ${MAX_LINE_CHARS} characters, which no patch file line needs`,
        );
      }
      const trimmed = text.slice(start, end).trim();
      if (trimmed === '' || trimmed.startsWith('#')) continue;
      return { number: this.lineNumber, fields: trimmed.split(/[\s,]+/).filter((f) => f !== '') };
    }
    return null;
  }

  take(what: string): Line {
    const line = this.next();
    if (!line) throw new TessInputError(`line ${this.lineNumber + 1}: file ended, expected ${what}`);
    return line;
  }
}

function numbersOf(line: Line, count: number, what: string): number[] {
  if (line.fields.length !== count) {
    throw new TessInputError(`line ${line.number}: expected ${count} numbers ${what}, got ${line.fields.length}`);
  }
  return line.fields.map((f) => {
    const v = Number(f);
    if (!Number.isFinite(v)) throw new TessInputError(`line ${line.number}: "${f}" is not a number (${what})`);
    return v;
  });
}

function pointOf(line: Line, what: string): number[] {
  const point = numbersOf(line, 3, what);
  for (const v of point) {
    if (Math.abs(v) > MAX_FILE_COORDINATE) {
      throw new TessInputError(`line ${line.number}: coordinates must be within ±${MAX_FILE_COORDINATE}, got ${v}`);
    }
  }
  return point;
}

function countOf(line: Line, what: string, max: number): number {
  const [v] = numbersOf(line, 1, what);
  if (!(Number.isInteger(v) && v! >= 1 && v! <= max)) {
    throw new TessInputError(
      `line ${line.number}: ${what} must be a whole number from 1 to ${max}, got ${line.fields[0]}`,
    );
  }
  return v!;
}

function requireFileSize(text: string): void {
  if (text.length > MAX_PATCH_FILE_BYTES) {
    throw new TessInputError(
      `the file has ${text.length} characters, more than the ${MAX_PATCH_FILE_BYTES} the largest legal model needs`,
    );
  }
}

/** Parses the Newell teaset text format into bicubic patches, in file order. */
export function parseTeaset(text: string): BezierPatch[] {
  requireFileSize(text);
  const reader = new Reader(text);
  const patchCount = countOf(reader.take('the patch count'), 'the patch count', MAX_FILE_PATCHES);
  const patchLines: Line[] = [];
  for (let p = 0; p < patchCount; p++) patchLines.push(reader.take(`16 vertex indices of patch ${p}`));
  const vertexCount = countOf(reader.take('the vertex count'), 'the vertex count', MAX_FILE_CONTROL_POINTS);
  const vertices: number[][] = [];
  for (let v = 0; v < vertexCount; v++) vertices.push(pointOf(reader.take(`vertex ${v + 1}`), 'x,y,z'));
  const extra = reader.next();
  if (extra) throw new TessInputError(`line ${extra.number}: unexpected text after the ${vertexCount} vertices`);

  return patchLines.map((line, p) => {
    const indices = numbersOf(line, 16, `(vertex indices of patch ${p})`);
    const points: number[] = [];
    for (const index of indices) {
      if (!(Number.isInteger(index) && index >= 1 && index <= vertexCount)) {
        throw new TessInputError(`line ${line.number}: vertex index ${index} is outside 1..${vertexCount}`);
      }
      points.push(...vertices[index - 1]!);
    }
    return createPatch(3, 3, points);
  });
}

/** Parses the .bpt format (patch count; per patch "m n" then (m+1)(n+1) lines "x y z"). */
export function parseBpt(text: string): BezierPatch[] {
  requireFileSize(text);
  const reader = new Reader(text);
  const patchCount = countOf(reader.take('the patch count'), 'the patch count', MAX_FILE_PATCHES);
  const patches: BezierPatch[] = [];
  let pointCount = 0;
  for (let p = 0; p < patchCount; p++) {
    const header = reader.take(`the degrees "m n" of patch ${p}`);
    const [m, n] = numbersOf(header, 2, `m n (the degrees of patch ${p})`) as [number, number];
    for (const d of [m, n]) {
      if (!(Number.isInteger(d) && d >= 1 && d <= MAX_PATCH_DEGREE)) {
        throw new TessInputError(
          `line ${header.number}: a patch degree must be a whole number from 1 to ${MAX_PATCH_DEGREE}, got ${d}`,
        );
      }
    }
    pointCount += (m + 1) * (n + 1);
    if (pointCount > MAX_FILE_CONTROL_POINTS) {
      throw new TessInputError(
        `line ${header.number}: more than ${MAX_FILE_CONTROL_POINTS} control points in all, the largest model accepted`,
      );
    }
    const points: number[] = [];
    for (let k = 0; k < (m + 1) * (n + 1); k++) {
      points.push(...pointOf(reader.take(`control point ${k} of patch ${p}`), 'x y z'));
    }
    patches.push(createPatch(n, m, points));
  }
  const extra = reader.next();
  if (extra) throw new TessInputError(`line ${extra.number}: unexpected text after the ${patchCount} patches`);
  return patches;
}

/**
 * Picks the format from the content: a teaset file's second meaningful line has 16 fields, a .bpt
 * file's has 2. Anything else is reported with its line number.
 */
export function parsePatchFile(text: string): BezierPatch[] {
  requireFileSize(text);
  const reader = new Reader(text);
  const first = reader.next();
  // Line 1 is the patch count in both formats: a file that is no patch file stops here.
  if (first) countOf(first, 'the patch count', MAX_FILE_PATCHES);
  const second = reader.next();
  if (second && second.fields.length === 16) return parseTeaset(text);
  if (second && second.fields.length === 2) return parseBpt(text);
  if (!first) throw new TessInputError('line 1: the file is empty, expected a patch count');
  if (!second) throw new TessInputError(`line ${first.number + 1}: file ended after the patch count`);
  throw new TessInputError(
    `line ${second.number}: expected 16 vertex indices (teaset format) or "m n" degrees (.bpt format), got ${second.fields.length} fields`,
  );
}
