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
import { tessellateAdaptive } from '../../../src/tess/surfaces/adaptive-tessellate.ts';
import type { AdaptiveEvent, DecisionEvent, TestEvent } from '../../../src/tess/surfaces/adaptive-events.ts';
import { findCracks } from '../../../src/tess/patches/mesh-topology.ts';
import { getModel } from '../../../src/tess/patches/models/index.ts';
import type { Mesh as CoreMesh } from '../../../src/tess/core/mesh.ts';
import { runWorkbenchJob } from '../../../src/figures/workbench/workbench-jobs.ts';
import type {
  MeasureResponse,
  MeshResponse,
  TessellationSettings,
  WorkbenchResponse,
} from '../../../src/figures/workbench/workbench-protocol.ts';
import type { CameraSpec } from '../../../src/tess/core/camera.ts';
import { runRayJob } from '../../../src/figures/raytrace/ray-jobs.ts';
import type { ErrorStats, RayResponse, RayStats, RowsResponse } from '../../../src/figures/raytrace/ray-protocol.ts';
import type { RayStrategy } from '../../../src/tess/raytrace/ray.ts';
import { RAY_CAMERA } from '../../../src/figures/raytrace/ray-camera.ts';
import { runDisplacementJob } from '../../../src/figures/displacement/displacement-jobs.ts';
import {
  type DisplacementJobRequest,
  type DisplacementJobResponse,
  type DisplacementJobResult,
  traceLength,
  traceVisitAt,
} from '../../../src/figures/displacement/displacement-protocol.ts';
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
    let s = 0,
      t = 0;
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
    const inTwistedCorner = (c: { s: number; t: number }): boolean =>
      (c.s < 0.25 && c.t > 0.75) || (c.s > 0.75 && c.t < 0.25);
    expect(coarse.every(inTwistedCorner)).toBe(true);
    expect(stepText(10, 4)).toMatch(/only 16 of its 200 triangles/);
  });
  it('10.4: on the flat square every triangle is finer than needed, even at n = 1', () => {
    const cells = uniformStep({ preset: 'flat', points: [0], tolerance: 0.02 }, 1);
    expect(cells.every((c) => c.verdict === 'wasted')).toBe(true);
  });
});

/** The adaptive figure's trace for a step: the same call the figure makes (traceOf in surface-adaptive.ts). */
function adaptiveTrace(
  params: ParamValues,
  tolerance = Number(params.tolerance),
): { events: AdaptiveEvent[]; leaves: number } {
  const events: AdaptiveEvent[] = [];
  const patch = patchFromParams(String(params.preset), params.points as number[]);
  const result = tessellateAdaptive([patch], { tolerance, onEvent: (e) => events.push(e) });
  return { events, leaves: result.report.leaves };
}
const shownEvent = (params: ParamValues): AdaptiveEvent => {
  const { events } = adaptiveTrace(params);
  return events[Math.min(Number(params.event), events.length - 1)]!;
};

