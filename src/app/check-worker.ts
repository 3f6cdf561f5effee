/**
 * The checks' Web Worker: computes a check's answer off the main thread, so the ray tracing and
 * displacement checks (seconds each) never freeze the page. The job is in check-jobs.ts.
 *
 * Loaded with `new Worker(new URL('./check-worker.ts', import.meta.url), { type: 'module' })`.
 */
import { FIGURE_COMPUTATIONS } from '../figures/checks.ts';
import { runCheckJob, type CheckRequest } from './check-jobs.ts';

// A worker's postMessage has no target origin: the options form says so to the linter.
self.addEventListener('message', (event: MessageEvent<CheckRequest>) =>
  self.postMessage(runCheckJob(event.data, FIGURE_COMPUTATIONS), { transfer: [] }),
);
