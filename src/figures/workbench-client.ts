/**
 * One job at a time on one tessellation worker, latest wins.
 *
 * A worker cannot be interrupted in the middle of a synchronous tessellation, so a newer request
 * terminates a busy worker and starts a fresh one (the worker is stateless, so nothing is lost);
 * an idle worker is reused. Answers to superseded requests can never arrive: their worker is gone.
 */
import type { WorkbenchRequest, WorkbenchResponse } from './workbench-protocol.ts';

type RequestBody = WorkbenchRequest extends infer R ? (R extends WorkbenchRequest ? Omit<R, 'id'> : never) : never;

export class WorkerChannel {
  private worker: Worker | null = null;
  private busy = false;
  private nextId = 1;
  private currentId = 0;
  private onResponse: ((response: WorkbenchResponse) => void) | null = null;

  /** Sends a request; `onResponse` gets each of its answers (the last one has final: true). */
  send(body: RequestBody, onResponse: (response: WorkbenchResponse) => void): void {
    if (this.busy) this.stop();
    const worker = this.worker ?? this.spawn();
    this.currentId = this.nextId++;
    this.onResponse = onResponse;
    this.busy = true;
    worker.postMessage({ ...body, id: this.currentId }, []);
  }

  get isBusy(): boolean {
    return this.busy;
  }

  /** Cancels the job in flight, if any (its callback is never called again). */
  stop(): void {
    this.worker?.terminate();
    this.worker = null;
    this.busy = false;
    this.onResponse = null;
  }

  private spawn(): Worker {
    const worker = new Worker(new URL('./workbench-worker.ts', import.meta.url), { type: 'module' });
    worker.addEventListener('message', (event: MessageEvent<WorkbenchResponse>) => {
      const response = event.data;
      if (worker !== this.worker || response.id !== this.currentId) return;
      const listener = this.onResponse;
      if (response.final) {
        this.busy = false;
        this.onResponse = null;
      }
      listener?.(response);
    });
    // The script failed to load or threw outside a request: report it as this request's failure.
    worker.addEventListener('error', (event: ErrorEvent) => {
      if (worker !== this.worker) return;
      event.preventDefault();
      const listener = this.onResponse;
      this.stop();
      listener?.({ kind: 'failed', id: this.currentId, final: true, message: `the tessellation worker failed: ${event.message || 'it could not start'}` });
    });
    this.worker = worker;
    return worker;
  }
}
