/**
 * A worker thread of `tess render --workers N` (RenderPool in render-command.ts): for each job it
 * receives, traces that share of the rows (renderShare) and posts the result back, its pixel
 * arrays transferred. It stays alive between jobs, so a warm pool keeps its compiled code.
 */
import { parentPort } from 'node:worker_threads';
import { type RenderShareJob, renderShare } from '../tess/raytrace/ray-render.ts';

parentPort?.on('message', (job: RenderShareJob) => {
  const share = renderShare(job);
  const h = share.hits;
  const buffers = [h.distance, h.s, h.t, h.patch, h.normal, h.newtonSteps, h.boxTests].map(
    (a) => a.buffer as ArrayBuffer,
  );
  parentPort?.postMessage(share, buffers);
});
