/**
 * The step's checks under its text: predict, then the app computes the answer on the figure's
 * state (src/figures/checks.ts), says why in one sentence with the numbers, and moves the figure
 * to the state that shows it, the same way for a right or a wrong answer. "Try another" draws a
 * seeded practice case (the seed goes into the link). Challenges are re-measured on every change
 * of the figure's state or its reported measurements; a met one is kept with its link.
 *
 * A check's answer and a challenge's measurement are computed in Web Workers (check-worker.ts):
 * the ray tracing and displacement checks take a second or more and the cracks challenge up to
 * half a second on every change, and the page must stay live meanwhile. Practice draws stay on
 * this thread: they trace one curve or patch (about a millisecond).
 */
import type { CompiledCheck, StepSummary } from '../build/lesson-types.ts';
import type { FigureComputations } from '../figures/check-types.ts';
import {
  drawPractice,
  type ChallengeComputation,
  type CheckComputation,
  type CheckOutcome,
  type FigureParamChanges,
  type FigureReport,
  type PracticeGenerator,
} from '../figures/check-types.ts';
import type { ParamValues } from '../figures/params.ts';
import { LatestJobChannel, type JobRequestBody } from '../figures/shared/worker-channel.ts';
import type { CheckRequest, CheckResponse } from './check-jobs.ts';
import type { ProgressStore } from './progress.ts';

export interface LearningHost {
  /** The figure's parameters as they are now. */
  params(): ParamValues;
  /** Move the figure (update) and the link to these parameters. */
  apply(changes: FigureParamChanges): void;
  /** The link to the state on screen now (with the practice seed). */
  link(): string;
  /** A new practice seed (null: none), kept in the link. */
  setSeed(seed: number | null): void;
  /** The figure's latest measurements (ctx.report), or null. */
  report(): FigureReport | null;
}

export interface StepChecks {
  /** The figure's state changed (a control, a drag, a reveal): re-measure the challenges. */
  paramsChanged(): void;
  /** The figure reported new measurements. */
  reported(): void;
  dispose(): void;
}

type ComputationTable = Readonly<Record<string, FigureComputations>>;
let computations: Promise<ComputationTable> | null = null;
/**
 * The computations, loaded on first use: they pull in the whole core (the teaset, the ray
 * tracers), which the first page must not wait for.
 */
export function loadComputations(): Promise<ComputationTable> {
  return (computations ??= import('../figures/checks.ts').then((module) => module.FIGURE_COMPUTATIONS));
}

export function checkId(slug: string, stepIndex: number, k: number): string {
  return `${slug}/${stepIndex}/${k}`;
}

function computationOf(
  table: ComputationTable,
  figure: string,
  check: CompiledCheck,
): CheckComputation | ChallengeComputation {
  const computation = table[figure]?.[check.computation];
  if (!computation) throw new Error(`figure ${figure} has no computation ${check.computation}`);
  return computation;
}

/**
 * A check's practice generator, unless its question is about a fixed state (parameters in its
 * block, "at a tolerance of 0.3"), which a drawn case would contradict.
 */
function practiceOf(check: CompiledCheck, computation: CheckComputation): PracticeGenerator | null {
  return computation.practice && Object.keys(check.at).length === 0 ? computation.practice : null;
}

/** The first practice generator among the step's checks: the one a link's seed is for. */
function practiceCheck(table: ComputationTable, step: StepSummary): PracticeGenerator | null {
  for (const check of step.checks) {
    const computation = table[step.figure]?.[check.computation];
    const practice = computation && computation.kind !== 'challenge' ? practiceOf(check, computation) : null;
    if (practice) return practice;
  }
  return null;
}

/** The figure parameters a practice seed stands for on this step, or null if the step has no practice. */
export async function practiceParams(step: StepSummary, seed: number): Promise<FigureParamChanges | null> {
  if (step.checks.length === 0) return null;
  const practice = practiceCheck(await loadComputations(), step);
  return practice ? drawPractice(practice, step.params, seed) : null;
}

/** A check's answer on its way from the worker: null when a Cancel, a newer check or leaving the step stopped it. */
interface RunningCheck {
  result: Promise<CheckOutcome | null>;
  cancel(): void;
}