describe('11 Adaptive tessellation', () => {
  it('11.1: the first rectangle is the whole square, and the five midpoint tests follow its visit', () => {
    const params = stepParams(11, 1);
    const { events } = adaptiveTrace(params);
    expect(events[0]).toMatchObject({ kind: 'visit', id: 0, s0: 0, s1: 1, t0: 0, t1: 1 });
    expect(shownEvent(params)).toMatchObject({ kind: 'test', id: 0, which: 'centre' });
    expect(events.slice(1, 6).map((e) => (e.kind === 'test' ? e.which : e.kind))).toEqual([
      's-edge-bottom',
      's-edge-top',
      't-edge-left',
      't-edge-right',
      'centre',
    ]);
  });
  it('11.2: the left and right edges fail, so the cut runs across t; 11.3: the saddle fails only at the centre and splits both ways', () => {
    expect(shownEvent(stepParams(11, 2))).toMatchObject({
      kind: 'decision',
      decision: 'split-t',
      sFailed: false,
      tFailed: true,
    });
    const saddle = adaptiveTrace(stepParams(11, 3)).events.filter(
      (e): e is TestEvent => e.kind === 'test' && e.id === 0,
    );
    expect(saddle.filter((e) => !e.pass).map((e) => e.which)).toEqual(['centre']);
    expect(shownEvent(stepParams(11, 3))).toMatchObject({
      kind: 'decision',
      decision: 'split-both',
      centreFailed: true,
    });
  });
  it('11.4: the step opens on the first split in s', () => {
    const params = stepParams(11, 4);
    const { events } = adaptiveTrace(params);
    const firstSplitS = events.findIndex((e) => e.kind === 'decision' && e.decision === 'split-s');
    expect(Number(params.event)).toBe(firstSplitS);
  });
  it('11.5: the step opens on the first accept, the rectangle s 0.25–0.5, t 0–0.125 at depth 4', () => {
    const params = stepParams(11, 5);
    const { events } = adaptiveTrace(params);
    const firstAccept = events.findIndex((e) => e.kind === 'decision' && e.decision === 'accept');
    expect(Number(params.event)).toBe(firstAccept);
    const id = (events[firstAccept] as DecisionEvent).id;
    expect(events.find((e) => e.kind === 'visit' && e.id === id)).toMatchObject({
      depth: 4,
      s0: 0.25,
      s1: 0.5,
      t0: 0,
      t1: 0.125,
    });
    const tests = events.filter((e): e is TestEvent => e.kind === 'test' && e.id === id);
    expect(tests.length).toBe(5);
    expect(tests.every((e) => e.pass)).toBe(true);
  });
  it('11.6: the middle band s 0.25–0.75 ends in 16 rectangles a quarter wide, the outer bands in 32 an eighth wide', () => {
    const { events } = adaptiveTrace(stepParams(11, 6));
    const visits = new Map(events.flatMap((e) => (e.kind === 'visit' ? [[e.id, e] as const] : [])));
    const leaves = events.flatMap((e) => (e.kind === 'decision' && e.decision === 'accept' ? [visits.get(e.id)!] : []));
    const wide = leaves.filter((v) => v.s1 - v.s0 === 0.25);
    const narrow = leaves.filter((v) => v.s1 - v.s0 === 0.125);
    expect([wide.length, narrow.length, leaves.length]).toEqual([16, 32, 48]);
    expect(wide.every((v) => v.s0 >= 0.25 && v.s1 <= 0.75)).toBe(true);
    expect(narrow.every((v) => v.s1 <= 0.25 || v.s0 >= 0.75)).toBe(true);
  });
  it('11.6: the finished tree used all four decisions; a smaller tolerance grows a deeper tree with more triangles', () => {
    const params = stepParams(11, 6);
    expect(params.follow).toBe(false);
    const { events, leaves } = adaptiveTrace(params);
    expect(Number(params.event)).toBeGreaterThanOrEqual(events.length - 1);
    expect(new Set(events.flatMap((e) => (e.kind === 'decision' ? [e.decision] : [])))).toEqual(
      new Set(['split-s', 'split-t', 'split-both', 'accept']),
    );
    const maxDepth = (list: AdaptiveEvent[]): number =>
      Math.max(...list.map((e) => (e.kind === 'visit' ? e.depth : 0)));
    const finer = adaptiveTrace(params, Number(params.tolerance) / 2);
    expect(finer.leaves).toBeGreaterThan(leaves);
    expect(maxDepth(finer.events)).toBeGreaterThan(maxDepth(events));
  });
  it('11.6: a uniform grid within the same tolerance needs more triangles than the finished tree', () => {
    const params = stepParams(11, 6);
    const adaptiveTriangles = 2 * adaptiveTrace(params).leaves;
    const patch = patchFromParams(String(params.preset), params.points as number[]);
    let n = 1;
    while (uniformVerdicts(patch, n, Number(params.tolerance)).maxError > Number(params.tolerance)) n++;
    expect(2 * n * n).toBeGreaterThan(adaptiveTriangles);
  });
  it('11.7: on the wave all five distances are zero and the whole patch is accepted at once', () => {
    const params = stepParams(11, 7);
    const { events, leaves } = adaptiveTrace(params);
    const tests = events.filter((e): e is TestEvent => e.kind === 'test' && e.id === 0);
    expect(tests.length).toBe(5);
    for (const test of tests) expect(test.distance).toBeLessThan(1e-12);
    expect(shownEvent(params)).toMatchObject({ kind: 'decision', decision: 'accept', id: 0 });
    expect(leaves).toBe(1);
  });
});

