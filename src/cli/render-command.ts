/**
 * `npm run tess -- render --model teapot|teacup|teaspoon|FILE --strategy pre|lazy|direct --size WxH
 *   [--camera "eye=x,y,z target=x,y,z fov=DEG [up=x,y,z] [near=N]"] [--tolerance T] [--budget NODES]
 *   [--workers N] [--repeat N] --out image.png`
 *
 * Ray traces the model with one of the three strategies of the ray tracing lesson (pre-tessellation,
 * lazy evaluation, direct intersection), writes a PNG shaded as the lesson shades it
 * (ray-shading.ts) and prints JSON: rays, hits, boxTests, triangleTests, nodes and bytes (the most
 * the tracer held at once), setupMs, bvhMs (pre), traceMs, ms, newtonSteps (direct), evictions and
 * budgetOverruns (lazy with --budget). Without --camera the view frames the whole model from the
 * front right, a little above. --workers N splits the rows over N worker threads (row k to worker
 * k mod N; each builds its own tracer, so nodes and bytes add up); --repeat N renders N times and
 * reports the median times.
 */
import { accessSync, constants, existsSync, statSync, writeFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { Worker } from 'node:worker_threads';
import { PNG } from 'pngjs';
import { type CameraSpec, makeCamera } from '../tess/core/camera.ts';
import type { BezierPatch } from '../tess/patches/bezier-patch.ts';
import { type UpAxis, getModel, isModelName } from '../tess/patches/models/index.ts';
import {
  MAX_IMAGE_SIDE,
  MIN_NODE_BUDGET,
  type PixelHits,
  type RayStrategy,
  createPixelHits,
} from '../tess/raytrace/ray.ts';
import { MAX_LAZY_NODES } from '../tess/raytrace/ray-lazy.ts';
import { type RenderShare, type RenderShareJob, mergeShareRows, renderShare } from '../tess/raytrace/ray-render.ts';
import { shadeRows } from '../tess/raytrace/ray-shading.ts';
import { tessellateUniform } from '../tess/surfaces/uniform-tessellate.ts';
import {
  type CliCommand,
  CliUsageError,
  cameraFromFlags,
  parseCommandFlags,
  parseIntegerFlag,
  parseNumberFlag,
} from './args.ts';
import { loadModelPatches, median } from './surface-command.ts';

const USAGE =
  'render --model teapot|teacup|teaspoon|FILE --strategy pre|lazy|direct --size WxH ' +
  '[--camera "eye=x,y,z target=x,y,z fov=DEG [up=x,y,z] [near=N]"] [--tolerance T] [--budget NODES] [--workers N] [--repeat N] --out image.png';

const FLAGS = {
  model: 'value',
  strategy: 'value',
  size: 'value',
  camera: 'value',
  tolerance: 'value',
  budget: 'value',
  workers: 'value',
  repeat: 'value',
  out: 'value',
} as const;

const STRATEGIES: Readonly<Record<string, RayStrategy>> = { pre: 'pretessellate', lazy: 'lazy', direct: 'direct' };
export const MAX_RENDER_WORKERS = 16;
const MAX_REPEAT = 100;
const DEFAULT_TOLERANCE = 0.01;

function parseSize(text: string): [number, number] {
  const match = /^(\d{1,5})x(\d{1,5})$/.exec(text.trim());
  const width = match ? Number(match[1]) : NaN,
    height = match ? Number(match[2]) : NaN;
  if (!(width >= 1 && width <= MAX_IMAGE_SIDE && height >= 1 && height <= MAX_IMAGE_SIDE)) {
    throw new CliUsageError(
      `--size must be WxH, whole numbers from 1 to ${MAX_IMAGE_SIDE}, e.g. 320x240; got "${text}"`,
    );
  }
  return [width, height];
}

/** The --out path, checked before any work: a PNG name in a writable folder, not a folder itself. */
function checkOutPath(out: string): string {
  if (!out.toLowerCase().endsWith('.png')) throw new CliUsageError(`--out must name a .png file, got "${out}"`);
  const path = resolve(out);
  const problem = (() => {
    if (existsSync(path)) {
      if (statSync(path).isDirectory()) return 'it is a folder';
      try {
        accessSync(path, constants.W_OK);
      } catch {
        return 'it is not writable';
      }
      return null;
    }
    const folder = dirname(path);
    if (!existsSync(folder) || !statSync(folder).isDirectory()) return `folder "${folder}" does not exist`;
    try {
      accessSync(folder, constants.W_OK);
    } catch {
      return `folder "${folder}" is not writable`;
    }
    return null;
  })();
  if (problem !== null) throw new CliUsageError(`--out "${out}": cannot write there (${problem})`);
  return path;
}

/**
 * A view of the whole model: from the front right, a little above (as the lesson sees the
 * teapot), looking at the centre of the control points' box, just far enough that the surface
 * (sampled on a grid, with a margin) is inside the field of view.
 */
const FRAMING_SEGMENTS = 12;
export function framingCamera(
  patches: readonly BezierPatch[],
  upAxis: UpAxis,
  width: number,
  height: number,
): CameraSpec {
  const lo = [Infinity, Infinity, Infinity],
    hi = [-Infinity, -Infinity, -Infinity];
  for (const p of patches) {
    for (let k = 0; k < p.points.length; k++) {
      lo[k % 3] = Math.min(lo[k % 3]!, p.points[k]!);
      hi[k % 3] = Math.max(hi[k % 3]!, p.points[k]!);
    }
  }
  const centre = [0, 1, 2].map((a) => (lo[a]! + hi[a]!) / 2);
  // Direction to the eye in a z-up frame; for a y-up model (x, y, z) → (x, z, −y), still right-handed.
  const zUp = [0.62, -0.66, 0.42];
  const direction = upAxis === 'z' ? zUp : [zUp[0]!, zUp[2]!, -zUp[1]!];
  const up = upAxis === 'z' ? [0, 0, 1] : [0, 1, 0];
  const fovYDeg = 36;
  const tanY = Math.tan((fovYDeg * Math.PI) / 360),
    tanX = tanY * (width / height);
  const frame = makeCamera({
    eye: centre.map((c, a) => c + direction[a]!),
    target: centre,
    up,
    fovYDeg,
    heightPx: height,
  });
  const dot = (v: readonly number[], w: readonly number[]): number => v[0]! * w[0]! + v[1]! * w[1]! + v[2]! * w[2]!;
  // Points of the surface itself (a coarse uniform grid: it lies within a few per cent of the
  // surface) rather than the box's corners, which stand far off the model.
  const points = tessellateUniform(patches, FRAMING_SEGMENTS).positions;
  let distance = 1e-6;
  for (let k = 0; k < points.length; k += 3) {
    const offset = [points[k]! - centre[0]!, points[k + 1]! - centre[1]!, points[k + 2]! - centre[2]!];
    // A point at depth (distance − towards the eye) must satisfy |right| ≤ depth · tanX and |up| ≤ depth · tanY.
    const towards = -dot(offset, frame.forward);
    distance = Math.max(
      distance,
      towards + Math.abs(dot(offset, frame.right)) / tanX,
      towards + Math.abs(dot(offset, frame.screenUp)) / tanY,
    );
  }
  distance *= 1.08;
  const eye = centre.map((c, a) => c - frame.forward[a]! * distance);
  return { eye, target: centre, up, fovYDeg, heightPx: height };
}

function cameraOf(
  text: string | undefined,
  patches: readonly BezierPatch[],
  upAxis: UpAxis,
  width: number,
  height: number,
): CameraSpec {
  if (text === undefined) return framingCamera(patches, upAxis, width, height);
  if (/(^|\s)height=/.test(text))
    throw new CliUsageError('--camera: leave out height=, the image height comes from --size');
  // The shared --camera parsing and limits, with the height of --size.
  const c = cameraFromFlags({ flags: new Map([['camera', `${text} height=${height}`]]), positionals: [] })!;
  return { eye: [...c.eye], target: [...c.target], up: [...c.up], fovYDeg: c.fovYDeg, heightPx: height, near: c.near };
}

/** Worker threads that each trace a share of the rows (row k to worker k mod N), kept between renders. */
export class RenderPool {
  private readonly workers: Worker[];

  constructor(readonly size: number) {
    // The worker is TypeScript: a small bootstrap registers tsx in its thread, then loads it.
    const entry = new URL('./render-worker.ts', import.meta.url).href;
    const bootstrap = `import('tsx/esm/api').then(({ register }) => { register(); return import(${JSON.stringify(entry)}); })`;
    this.workers = Array.from({ length: size }, () => new Worker(bootstrap, { eval: true }));
  }

  /** One render of the whole image, the rows split over the pool. */
  async render(job: Omit<RenderShareJob, 'rowStart' | 'rowStep'>): Promise<RenderOutcome> {
    const started = performance.now();
    const shares = await Promise.all(
      this.workers.map(
        (worker, k) =>
          new Promise<RenderShare>((resolveShare, reject) => {
            worker.once('message', resolveShare);
            worker.once('error', reject);
            // A worker_threads Worker, not a window: postMessage takes no target origin.
            // oxlint-disable-next-line unicorn/require-post-message-target-origin
            worker.postMessage({ ...job, rowStart: k, rowStep: this.size } satisfies RenderShareJob);
          }),
      ),
    );
    for (const worker of this.workers) worker.removeAllListeners('error');
    const image = createPixelHits(job.width, job.camera.heightPx);
    shares.forEach((share, k) => mergeShareRows(image, share.hits, k, this.size));
    return { image, shares, ms: performance.now() - started };
  }

  async close(): Promise<void> {
    await Promise.all(this.workers.map((worker) => worker.terminate()));
  }
}

export interface RenderOutcome {
  image: PixelHits;
  shares: RenderShare[];
  ms: number;
}

/** One render of the whole image on this thread. */
export function renderImage(job: Omit<RenderShareJob, 'rowStart' | 'rowStep'>): RenderOutcome {
  const started = performance.now();
  const share = renderShare({ ...job, rowStart: 0, rowStep: 1 });
  return { image: share.hits, shares: [share], ms: performance.now() - started };
}

const round = (ms: number): number => Math.round(ms * 100) / 100;

export const renderCommand: CliCommand = {
  summary: 'ray trace a model (pre-tessellation, lazy evaluation or direct intersection) into a PNG; print the counts',
  usage: USAGE,
  async run(argv, io) {
    const f = parseCommandFlags(argv, FLAGS, USAGE).flags;
    const model = f.get('model');
    if (model === undefined) throw new CliUsageError('give --model teapot, teacup, teaspoon or a patch file');
    const strategyName = f.get('strategy');
    const strategy = strategyName === undefined ? undefined : STRATEGIES[strategyName];
    if (strategy === undefined)
      throw new CliUsageError(`--strategy must be pre, lazy or direct, got "${strategyName ?? ''}"`);
    const sizeText = f.get('size');
    if (sizeText === undefined) throw new CliUsageError('give --size WxH, e.g. --size 320x240');
    const [width, height] = parseSize(sizeText);
    const outText = f.get('out');
    if (outText === undefined) throw new CliUsageError('give --out image.png');
    const tolerance = f.has('tolerance') ? parseNumberFlag('tolerance', f.get('tolerance')!) : DEFAULT_TOLERANCE;
    if (!(tolerance > 0)) throw new CliUsageError(`--tolerance must be above 0, got "${f.get('tolerance') ?? ''}"`);
    const budgetText = f.get('budget');
    if (budgetText !== undefined && strategy !== 'lazy')
      throw new CliUsageError('--budget is a node budget of --strategy lazy only');
    const nodeBudget =
      budgetText === undefined ? undefined : parseIntegerFlag('budget', budgetText, MIN_NODE_BUDGET, MAX_LAZY_NODES);
    const workers = f.has('workers') ? parseIntegerFlag('workers', f.get('workers')!, 1, MAX_RENDER_WORKERS) : 1;
    const repeat = f.has('repeat') ? parseIntegerFlag('repeat', f.get('repeat')!, 1, MAX_REPEAT) : 1;
    const out = checkOutPath(outText);
    const patches = loadModelPatches(model);
    const upAxis: UpAxis = isModelName(model) ? getModel(model).upAxis : 'z';
    const camera = cameraOf(f.get('camera'), patches, upAxis, width, height);

    const job = { strategy, patches, tolerance, camera, width, ...(nodeBudget === undefined ? {} : { nodeBudget }) };
    const runs: RenderOutcome[] = [];
    const pool = workers > 1 ? new RenderPool(workers) : null;
    try {
      for (let k = 0; k < repeat; k++) runs.push(pool ? await pool.render(job) : renderImage(job));
    } finally {
      await pool?.close();
    }
    const last = runs.at(-1)!;
    const sum = (pick: (s: RenderShare) => number): number => last.shares.reduce((total, s) => total + pick(s), 0);
    // Workers run side by side: a render waits for the slowest one.
    const slowest =
      (pick: (s: RenderShare) => number) =>
      (run: RenderOutcome): number =>
        Math.max(...run.shares.map(pick));

    const rgba = new Uint8Array(width * height * 4);
    shadeRows(last.image, makeCamera(camera), 0, height, rgba);
    const png = new PNG({ width, height });
    png.data = Buffer.from(rgba.buffer);
    try {
      writeFileSync(out, PNG.sync.write(png));
    } catch (error) {
      throw new CliUsageError(
        `--out "${outText}": cannot write there (${(error as { code?: string }).code ?? String(error)})`,
      );
    }
    const stats: Record<string, unknown> = {
      model,
      strategy: strategyName,
      width,
      height,
      workers,
      repeat,
      rays: sum((s) => s.counters.rays),
      hits: sum((s) => s.counters.hits),
      boxTests: sum((s) => s.counters.boxTests),
      triangleTests: sum((s) => s.counters.triangleTests),
      nodes: sum((s) => s.peakNodes),
      bytes: sum((s) => s.peakBytes),
      setupMs: round(median(runs.map(slowest((s) => s.setupMs)))),
      bvhMs: round(median(runs.map(slowest((s) => s.bvhMs)))),
      traceMs: round(median(runs.map(slowest((s) => s.traceMs)))),
      ms: round(median(runs.map((r) => r.ms))),
    };
    if (strategy === 'direct') stats.newtonSteps = sum((s) => s.counters.newtonSteps);
    if (strategy === 'lazy' && nodeBudget !== undefined) {
      stats.budget = nodeBudget;
      stats.evictions = sum((s) => s.counters.nodesEvicted);
      stats.budgetOverruns = sum((s) => s.budgetOverruns);
    }
    if (strategy !== 'pretessellate') delete stats.bvhMs;
    io.stdout(`${JSON.stringify(stats)}\n`);
  },
};
