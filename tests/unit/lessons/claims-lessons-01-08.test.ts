/**
 * What lessons 1–8 say their figures show, checked against the numbers those figures compute.
 * Each test opens a step by its title in the compiled lessons, takes that step's parameters and
 * runs the same core functions the figure runs with them. The claim being tested is quoted (or
 * paraphrased) in each test's name; the browser checks of what is drawn are in
 * tests/e2e/lesson-claims.test.ts.
 */
import { describe, expect, it } from 'vitest';
import { compileLessons } from '../../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../../src/build/vite-plugin-lessons.ts';
import type { ParamValue } from '../../../src/figures/params.ts';
import { makeTiling, measureCoverage, type TilingKind } from '../../../src/tess/core/plane-tilings.ts';
import { PARAMETRIC_SURFACES, tessellateParametricGrid } from '../../../src/tess/patches/parametric-surfaces.ts';
import { triangleCount } from '../../../src/tess/core/mesh.ts';
import { bezierCurveFromPoints, makeBezierCurve, type BezierCurve } from '../../../src/tess/curves/bezier-curve.ts';
import { tessellateCurve, type CurveTraceEvent } from '../../../src/tess/curves/curve-tessellate.ts';
import { measurePolylineError } from '../../../src/tess/curves/curve-error.ts';
import { LESSON_CUBICS } from '../../../src/tess/curves/curve-presets.ts';
import {
  DEFAULT_MAX_ANGLE_DEG,
  DEFAULT_MAX_DEPTH,
  DEFAULT_MAX_RATIO,
  SUBDIVISION_RULES,
  type SubdivisionRule,
} from '../../../src/tess/core/subdivision-rules.ts';
import { CURVE_HALF_DEPTH, PIXEL_CAMERA, pixelOutcome } from '../../../src/figures/curves/pixel-curve.ts';
import { traceStateAt } from '../../../src/figures/curves/curve-subdivision.ts';
import { ASKS_THE_RULES, emittingLineOf, PSEUDOCODE, pseudocodeLinesOf, RECURSIVE_STEP, WHOLE_FUNCTION } from '../../../src/figures/curves/curve-source-panel.ts';
import {
  createPatchDerivatives,
  evaluatePatch,
  evaluatePatchDerivatives,
  evaluatePatchTThenS,
  patchNormal,
  sampledDistanceToPatch,
} from '../../../src/tess/patches/bezier-patch.ts';
import { getModel } from '../../../src/tess/patches/models/index.ts';
import { patchFromParams } from '../../../src/figures/surfaces/patch-editor.ts';
import { legendText } from '../../../src/figures/intro/parametric-surface.ts';
import { COLOUR_NAME } from '../../../src/view/palette.ts';

const LESSONS = compileLessons(readLessonFiles('lessons'));

/** The parameters of the step titled `title` in lesson `slug` (fails loudly if the step was renamed). */
function stepParams(slug: string, title: string): Record<string, ParamValue> {
  const lesson = LESSONS.find((l) => l.slug === slug);
  const step = lesson?.steps.find((s) => s.title === title);
  if (!step) throw new Error(`no step "${title}" in lesson ${slug}`);
  return step.params;
}

function stepText(slug: string, title: string): string {
  const step = LESSONS.find((l) => l.slug === slug)?.steps.find((s) => s.title === title);
  if (!step) throw new Error(`no step "${title}" in lesson ${slug}`);
  return step.html.replace(/<[^>]+>/g, '');
}

function curveOf(params: Record<string, ParamValue>): BezierCurve {
  const preset = LESSON_CUBICS[String(params.preset)];
  if (preset) return preset;
  const p = params.points as number[];
  return bezierCurveFromPoints([[p[0]!, p[1]!], [p[2]!, p[3]!], [p[4]!, p[5]!], [p[6]!, p[7]!]]);
}

