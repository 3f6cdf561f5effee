/**
 * The displaced measurement across a pool of workers: the mesh's triangles are split into one
 * contiguous range per worker (navigator.hardwareConcurrency of them, at most MAX_POOL), each
 * worker samples its range exactly as one worker would (workbench-jobs.ts, measure-part), and
 * the per-triangle errors are joined in order, the certified bound is the largest part's. The
 * sampled errors are a single worker's; the bound may be tighter (each part tightens against its own
 * sampled max). It arrives about as many times sooner as there are free cores.
 */
import { triangleCount, type Mesh } from '../../tess/core/mesh.ts';
import { WorkbenchChannel } from './workbench-client.ts';
import type { MeasurePartRequest } from './workbench-protocol.ts';

const MAX_POOL = 8;
/** Below this many triangles per worker a part is not worth a worker's start-up. */
const MIN_TRIANGLES_PER_PART = 2000;

export function poolSize(): number {
  const cores = typeof navigator === 'undefined' ? 1 : navigator.hardwareConcurrency || 2;
  return Math.max(1, Math.min(MAX_POOL, cores));
}

/** [first, end) triangle ranges, `parts` of them or fewer, covering 0..triangles. */
export function triangleRanges(triangles: number, parts: number): [number, number][] {
  const count = Math.max(1, Math.min(parts, Math.floor(triangles / MIN_TRIANGLES_PER_PART)));
  const ranges: [number, number][] = [];
  for (let k = 0; k < count; k++)
    ranges.push([Math.floor((triangles * k) / count), Math.floor((triangles * (k + 1)) / count)]);
  return ranges;
}

export type MeasureJob = Omit<MeasurePartRequest, 'id' | 'kind' | 'mesh'> & { mesh: Mesh };

export class MeasurePool {
  private readonly channels: WorkbenchChannel[] = [];
  private generation = 0;

  constructor(private readonly size = poolSize()) {}

  get workers(): number {
    return this.size;
  }

  /** Measures every triangle; `onProgress` hears the fraction done; a newer call or stop() cancels. */
  measure(
    job: MeasureJob,
    onProgress: (fraction: number) => void,
    onDone: (triangleError: Float32Array, maxErrorBound: number) => void,
    onFailed: (message: string) => void,
  ): void {
    this.stop();
    const generation = ++this.generation;
    const triangles = triangleCount(job.mesh);
    const ranges = triangleRanges(triangles, this.size);
    const errors = new Float32Array(triangles);
    const fractions = ranges.map(() => 0);
    let remaining = ranges.length;
    let bound = 0;
    ranges.forEach(([first, end], k) => {
      const channel = (this.channels[k] ??= new WorkbenchChannel());
      const { positions, params, patchIds, indices } = job.mesh;
      const mesh: Mesh = {
        positions,
        params,
        patchIds,
        normals: new Float32Array(0),
        indices: indices.slice(first * 3, end * 3),
      };
      channel.send(
        { kind: 'measure-part', model: job.model, settings: job.settings, camera: job.camera, mesh },
        (response) => {
          if (generation !== this.generation) return;
          if (response.kind === 'measure-progress') {
            fractions[k] = response.fraction;
            onProgress(
              fractions.reduce((sum, f, j) => sum + f * (ranges[j]![1] - ranges[j]![0]), 0) / Math.max(1, triangles),
            );
          } else if (response.kind === 'measure-part') {
            errors.set(response.triangleError, first);
            bound = Math.max(bound, response.maxErrorBound);
            if (--remaining === 0) onDone(errors, bound);
          } else if (response.kind === 'failed') {
            this.stop();
            onFailed(response.message);
          }
        },
      );
    });
  }

  /** Starts every worker of the pool (they load while the mesh is tessellated). */
  warm(): void {
    for (let k = 0; k < this.size; k++) (this.channels[k] ??= new WorkbenchChannel()).warm();
  }

  /** Cancels the measurement: busy workers are terminated, idle ones kept for the next. */
  stop(): void {
    this.generation++;
    for (const channel of this.channels) if (channel.isBusy) channel.stop();
  }

  /** Ends every worker (the figure is going). */
  dispose(): void {
    this.generation++;
    for (const channel of this.channels) channel.stop();
  }
}
