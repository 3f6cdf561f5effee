/**
 * ```check blocks of a lesson step: a question whose answer a named computation of the step's
 * figure gives (src/figures/checks.ts), never the lesson. A block reads
 *
 *     ```check
 *     number segments-at within=1 distance=4
 *     How many segments does the curve need at distance 4?
 *     ```
 *
 * First line: the kind (choice, number or challenge), the computation's name, then key=value
 * words: `within=` (number checks: the allowed difference) and figure parameters the question is
 * about, which the figure moves to when the answer is revealed. The other lines are the question.
 * The build runs every check once on its step's state, so a check that cannot compute stops the
 * build with its file and line.
 */
import type MarkdownIt from 'markdown-it';
import { FIGURE_CATALOG } from '../figures/catalog.ts';
import { FIGURE_COMPUTATIONS } from '../figures/checks.ts';
import { CHECK_KINDS, type CheckKind } from '../figures/check-types.ts';
import { parseParams, type ParamValue } from '../figures/params.ts';
import type { CompiledCheck } from './lesson-types.ts';

/** A check block as the lesson scanner found it. */
export interface RawCheckBlock {
  /** The line of the opening fence, for messages. */
  line: number;
  lines: string[];
}

type Fail = (line: number, message: string) => Error;

function isCheckKind(word: string): word is CheckKind {
  return (CHECK_KINDS as readonly string[]).includes(word);
}

/** Compiles one block for a step showing `figure` with `stepParams`; `fail` makes the file:line error. */
export function compileCheckBlock(
  block: RawCheckBlock,
  figure: string,
  stepParams: Readonly<Record<string, ParamValue>>,
  md: InstanceType<typeof MarkdownIt>,
  fail: Fail,
): CompiledCheck {
  const [head = '', ...questionLines] = block.lines;
  const words = head
    .trim()
    .split(/\s+/)
    .filter((w) => w !== '');
  const [kind, name, ...rest] = words;
  if (kind === undefined)
    throw fail(
      block.line,
      'the check block is empty; start it with a kind (choice, number or challenge) and a computation',
    );
  if (!isCheckKind(kind)) throw fail(block.line, `unknown check kind "${kind}"; kinds are ${CHECK_KINDS.join(', ')}`);
  const available = FIGURE_COMPUTATIONS[figure] ?? {};
  const names = Object.keys(available).filter((key) => available[key]!.kind === kind);
  if (name === undefined)
    throw fail(
      block.line,
      `the check names no computation; figure ${figure} has ${kind} computations: ${names.join(', ') || 'none'}`,
    );
  const computation = available[name];
  if (!computation || computation.kind !== kind) {
    throw fail(
      block.line,
      `figure ${figure} has no ${kind} computation "${name}"; it has: ${names.join(', ') || 'none'}`,
    );
  }

  let within: number | undefined;
  const pairs: [string, string][] = [];
  for (const word of rest) {
    const eq = word.indexOf('=');
    if (eq <= 0) throw fail(block.line, `"${word}" should be key=value`);
    const key = word.slice(0, eq),
      value = word.slice(eq + 1);
    if (key === 'within') {
      within = Number(value);
      if (kind !== 'number' || !Number.isFinite(within) || within < 0)
        throw fail(block.line, `within= is for number checks and needs a number >= 0, got "${value}"`);
      continue;
    }
    if (!(key in (FIGURE_CATALOG[figure]?.params ?? {})))
      throw fail(block.line, `figure ${figure} has no parameter "${key}"`);
    pairs.push([key, value]);
  }
  const schema = FIGURE_CATALOG[figure]?.params ?? {};
  const parsed = parseParams(schema, pairs, stepParams);
  if (parsed.problems.length > 0) throw fail(block.line, `check ${name}: ${parsed.problems.join('; ')}`);
  const at = Object.fromEntries(pairs.map(([key]) => [key, parsed.values[key]!]));

  const question = questionLines.join(' ').trim();
  if (question === '') throw fail(block.line, `check ${name} needs a question under its first line`);

  // Run it once: a computation that throws on its own step would throw in front of a student.
  try {
    if (computation.kind === 'challenge') computation.evaluate(parsed.values, null);
    else computation.compute(parsed.values);
  } catch (error) {
    throw fail(
      block.line,
      `check ${name} failed on this step's figure state: ${error instanceof Error ? error.message : String(error)}`,
    );
  }

  return {
    kind,
    computation: name,
    at,
    ...(within === undefined ? {} : { within }),
    html: md.renderInline(question),
  };
}
