/**
 * The messages between the checks panel (checks-panel.ts) and its workers (check-worker.ts), and
 * the job itself: one named computation of one figure on one state, a check's answer or a
 * challenge's live measurement. Plain data only: a request names the computation instead of
 * carrying it, and the answer is the computation's outcome, the challenge's status or the error's
 * message. Pure (no DOM), so the unit tests run it in Node.
 */
import type { ChallengeStatus, CheckOutcome, FigureComputations, FigureReport } from '../figures/check-types.ts';
import type { ParamValues } from '../figures/params.ts';

interface RequestBase {
  id: number;
  figure: string;
  computation: string;
  /** The figure's parameters with the check's own (`at`) over them. */
  params: ParamValues;
}

export type CheckRequest =
  (RequestBase & { kind: 'check' }) | (RequestBase & { kind: 'challenge'; report: FigureReport | null });

export type CheckResponse =
  | { id: number; final: true; outcome: CheckOutcome }
  | { id: number; final: true; status: ChallengeStatus | null }
  | { id: number; final: true; error: string };

/** Runs one request against the computation table; a throw becomes the answer's message. */
export function runCheckJob(request: CheckRequest, table: Readonly<Record<string, FigureComputations>>): CheckResponse {
  const { id } = request;
  try {
    const computation = table[request.figure]?.[request.computation];
    if (!computation) throw new Error(`figure ${request.figure} has no computation ${request.computation}`);
    if (request.kind === 'challenge') {
      if (computation.kind !== 'challenge') throw new Error(`${request.computation} is a check, not a challenge`);
      return { id, final: true, status: computation.evaluate(request.params, request.report) };
    }
    if (computation.kind === 'challenge') throw new Error(`${request.computation} is a challenge, not a check`);
    return { id, final: true, outcome: computation.compute(request.params) };
  } catch (error) {
    return { id, final: true, error: error instanceof Error ? error.message : String(error) };
  }
}