/** The curve-rules figure's outcome for a step: the rules it has on, segments, measured error / tolerance, splits. */
function rulesOutcome(params: Record<string, ParamValue>, override: Partial<Record<SubdivisionRule, boolean>> = {}) {
  const rules = SUBDIVISION_RULES.filter((r) => (override[r] ?? params[r]) === true);
  const curve = curveOf(params);
  const tolerance = Number(params.tolerance);
  const splits: SubdivisionRule[][] = [];
  const result = tessellateCurve(curve, { tolerance, rules }, (e) => {
    if (e.kind === 'split') splits.push(e.rules);
  });
  const error = measurePolylineError(curve, result.params, result.points, { samplesPerSegment: 256 });
  return { rules, segments: result.segments, errorRatio: error.maxError / tolerance, splits };
}

describe('lesson 1, what tessellation is', () => {
  const coverage = (kind: TilingKind) => measureCoverage(makeTiling(kind));

  it('"for hexagons both numbers read zero"', () => {
    const { pattern } = stepParams('what-is-tessellation', 'Covering the plane with tiles');
    expect(pattern).toBe('hexagons');
    expect(coverage('hexagons')).toMatchObject({ gapFraction: 0, overlapFraction: 0 });
  });

  it('octagons leave gaps and no overlap; hexagons too large overlap', () => {
    expect(stepParams('what-is-tessellation', 'Gaps and overlaps').pattern).toBe('gaps');
    expect(coverage('gaps').gapFraction).toBeGreaterThan(0.05);
    expect(coverage('gaps').overlapFraction).toBe(0);
    expect(coverage('overlaps').overlapFraction).toBeGreaterThan(0.05);
  });

  it('"every triangle shares its edges with its neighbours": each inner edge has exactly two triangles', () => {
    const params = stepParams('what-is-tessellation', 'In graphics: triangles on a surface');
    const n = Number(params.resolution);
    const mesh = tessellateParametricGrid(PARAMETRIC_SURFACES[String(params.surface)]!.evaluate, n, n);
    const uses = new Map<string, number>();
    for (let i = 0; i < mesh.indices.length; i += 3) {
      const tri = [mesh.indices[i]!, mesh.indices[i + 1]!, mesh.indices[i + 2]!];
      for (let k = 0; k < 3; k++) {
        const a = tri[k]!;
        const b = tri[(k + 1) % 3]!;
        const key = a < b ? `${a},${b}` : `${b},${a}`;
        uses.set(key, (uses.get(key) ?? 0) + 1);
      }
    }
    const counts = [...uses.values()];
    expect(Math.max(...counts)).toBe(2); // no overlap
    expect(counts.filter((c) => c === 1).length).toBe(4 * n); // only the border is used once: no gap
  });
});

describe('lesson 2, parametric surfaces', () => {
  it('"an n × n grid gives 2n² triangles", at the step\'s own n', () => {
    const params = stepParams('parametric-surfaces', 'From grid to triangles');
    const n = Number(params.resolution);
    const mesh = tessellateParametricGrid(PARAMETRIC_SURFACES[String(params.surface)]!.evaluate, n, n);
    expect(triangleCount(mesh)).toBe(2 * n * n);
  });

  it('"one-to-one, like this one": no two points of a fine grid land on the same point of the surface', () => {
    const params = stepParams('parametric-surfaces', 'Lines of constant s and t');
    const f = PARAMETRIC_SURFACES[String(params.surface)]!.evaluate;
    const seen: number[][] = [];
    const p = [0, 0, 0];
    for (let j = 0; j <= 24; j++) for (let i = 0; i <= 24; i++) {
      f(i / 24, j / 24, p);
      seen.push([...p]);
    }
    let closest = Infinity;
    for (let a = 0; a < seen.length; a++) for (let b = a + 1; b < seen.length; b++) {
      closest = Math.min(closest, Math.hypot(seen[a]![0]! - seen[b]![0]!, seen[a]![1]! - seen[b]![1]!, seen[a]![2]! - seen[b]![2]!));
    }
    expect(closest).toBeGreaterThan(0.01);
  });

  it('every legend names colours from the palette, and the borders four different ones', () => {
    const names = new Set(Object.values(COLOUR_NAME));
    const border = legendText('border');
    const colours = [...border.matchAll(/[st] = [01] ([a-z-]+)/g)].map((m) => m[1]!);
    expect(colours).toHaveLength(4);
    expect(new Set(colours).size).toBe(4);
    for (const c of colours) expect(names.has(c)).toBe(true);
    expect(legendText('lines')).toMatch(/Solid blue: s held constant\. Dashed orange: t held constant/);
    expect(legendText('point')).not.toMatch(/held constant/);
  });
});

