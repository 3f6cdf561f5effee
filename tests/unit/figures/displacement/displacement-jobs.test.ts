/**
 * The displacement lesson's worker job, run in Node: the lesson's claims come out of it (the midpoint
 * rule misses the spike with two triangles, sub-pixel dicing catches it with tens of thousands, the
 * mipmap within the tolerance with under a thousand); progress comes in order before one final
 * answer; the answer survives structured cloning with its transfer list; the sliced measurement is
 * the one-pass measurement; the packed trace is the trace; bad input is a message.
 */
import { describe, expect, it } from 'vitest';
import { ERROR_SPACING, runDisplacementJob } from '../../../../src/figures/displacement/displacement-jobs.ts';
import {
  type DisplacementJobRequest,
  type DisplacementJobResponse,
  type DisplacementJobResult,
  packTrace,
  traceDecisionAt,
  traceLength,
  traceVisitAt,
} from '../../../../src/figures/displacement/displacement-protocol.ts';
import { proceduralHeightField } from '../../../../src/tess/displacement/procedural-fields.ts';
import type { AdaptiveEvent } from '../../../../src/tess/surfaces/adaptive-events.ts';
import { tessellateAdaptive } from '../../../../src/tess/surfaces/adaptive-tessellate.ts';
import { displacedPatches } from '../../../../src/tess/displacement/displaced-patch.ts';
import { MEASURE_PROGRESS_STEPS, measureDisplacedError } from '../../../../src/tess/displacement/displaced-error.ts';
import { createHeightMap } from '../../../../src/tess/displacement/height-map.ts';
import { getModel } from '../../../../src/tess/patches/models/index.ts';

const FLAT = getModel('flat').patches[0]!;
const SPIKE_STEP: Omit<DisplacementJobRequest, 'id' | 'rule'> = {
  kind: 'displace',
  patch: FLAT,
  source: { kind: 'procedural', name: 'spike' },
  displace: true,
  amplitude: 0.2,
  tolerance: 0.01,
  trace: false,
  drawLimit: Infinity,
};

function run(request: DisplacementJobRequest): { responses: DisplacementJobResponse[]; transfers: Transferable[][] } {
  const responses: DisplacementJobResponse[] = [];
  const transfers: Transferable[][] = [];
  runDisplacementJob(request, (message, transfer = []) => {
    responses.push(message);
    transfers.push(transfer);
  });
  return { responses, transfers };
}

function resultOf(responses: DisplacementJobResponse[]): DisplacementJobResult {
  const last = responses.at(-1)!;
  if (last.kind !== 'result') throw new Error(`expected a result, got ${JSON.stringify(last)}`);
  return last;
}

function triangles(result: DisplacementJobResult): number {
  return result.mesh.indices.length / 3;
}

describe("the displacement job on the lesson's spike", () => {
  it('midpoint: two triangles, and the spike missed by most of the amplitude', () => {
    const result = resultOf(run({ ...SPIKE_STEP, id: 1, rule: 'midpoint' }).responses);
    expect(triangles(result)).toBe(2);
    expect(result.error).toBeGreaterThan(0.5 * SPIKE_STEP.amplitude);
  });

  it(
    'sub-pixel dicing: tens of thousands of triangles, and the spike reached (error far below the amplitude)',
    { tags: ['slow'] },
    () => {
      const result = resultOf(run({ ...SPIKE_STEP, id: 2, rule: 'subpixel' }).responses);
      expect(triangles(result)).toBeGreaterThan(20_000);
      expect(result.error).toBeLessThan(0.5 * SPIKE_STEP.amplitude);
    },
  );

  it('mipmap: within the tolerance with under a thousand triangles', () => {
    const result = resultOf(run({ ...SPIKE_STEP, id: 3, rule: 'mipmap' }).responses);
    expect(triangles(result)).toBeLessThan(1000);
    expect(triangles(result)).toBeGreaterThan(100);
    expect(result.error).toBeLessThanOrEqual(SPIKE_STEP.tolerance);
  });
});

