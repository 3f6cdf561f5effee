/**
 * `npm run tess -- surface --model teapot|teacup|teaspoon|<preset>|FILE --mode uniform|adaptive|mixed
 *   [--segments N] [--tolerance T | --pixels P --camera "..."] [--rules ...] [--min-depth N] [--max-depth N]
 *   [--centre-only both|larger-edge] [--subpatch-pixels P | --subpatch-size W] [--dice K] [--no-stitch]
 *   [--max-leaves N] [--repeat N]
 *   [--displace FILE.png|procedural:NAME --amplitude A [--displace-offset C] [--displace-tangents AS,AT]
 *    [--displace-rule midpoint|mipmap|subpixel]]
 *   [--out mesh.obj]`
 *
 * Writes a Wavefront OBJ (one `g patch-<index>` per patch, 0-based in file order; `vt` = the
 * patch's (s, t); `vn` normals) and prints JSON stats:
 *   { "triangles", "vertices", "maxError", "meanError", "ms", "errorUnit", ...mode details }
 * ms is the tessellation alone (not reading, measuring or writing); with --repeat N it is the
 * median of N runs in this process. maxError / meanError are measured (surface-error.ts), in pixels
 * when --pixels is given, else world units.
 * Flags mean what they mean for `curve` (args.ts). Mixed mode: --subpatch-pixels with --camera, or
 * --subpatch-size in world units; --tolerance there is an optional certified bound on the cells.
 *
 * Displacement (displaced-tessellation.ts): --displace moves the surface along its normal by the map
 * times --amplitude, in every mode, with normals recomputed. --displace-rule (adaptive and mixed;
 * default mipmap) says how splitting sees it; subpixel needs --camera (triangles under one pixel).
 * maxError is then measured against the displaced surface, with samples at most half a texel apart
 * (meanError is null: the displaced measure has none), and the stats add a "displacement" entry
 * and "maxErrorBound": a certified upper bound on the error anywhere on the mesh, between the
 * samples too (displaced-error.ts), so the true maximum lies in [maxError, maxErrorBound].
 */
import { readFileSync, statSync } from 'node:fs';
import {
  type AdaptiveSurfaceOptions,
  MAX_LEAVES_HARD_CAP,
  tessellateAdaptive,
} from '../tess/surfaces/adaptive-tessellate.ts';
import type { BezierPatch } from '../tess/patches/bezier-patch.ts';
import { displacedPatches } from '../tess/displacement/displaced-patch.ts';
import type { SurfaceDisplacement } from '../tess/displacement/displaced-tessellation.ts';
import { displacedSamplesPerEdge, measureDisplacedError } from '../tess/displacement/displaced-error.ts';
import type { MinMaxMipmap } from '../tess/displacement/minmax-mipmap.ts';
import type { Mesh } from '../tess/core/mesh.ts';
import { tessellateMixed, MAX_DICE, type MixedSurfaceOptions } from '../tess/surfaces/mixed-tessellate.ts';
import { MODEL_NAMES, isModelName, getModel } from '../tess/patches/models/index.ts';
import { MAX_PATCH_FILE_BYTES, parsePatchFile } from '../tess/patches/models/patch-formats.ts';
import { measureSurfaceError } from '../tess/surfaces/surface-error.ts';
import { MAX_UNIFORM_SEGMENTS, tessellateUniform } from '../tess/surfaces/uniform-tessellate.ts';
import {
  type CliCommand,
  CliUsageError,
  SUBDIVISION_FLAGS,
  cameraFromFlags,
  parseCommandFlags,
  parseIntegerFlag,
  parseNumberFlag,
  subdivisionOptionsFromFlags,
} from './args.ts';
import { objChunks } from '../tess/core/mesh-obj.ts';
import { requireWritableTarget, writeFileAtomically } from './output-file.ts';
import { createProgress } from './progress.ts';
import {
  DISPLACEMENT_FLAGS,
  DISPLACEMENT_USAGE,
  displacementFromFlags,
  requireDisplacementReach,
} from './height-map-file.ts';

