/**
 * The surface workbench's Web Worker: tessellates, measures and sweeps off the main thread (the
 * jobs are in workbench-jobs.ts), so the page never stalls however big the job.
 *
 * Loaded with `new Worker(new URL('./workbench-worker.ts', import.meta.url), { type: 'module' })`.
 */
import { runWorkbenchJob } from './workbench-jobs.ts';
import type { WorkbenchRequest } from './workbench-protocol.ts';

self.addEventListener('message', (event: MessageEvent<WorkbenchRequest>) =>
  runWorkbenchJob(event.data, (message, transfer = []) => self.postMessage(message, { transfer })),
);