describe("the job's answers", () => {
  it('a mesh over the draw limit comes with a stand-in to draw, of its own vertices; the numbers stay whole', () => {
    const whole = resultOf(run({ ...SPIKE_STEP, id: 30, rule: 'mipmap' }).responses);
    expect(whole.drawnCorners).toBeNull();
    const limit = Math.floor(triangles(whole) / 3);
    const limited = resultOf(run({ ...SPIKE_STEP, id: 31, rule: 'mipmap', drawLimit: limit }).responses);
    const corners = limited.drawnCorners!;
    expect(corners.length / 3).toBeGreaterThan(0);
    expect(corners.length / 3).toBeLessThanOrEqual(limit);
    const vertices = limited.mesh.positions.length / 3;
    expect(corners.every((v) => v < vertices)).toBe(true);
    expect(triangles(limited)).toBe(triangles(whole));
    expect(limited.error).toBe(whole.error);
  });

  it('progress first (tessellating, then measuring with a rising fraction), then one final result for the same id', () => {
    const { responses } = run({ ...SPIKE_STEP, id: 7, rule: 'mipmap' });
    expect(responses.every((r) => r.id === 7)).toBe(true);
    expect(responses.filter((r) => r.final)).toHaveLength(1);
    expect(responses.at(-1)!.kind).toBe('result');
    const progress = responses.slice(0, -1);
    expect(progress.every((r) => r.kind === 'progress')).toBe(true);
    expect(progress[0]).toMatchObject({ stage: 'tessellating' });
    const fractions = progress.flatMap((r) => (r.kind === 'progress' && r.stage === 'measuring' ? [r.fraction] : []));
    expect(fractions[0]).toBe(0);
    expect(fractions.at(-1)).toBe(1);
    for (let k = 1; k < fractions.length; k++) expect(fractions[k]!).toBeGreaterThan(fractions[k - 1]!);
  });

  it('the result survives structured cloning with its transfer list (each buffer once), and the buffers move', () => {
    const { responses, transfers } = run({ ...SPIKE_STEP, id: 8, rule: 'mipmap', trace: true });
    const result = resultOf(responses);
    const transfer = transfers.at(-1)!;
    expect(new Set(transfer).size).toBe(transfer.length);
    const copy = structuredClone(result, { transfer }) as DisplacementJobResult;
    expect(copy.mesh.indices.length / 3).toBeGreaterThan(100);
    expect(copy.carriedOverNormals.length).toBe(copy.mesh.normals.length);
    expect(traceLength(copy.trace)).toBeGreaterThan(0);
    expect(result.mesh.positions.length).toBe(0); // moved, not copied
  });

  it("carried-over normals are the flat patch's (all along z) while the recomputed ones lean on the spike", () => {
    const result = resultOf(run({ ...SPIKE_STEP, id: 9, rule: 'mipmap' }).responses);
    const { carriedOverNormals: carried, mesh } = result;
    for (let k = 0; k < carried.length; k += 3) expect(Math.abs(carried[k + 2]!)).toBeCloseTo(1, 6);
    let leaning = 0;
    for (let k = 0; k < mesh.normals.length; k += 3) if (Math.abs(mesh.normals[k + 2]!) < 0.99) leaning++;
    expect(leaning).toBeGreaterThan(0);
  });

  it('displacement off: the bare patch under the midpoint rule, measured against the bare patch', () => {
    const result = resultOf(run({ ...SPIKE_STEP, id: 10, rule: 'mipmap', displace: false }).responses);
    expect(triangles(result)).toBe(2);
    expect(result.error).toBeLessThan(1e-6);
  });

  it("the student's image travels in the request and drives the splitter", () => {
    const data = new Float32Array(32 * 32);
    data[16 * 32 + 16] = 1;
    const image = createHeightMap(32, 32, data);
    const result = resultOf(
      run({ ...SPIKE_STEP, id: 11, rule: 'mipmap', source: { kind: 'image', name: 'dot.png', map: image } }).responses,
    );
    expect(triangles(result)).toBeGreaterThan(2);
    expect(result.error).toBeLessThanOrEqual(SPIKE_STEP.tolerance);
  });

  it('bad input is one final failure that states the rule', () => {
    const { responses } = run({ ...SPIKE_STEP, id: 12, rule: 'mipmap', amplitude: Number.NaN });
    expect(responses.at(-1)).toMatchObject({ kind: 'failed', id: 12, final: true });
    const last = responses.at(-1)!;
    expect(last.kind === 'failed' && last.message).toMatch(/amplitude must be a finite number/);
  });
});

