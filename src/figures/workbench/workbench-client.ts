/**
 * The surface workbench's end of its tessellation worker (workbench-worker.ts): one job at a time,
 * latest wins (worker-channel.ts says how).
 */
import type { WorkbenchRequest, WorkbenchResponse } from './workbench-protocol.ts';
import { LatestJobChannel } from '../shared/worker-channel.ts';

export class WorkbenchChannel extends LatestJobChannel<WorkbenchRequest, WorkbenchResponse> {
  constructor() {
    super(
      () => new Worker(new URL('./workbench-worker.ts', import.meta.url), { type: 'module' }),
      (id, message) => ({ kind: 'failed', id, final: true, message: `the tessellation worker failed: ${message}` }),
    );
  }
}
