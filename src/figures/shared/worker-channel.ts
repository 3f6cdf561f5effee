/**
 * One job at a time on one Web Worker, latest wins: the client side shared by the figures that
 * compute in a worker (the surface workbench, the displacement lesson, the ray tracer).
 *
 * A worker cannot be interrupted in the middle of a synchronous tessellation, so a newer request
 * terminates a busy worker and starts a fresh one (the workers are stateless, so nothing is lost);
 * an idle worker is reused. Answers to superseded requests can never arrive: their worker is gone.
 */

/** Every answer names its request and says whether it is the last one. */
export interface JobResponse {
  id: number;
  final: boolean;
}

/** A request as the caller writes it: the channel adds the id (distributes over unions). */
export type JobRequestBody<Request> = Request extends unknown ? Omit<Request, 'id'> : never;

export class LatestJobChannel<Request extends { id: number }, Response extends JobResponse> {
  private worker: Worker | null = null;
  private busy = false;
  private nextId = 1;
  private currentId = 0;
  private onResponse: ((response: Response) => void) | null = null;

  /**
   * @param spawnWorker makes a worker; write it as `() => new Worker(new URL('./x.ts', import.meta.url),
   *   { type: 'module' })` in the caller's file, so Vite bundles the worker script.
   * @param failure the final answer that stands for a worker that failed to load or crashed.
   */
  constructor(
    private readonly spawnWorker: () => Worker,
    private readonly failure: (id: number, message: string) => Response,
  ) {}

  /** Sends a request; `onResponse` gets each of its answers (the last one has final: true). */
  send(body: JobRequestBody<Request>, onResponse: (response: Response) => void, transfer: Transferable[] = []): void {
    if (this.busy) this.stop();
    const worker = this.worker ?? this.spawn();
    this.currentId = this.nextId++;
    this.onResponse = onResponse;
    this.busy = true;
    worker.postMessage({ ...body, id: this.currentId }, transfer);
  }

  /** Starts the worker now if there is none, so a request sent later does not wait for it to load. */
  warm(): void {
    if (!this.worker) this.spawn();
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
    const worker = this.spawnWorker();
    worker.addEventListener('message', (event: MessageEvent<Response>) => {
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
      const id = this.currentId;
      this.stop();
      listener?.(this.failure(id, event.message || 'it could not start'));
    });
    this.worker = worker;
    return worker;
  }
}