describe('lesson 3, recursive tessellation of a curve', () => {
  const trace = (params: Record<string, ParamValue>): CurveTraceEvent[] => {
    const events: CurveTraceEvent[] = [];
    const p = params.points as number[];
    const curve = bezierCurveFromPoints([[p[0]!, p[1]!], [p[2]!, p[3]!], [p[4]!, p[5]!], [p[6]!, p[7]!]]);
    tessellateCurve(curve, { tolerance: Number(params.tolerance), rules: ['midpoint'] }, (e) => events.push(e));
    return events;
  };

  it('"a span three halvings deep: its disc lies inside the circle"; three steps back, its parent\'s lay outside', () => {
    const params = stepParams('recursive-curve-tessellation', 'How far is too far?');
    const events = trace(params);
    const index = Number(params.event);
    const here = traceStateAt(events, index);
    expect(here.event).toMatchObject({ kind: 'test', depth: 3, fired: false });
    const parent = traceStateAt(events, index - 3);
    expect(parent.event).toMatchObject({ kind: 'test', depth: 2, fired: true });
    expect(here.current!.parentId).toBe(parent.current!.id);
  });

  it('"the left half is always finished before the right half starts": segments are accepted from left to right', () => {
    const events = trace(stepParams('recursive-curve-tessellation', 'Watch it decide'));
    const emits = events.filter((e) => e.kind === 'emit');
    expect(emits.length).toBeGreaterThan(3);
    for (let i = 1; i < emits.length; i++) expect(emits[i]!.t0).toBe(emits[i - 1]!.t1);
  });

  it('the pseudocode names the events the real code emits, one source line each, inside the recursive step shown', () => {
    for (const kind of ['visit', 'test', 'split', 'emit'] as const) {
      expect(pseudocodeLinesOf(kind).length).toBeGreaterThan(0);
      const line = emittingLineOf(kind);
      // 'test' is emitted by the rules' helper, which only the whole function shows.
      const shown = kind === 'test' ? WHOLE_FUNCTION : RECURSIVE_STEP;
      expect(line).toBeGreaterThanOrEqual(shown.first);
      expect(line).toBeLessThanOrEqual(shown.last);
    }
    expect(ASKS_THE_RULES).toBeGreaterThanOrEqual(RECURSIVE_STEP.first);
    expect(ASKS_THE_RULES).toBeLessThanOrEqual(RECURSIVE_STEP.last);
    expect(PSEUDOCODE.length).toBeLessThanOrEqual(12);
    expect(stepParams('recursive-curve-tessellation', 'The real code').pseudocode).toBe(true);
  });

  it('"from 0.3 down to 0.02, fifteen times smaller, the count grows only about four times"', () => {
    const params = stepParams('recursive-curve-tessellation', 'Tolerance sets the price');
    expect(params.tolerance).toBe(0.3);
    const count = (tolerance: number) => {
      const p = params.points as number[];
      const curve = bezierCurveFromPoints([[p[0]!, p[1]!], [p[2]!, p[3]!], [p[4]!, p[5]!], [p[6]!, p[7]!]]);
      return tessellateCurve(curve, { tolerance, rules: ['midpoint'] }).segments;
    };
    const ratio = count(0.02) / count(0.3);
    expect(ratio).toBeGreaterThanOrEqual(3);
    expect(ratio).toBeLessThanOrEqual(5);
  });
});

