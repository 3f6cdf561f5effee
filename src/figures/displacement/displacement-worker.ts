/**
 * The displacement lesson's Web Worker: tessellates, measures and records the trace off the main
 * thread (the job is in displacement-jobs.ts), so the page never stalls.
 *
 * Loaded with `new Worker(new URL('./displacement-worker.ts', import.meta.url), { type: 'module' })`.
 */
import { runDisplacementJob } from './displacement-jobs.ts';
import type { DisplacementJobRequest } from './displacement-protocol.ts';

self.addEventListener('message', (event: MessageEvent<DisplacementJobRequest>) =>
  runDisplacementJob(event.data, (message, transfer = []) => self.postMessage(message, { transfer })),
);
