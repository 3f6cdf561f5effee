/**
 * Displacement benchmark (printed, never asserted): on the map with seven sparse one-texel spikes
 * (procedural:spikes, 256²) over the flat 2 × 2 patch, amplitude 0.2, the triangles and CPU time
 * each subdivision rule needs so that the error measured against the displaced surface (samples
 * half a texel apart) is within a target:
 *   mipmap    tolerance = the target (the bound is certified);
 *   midpoint  the largest of target·0.5^k (k ≤ 10) that meets it, if any;
 *   subpixel  the smallest camera (80, 160, 320 px high, straight down) whose dicing meets it.
 * Times are medians of CPU time; the largest runs are timed once.
 */
import { tessellateAdaptive } from '../../src/tess/surfaces/adaptive-tessellate.ts';
import { makeCamera } from '../../src/tess/core/camera.ts';
import { displacedPatches } from '../../src/tess/displacement/displaced-patch.ts';
import { measureDisplacedError } from '../../src/tess/displacement/displaced-error.ts';
import type { Mesh } from '../../src/tess/core/mesh.ts';
import { heightFieldFromMap } from '../../src/tess/displacement/minmax-mipmap.ts';
import { flatPatch } from '../../src/tess/patches/models/index.ts';
import { proceduralHeightMap } from '../../src/tess/displacement/procedural-maps.ts';
import { proceduralHeightField } from '../../src/tess/displacement/procedural-fields.ts';
import { getModel } from '../../src/tess/patches/models/index.ts';
import { timeMedian } from './surfaces.ts';

const AMPLITUDE = 0.2;
const TARGETS = [0.02, 0.01, 0.005];
const SUBPIXEL_HEIGHTS = [80, 160, 320];

interface Outcome {
  setting: string;
  triangles: number;
  error: number;
  ms: number;
  met: boolean;
}

/**
 * The workbench's default displaced state (teapot, spike, amplitude 0.1, adaptive, tolerance 0.01,
 * mipmap rule): the dense measurement it used to make (every half texel, 3 samples per edge at
 * least) against the estimate it makes now (every 4 texels, the corners at least, bound tightened
 * to 1.75 × the sampled max). Interleaved runs, CPU time, median and range.
 */
function benchDisplacedEstimate(runs = 3): void {
  const teapot = getModel('teapot').patches;
  const field = proceduralHeightField('spike');
  const { mesh } = tessellateAdaptive(teapot, {
    tolerance: 0.01,
    displacement: { field, amplitude: 0.1, rule: 'mipmap' },
  });
  const surfaces = displacedPatches(teapot, field, { amplitude: 0.1 });
  const kinds = {
    dense: { maxParamSpacing: 0.5 / 256, samplesPerEdge: 3 },
    estimate: { maxParamSpacing: 4 / 256, samplesPerEdge: 1, boundRatio: 1.75 },
  } as const;
  const times: Record<keyof typeof kinds, number[]> = { dense: [], estimate: [] };
  const reports = {} as Record<keyof typeof kinds, ReturnType<typeof measureDisplacedError>>;
  for (let k = 0; k < runs; k++) {
    for (const kind of ['dense', 'estimate'] as const) {
      const c = process.cpuUsage();
      reports[kind] = measureDisplacedError(surfaces, mesh, kinds[kind]);
      const d = process.cpuUsage(c);
      times[kind].push((d.user + d.system) / 1000);
    }
  }
  const median = (v: number[]): number => v.toSorted((a, b) => a - b)[v.length >> 1]!;
  console.log(
    `\nDisplaced error on the workbench's default spike state (teapot, ${mesh.indices.length / 3} triangles), ${runs} interleaved runs, CPU ms`,
  );
  console.log(
    `${'measure'.padStart(9)} ${'median ms'.padStart(10)} ${'range'.padStart(17)} ${'samples'.padStart(10)} ${'max'.padStart(9)} ${'bound'.padStart(9)}  ×dense ms`,
  );
  for (const kind of ['dense', 'estimate'] as const) {
    const t = times[kind];
    const r = reports[kind];
    console.log(
      `${kind.padStart(9)} ${median(t).toFixed(0).padStart(10)} ${`${Math.min(...t).toFixed(0)}–${Math.max(...t).toFixed(0)}`.padStart(17)} ${String(r.samples).padStart(10)} ${r.maxError.toFixed(5).padStart(9)} ${r.maxErrorBound.toFixed(5).padStart(9)}  ${(median(t) / median(times.dense)).toFixed(3).padStart(9)}`,
    );
  }
  console.log(
    `bound of the estimate / dense max: ${(reports.estimate.maxErrorBound / reports.dense.maxError).toFixed(2)}`,
  );
}