function checkWorkerChannel(): LatestJobChannel<CheckRequest, CheckResponse> {
  return new LatestJobChannel<CheckRequest, CheckResponse>(
    () => new Worker(new URL('./check-worker.ts', import.meta.url), { type: 'module' }),
    (id, message) => ({ id, final: true, error: message }),
  );
}

// One worker for every check, made at the first answer; one job at a time, the latest wins.
let checkChannel: LatestJobChannel<CheckRequest, CheckResponse> | null = null;
/** Ends the job in flight as stopped (its form says so) when a newer one replaces it. */
let stopInFlight: (() => void) | null = null;

function computeInWorker(request: JobRequestBody<CheckRequest>): RunningCheck {
  const channel = (checkChannel ??= checkWorkerChannel());
  stopInFlight?.(); // the channel's send terminates that job's worker
  let cancel = (): void => {};
  const result = new Promise<CheckOutcome | null>((resolve, reject) => {
    const stopped = (): void => {
      if (stopInFlight === stopped) stopInFlight = null;
      resolve(null);
    };
    stopInFlight = stopped;
    cancel = () => {
      if (stopInFlight !== stopped) return; // already answered or replaced
      channel.stop();
      stopped();
    };
    channel.send(request, (response) => {
      if (stopInFlight === stopped) stopInFlight = null;
      if ('outcome' in response) resolve(response.outcome);
      else reject(new Error('error' in response ? response.error : 'the worker answered a challenge'));
    });
  });
  return { result, cancel: () => cancel() };
}

let formCounter = 0;

function answerLabel(computation: CheckComputation, answer: string | number): string {
  if (computation.kind === 'number') return String(answer);
  return computation.options.find((o) => o.id === answer)?.label ?? String(answer);
}

export function renderStepChecks(
  container: HTMLElement,
  step: StepSummary,
  ids: { slug: string; stepIndex: number },
  host: LearningHost,
  progress: ProgressStore,
): StepChecks {
  const challenges: (() => void)[] = [];
  const stops: (() => void)[] = [];
  const timers = new Set<ReturnType<typeof setTimeout>>();
  const later = (fn: () => void, ms: number): void => {
    const timer = setTimeout(() => {
      timers.delete(timer);
      fn();
    }, ms);
    timers.add(timer);
  };

  let disposed = false;
  if (step.checks.length > 0) {
    void loadComputations().then((table) => {
      if (disposed) return;
      step.checks.forEach((check, k) => {
        const id = checkId(ids.slug, ids.stepIndex, k);
        const computation = computationOf(table, step.figure, check);
        if (computation.kind === 'challenge') {
          const challenge = renderChallenge(container, step.figure, check, id, host, progress);
          challenges.push(challenge.measure);
          stops.push(challenge.stop);
        } else stops.push(renderCheck(container, step.figure, check, computation, id, host, progress));
      });
      for (const measure of challenges) measure();
    });
  }

  let pending = false;
  function remeasure(): void {
    if (pending) return;
    pending = true;
    later(() => {
      pending = false;
      for (const measure of challenges) measure();
    }, 250);
  }
  return {
    paramsChanged: remeasure,
    reported: remeasure,
    dispose() {
      disposed = true;
      for (const stop of stops) stop();
      for (const timer of timers) clearTimeout(timer);
      timers.clear();
    },
  };
}

