/**
 * The ray tracing figure's Web Worker: traces the teapot off the main thread and streams rows back
 * as they are done (the jobs are in ray-jobs.ts), so the page never stalls, even for direct
 * intersection at the largest image.
 *
 * Loaded with `new Worker(new URL('./ray-worker.ts', import.meta.url), { type: 'module' })`.
 */
import { runRayJob } from './ray-jobs.ts';
import type { RayRequest } from './ray-protocol.ts';

self.addEventListener('message', (event: MessageEvent<RayRequest>) =>
  runRayJob(event.data, (message, transfer = []) => self.postMessage(message, { transfer })),
);
