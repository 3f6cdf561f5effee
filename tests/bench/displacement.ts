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

export default async function benchDisplacement(): Promise<void> {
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