/** Renders one check; returns what stops it when the step goes (a computation in flight is cancelled). */
function renderCheck(
  container: HTMLElement,
  figure: string,
  check: CompiledCheck,
  computation: CheckComputation,
  id: string,
  host: LearningHost,
  progress: ProgressStore,
): () => void {
  const n = ++formCounter;
  const form = document.createElement('form');
  form.className = 'check';
  form.dataset.check = id;
  form.noValidate = true;
  const questionId = `check-question-${n}`;
  const heading = document.createElement('p');
  heading.className = 'check-kicker';
  heading.textContent = 'Predict';
  const question = document.createElement('p');
  question.className = 'check-question';
  question.id = questionId;
  question.innerHTML = check.html; // Trusted: rendered by the lesson build from our own markdown.

  let readAnswer: () => string | number | null;
  const inputs = document.createElement('div');
  inputs.className = 'check-inputs';
  if (computation.kind === 'choice') {
    const fieldset = document.createElement('fieldset');
    fieldset.setAttribute('aria-labelledby', questionId);
    for (const option of computation.options) {
      const label = document.createElement('label');
      const radio = document.createElement('input');
      radio.type = 'radio';
      radio.name = `check-${n}`;
      radio.value = option.id;
      label.append(radio, ` ${option.label}`);
      fieldset.append(label);
    }
    inputs.append(fieldset);
    readAnswer = () => fieldset.querySelector<HTMLInputElement>('input:checked')?.value ?? null;
  } else {
    const label = document.createElement('label');
    label.textContent = 'Your answer ';
    const input = document.createElement('input');
    input.type = 'text';
    input.inputMode = 'decimal';
    input.autocomplete = 'off';
    input.size = 8;
    input.setAttribute('aria-describedby', questionId);
    label.append(input);
    inputs.append(label);
    readAnswer = () => {
      const text = input.value.trim().replace(',', '.');
      const value = Number(text);
      return text === '' || !Number.isFinite(value) ? null : value;
    };
  }

  const buttons = document.createElement('div');
  buttons.className = 'check-buttons';
  const submit = document.createElement('button');
  submit.type = 'submit';
  submit.textContent = 'Check';
  // While the worker computes: an indeterminate bar beside "Working it out…", and a way out.
  const cancel = document.createElement('button');
  cancel.type = 'button';
  cancel.className = 'check-cancel';
  cancel.textContent = 'Cancel';
  cancel.hidden = true;
  const working = document.createElement('progress');
  working.className = 'check-progress';
  working.setAttribute('aria-label', 'Working it out');
  working.hidden = true;
  buttons.append(submit, cancel);
  const practice = practiceOf(check, computation);
  if (practice) {
    const another = document.createElement('button');
    another.type = 'button';
    another.className = 'check-another';
    another.textContent = 'Try another';
    another.addEventListener('click', () => {
      const seed = 1 + Math.floor(Math.random() * 999_999);
      const changes = drawPractice(practice, host.params(), seed);
      if (!changes) return;
      abandon();
      outcome = null;
      form.reset();
      feedback.textContent = '';
      form.classList.remove('check-right', 'check-wrong');
      host.setSeed(seed);
      host.apply(changes);
      feedback.textContent = 'A new case: predict again before you look.';
    });
    buttons.append(another);
  }
  const feedback = document.createElement('p');
  feedback.className = 'check-feedback';
  feedback.setAttribute('role', 'status');

  /**
   * Computed at the first answer and kept while the question's state stands: the reveal changes
   * the figure, not the question; the student changing anything else asks it anew.
   */
  let outcome: CheckOutcome | null = null;
  let askedOf = '';
  const stateKey = (params: ParamValues, reveal: FigureParamChanges): string =>
    JSON.stringify(Object.entries(params).filter(([key]) => !(key in reveal)));
  let running: RunningCheck | null = null;
  let gone = false;

  function setWorking(on: boolean): void {
    submit.disabled = on;
    cancel.hidden = !on;
    working.hidden = !on;
    if (on) form.setAttribute('aria-busy', 'true');
    else form.removeAttribute('aria-busy');
  }

  function reveal(answer: string | number, found: CheckOutcome): void {
    const within = check.within ?? (computation.kind === 'number' ? computation.within : 0);
    const correct =
      computation.kind === 'number'
        ? Math.abs(Number(answer) - Number(found.answer)) <= within + 1e-9
        : answer === found.answer;
    progress.answer(id, correct);
    form.classList.toggle('check-right', correct);
    form.classList.toggle('check-wrong', !correct);
    const right = answerLabel(computation, found.answer);
    feedback.textContent = `${correct ? 'Right.' : `Not this time: the answer is ${right}.`} ${found.because}`;
    host.apply({ ...check.at, ...found.reveal });
  }

  form.addEventListener('submit', (event) => {
    event.preventDefault();
    if (running) return;
    const answer = readAnswer();
    if (answer === null) {
      feedback.textContent = computation.kind === 'choice' ? 'Pick one answer first.' : 'Type a number first.';
      return;
    }
    const state = { ...host.params(), ...check.at };
    if (outcome && stateKey(state, outcome.reveal) === askedOf) {
      reveal(answer, outcome);
      return;
    }
    feedback.textContent = 'Working it out…';
    feedback.prepend(working);
    setWorking(true);
    const job = computeInWorker({ kind: 'check', figure, computation: check.computation, params: state });
    running = job;
    const settle = (): boolean => {
      if (running !== job || gone) return false;
      running = null;
      const refocus = document.activeElement === cancel;
      setWorking(false);
      if (refocus) submit.focus();
      return true;
    };
    job.result.then(
      (found) => {
        if (!settle()) return;
        if (!found) {
          feedback.textContent = 'Stopped before the answer. Check again to work it out.';
          return;
        }
        outcome = found;
        askedOf = stateKey(state, found.reveal);
        reveal(answer, found);
      },
      (error: unknown) => {
        if (!settle()) return;
        feedback.textContent = `This check could not be computed: ${error instanceof Error ? error.message : String(error)}`;
      },
    );
  });
  cancel.addEventListener('click', () => running?.cancel());
  /** Drops the computation in flight without a word: its question is gone (a new case, the step left). */
  function abandon(): void {
    const job = running;
    running = null;
    setWorking(false);
    job?.cancel();
  }

  form.append(heading, question, inputs, buttons, feedback);
  container.append(form);
  return () => {
    gone = true;
    abandon();
  };
}

