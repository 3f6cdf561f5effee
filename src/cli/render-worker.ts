/**
 * A worker thread of `tess render --workers N`: traces its share of the rows (renderShare) and
 * posts the result back, its pixel arrays transferred.
 */
import { parentPort, workerData } from 'node:worker_threads';
import { type RenderShareJob, renderShare } from '../tess/raytrace/ray-render.ts';

const share = renderShare(workerData as RenderShareJob);
const h = share.hits;
const buffers = [h.distance, h.s, h.t, h.patch, h.normal, h.newtonSteps, h.boxTests].map((a) => a.buffer as ArrayBuffer);
parentPort?.postMessage(share, buffers);