/** The cracks figure's mesh for a step and the core's crack report on it (what the figure counts). */
function cracksStep(params: ParamValues): { mesh: CoreMesh; report: ReturnType<typeof findCracks> } {
  const patches = getModel(params.model as 'bump' | 'teapot').patches;
  const mesh = tessellateAdaptive(patches, {
    tolerance: Number(params.tolerance),
    stitch: Boolean(params.stitch),
  }).mesh;
  return { mesh, report: findCracks(patches, mesh) };
}

describe('13 Cracks', () => {
  it('13.1–13.2: unstitched, the bump has crack edges inside the surface besides its open border', () => {
    for (const step of [1, 2]) {
      const { report } = cracksStep(stepParams(13, step));
      expect(stepParams(13, step).stitch).toBe(false);
      expect(report.cracks).toBeGreaterThan(0);
      expect(report.open).toBeGreaterThan(report.cracks);
    }
  });
  it('13.3: stitching drops the crack count to zero, and only the open border is left', () => {
    const stitched = cracksStep(stepParams(13, 3)).report;
    const unstitched = cracksStep({ ...stepParams(13, 3), stitch: false }).report;
    expect(stitched.cracks).toBe(0);
    expect(stitched.open).toBe(unstitched.open - unstitched.cracks);
  });
  it('13.4: on the unstitched teapot some cracks run along patch borders; stitched, only the natural openings stay', () => {
    const { mesh, report } = cracksStep(stepParams(13, 4));
    const onBorder = (v: number): boolean =>
      [mesh.params[v * 2]!, mesh.params[v * 2 + 1]!].some((x) => x === 0 || x === 1);
    expect(report.crackEdges.some((e) => onBorder(e.a) && onBorder(e.b))).toBe(true);
    expect(cracksStep({ ...stepParams(13, 4), stitch: true }).report.cracks).toBe(0);
    expect(cracksStep(stepParams(13, 5)).report.cracks).toBe(0);
  });
});

/** One workbench mesh job (the worker's own code) for a step's parameters, with overrides. */
function workbenchStep(
  params: ParamValues,
  change: Partial<TessellationSettings> = {},
  model = String(params.model),
): { mesh: MeshResponse; measure: MeasureResponse } {
  const settings: TessellationSettings = {
    mode: params.mode as TessellationSettings['mode'],
    segments: Number(params.segments),
    pixels: false,
    tolerance: Number(params.tolerance),
    pixelTolerance: Number(params.pixelTolerance),
    rules: [params.rules as TessellationSettings['rules'][number]],
    centreOnly: params.centreOnly as TessellationSettings['centreOnly'],
    subpatchPixels: Number(params.subpatch),
    dice: Number(params.dice),
    stitch: Boolean(params.stitch),
    displacement: null,
    ...change,
  };
  const responses: WorkbenchResponse[] = [];
  runWorkbenchJob(
    {
      kind: 'mesh',
      id: 1,
      model: { kind: 'named', name: model as 'teapot' },
      settings,
      camera: WORKBENCH_CAMERA,
      drawLimit: Infinity,
      poolMeasure: false,
    },
    (m) => responses.push(m),
  );
  return {
    mesh: responses.find((r): r is MeshResponse => r.kind === 'mesh')!,
    measure: responses.find((r): r is MeasureResponse => r.kind === 'measure')!,
  };
}
const WORKBENCH_CAMERA: CameraSpec = {
  eye: [0, -9, 5],
  target: [0, 0, 1.5],
  up: [0, 0, 1],
  fovYDeg: 35,
  heightPx: 400,
};

