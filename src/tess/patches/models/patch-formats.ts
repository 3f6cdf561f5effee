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
 */
import { TessInputError } from '../../core/errors.ts';
import { createPatch, MAX_PATCH_DEGREE, type BezierPatch } from '../bezier-patch.ts';

/** Largest patch count accepted from a file (an output-size guard, not a format rule). */
export const MAX_FILE_PATCHES = 100_000;

interface Line {
  number: number;
  fields: string[];
}

function meaningfulLines(text: string): Line[] {
  const lines: Line[] = [];
  const raw = text.split(/\r?\n/);
  for (let k = 0; k < raw.length; k++) {
    const trimmed = raw[k]!.trim();
    if (trimmed === '' || trimmed.startsWith('#')) continue;
    lines.push({ number: k + 1, fields: trimmed.split(/[\s,]+/).filter((f) => f !== '') });
  }
  return lines;
}

class Reader {
  private next = 0;
  constructor(
    private readonly lines: Line[],
    private readonly totalLines: number,
  ) {}

  take(what: string): Line {
    const line = this.lines[this.next++];
    if (!line) throw new TessInputError(`line ${this.totalLines + 1}: file ended, expected ${what}`);
    return line;
  }

  get remaining(): Line[] {
    return this.lines.slice(this.next);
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

function countOf(line: Line, what: string, max: number): number {
  const [v] = numbersOf(line, 1, what);
  if (!(Number.isInteger(v) && v! >= 1 && v! <= max)) {
    throw new TessInputError(`line ${line.number}: ${what} must be a whole number from 1 to ${max}, got ${line.fields[0]}`);
  }
  return v!;
}

/** Lines in the file, not counting the empty piece after a final newline. */
function totalLineCount(text: string): number {
  const lines = text.split(/\r?\n/);
  return lines[lines.length - 1] === '' ? lines.length - 1 : lines.length;
}

/** Parses the Newell teaset text format into bicubic patches, in file order. */
export function parseTeaset(text: string): BezierPatch[] {
  const reader = new Reader(meaningfulLines(text), totalLineCount(text));
  const patchCount = countOf(reader.take('the patch count'), 'the patch count', MAX_FILE_PATCHES);
  const patchLines: Line[] = [];
  for (let p = 0; p < patchCount; p++) patchLines.push(reader.take(`16 vertex indices of patch ${p}`));
  const vertexCount = countOf(reader.take('the vertex count'), 'the vertex count', 16 * MAX_FILE_PATCHES);
  const vertices: number[][] = [];
  for (let v = 0; v < vertexCount; v++) vertices.push(numbersOf(reader.take(`vertex ${v + 1}`), 3, 'x,y,z'));
  const extra = reader.remaining[0];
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
  const reader = new Reader(meaningfulLines(text), totalLineCount(text));
  const patchCount = countOf(reader.take('the patch count'), 'the patch count', MAX_FILE_PATCHES);
  const patches: BezierPatch[] = [];
  for (let p = 0; p < patchCount; p++) {
    const header = reader.take(`the degrees "m n" of patch ${p}`);
    const [m, n] = numbersOf(header, 2, `m n (the degrees of patch ${p})`) as [number, number];
    for (const d of [m, n]) {
      if (!(Number.isInteger(d) && d >= 1 && d <= MAX_PATCH_DEGREE)) {
        throw new TessInputError(`line ${header.number}: a patch degree must be a whole number from 1 to ${MAX_PATCH_DEGREE}, got ${d}`);
      }
    }
    const points: number[] = [];
    for (let k = 0; k < (m + 1) * (n + 1); k++) {
      points.push(...numbersOf(reader.take(`control point ${k} of patch ${p}`), 3, 'x y z'));
    }
    patches.push(createPatch(n, m, points));
  }
  const extra = reader.remaining[0];
  if (extra) throw new TessInputError(`line ${extra.number}: unexpected text after the ${patchCount} patches`);
  return patches;
}

/**
 * Picks the format from the content: a teaset file's second meaningful line has 16 fields, a .bpt
 * file's has 2. Anything else is reported with its line number.
 */
export function parsePatchFile(text: string): BezierPatch[] {
  const lines = meaningfulLines(text);
  const second = lines[1];
  if (second && second.fields.length === 16) return parseTeaset(text);
  if (second && second.fields.length === 2) return parseBpt(text);
  if (!lines[0]) throw new TessInputError('line 1: the file is empty, expected a patch count');
  if (!second) throw new TessInputError(`line ${lines[0].number + 1}: file ended after the patch count`);
  throw new TessInputError(
    `line ${second.number}: expected 16 vertex indices (teaset format) or "m n" degrees (.bpt format), got ${second.fields.length} fields`,
  );
}
