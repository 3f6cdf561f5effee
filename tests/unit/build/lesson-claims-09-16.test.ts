/**
 * Claims the prose of lessons 9–16 makes about what a step's figure shows, checked against the
 * same core calls the figures make, with the parameters taken from the compiled lesson. When a
 * step's parameters or its sentence change, these fail until both agree again.
 */
import { describe, expect, it } from 'vitest';
import { compileLessons } from '../../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../../src/build/vite-plugin-lessons.ts';
import type { ParamValues } from '../../../src/figures/params.ts';
import { patchFromParams } from '../../../src/figures/surfaces/patch-editor.ts';
import { splitHulls, type HullSplit } from '../../../src/figures/surfaces/surface-hull.ts';
import { uniformVerdicts, type Verdict } from '../../../src/figures/surfaces/surface-uniform.ts';

const lessons = compileLessons(readLessonFiles('lessons'));

/** The parameters of step `step` (1-based, as in the contents) of lesson `lesson` (1-based). */
function stepParams(lesson: number, step: number): ParamValues {
  const found = lessons[lesson - 1]?.steps[step - 1];
  if (!found) throw new Error(`no step ${lesson}.${step}`);
  return found.params;
}

/** The prose of a step, as plain text (tags and KaTeX markup dropped). */
function stepText(lesson: number, step: number): string {
  return lessons[lesson - 1]!.steps[step - 1]!.html.replace(/<[^>]+>/g, ' ').replace(/\s+/g, ' ');
}

const roomShare = (params: ParamValues, split: HullSplit): number => {
  const patch = patchFromParams(String(params.preset), params.points as number[]);
  const whole = splitHulls(patch, 'none')[0]!.room;
  return splitHulls(patch, split).reduce((sum, piece) => sum + piece.room, 0) / whole;
};

describe('9 The convex hull property', () => {
  it('9.3: split at s = ½, the two hulls hold well under half the room; in four, about a quarter', () => {
    const params = stepParams(9, 3);
    expect(params.split).toBe('s');
    expect(stepText(9, 3)).toMatch(/well under half/);
    expect(roomShare(params, 's')).toBeLessThan(0.45);
    expect(roomShare(params, 'both')).toBeGreaterThan(0.2);
    expect(roomShare(params, 'both')).toBeLessThan(0.3);
  });
});

/** Verdicts of the uniform figure for a step's parameters, with each triangle's (s, t) centre. */
function uniformStep(params: ParamValues, n = Number(params.n)): { verdict: Verdict; s: number; t: number }[] {
  const patch = patchFromParams(String(params.preset), params.points as number[]);
  const { mesh, verdicts } = uniformVerdicts(patch, n, Number(params.tolerance));
  return verdicts.map((verdict, k) => {
    let s = 0, t = 0;
    for (let c = 0; c < 3; c++) {
      const v = mesh.indices[k * 3 + c]!;
      s += mesh.params[v * 2]! / 3;
      t += mesh.params[v * 2 + 1]! / 3;
    }
    return { verdict, s, t };
  });
}

describe('10 Uniform tessellation', () => {
  it('10.2: the curled side (s near 1) fails while the flat side has triangles to spare', () => {
    const cells = uniformStep(stepParams(10, 2));
    const coarse = cells.filter((c) => c.verdict === 'coarse');
    expect(coarse.length).toBeGreaterThan(0);
    expect(coarse.every((c) => c.s > 0.5)).toBe(true);
    expect(cells.filter((c) => c.s < 0.5).some((c) => c.verdict === 'wasted')).toBe(true);
  });
  it('10.3: too coarse first reaches 0 at n = 7, with 98 triangles, 28 of them finer than needed', () => {
    const params = stepParams(10, 3);
    expect(params.n).toBe(7);
    expect(uniformStep(params, 6).some((c) => c.verdict === 'coarse')).toBe(true);
    const cells = uniformStep(params);
    expect(cells.length).toBe(98);
    expect(cells.filter((c) => c.verdict === 'coarse').length).toBe(0);
    expect(cells.filter((c) => c.verdict === 'wasted').length).toBe(28);
    expect(stepText(10, 3)).toMatch(/n = 7 , with 98 triangles, and by then 28/);
  });
  it('10.4: on the bump at n = 10, 16 of 200 are too coarse, all in the corners s = 0, t = 1 and s = 1, t = 0', () => {
    const params = stepParams(10, 4);
    expect([params.preset, params.n]).toEqual(['bump', 10]);
    const cells = uniformStep(params);
    const coarse = cells.filter((c) => c.verdict === 'coarse');
    expect([coarse.length, cells.length]).toEqual([16, 200]);
    const inTwistedCorner = (c: { s: number; t: number }): boolean => (c.s < 0.25 && c.t > 0.75) || (c.s > 0.75 && c.t < 0.25);
    expect(coarse.every(inTwistedCorner)).toBe(true);
    expect(stepText(10, 4)).toMatch(/only 16 of its 200 triangles/);
  });
  it('10.4: on the flat square every triangle is finer than needed, even at n = 1', () => {
    const cells = uniformStep({ preset: 'flat', points: [0], tolerance: 0.02 }, 1);
    expect(cells.every((c) => c.verdict === 'wasted')).toBe(true);
  });
});