describe('14 Surface workbench', () => {
  it('14.2: at tolerance 0.005 no triangle goes past it, and not all come close to it', () => {
    const params = stepParams(14, 2);
    expect(params.tolerance).toBe(0.005);
    const { measure } = workbenchStep(params);
    expect(measure.maxError).toBeLessThanOrEqual(0.005);
    expect(Math.min(...measure.triangleError)).toBeLessThan(0.005 / 4);
  });
  it('14.2: the body patches are halved more often than those of the spout and the lid', () => {
    const { mesh } = workbenchStep(stepParams(14, 2));
    const meanDepth = (from: number, to: number): number => {
      let sum = 0,
        count = 0;
      for (let tri = 0; tri < mesh.triangleDepth.length; tri++) {
        const patch = mesh.mesh.patchIds[mesh.mesh.indices[tri * 3]!]!;
        if (patch < from || patch >= to) continue;
        sum += mesh.triangleDepth[tri]!;
        count++;
      }
      return sum / count;
    };
    // Newell's order: body 4–11, spout 16–19, lid 20–27.
    expect(meanDepth(4, 12)).toBeGreaterThan(meanDepth(16, 20));
    expect(meanDepth(4, 12)).toBeGreaterThan(meanDepth(20, 28));
  });
  it('14.2: a uniform grid as accurate as adaptive needs more triangles, but not dramatically more; larger-edge needs fewer still', () => {
    const params = stepParams(14, 2);
    const adaptive = workbenchStep(params);
    let n = 2;
    while (workbenchStep(params, { mode: 'uniform', segments: n }).measure.maxError > adaptive.measure.maxError) n++;
    const uniform = workbenchStep(params, { mode: 'uniform', segments: n }).mesh.stats.triangles;
    expect(uniform).toBeGreaterThan(adaptive.mesh.stats.triangles);
    expect(uniform).toBeLessThan(3 * adaptive.mesh.stats.triangles);
    expect(workbenchStep(params, { centreOnly: 'larger-edge' }).mesh.stats.triangles).toBeLessThan(
      adaptive.mesh.stats.triangles,
    );
  });
  it('14.2: on the wave the midpoint test accepts two triangles; quarter points split it; the certified bound pays with more', () => {
    const params = stepParams(14, 2);
    const midpoint = workbenchStep(params, { rules: ['midpoint'] }, 'wave');
    expect(midpoint.mesh.stats.triangles).toBe(2);
    const quarter = workbenchStep(params, { rules: ['quarter'] }, 'wave');
    expect(quarter.mesh.stats.triangles).toBeGreaterThan(2);
    expect(quarter.measure.maxError).toBeLessThan(midpoint.measure.maxError / 10);
    let n = 2;
    while (workbenchStep(params, { mode: 'uniform', segments: n }, 'wave').measure.maxError > quarter.measure.maxError)
      n++;
    expect(workbenchStep(params, { mode: 'uniform', segments: n }, 'wave').mesh.stats.triangles).toBeGreaterThan(
      quarter.mesh.stats.triangles,
    );
    expect(workbenchStep(params, { rules: ['bound'] }, 'wave').mesh.stats.triangles).toBeGreaterThan(
      quarter.mesh.stats.triangles,
    );
  });
  it('14.3: without stitching there are more open edges (the cracks) than with it', () => {
    const params = stepParams(14, 3);
    const stitched = workbenchStep(params, { stitch: true }).measure.openEdgeCount!;
    expect(workbenchStep(params, { stitch: false }).measure.openEdgeCount!).toBeGreaterThan(stitched);
  });
});

/** The figure's own camera (ray-camera.ts) for an image `height` rows high. */
const rayCamera = (height: number): CameraSpec => ({
  ...RAY_CAMERA,
  eye: [...RAY_CAMERA.eye],
  target: [...RAY_CAMERA.target],
  up: [...RAY_CAMERA.up],
  heightPx: height,
});