describe('lesson 4, subdivision rules', () => {
  const slug = 'subdivision-rules';

  it('"a lucky midpoint": the S-curve with M alone is one segment, several times over the tolerance', () => {
    const outcome = rulesOutcome(stepParams(slug, 'A lucky midpoint'));
    expect(outcome.rules).toEqual(['midpoint']);
    expect(outcome.segments).toBe(1);
    expect(outcome.errorRatio).toBeGreaterThan(3);
  });

  it('"look in more places": with Q the first span splits (Q alone fires there) and the result is within the tolerance', () => {
    const outcome = rulesOutcome(stepParams(slug, 'Look in more places'));
    expect(outcome.splits[0]).toEqual(['quarter']);
    expect(outcome.errorRatio).toBeLessThanOrEqual(1);
    expect(outcome.segments).toBeGreaterThan(1);
  });

  it('angles and curvature: both on; A alone and AC labels; C alone gives M\'s count; without C the count stays', () => {
    const params = stepParams(slug, 'Angles and curvature');
    const both = rulesOutcome(params);
    expect(both.rules).toEqual(['angle', 'curvature']);
    expect(both.splits.some((r) => r.join() === 'angle')).toBe(true);
    expect(both.splits.some((r) => r.join() === 'angle,curvature')).toBe(true);
    const curvatureOnly = rulesOutcome(params, { angle: false });
    const midpointOnly = rulesOutcome(params, { angle: false, curvature: false, midpoint: true });
    expect(curvatureOnly.segments).toBe(midpointOnly.segments);
    expect(rulesOutcome(params, { curvature: false }).segments).toBe(both.segments);
  });

  it('"the angle rule knows nothing about size": ten times larger, the same number of pieces', () => {
    const curve = LESSON_CUBICS.arch!;
    const big = makeBezierCurve(2, Array.from(curve.points, (v) => v * 10));
    const count = (c: BezierCurve) => tessellateCurve(c, { tolerance: 0.1, rules: ['angle'] }).segments;
    expect(count(big)).toBe(count(curve));
  });

  it('"on the S-curve neither A nor C notices anything wrong": one segment', () => {
    const params = { ...stepParams(slug, 'Angles and curvature'), preset: 's-curve' };
    const outcome = rulesOutcome(params);
    expect(outcome.segments).toBe(1);
    expect(outcome.errorRatio).toBeGreaterThan(3);
  });

  it('R: "the same answer for a curve and for a copy scaled up ten times"; more segments than M on this arch', () => {
    const params = stepParams(slug, 'Distance per length');
    const curve = curveOf(params);
    const big = makeBezierCurve(2, Array.from(curve.points, (v) => v * 10));
    const count = (c: BezierCurve, tolerance: number) => tessellateCurve(c, { tolerance, rules: ['ratio'] }).segments;
    expect(count(big, 1)).toBe(count(curve, 0.1));
    // "more than three times the midpoint rule's, and the measured error is far below the tolerance"
    expect(rulesOutcome(params).segments).toBeGreaterThan(3 * rulesOutcome(params, { ratio: false, midpoint: true }).segments);
    expect(rulesOutcome(params).errorRatio).toBeLessThan(0.25);
  });

  it('B on the S-curve: within the tolerance everywhere, with more segments than M alone', () => {
    const params = stepParams(slug, 'A rule with a guarantee');
    const certified = rulesOutcome(params);
    expect(certified.rules).toEqual(['bound']);
    expect(certified.errorRatio).toBeLessThanOrEqual(1);
    expect(certified.segments).toBeGreaterThan(rulesOutcome(params, { bound: false, midpoint: true }).segments);
  });
});