const USAGE =
  'surface --model teapot|teacup|teaspoon|FILE --mode uniform|adaptive|mixed [--segments N] ' +
  '[--tolerance T | --pixels P --camera "eye=x,y,z target=x,y,z fov=DEG height=PX"] [--rules midpoint,quarter,angle,ratio,bound] ' +
  '[--centre-only both|larger-edge] [--subpatch-pixels P | --subpatch-size W] [--dice K] [--no-stitch] [--max-leaves N] [--repeat N] ' +
  `${DISPLACEMENT_USAGE} [--out mesh.obj]`;

const FLAGS = {
  ...SUBDIVISION_FLAGS,
  ...DISPLACEMENT_FLAGS,
  model: 'value',
  mode: 'value',
  segments: 'value',
  'subpatch-pixels': 'value',
  'subpatch-size': 'value',
  dice: 'value',
  'no-stitch': 'boolean',
  'max-leaves': 'value',
  'centre-only': 'value',
  repeat: 'value',
  out: 'value',
  'error-samples': 'value',
} as const;

/** The patches of --model: a registered name or a teaset / .bpt file. */
export function loadModelPatches(model: string): readonly BezierPatch[] {
  if (isModelName(model)) return getModel(model).patches;
  let text: string;
  try {
    // The size first: a file larger than the largest legal model is refused before it is read.
    const stat = statSync(model);
    if (!stat.isFile()) throw new CliUsageError(`--model "${model}" is not a file`);
    if (stat.size > MAX_PATCH_FILE_BYTES) {
      throw new CliUsageError(
        `--model "${model}" is ${stat.size} bytes, more than the ${MAX_PATCH_FILE_BYTES} the largest legal model needs`,
      );
    }
    text = readFileSync(model, 'utf8');
  } catch (error) {
    if (error instanceof CliUsageError) throw error;
    const code = (error as { code?: string }).code ?? 'unreadable';
    throw new CliUsageError(
      `--model "${model}" is neither a model (${MODEL_NAMES.join(', ')}) nor a readable file (${code})`,
    );
  }
  try {
    return parsePatchFile(text);
  } catch (error) {
    if (error instanceof Error) throw new CliUsageError(`${model}: ${error.message}`);
    throw error;
  }
}

export { meshToObj } from '../tess/core/mesh-obj.ts';

/**
 * Output and work limits of the command, so every legal command line ends in well under a minute
 * on a small machine: triangles written, leaves of the adaptive splitter, error samples (fewer
 * per triangle, or sparser under displacement, beyond it; the stats say how many), time spent on
 * --repeat runs.
 */
export const SURFACE_LIMITS = {
  maxTriangles: 1 << 22,
  maxLeaves: 1 << 20,
  /** Displaced splitting costs a height-range query per test: half the leaves. */
  maxDisplacedLeaves: 1 << 19,
  maxErrorSamples: 1 << 25,
  /** A displaced sample evaluates the patch, its frame and the map: a quarter of the samples. */
  maxDisplacedErrorSamples: 1 << 23,
  /** Extra samples where the displaced error's certified bound stands above 1.5 × the sampled max. */
  maxDisplacedBoundSamples: 1 << 21,
  repeatBudgetMs: 20_000,
} as const;

/** Samples per triangle of a barycentric grid with k steps per edge. */
function gridSamples(k: number): number {
  return ((k + 1) * (k + 2)) / 2;
}

/** The largest samples per edge, at most `wanted`, that keeps the measurement within the budget. */
function plainErrorSamples(triangles: number, wanted: number, budget: number = SURFACE_LIMITS.maxErrorSamples): number {
  let k = wanted;
  while (k > 1 && triangles * gridSamples(k) > budget) k--;
  return k;
}