/** The ray figure's trace job for a step's parameters (the worker's own code); its last counts. */
function rayStep(
  params: ParamValues,
  change: { width?: number; budget?: number; strategy?: RayStrategy } = {},
): RayStats {
  const width = change.width ?? Number(params.width);
  const height = Math.max(12, Math.round((width * 3) / 4));
  const messages: RayResponse[] = [];
  runRayJob(
    {
      kind: 'trace',
      id: 1,
      strategy: change.strategy ?? (params.strategy as RayStrategy),
      width,
      height,
      tolerance: Number(params.tolerance),
      nodeBudget: change.budget ?? Number(params.budget),
      rowStart: 0,
      rowStep: 1,
      camera: rayCamera(height),
    },
    (m) => messages.push(m),
  );
  return messages.filter((m): m is RowsResponse => m.kind === 'rows').at(-1)!.stats!;
}

describe('16 Ray tracing curved surfaces', () => {
  it(
    '16.3: the tree grows only where rays come: some patches stay one unsplit box, others are cut fine',
    { timeout: 120_000 },
    () => {
      const params = stepParams(16, 3);
      const width = Number(params.width),
        height = Math.round((width * 3) / 4);
      const messages: RayResponse[] = [];
      runRayJob(
        {
          kind: 'trace',
          id: 1,
          strategy: 'lazy',
          width,
          height,
          tolerance: Number(params.tolerance),
          nodeBudget: 0,
          rowStart: 0,
          rowStep: 1,
          camera: rayCamera(height),
        },
        (m) => messages.push(m),
      );
      const frontier = messages.filter((m): m is RowsResponse => m.kind === 'rows').at(-1)!.frontier!;
      const piecesPerPatch = new Map<number, number>();
      for (let k = 0; k < frontier.length; k += 6)
        piecesPerPatch.set(frontier[k]!, (piecesPerPatch.get(frontier[k]!) ?? 0) + 1);
      const counts = [...piecesPerPatch.values()];
      expect(counts.length).toBe(32);
      expect(counts.filter((c) => c === 1).length).toBeGreaterThan(0);
      expect(Math.max(...counts)).toBeGreaterThan(50);
    },
  );
  it('16.4: few rays build a small tree (width 16 against 192)', { tags: ['slow'], timeout: 120_000 }, () => {
    const params = stepParams(16, 4);
    const few = rayStep(params, { width: 16, budget: 0 });
    const many = rayStep(params, { width: 192, budget: 0 });
    expect(few.nodesBuilt * 3).toBeLessThan(many.nodesBuilt);
  });
  it(
    '16.4: with the budget of 1500 the tree stays within it, evicting; without a limit the same image needs more',
    { timeout: 120_000 },
    () => {
      const params = stepParams(16, 4);
      expect(params.budget).toBe(1500);
      const limited = rayStep(params);
      expect(limited.retainedNodes).toBeLessThanOrEqual(1500);
      expect(limited.nodesEvicted).toBeGreaterThan(0);
      expect(rayStep(params, { budget: 0 }).retainedNodes).toBeGreaterThan(1500);
    },
  );
  it(
    '16.5: direct intersection keeps nothing and takes Newton steps; pre-tessellation keeps its whole mesh',
    { timeout: 120_000 },
    () => {
      const params = stepParams(16, 5);
      const direct = rayStep(params);
      expect(direct.retainedTriangles).toBe(0);
      expect(direct.newtonSteps).toBeGreaterThan(direct.hits);
      const pre = rayStep(params, { strategy: 'pretessellate' });
      expect(pre.retainedTriangles).toBe(pre.trianglesBuilt);
    },
  );
  it(
    '16.6: against the direct hits no pixel differs at this width; raising the coarse mesh N shrinks its gap',
    { timeout: 120_000 },
    () => {
      const params = stepParams(16, 6);
      const width = Number(params.width),
        height = Math.round((width * 3) / 4);
      const gapOf = (coarseSegments: number): ErrorStats => {
        const messages: RayResponse[] = [];
        runRayJob(
          {
            kind: 'compare',
            id: 1,
            width,
            height,
            tolerance: Number(params.tolerance),
            coarseSegments,
            camera: rayCamera(height),
          },
          (m) => messages.push(m),
        );
        return messages.find((m): m is RowsResponse => m.kind === 'rows' && m.panel === 3)!.error!;
      };
      const shown = gapOf(Number(params.coarse));
      expect(stepText(16, 6)).toMatch(/at this width none/);
      expect(shown.preVsDirect).toBe(0);
      expect(shown.lazyVsDirect).toBe(0);
      expect(gapOf(Number(params.coarse) * 3).maxGapPx).toBeLessThan(shown.maxGapPx);
    },
  );
});