describe('lesson 5, pixel-based error', () => {
  const slug = 'pixel-based-error';
  const at = (title: string) => {
    const params = stepParams(slug, title);
    return { distance: Number(params.distance), outcome: pixelOutcome(Number(params.distance), Number(params.pixels)) };
  };

  it('"closer means more segments": the close step needs well more than the first steps, and the far step fewer', () => {
    const first = at('Tolerance on the screen');
    const close = at('Closer means more segments');
    const far = at('Far away, cheaper');
    expect(close.distance).toBeLessThan(first.distance);
    expect(close.outcome.result.segments).toBeGreaterThanOrEqual(first.outcome.result.segments * 1.4);
    expect(far.outcome.result.segments).toBeLessThan(first.outcome.result.segments);
    // "fewer than half of the segments it needed up close"
    expect(far.outcome.result.segments * 2).toBeLessThan(close.outcome.result.segments);
    expect(close.outcome.result.maxDepthReached).toBe(false);
  });

  it('"the near end is only 1 away" in the close step, and its near half gets more and shorter segments', () => {
    const { distance, outcome } = at('Closer means more segments');
    expect(stepText(slug, 'Closer means more segments')).toContain(`now ${distance} units away, and its near end only ${distance - CURVE_HALF_DEPTH}.`);
    expect(outcome.near.segments).toBeGreaterThan(outcome.far.segments);
    expect(outcome.near.meanLength).toBeLessThan(outcome.far.meanLength * 0.75);
    expect(outcome.near.segments + outcome.far.segments).toBe(outcome.result.segments);
  });

  it('far away the two halves get the same number of segments', () => {
    const { outcome } = at('Far away, cheaper');
    expect(outcome.near.segments).toBe(outcome.far.segments);
  });

  it('"four times farther away needs roughly half as many segments, not a quarter"', () => {
    for (const d of [5, 6, 7]) {
      const near = pixelOutcome(d, 1).result.segments;
      const far = pixelOutcome(4 * d, 1).result.segments;
      expect(far).toBeGreaterThan(near / 4);
      expect(far).toBeLessThanOrEqual(near * 0.6);
    }
  });

  it('every sampled distance from the close step outwards gives a count no larger than at a nearer one', () => {
    const counts = [5, 6, 8, 10, 12, 16, 20, 28].map((d) => pixelOutcome(d, 1).result.segments);
    for (let i = 1; i < counts.length; i++) expect(counts[i]!).toBeLessThanOrEqual(counts[i - 1]!);
    expect(counts[0]).toBeGreaterThan(counts.at(-1)! * 2);
  });

  it('behind the camera: thousands of segments, the depth cap reached, nearly all of them where nothing is seen', () => {
    const { outcome } = at('Behind the camera');
    expect(outcome.result.maxDepthReached).toBe(true);
    expect(outcome.result.segments).toBeGreaterThan(1000);
    let unseen = 0;
    for (let i = 0; i < outcome.result.segments; i++) {
      if (-outcome.result.points[3 * i + 2]! <= PIXEL_CAMERA.near) unseen++;
    }
    expect(unseen / outcome.result.segments).toBeGreaterThan(0.9);
  });
});

describe('lesson 6, the control mesh', () => {
  const slug = 'bezier-control-mesh';
  const held = (title: string) => {
    const params = stepParams(slug, title);
    const patch = patchFromParams(String(params.preset), params.points as number[]);
    const k = Number(params.selected);
    return { k, gap: sampledDistanceToPatch(patch, patch.points.subarray(3 * k, 3 * k + 3)).distance, patch };
  };

  it('step 2 is not step 1: its held inner point has been pulled to twice its height', () => {
    const first = held('From a curve to a surface');
    const pulled = held('Pull a control point');
    expect(pulled.k).toBe(first.k);
    expect(pulled.patch.points[3 * pulled.k + 2]).toBeCloseTo(2 * first.patch.points[3 * first.k + 2]!, 5);
  });

  it('"the surface bends towards the point, but does not go through it"', () => {
    const first = held('From a curve to a surface');
    const pulled = held('Pull a control point');
    expect(pulled.gap).toBeGreaterThan(0.5);
    const centre = (patch: typeof first.patch) => evaluatePatch(patch, 1 / 3, 1 / 3, new Float64Array(3))[2]!;
    expect(centre(pulled.patch)).toBeGreaterThan(centre(first.patch) + 0.1);
  });

  it('"the surface passes exactly through the four corner points": the held corner has no gap', () => {
    const corner = held('Only the corners are pinned');
    expect(corner.k).toBe(0);
    expect(corner.gap).toBeLessThan(1e-12);
    for (const k of [3, 12, 15]) {
      expect(sampledDistanceToPatch(corner.patch, corner.patch.points.subarray(3 * k, 3 * k + 3)).distance).toBeLessThan(1e-12);
    }
  });
});