/** The sample spacing of the displaced measure: half a texel, doubled until the samples fit the budget. */
function displacedErrorSpacing(mesh: Mesh, kMin: number, halfTexel: number): number {
  const { params: ST, indices: I } = mesh;
  for (let spacing = halfTexel; ; spacing *= 2) {
    let samples = 0;
    for (let k = 0; k < I.length && samples <= SURFACE_LIMITS.maxDisplacedErrorSamples; k += 3) {
      const a = I[k]! * 2,
        b = I[k + 1]! * 2,
        c = I[k + 2]! * 2;
      samples += gridSamples(
        displacedSamplesPerEdge(ST[a]!, ST[a + 1]!, ST[b]!, ST[b + 1]!, ST[c]!, ST[c + 1]!, kMin, spacing),
      );
    }
    if (samples <= SURFACE_LIMITS.maxDisplacedErrorSamples || spacing > 1) return spacing;
  }
}

export function median(values: number[]): number {
  const sorted = values.toSorted((a, b) => a - b);
  const mid = sorted.length >> 1;
  return sorted.length % 2 === 1 ? sorted[mid]! : (sorted[mid - 1]! + sorted[mid]!) / 2;
}

/**
 * The stats' error under displacement: measured against the displaced surfaces, with samples at
 * most half a texel apart (a map's texel, or 1/256 for a formula: the spike's width), so a peak
 * inside a large triangle is measured rather than stepped over.
 */
function measureDisplaced(
  patches: readonly BezierPatch[],
  displacement: SurfaceDisplacement,
  mesh: Mesh,
  samplesPerEdge: number,
  camera: ReturnType<typeof cameraFromFlags> | undefined,
  onProgress: (fraction: number) => void,
): {
  maxError: number;
  maxErrorBound: number;
  meanError: number;
  triangles: number;
  vertices: number;
  errorSpacing: number;
  errorSamples: number;
} {
  const map = (displacement.field as { mipmap?: MinMaxMipmap }).mipmap?.map;
  const kMin = plainErrorSamples(mesh.indices.length / 3, samplesPerEdge, SURFACE_LIMITS.maxDisplacedErrorSamples);
  const spacing = displacedErrorSpacing(mesh, kMin, 0.5 / (map ? Math.max(map.width, map.height) : 256));
  const surfaces = displacedPatches(patches, displacement.field, displacement);
  const report = measureDisplacedError(surfaces, mesh, {
    maxParamSpacing: spacing,
    samplesPerEdge: kMin,
    boundRatio: 1.5,
    boundSampleBudget: SURFACE_LIMITS.maxDisplacedBoundSamples,
    onProgress,
    ...(camera ? { camera } : {}),
  });
  return {
    maxError: report.maxError,
    maxErrorBound: report.maxErrorBound,
    meanError: NaN,
    triangles: mesh.indices.length / 3,
    vertices: mesh.positions.length / 3,
    errorSpacing: spacing,
    errorSamples: kMin,
  };
}