/**
 * Renders one challenge; `measure` re-measures it in its own worker (made here, so a drag never
 * stops a check's answer), `stop` ends that worker when the step goes.
 */
function renderChallenge(
  container: HTMLElement,
  figure: string,
  check: CompiledCheck,
  id: string,
  host: LearningHost,
  progress: ProgressStore,
): { measure: () => void; stop: () => void } {
  const section = document.createElement('section');
  section.className = 'challenge';
  section.dataset.challenge = id;
  const n = ++formCounter;
  section.setAttribute('aria-labelledby', `challenge-${n}`);
  const heading = document.createElement('h3');
  heading.id = `challenge-${n}`;
  heading.textContent = 'Challenge';
  const task = document.createElement('p');
  task.innerHTML = check.html; // Trusted: rendered by the lesson build.
  const now = document.createElement('p');
  now.className = 'challenge-now';
  // Only meeting it is announced: the live numbers change with every drag.
  const met = document.createElement('p');
  met.className = 'challenge-met';
  met.setAttribute('role', 'status');
  section.append(heading, task, now, met);
  container.append(section);

  function showMet(): void {
    const record = progress.state.challenges[id];
    section.classList.toggle('challenge-done', record !== undefined);
    met.replaceChildren();
    if (!record) return;
    const link = document.createElement('a');
    link.href = record.link;
    link.textContent = 'the state that met it';
    met.append(`✓ Met (${record.measured}): `, link, '.');
  }
  showMet();

  const channel = checkWorkerChannel();
  let measuring = false;
  let again = false;
  let gone = false;
  function show(response: CheckResponse, link: string): void {
    if ('error' in response) {
      now.textContent = `Cannot measure this state: ${response.error}`;
      return;
    }
    const status = 'status' in response ? response.status : null;
    if (!status) {
      now.textContent = 'Waiting for the figure’s measurements…';
      return;
    }
    now.textContent = `${status.met ? 'Met now' : 'Now'}: ${status.measured}.`;
    if (status.met && !progress.state.challenges[id]) {
      progress.meet(id, link, status.measured);
      showMet();
    }
  }
  // One measurement at a time: changes during one ask for one more after it, with the newest state.
  function measure(): void {
    if (gone) return;
    if (measuring) {
      again = true;
      return;
    }
    measuring = true;
    const link = host.link(); // the state measured, should it meet the challenge
    const request = { params: { ...host.params(), ...check.at }, report: host.report() };
    channel.send({ kind: 'challenge', figure, computation: check.computation, ...request }, (response) => {
      measuring = false;
      if (gone) return;
      show(response, link);
      if (again) {
        again = false;
        measure();
      }
    });
  }
  return {
    measure,
    stop() {
      gone = true;
      channel.stop();
    },
  };
}