describe('measureDisplacedError with progress', () => {
  it('reports rising fractions up to 1 and measures exactly as without them', () => {
    const field = proceduralHeightField('bumps');
    const patch = getModel('wave').patches[0]!;
    const { mesh } = tessellateAdaptive([patch], {
      tolerance: 0.05,
      displacement: { field, amplitude: 0.15, rule: 'mipmap' },
    });
    const surfaces = displacedPatches([patch], field, { amplitude: 0.15 });
    const options = { maxParamSpacing: 4 * ERROR_SPACING, samplesPerEdge: 2 };
    const whole = measureDisplacedError(surfaces, mesh, options);
    const fractions: number[] = [];
    const withProgress = measureDisplacedError(surfaces, mesh, { ...options, onProgress: (f) => fractions.push(f) });
    expect(withProgress).toEqual(whole);
    expect(fractions.length).toBeGreaterThanOrEqual(MEASURE_PROGRESS_STEPS);
    expect(fractions.length).toBeLessThanOrEqual(MEASURE_PROGRESS_STEPS + 1);
    expect(fractions.every((f, k) => k === 0 || f > fractions[k - 1]!)).toBe(true);
    expect(fractions.at(-1)).toBe(1);
  });
});

describe('the packed trace', () => {
  it('has one row per visit with its rectangle, its mipmap query and its decision', () => {
    const events: AdaptiveEvent[] = [];
    tessellateAdaptive([FLAT], {
      tolerance: 0.02,
      displacement: { field: proceduralHeightField('spike'), amplitude: 0.2, rule: 'mipmap' },
      onEvent: (e) => events.push(e),
    });
    const visits = events.filter((e) => e.kind === 'visit');
    const decisions = events.filter((e) => e.kind === 'decision');
    const queries = events.filter((e) => e.kind === 'mipmap-query');
    const trace = packTrace(events);
    expect(traceLength(trace)).toBe(visits.length);
    expect(queries.length).toBeGreaterThan(0);
    // Each visit's own events follow it: match them up by position in the event list.
    let k = -1;
    let checked = 0;
    for (const e of events) {
      if (e.kind === 'visit') {
        k++;
        expect(traceVisitAt(trace, k)).toMatchObject({
          s0: e.s0,
          s1: e.s1,
          t0: e.t0,
          t1: e.t1,
          depth: e.depth,
          patchIndex: e.patchIndex,
        });
      } else if (e.kind === 'decision') {
        expect(traceDecisionAt(trace, k)).toBe(e.decision);
        checked++;
      } else if (e.kind === 'mipmap-query') {
        const { level, i0, i1, j0, j1, exact, minHeight, maxHeight, bound, tolerance } = e;
        expect(traceVisitAt(trace, k).query).toEqual({
          level,
          i0,
          i1,
          j0,
          j1,
          exact,
          minHeight,
          maxHeight,
          bound,
          tolerance,
        });
      }
    }
    expect(checked).toBe(decisions.length);
  });

  it('is empty without events, and a visit without a decision reads as null', () => {
    expect(traceLength(packTrace([]))).toBe(0);
    const trace = packTrace([
      { kind: 'visit', id: 0, parentId: null, patchIndex: 0, depth: 0, s0: 0, s1: 1, t0: 0, t1: 1 } as AdaptiveEvent,
    ]);
    expect(traceVisitAt(trace, 0)).toMatchObject({ decision: null, query: null });
  });
});
