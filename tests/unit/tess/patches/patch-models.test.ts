import { describe, expect, it } from 'vitest';
import { evaluatePatch } from '../../../../src/tess/patches/bezier-patch.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import { MODEL_NAMES, getModel, requireModel } from '../../../../src/tess/patches/models/index.ts';
import { parseBpt, parsePatchFile, parseTeaset } from '../../../../src/tess/patches/models/patch-formats.ts';
import { TEAPOT_TEXT } from '../../../../src/tess/patches/models/teapot-data.ts';

function errorOf(fn: () => unknown): TessInputError {
  try {
    fn();
  } catch (e) {
    if (e instanceof TessInputError) return e;
    throw e;
  }
  throw new Error('expected a TessInputError');
}

describe('teaset models', () => {
  it('have the patch counts and up axes of shared/data/README.md', () => {
    expect(getModel('teapot').patches.length).toBe(32);
    expect(getModel('teacup').patches.length).toBe(26);
    expect(getModel('teaspoon').patches.length).toBe(16);
    expect(getModel('teapot').upAxis).toBe('z');
    expect(getModel('teacup').upAxis).toBe('y');
    expect(getModel('teaspoon').upAxis).toBe('y');
  });

  it('keep the original coordinates (first patch, first control point is vertex 1 = 1.4,0.0,2.4)', () => {
    const p = getModel('teapot').patches[0]!.points;
    expect(Array.from(p.slice(0, 3))).toEqual([1.4, 0, 2.4]);
    // Index 5 of the first row-line (k = 4) is the second s-curve's first point: vertex 5.
    expect(Array.from(p.slice(12, 15))).toEqual([1.3375, 0, 2.53125]);
  });

  it('every registered model builds and is cached', () => {
    for (const name of MODEL_NAMES) expect(getModel(name).patches.length).toBeGreaterThan(0);
    expect(getModel('teapot')).toBe(getModel('teapot'));
    expect(() => requireModel('kettle')).toThrow(/unknown model "kettle"; use one of teapot/);
  });
});

describe('parseTeaset', () => {
  it('reports the line of a vertex with two numbers', () => {
    const lines = TEAPOT_TEXT.split('\n');
    lines[40] = '1.0,2.0';
    const e = errorOf(() => parseTeaset(lines.join('\n')));
    expect(e.message).toBe('line 41: expected 3 numbers x,y,z, got 2');
  });

  it('reports an index out of range, a bad count and a truncated file with line numbers', () => {
    expect(errorOf(() => parseTeaset('1\n1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,99\n1\n0,0,0\n')).message).toBe(
      'line 2: vertex index 99 is outside 1..1',
    );
    expect(errorOf(() => parseTeaset('x\n')).message).toMatch(/^line 1: "x" is not a number/);
    expect(errorOf(() => parseTeaset('2\n1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1\n')).message).toMatch(
      /^line 3: file ended, expected 16 vertex indices of patch 1/,
    );
    expect(errorOf(() => parseTeaset('1\n1,2\n')).message).toMatch(/^line 3: file ended/);
  });
});

describe('parseBpt', () => {
  const bilinear = '# a comment\n1\n1 1\n0 0 0\n1 0 0\n0 1 0\n1 1 1\n';

  it('reads degrees and points in our layout', () => {
    const [patch] = parseBpt(bilinear);
    expect(patch!.degreeS).toBe(1);
    expect(patch!.degreeT).toBe(1);
    const p = evaluatePatch(patch!, 0.5, 0.5, new Float64Array(3));
    expect(Array.from(p)).toEqual([0.5, 0.5, 0.25]);
  });

  it('reads a teapot written as .bpt exactly as the teaset file (same point order)', () => {
    const teapot = getModel('teapot').patches;
    const text = [String(teapot.length)];
    for (const patch of teapot) {
      text.push('3 3');
      for (let k = 0; k < 16; k++) text.push(Array.from(patch.points.slice(k * 3, k * 3 + 3)).join(' '));
    }
    const parsed = parsePatchFile(text.join('\n'));
    expect(parsed.map((p) => Array.from(p.points))).toEqual(teapot.map((p) => Array.from(p.points)));
  });

  it('mixed degrees: "m n" gives degreeT = m (slow index) and degreeS = n', () => {
    const text = '1\n1 2\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n';
    const [patch] = parseBpt(text);
    expect([patch!.degreeS, patch!.degreeT]).toEqual([2, 1]);
  });

  it('errors name the line: "line 17: expected 3 numbers x y z, got 2"', () => {
    const lines = ['2', '3 3'];
    for (let k = 0; k < 16; k++) lines.push('0 0 0');
    lines[16] = '1 2';
    expect(errorOf(() => parseBpt(lines.join('\n'))).message).toBe('line 17: expected 3 numbers x y z, got 2');
    expect(errorOf(() => parseBpt('1\n3\n')).message).toMatch(/^line 2: expected 2 numbers m n/);
    expect(errorOf(() => parseBpt('1\n0 3\n')).message).toMatch(
      /^line 2: a patch degree must be a whole number from 1 to 15, got 0/,
    );
    expect(errorOf(() => parseBpt(bilinear + '5 5 5\n')).message).toMatch(/^line 8: unexpected text/);
  });

  it('parsePatchFile tells the formats apart and rejects anything else with a line number', () => {
    expect(parsePatchFile(TEAPOT_TEXT).length).toBe(32);
    expect(parsePatchFile(bilinear).length).toBe(1);
    expect(errorOf(() => parsePatchFile('')).message).toMatch(/^line 1: the file is empty/);
    expect(errorOf(() => parsePatchFile('1\n1 2 3\n')).message).toMatch(/^line 2: expected 16 vertex indices/);
  });
});