/** The displacement figure's worker job for a step's parameters (procedural maps), with overrides. */
function displacementStep(params: ParamValues, change: Partial<DisplacementJobRequest> = {}): DisplacementJobResult {
  const responses: DisplacementJobResponse[] = [];
  runDisplacementJob(
    {
      kind: 'displace',
      id: 1,
      patch: getModel(params.patch as 'flat').patches[0]!,
      source: { kind: 'procedural', name: params.map as 'spike' },
      displace: Boolean(params.displace),
      amplitude: Number(params.amplitude),
      rule: params.rule as DisplacementJobRequest['rule'],
      tolerance: Number(params.tolerance),
      trace: false,
      drawLimit: Infinity,
      ...change,
    },
    (m) => responses.push(m),
  );
  const last = responses.at(-1)!;
  if (last.kind !== 'result') throw new Error(`no result: ${JSON.stringify(last)}`);
  return last;
}
const triangleCount = (r: DisplacementJobResult): number => r.mesh.indices.length / 3;

describe('15 Displacement mapping', () => {
  it(
    '15.1: with the bumps displaced the splitter needs more triangles than for the bare patch',
    { tags: ['slow'], timeout: 120_000 },
    () => {
      const params = stepParams(15, 1);
      expect(triangleCount(displacementStep(params))).toBeGreaterThan(
        triangleCount(displacementStep(params, { displace: false })),
      );
    },
  );
  it('15.2: the midpoint rule accepts the spiked square as two triangles, missing by most of the amplitude', () => {
    const params = stepParams(15, 2);
    const result = displacementStep(params);
    expect(triangleCount(result)).toBe(2);
    expect(result.error).toBeGreaterThan(0.5 * Number(params.amplitude));
  });
  it('15.5: the first rectangle reads a coarse level; the reads move down the pyramid to the map itself near the spike', () => {
    const params = stepParams(15, 5);
    const { trace } = displacementStep(params, { trace: true });
    const visits = Array.from({ length: traceLength(trace) }, (_, k) => traceVisitAt(trace, k));
    expect(visits.length).toBeGreaterThan(10);
    const levels = visits.map((v) => v.query!.level);
    expect(levels[0]).toBeGreaterThanOrEqual(4);
    expect(Math.min(...levels)).toBe(0);
    // Deeper rectangles read finer levels: the mean level falls with depth.
    const meanLevelAt = (depth: number): number => {
      const at = visits.filter((v) => v.depth === depth);
      return at.reduce((sum, v) => sum + v.query!.level, 0) / at.length;
    };
    expect(meanLevelAt(4)).toBeLessThan(meanLevelAt(1));
  });
  it(
    '15.3–15.4: sub-pixel dicing cuts to 1/128 and reaches the spike; the mipmap stays within the tolerance with a small fraction of its triangles',
    { tags: ['slow'], timeout: 120_000 },
    () => {
      const dice = displacementStep(stepParams(15, 3));
      // Every rectangle down to 1/128 of the side: at least the 2 · 128² triangles of that grid.
      expect(triangleCount(dice)).toBeGreaterThanOrEqual(2 * 128 * 128);
      expect(dice.error).toBeLessThan(0.5 * Number(stepParams(15, 3).amplitude));
      const params = stepParams(15, 4);
      const mipmap = displacementStep(params);
      expect(mipmap.error).toBeLessThanOrEqual(Number(params.tolerance));
      expect(triangleCount(mipmap)).toBeLessThan(0.05 * triangleCount(dice));
    },
  );
});