describe('lesson 7, evaluating a surface', () => {
  it('"both end at the same point": rows first and columns first agree', () => {
    const params = stepParams('evaluating-a-surface', 'The other way round');
    const patch = patchFromParams(String(params.preset), params.points as number[]);
    const a = evaluatePatch(patch, Number(params.s), Number(params.t), new Float64Array(3));
    const b = evaluatePatchTThenS(patch, Number(params.s), Number(params.t), new Float64Array(3));
    expect(Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!)).toBeLessThan(1e-12);
  });
});

describe('lesson 8, normals', () => {
  const slug = 'surface-normals';
  const at = (title: string) => {
    const params = stepParams(slug, title);
    const patch = getModel('teapot').patches[Number(params.patch)]!;
    const d = createPatchDerivatives();
    evaluatePatchDerivatives(patch, Number(params.s), Number(params.t), d);
    const normal = patchNormal(patch, Number(params.s), Number(params.t), new Float64Array(3));
    return { lenS: Math.hypot(...d.ds), lenT: Math.hypot(...d.dt), normal };
  };

  it('"each of the four patches there has one whole row of control points collapsed onto that point"', () => {
    const params = stepParams(slug, 'A pole on the teapot\'s lid');
    const teapot = getModel('teapot');
    const row0 = (k: number) => Array.from(teapot.patches[k]!.points.subarray(0, 12));
    const tip = row0(Number(params.patch)).slice(0, 3);
    const collapsedAt = (k: number) => {
      const row = row0(k);
      return [0, 1, 2, 3].every((i) => Math.hypot(row[3 * i]! - tip[0]!, row[3 * i + 1]! - tip[1]!, row[3 * i + 2]! - tip[2]!) < 1e-9);
    };
    expect(collapsedAt(Number(params.patch))).toBe(true);
    expect(teapot.patches.filter((_, k) => collapsedAt(k))).toHaveLength(4);
  });

  it('near the lid\'s pole the s tangent is short; at the pole it is zero, and the normal is a unit vector straight up', () => {
    const near = at('A pole on the teapot\'s lid');
    const pole = at('How the pole is handled');
    expect(near.lenS).toBeGreaterThan(0);
    expect(near.lenS).toBeLessThan(near.lenT);
    // "about 0.17 for ∂x/∂s against about 1.95 for ∂x/∂t"
    expect(near.lenS).toBeCloseTo(0.17, 2);
    expect(near.lenT).toBeCloseTo(1.95, 2);
    expect(pole.lenS).toBeLessThan(1e-9);
    expect(Math.hypot(...pole.normal)).toBeCloseTo(1, 12);
    expect(pole.normal[2]).toBeCloseTo(1, 6);
  });
});

describe('numbers written in the prose are the ones the code uses', () => {
  const lessonText = (slug: string) => LESSONS.find((l) => l.slug === slug)!.steps.map((st) => st.html.replace(/<[^>]+>/g, '')).join('\n');

  it('lesson 3: "ten lines of pseudocode"', () => {
    expect(stepText('recursive-curve-tessellation', 'The real code')).toContain('ten lines of pseudocode');
    expect(PSEUDOCODE.filter((line) => line.text.trim() !== '')).toHaveLength(10);
  });

  it('lesson 4: the angle rule splits above 10°, the ratio rule above 0.02', () => {
    const source = readLessonFiles('lessons').find((f) => f.name.includes('subdivision-rules'))!.text;
    expect(source).toContain(`differ by more than $${DEFAULT_MAX_ANGLE_DEG}^\\circ$`);
    expect(source).toContain(`splits above $${DEFAULT_MAX_RATIO}$`);
  });

  it('lesson 5: a 720-pixel image, a curve 8 units deep, a depth limit of 16 halvings', () => {
    const text = lessonText('pixel-based-error');
    expect(text).toContain(`${PIXEL_CAMERA.heightPx}-pixel-tall image`);
    expect(text).toContain(`${2 * CURVE_HALF_DEPTH} units from its near end to its far end`);
    expect(text).toContain(`depth limit (${DEFAULT_MAX_DEPTH} halvings)`);
  });
});

