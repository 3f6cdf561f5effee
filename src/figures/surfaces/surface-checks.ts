/**
 * Checks and challenges of the surface lessons (6–13): computed on the patch, tolerance and grid
 * the figure shows, by the core (evaluatePatch, patchNormalMethod, convexHull, tessellateUniform,
 * tessellateAdaptive and its trace, tessellateMixed, findCracks). See check-types.ts.
 */
import {
  evaluatePatch,
  evaluatePatchTThenS,
  patchExtent,
  patchNormalMethod,
  type BezierPatch,
} from '../../tess/patches/bezier-patch.ts';
import { getModel } from '../../tess/patches/models/index.ts';
import { convexHull, isInsideHull, type ConvexHull } from '../../tess/core/convex-hull.ts';
import { triangleCount } from '../../tess/core/mesh.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { measureSurfaceError } from '../../tess/surfaces/surface-error.ts';
import { tessellateAdaptive } from '../../tess/surfaces/adaptive-tessellate.ts';
import { tessellateMixed } from '../../tess/surfaces/mixed-tessellate.ts';
import type { AdaptiveEvent, DecisionEvent, TestEvent } from '../../tess/surfaces/adaptive-events.ts';
import { findCracks } from '../../tess/patches/mesh-topology.ts';
import { patchFromParams } from './patch-params.ts';
import { formatMeasure as f, YES_NO, type FigureComputations, type Random, figureChecks } from '../check-types.ts';
import { SURFACE_FIGURE_CATALOG } from './surface-catalog.ts';

/** The values of the figures that show one patch (surface-catalog.ts, patchParams). */
interface PatchValues {
  readonly preset: string;
  readonly points: readonly number[];
}

function figurePatch(params: PatchValues): BezierPatch {
  return patchFromParams(params.preset, params.points);
}

function presetPatch(params: PatchValues): BezierPatch {
  return patchFromParams(params.preset, [0]);
}

function pointOf(patch: BezierPatch, k: number): [number, number, number] {
  return [patch.points[k * 3]!, patch.points[k * 3 + 1]!, patch.points[k * 3 + 2]!];
}

function distance3(a: ArrayLike<number>, b: ArrayLike<number>): number {
  return Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!);
}

/** The surface's nearest approach to p: a 33 × 33 grid, then a shrinking pattern search around the best sample. */
function distanceToSurface(patch: BezierPatch, p: ArrayLike<number>): number {
  const q = new Float64Array(3);
  const at = (s: number, t: number): number => distance3(evaluatePatch(patch, s, t, q), p);
  let best = { s: 0, t: 0, d: Infinity };
  for (let j = 0; j <= 32; j++) {
    for (let i = 0; i <= 32; i++) {
      const d = at(i / 32, j / 32);
      if (d < best.d) best = { s: i / 32, t: j / 32, d };
    }
  }
  for (let step = 1 / 32; step > 1e-7; step /= 2) {
    for (const [ds, dt] of [
      [step, 0],
      [-step, 0],
      [0, step],
      [0, -step],
      [step, step],
      [-step, -step],
      [step, -step],
      [-step, step],
    ] as const) {
      const s = Math.min(1, Math.max(0, best.s + ds));
      const t = Math.min(1, Math.max(0, best.t + dt));
      const d = at(s, t);
      if (d < best.d) best = { s, t, d };
    }
  }
  return best.d;
}

/** Surface points on a 33 × 33 (s, t) grid that lie outside `hull`. */
function pointsOutside(patch: BezierPatch, hull: ConvexHull): { outside: number; samples: number } {
  const q = new Float64Array(3);
  let outside = 0;
  for (let j = 0; j <= 32; j++) {
    for (let i = 0; i <= 32; i++) {
      evaluatePatch(patch, i / 32, j / 32, q);
      if (!isInsideHull(hull, q[0]!, q[1]!, q[2]!)) outside++;
    }
  }
  return { outside, samples: 33 * 33 };
}

function uniformError(patch: BezierPatch, n: number): { triangles: number; maxError: number } {
  const mesh = tessellateUniform([patch], n);
  return {
    triangles: triangleCount(mesh),
    maxError: measureSurfaceError([patch], mesh, { samplesPerEdge: 8 }).maxError,
  };
}

/** The smallest uniform n (1..48, the figure's range) whose measured error is within the tolerance, or null. */
function smallestUniformN(patch: BezierPatch, tolerance: number): number | null {
  for (let n = 1; n <= 48; n++) if (uniformError(patch, n).maxError <= tolerance) return n;
  return null;
}