export default async function benchDisplacement(): Promise<void> {
  benchDisplacedEstimate();
  const patches = [flatPatch()];
  const field = heightFieldFromMap(proceduralHeightMap('spikes', 256), 'spikes');
  const surfaces = displacedPatches(patches, field, { amplitude: AMPLITUDE });
  const errorOf = (mesh: Mesh): number =>
    measureDisplacedError(surfaces, mesh, { maxParamSpacing: 0.5 / 256, samplesPerEdge: 2 }).maxError;
  const timed = (make: () => Mesh, big: boolean): { mesh: Mesh; ms: number } => {
    let mesh = make();
    const ms = big ? timeMedian(() => void (mesh = make()), 1, 0, 0) : timeMedian(() => void (mesh = make()));
    return { mesh, ms };
  };

  // Sub-pixel dicing ignores the tolerance: one run per camera serves every target.
  const subpixelRuns = new Map<number, Omit<Outcome, 'met'>>();
  const subpixelRun = (heightPx: number): Omit<Outcome, 'met'> => {
    let run = subpixelRuns.get(heightPx);
    if (!run) {
      const camera = makeCamera({ eye: [0, 0, 4], target: [0, 0, 0], fovYDeg: 30, heightPx });
      const r = timed(
        () =>
          tessellateAdaptive(patches, {
            tolerance: 1,
            displacement: { field, amplitude: AMPLITUDE, rule: 'subpixel', camera },
          }).mesh,
        heightPx > 80,
      );
      run = {
        setting: `${heightPx} px camera`,
        triangles: r.mesh.indices.length / 3,
        error: errorOf(r.mesh),
        ms: r.ms,
      };
      subpixelRuns.set(heightPx, run);
    }
    return run;
  };

  console.log(
    `\nDisplacement: 7 one-texel spikes on a 256² map, flat 2 × 2 patch, amplitude ${AMPLITUDE}; error measured against the displaced surface`,
  );
  console.log(
    `${'target'.padStart(8)} ${'rule'.padStart(9)} ${'setting'.padStart(16)} ${'triangles'.padStart(10)} ${'max error'.padStart(10)} ${'ms'.padStart(9)}  ×mipmap triangles  ×mipmap ms`,
  );
  for (const target of TARGETS) {
    const rows: Array<[string, Outcome]> = [];
    const mip = timed(
      () =>
        tessellateAdaptive(patches, {
          tolerance: target,
          displacement: { field, amplitude: AMPLITUDE, rule: 'mipmap' },
        }).mesh,
      false,
    );
    const mipmap: Outcome = {
      setting: `tolerance ${target}`,
      triangles: mip.mesh.indices.length / 3,
      error: errorOf(mip.mesh),
      ms: mip.ms,
      met: false,
    };
    mipmap.met = mipmap.error <= target;
    rows.push(['mipmap', mipmap]);

    let midpoint: Outcome | null = null;
    for (let k = 0; k <= 10; k++) {
      const tolerance = target * 0.5 ** k;
      const run = timed(
        () =>
          tessellateAdaptive(patches, { tolerance, displacement: { field, amplitude: AMPLITUDE, rule: 'midpoint' } })
            .mesh,
        false,
      );
      const error = errorOf(run.mesh);
      midpoint = {
        setting: `tolerance ${tolerance.toPrecision(2)}`,
        triangles: run.mesh.indices.length / 3,
        error,
        ms: run.ms,
        met: error <= target,
      };
      if (midpoint.met) break;
    }
    rows.push(['midpoint', midpoint!]);

    let subpixel: Outcome | null = null;
    for (const heightPx of SUBPIXEL_HEIGHTS) {
      const run = subpixelRun(heightPx);
      subpixel = { ...run, met: run.error <= target };
      if (subpixel.met) break;
    }
    rows.push(['subpixel', subpixel!]);

    for (const [rule, o] of rows) {
      const ratioT = (o.triangles / mipmap.triangles).toFixed(1);
      const ratioMs = (o.ms / mipmap.ms).toFixed(1);
      console.log(
        `${String(target).padStart(8)} ${rule.padStart(9)} ${o.setting.padStart(16)} ${String(o.triangles).padStart(10)} ${o.error.toFixed(4).padStart(10)} ${o.ms.toFixed(2).padStart(9)}  ${ratioT.padStart(17)}  ${ratioMs.padStart(10)}${o.met ? '' : '  (target not met)'}`,
      );
    }
  }
}