export const surfaceCommand: CliCommand = {
  summary: 'tessellate Bezier patches (teaset, presets or a file) uniform, adaptive or mixed; write OBJ, print stats',
  usage: USAGE,
  async run(argv, io) {
    const args = parseCommandFlags(argv, FLAGS, USAGE);
    const f = args.flags;
    const model = f.get('model');
    if (model === undefined) throw new CliUsageError(`give --model (${MODEL_NAMES.join(', ')} or a file)`);
    const mode = f.get('mode') ?? 'uniform';
    if (mode !== 'uniform' && mode !== 'adaptive' && mode !== 'mixed') {
      throw new CliUsageError(`--mode must be uniform, adaptive or mixed, got "${mode}"`);
    }
    if (f.has('max-segments')) throw new CliUsageError('--max-segments caps curves; for surfaces use --max-leaves');
    const only = (flags: string[], modes: string): void => {
      for (const name of flags) if (f.has(name)) throw new CliUsageError(`--${name} is used only with --mode ${modes}`);
    };
    const repeat = parseIntegerFlag('repeat', f.get('repeat') ?? '1', 1, 1000);
    const errorSamples = parseIntegerFlag('error-samples', f.get('error-samples') ?? '4', 1, 64);
    const stitch = !f.has('no-stitch');
    const out = f.get('out');
    if (out !== undefined) requireWritableTarget('out', out);
    const patches = loadModelPatches(model);
    const displaceFlags = displacementFromFlags(args);
    let displacement: SurfaceDisplacement | undefined;
    if (displaceFlags) {
      requireDisplacementReach(patches, displaceFlags.options);
      displacement = { field: displaceFlags.field, ...displaceFlags.options, rule: displaceFlags.rule };
      if (mode === 'uniform' && f.has('displace-rule'))
        throw new CliUsageError(
          '--displace-rule is used only with --mode adaptive or mixed (uniform samples the map where its grid falls)',
        );
      if (displaceFlags.rule === 'subpixel') {
        const camera = cameraFromFlags(args);
        if (!camera)
          throw new CliUsageError(
            '--displace-rule subpixel needs --camera "eye=x,y,z target=x,y,z fov=DEG height=PX" (it dices to triangles under one pixel)',
          );
        displacement.camera = camera;
      }
    }

    let run: () => Mesh;
    let errorCamera = undefined as ReturnType<typeof cameraFromFlags> | undefined;
    const details: Record<string, unknown> = { mode };
    if (mode === 'uniform') {
      only(
        [
          'tolerance',
          'pixels',
          'rules',
          'min-depth',
          'max-depth',
          'max-angle',
          'max-ratio',
          'max-leaves',
          'centre-only',
          'no-stitch',
          'camera',
          'displace-rule',
        ],
        'adaptive or mixed',
      );
      only(['subpatch-pixels', 'subpatch-size', 'dice'], 'mixed');
      const segments = parseIntegerFlag('segments', f.get('segments') ?? '16', 1, MAX_UNIFORM_SEGMENTS);
      const triangles = patches.length * 2 * segments * segments;
      if (triangles > SURFACE_LIMITS.maxTriangles) {
        const largest = Math.floor(Math.sqrt(SURFACE_LIMITS.maxTriangles / (2 * patches.length)));
        throw new CliUsageError(
          `--segments ${segments} on ${patches.length} patches makes ${triangles} triangles, more than the ${SURFACE_LIMITS.maxTriangles} the command writes; give --segments ${largest} or less`,
        );
      }
      details.segments = segments;
      run = () => tessellateUniform(patches, segments, segments, displacement ? { displacement } : {});
    } else if (mode === 'adaptive') {
      only(['segments'], 'uniform');
      only(['subpatch-pixels', 'subpatch-size', 'dice'], 'mixed');
      const options: AdaptiveSurfaceOptions = { ...subdivisionOptionsFromFlags(args), stitch };
      if (displacement) options.displacement = displacement;
      const maxLeaves = f.get('max-leaves');
      const leavesLimit = Math.min(
        MAX_LEAVES_HARD_CAP,
        displacement ? SURFACE_LIMITS.maxDisplacedLeaves : SURFACE_LIMITS.maxLeaves,
      );
      if (maxLeaves !== undefined) options.maxLeaves = parseIntegerFlag('max-leaves', maxLeaves, 1, leavesLimit);
      const centreOnly = f.get('centre-only');
      if (centreOnly !== undefined) {
        if (centreOnly !== 'both' && centreOnly !== 'larger-edge')
          throw new CliUsageError(`--centre-only must be both or larger-edge, got "${centreOnly}"`);
        options.centreOnly = centreOnly;
      }
      errorCamera = options.camera;
      run = () => {
        const result = tessellateAdaptive(patches, options);
        details.leaves = result.report.leaves;
        details.depthCapHits = result.report.depthCapHits;
        details.sizeCapHits = result.report.sizeCapHits;
        return result.mesh;
      };
    } else {
      only(['segments'], 'uniform');
      only(['pixels', 'rules', 'min-depth', 'max-angle', 'max-ratio', 'max-leaves', 'centre-only'], 'adaptive');
      const options: MixedSurfaceOptions = { stitch };
      const camera = cameraFromFlags(args);
      if (camera) options.camera = camera;
      if (displacement) options.displacement = displacement;
      const px = f.get('subpatch-pixels');
      const size = f.get('subpatch-size');
      if (px !== undefined) {
        if (!camera)
          throw new CliUsageError('--subpatch-pixels needs --camera "eye=x,y,z target=x,y,z fov=DEG height=PX"');
        options.subpatchPixels = parseNumberFlag('subpatch-pixels', px);
      } else if (size !== undefined) {
        if (camera) throw new CliUsageError('--subpatch-size is in world units; with --camera give --subpatch-pixels');
        options.subpatchSize = parseNumberFlag('subpatch-size', size);
      } else if (!camera) {
        throw new CliUsageError(
          'mixed mode needs --subpatch-pixels P with --camera, or --subpatch-size W (world units)',
        );
      }
      const dice = f.get('dice');
      if (dice !== undefined) options.dice = parseIntegerFlag('dice', dice, 1, MAX_DICE);
      const tolerance = f.get('tolerance');
      if (tolerance !== undefined) options.tolerance = parseNumberFlag('tolerance', tolerance);
      const maxDepth = f.get('max-depth');
      if (maxDepth !== undefined) options.maxDepth = parseIntegerFlag('max-depth', maxDepth, 0, 24);
      run = () => {
        const result = tessellateMixed(patches, options);
        details.subpatches = result.report.subpatches;
        details.depthCapHits = result.report.depthCapHits;
        details.sizeCapHits = result.report.sizeCapHits;
        return result.mesh;
      };
    }

    const progress = createProgress('tess surface', io.stderr);
    const times: number[] = [];
    let mesh: Mesh | undefined;
    for (let k = 0; k < repeat; k++) {
      progress.report(repeat > 1 ? `tessellating, run ${k + 1} of ${repeat}` : 'tessellating');
      const t0 = performance.now();
      mesh = run();
      times.push(performance.now() - t0);
      // --repeat is for timing: it stops once the runs took the budget, and the stats say how many ran.
      if (k + 1 < repeat && times.reduce((a, b) => a + b, 0) > SURFACE_LIMITS.repeatBudgetMs) break;
    }
    if (!mesh) throw new Error('no run');
    if (repeat > 1) details.runs = times.length;
    const triangleCount = mesh.indices.length / 3;
    progress.report(`measuring the error of ${triangleCount} triangles`);
    let measured: { maxError: number; meanError: number; triangles: number; vertices: number };
    if (displacement) {
      const report = measureDisplaced(patches, displacement, mesh, errorSamples, errorCamera, (fraction) =>
        progress.report('measuring the error', fraction),
      );
      details.errorSamples = report.errorSamples;
      details.errorSpacing = report.errorSpacing;
      // Certified: the error anywhere on the mesh, between the samples too (null like maxError when not finite).
      details.maxErrorBound = Number.isFinite(report.maxErrorBound) ? report.maxErrorBound : null;
      measured = report;
    } else {
      const samplesPerEdge = plainErrorSamples(triangleCount, errorSamples);
      details.errorSamples = samplesPerEdge;
      measured = measureSurfaceError(
        patches,
        mesh,
        errorCamera ? { camera: errorCamera, samplesPerEdge } : { samplesPerEdge },
      );
    }
    if (displaceFlags)
      details.displacement = {
        source: f.get('displace'),
        amplitude: displaceFlags.options.amplitude,
        rule: displaceFlags.rule,
      };
    if (out !== undefined) {
      const written = mesh;
      const vertices = written.positions.length / 3;
      // v, vt, vn lines, then faces: about 100 bytes a vertex and 45 a triangle.
      const expectedBytes = vertices * 100 + (written.indices.length / 3) * 45;
      progress.report(`writing ${out}`, 0);
      await writeFileAtomically('out', out, objChunks(written, patches.length, `${model} ${mode}`), (bytes) =>
        progress.report(`writing ${out}`, Math.min(1, bytes / expectedBytes)),
      );
    }
    const stats = {
      triangles: measured.triangles,
      vertices: measured.vertices,
      maxError: Number.isFinite(measured.maxError) ? measured.maxError : null,
      meanError: Number.isFinite(measured.meanError) ? measured.meanError : null,
      ms: Math.round(median(times) * 1000) / 1000,
      errorUnit: errorCamera ? 'pixels' : 'world',
      ...details,
    };
    io.stdout(`${JSON.stringify(stats)}\n`);
  },
};