interface AdaptiveTrace {
  events: AdaptiveEvent[];
  leaves: number;
  triangles: number;
}
function adaptiveTrace(patch: BezierPatch, tolerance: number): AdaptiveTrace {
  const events: AdaptiveEvent[] = [];
  const result = tessellateAdaptive([patch], { tolerance, onEvent: (e) => events.push(e) });
  return { events, leaves: result.report.leaves, triangles: triangleCount(result.mesh) };
}

const DECISION_WORDS: Record<DecisionEvent['decision'], string> = {
  'split-s': 'splits in s',
  'split-t': 'splits in t',
  'split-both': 'splits both ways',
  accept: 'is accepted as two triangles',
};

function rootTests(events: readonly AdaptiveEvent[]): TestEvent[] {
  return events.filter((e): e is TestEvent => e.kind === 'test' && e.id === 0);
}

/** A random bicubic height patch over [-1, 1]² the adaptive figure can show. */
function randomHeightPatch(random: Random): number[] {
  const points: number[] = [];
  // Each shape is present or not (a coin each), so all four decisions come up: a bend across s
  // bends the s-edges, a bend along t the t-edges, and the twist moves only the centre.
  const coin = (): boolean => random() < 0.5;
  const waveS = coin() ? random() * 1.6 - 0.8 : 0;
  const bendT = coin() ? random() * 1.2 - 0.6 : 0;
  let twist = coin() ? random() * 0.8 - 0.4 : 0;
  if (waveS === 0 && bendT === 0 && twist === 0) twist = 0.5; // never the flat square
  for (let j = 0; j < 4; j++) {
    for (let i = 0; i < 4; i++) {
      const inner = (k: number): number => (k === 1 || k === 2 ? 1 : 0);
      const z = waveS * inner(i) + bendT * inner(j) + twist * (i - 1.5) * (j - 1.5);
      points.push(Number((-1 + (2 * i) / 3).toFixed(4)), Number((-1 + (2 * j) / 3).toFixed(4)), Number(z.toFixed(3)));
    }
  }
  return points;
}

const TEST_WORDS: Record<string, string> = {
  's-edge-bottom': 's-edge t = t0',
  's-edge-top': 's-edge t = t1',
  't-edge-left': 't-edge s = s0',
  't-edge-right': 't-edge s = s1',
  centre: 'centre',
  whole: 'whole',
};

function crackCounts(params: { readonly model: string; readonly tolerance: number }): {
  unstitched: number;
  stitched: number;
} {
  const patches = getModel(params.model === 'teapot' ? 'teapot' : 'bump').patches;
  const tolerance = params.tolerance;
  const count = (stitch: boolean): number =>
    findCracks(patches, tessellateAdaptive(patches, { tolerance, stitch }).mesh).cracks;
  return { unstitched: count(false), stitched: count(true) };
}

export const SURFACE_CHECKS: Readonly<Record<string, FigureComputations>> = {
  'surface-control-mesh': figureChecks(SURFACE_FIGURE_CATALOG['surface-control-mesh'].params, {
    'touches-selected': {
      kind: 'choice',
      summary: 'whether the surface passes through the selected control point',
      options: YES_NO,
      compute(params) {
        const patch = figurePatch(params);
        const k = params.selected;
        const d = distanceToSurface(patch, pointOf(patch, k));
        const touches = d <= 1e-4 * patchExtent(patch);
        return {
          answer: touches ? 'yes' : 'no',
          because: touches
            ? `Control point ${k} lies on the surface (the nearest surface point is ${f(d)} away): the corners are the points a patch always passes through.`
            : `Control point ${k} is ${f(d)} from the nearest surface point: it pulls the surface towards it without the surface reaching it.`,
          reveal: { surface: true, selected: k },
        };
      },
    },
    'move-the-middle': {
      kind: 'challenge',
      summary: 'the surface point x(½, ½) moved by 0.5 or more, the four corners where they were',
      evaluate(params) {
        const patch = figurePatch(params);
        const preset = presetPatch(params);
        const a = evaluatePatch(patch, 0.5, 0.5, new Float64Array(3));
        const b = evaluatePatch(preset, 0.5, 0.5, new Float64Array(3));
        const moved = distance3(a, b);
        const cornersMoved = Math.max(...[0, 3, 12, 15].map((k) => distance3(pointOf(patch, k), pointOf(preset, k))));
        return {
          met: moved >= 0.5 && cornersMoved < 1e-9,
          measured: `centre moved ${f(moved)}; corners moved up to ${f(cornersMoved)}`,
        };
      },
    },
  }),
  'surface-evaluation': figureChecks(SURFACE_FIGURE_CATALOG['surface-evaluation'].params, {
    'orders-agree': {
      kind: 'number',
      summary: 'the distance between the points from evaluating s first and t first',
      within: 0.001,
      compute(params) {
        const patch = figurePatch(params);
        const s = params.s,
          t = params.t;
        const a = evaluatePatch(patch, s, t, new Float64Array(3));
        const b = evaluatePatchTThenS(patch, s, t, new Float64Array(3));
        const d = distance3(a, b);
        return {
          answer: Number(d.toFixed(6)),
          because: `s first lands on (${[...a].map(f).join(', ')}) and t first on (${[...b].map(f).join(', ')}): ${f(d)} apart, since both orders compute the same double sum of Bernstein weights.`,
          reveal: { order: 'both', frame: 12 },
        };
      },
    },
    'highest-point': {
      kind: 'challenge',
      summary: 'an (s, t) within 1 % of the surface’s greatest height',
      evaluate(params) {
        const patch = figurePatch(params);
        const q = new Float64Array(3);
        let top = -Infinity,
          bottom = Infinity;
        for (let j = 0; j <= 64; j++) {
          for (let i = 0; i <= 64; i++) {
            const z = evaluatePatch(patch, i / 64, j / 64, q)[2]!;
            top = Math.max(top, z);
            bottom = Math.min(bottom, z);
          }
        }
        const z = evaluatePatch(patch, params.s, params.t, q)[2]!;
        return {
          met: top - z <= 0.01 * Math.max(1e-9, top - bottom),
          measured: `height ${f(z)} at (${f(params.s)}, ${f(params.t)}); the top is ${f(top)}`,
        };
      },
    },
  }),
  'surface-normals': figureChecks(SURFACE_FIGURE_CATALOG['surface-normals'].params, {
    'normal-method': {
      kind: 'choice',
      summary: 'how patchNormal finds the normal at (s, t)',
      options: [
        { id: 'cross', label: 'The cross product of the two tangents' },
        { id: 'twist', label: 'A fallback: a tangent crossed with the twist ∂²x/∂s∂t' },
        { id: 'limit', label: 'A fallback: the normal just inside the patch' },
        { id: 'default', label: 'No normal can be found' },
      ],
      compute(params) {
        const patch = params.model === 'teapot' ? getModel('teapot').patches[params.patch]! : figurePatch(params);
        const s = params.s,
          t = params.t;
        const method = patchNormalMethod(patch, s, t, new Float64Array(3));
        const words = {
          cross: 'the plain cross product',
          twist: 'the twist fallback',
          limit: 'the limit from inside',
          default: 'the default +z',
        }[method];
        return {
          answer: method,
          because:
            method === 'cross'
              ? `At (${f(s)}, ${f(t)}) both tangents are long enough and not parallel, so patchNormal uses ${words}.`
              : `At (${f(s)}, ${f(t)}) the tangents' cross product vanishes (a pole), so patchNormal falls back to ${words}.`,
          reveal: { s, t },
        };
      },
    },
    'find-the-pole': {
      kind: 'challenge',
      summary: 'an (s, t) on a teapot patch other than the lesson’s patch 20 where the plain cross product fails',
      evaluate(params) {
        if (params.model !== 'teapot') return { met: false, measured: 'switch the surface to the teapot' };
        const patch = getModel('teapot').patches[params.patch]!;
        const method = patchNormalMethod(patch, params.s, params.t, new Float64Array(3));
        return {
          met: method !== 'cross' && params.patch !== 20,
          measured: `patch ${params.patch} at (${f(params.s)}, ${f(params.t)}): ${method}`,
        };
      },
    },
  }),
  'surface-hull': figureChecks(SURFACE_FIGURE_CATALOG['surface-hull'].params, {
    'outside-count': {
      kind: 'number',
      summary: 'how many of 33 × 33 sampled surface points lie outside the control points’ hull',
      within: 0,
      compute(params) {
        const patch = figurePatch(params);
        const { outside, samples } = pointsOutside(patch, convexHull(patch.points));
        return {
          answer: outside,
          because: `${samples - outside} of ${samples} sampled surface points lie inside the hull of the 16 control points: every surface point is a weighted average of them with weights that are positive and sum to 1.`,
          reveal: { hull: true },
        };
      },
    },
    'leave-the-old-hull': {
      kind: 'challenge',
      summary: 'the surface pushed outside the hull of the preset’s own control points',
      evaluate(params) {
        const patch = figurePatch(params);
        const old = pointsOutside(patch, convexHull(presetPatch(params).points));
        const own = pointsOutside(patch, convexHull(patch.points));
        return {
          met: old.outside > 0,
          measured: `${old.outside} sampled points outside the preset's hull, ${own.outside} outside the current one`,
        };
      },
    },
  }),
  'surface-uniform': figureChecks(SURFACE_FIGURE_CATALOG['surface-uniform'].params, {
    'grid-triangles': {
      kind: 'number',
      summary: 'how many triangles tessellateUniform makes for an n × n grid',
      within: 0,
      compute(params) {
        const n = params.n;
        const triangles = triangleCount(tessellateUniform([figurePatch(params)], n));
        return {
          answer: triangles,
          because: `An ${n} × ${n} grid has ${n * n} cells of 2 triangles each: tessellateUniform returns ${triangles}.`,
          reveal: { n },
        };
      },
    },
    'grid-passes': {
      kind: 'choice',
      summary: 'whether the n × n grid’s measured error is within the tolerance',
      options: YES_NO,
      compute(params) {
        const n = params.n;
        const tolerance = params.tolerance;
        const { maxError } = uniformError(figurePatch(params), n);
        return {
          answer: maxError <= tolerance ? 'yes' : 'no',
          because: `At n = ${n} the largest measured error is ${f(maxError)}, ${maxError <= tolerance ? 'within' : 'over'} the tolerance ${f(tolerance)}.`,
          reveal: { n, colour: true },
        };
      },
    },
    'smallest-passing-n': {
      kind: 'challenge',
      summary: 'the smallest n whose measured error is within the tolerance',
      evaluate(params) {
        const patch = figurePatch(params);
        const n = params.n;
        const tolerance = params.tolerance;
        const here = uniformError(patch, n).maxError;
        const below = n > 1 ? uniformError(patch, n - 1).maxError : Infinity;
        return {
          met: here <= tolerance && below > tolerance,
          measured: `error ${f(here)} at n = ${n}${n > 1 ? `, ${f(below)} at n = ${n - 1}` : ''}, tolerance ${f(tolerance)}`,
        };
      },
    },
  }),
  'surface-adaptive': figureChecks(SURFACE_FIGURE_CATALOG['surface-adaptive'].params, {
    'first-decision': {
      kind: 'choice',
      summary: 'how tessellateAdaptive decides on the whole patch',
      options: [
        { id: 'split-s', label: 'Split in s' },
        { id: 'split-t', label: 'Split in t' },
        { id: 'split-both', label: 'Split both ways' },
        { id: 'accept', label: 'Accept: two triangles' },
      ],
      compute(params) {
        const tolerance = params.tolerance;
        const { events } = adaptiveTrace(figurePatch(params), tolerance);
        const index = events.findIndex((e) => e.kind === 'decision' && e.id === 0);
        const decision = events[index] as DecisionEvent;
        const tests = rootTests(events).map((e) => `${TEST_WORDS[e.which]} ${f(e.distance)}`);
        return {
          answer: decision.decision,
          because: `Against a tolerance of ${f(tolerance)} the whole patch measures ${tests.join(', ')}, so it ${DECISION_WORDS[decision.decision]}.`,
          reveal: { event: index },
        };
      },
      practice: {
        draw: (random) => ({
          points: randomHeightPatch(random),
          tolerance: Number((0.02 + random() * 0.2).toFixed(3)),
          event: 0,
        }),
        margin: (params) =>
          Math.min(
            ...rootTests(adaptiveTrace(figurePatch(params), params.tolerance).events).map(
              (e) => Math.abs(e.distance - e.tolerance) / e.tolerance,
            ),
          ),
      },
    },
    'leaf-count': {
      kind: 'number',
      summary: 'how many rectangles tessellateAdaptive accepts',
      within: 0,
      compute(params) {
        const tolerance = params.tolerance;
        const trace = adaptiveTrace(figurePatch(params), tolerance);
        return {
          answer: trace.leaves,
          because: `At tolerance ${f(tolerance)} the recursion accepts ${trace.leaves} rectangles, meshed into ${trace.triangles} triangles.`,
          reveal: { event: trace.events.length - 1 },
        };
      },
    },
    'beat-uniform': {
      kind: 'challenge',
      summary:
        'adaptive within the tolerance (measured) with under half the triangles of the smallest uniform grid that meets it',
      evaluate(params) {
        const patch = figurePatch(params);
        const tolerance = params.tolerance;
        const mesh = tessellateAdaptive([patch], { tolerance }).mesh;
        const adaptive = triangleCount(mesh);
        const error = measureSurfaceError([patch], mesh, { samplesPerEdge: 8 }).maxError;
        if (error > tolerance)
          return {
            met: false,
            measured: `adaptive's ${adaptive} triangles miss the tolerance ${f(tolerance)}: measured error ${f(error)}`,
          };
        const n = smallestUniformN(patch, tolerance);
        if (n === null) return { met: false, measured: `no uniform grid up to 48 × 48 meets ${f(tolerance)}` };
        const uniform = 2 * n * n;
        return {
          met: adaptive < uniform / 2,
          measured: `adaptive ${adaptive} triangles, uniform ${uniform} (n = ${n}) at tolerance ${f(tolerance)}`,
        };
      },
    },
  }),
  'surface-mixed': figureChecks(SURFACE_FIGURE_CATALOG['surface-mixed'].params, {
    'subpatch-triangles': {
      kind: 'number',
      summary: 'how many triangles one subpatch diced K × K gives',
      within: 0,
      compute(params) {
        const dice = params.dice;
        // One subpatch: a target size larger than the whole bump patch, so it is never split.
        const triangles = triangleCount(tessellateMixed(getModel('bump').patches, { subpatchSize: 100, dice }).mesh);
        return {
          answer: triangles,
          because: `Dicing one subpatch ${dice} × ${dice} gives ${dice * dice} cells of 2 triangles: tessellateMixed returns ${triangles}.`,
          reveal: { dice },
        };
      },
    },
    'small-triangles-cheap': {
      kind: 'challenge',
      summary: 'teapot triangles at most 5 px across with fewer than 20,000 triangles',
      evaluate(params, report) {
        if (!report || report.triangles === undefined) return null;
        const size = params.pixels / params.dice;
        return {
          met: params.model === 'teapot' && size <= 5 && report.triangles < 20000,
          measured: `${params.model}: ${report.triangles} triangles of about ${f(size)} px`,
        };
      },
    },
  }),
  'surface-cracks': figureChecks(SURFACE_FIGURE_CATALOG['surface-cracks'].params, {
    'crack-count': {
      kind: 'number',
      summary: 'how many crack edges the unstitched mesh has',
      within: 0,
      compute(params) {
        const counts = crackCounts(params);
        return {
          answer: counts.unstitched,
          because: `Unstitched, tessellateAdaptive's mesh at tolerance ${f(params.tolerance)} has ${counts.unstitched} edges used by one triangle inside the surface; stitched, ${counts.stitched}.`,
          reveal: { stitch: false },
        };
      },
    },
    'cracks-after-stitching': {
      kind: 'choice',
      summary: 'whether any crack edge is left after stitching',
      options: YES_NO,
      compute(params) {
        const counts = crackCounts(params);
        return {
          answer: counts.stitched > 0 ? 'yes' : 'no',
          because: `Stitching takes the ${counts.unstitched} crack edges down to ${counts.stitched}: each cell with a neighbour's vertices on its edges is cut so it uses them.`,
          reveal: { stitch: true },
        };
      },
    },
    'many-cracks-closed': {
      kind: 'challenge',
      summary: 'a teapot tolerance of 0.2 or more with over 100 crack edges unstitched, then stitched shut',
      evaluate(params) {
        if (params.model !== 'teapot') return { met: false, measured: 'switch the model to the teapot' };
        const counts = crackCounts(params);
        return {
          met: params.tolerance >= 0.2 && counts.unstitched > 100 && params.stitch === true && counts.stitched === 0,
          measured: `tolerance ${f(params.tolerance)}: ${counts.unstitched} crack edges unstitched, ${counts.stitched} stitched; stitching is ${params.stitch ? 'on' : 'off'}`,
        };
      },
    },
  }),
};
