/**
 * Step addresses: `#/<lesson-slug>/<step>` (1-based) with optional figure parameters after `?`,
 * e.g. `#/parametric-surfaces/2?resolution=8`. Pure, so the rules are unit-tested in Node.
 *
 * No hash, `#` or `#/` is the course start page.
 * Parsing never throws: an unknown or malformed hash resolves to the first step with a notice
 * that says what was wrong, so a mistyped link on a course page never shows a blank page.
 */

export interface LessonIndexEntry {
  slug: string;
  stepCount: number;
}

export interface Route {
  lessonIndex: number;
  /** 0-based here; 1-based in the URL. */
  stepIndex: number;
  /** Raw figure parameters from the query, validated later against the step's figure schema. */
  query: [string, string][];
  /** Set when the hash could not be honoured as written. */
  notice?: string;
  /** The course start page (`#/` or no hash): the lesson list, no step shown. */
  start?: true;
}

export const MAX_HASH_LENGTH = 2000;
const MAX_QUERY_PAIRS = 32;
const SLUG_PATTERN = /^[a-z0-9]+(-[a-z0-9]+)*$/;

function safeDecode(text: string): string | undefined {
  try {
    return decodeURIComponent(text.replace(/\+/g, ' '));
  } catch {
    return undefined;
  }
}

function firstStep(notice?: string): Route {
  return notice === undefined
    ? { lessonIndex: 0, stepIndex: 0, query: [] }
    : { lessonIndex: 0, stepIndex: 0, query: [], notice };
}

function parseQuery(text: string): { pairs: [string, string][]; problem?: string } {
  const pairs: [string, string][] = [];
  if (text === '') return { pairs };
  const parts = text.split('&');
  if (parts.length > MAX_QUERY_PAIRS) return { pairs, problem: 'too many parameters in the link' };
  for (const part of parts) {
    if (part === '') continue;
    const eq = part.indexOf('=');
    const key = safeDecode(eq < 0 ? part : part.slice(0, eq));
    const value = safeDecode(eq < 0 ? '' : part.slice(eq + 1));
    if (key === undefined || value === undefined) {
      return { pairs: [], problem: 'the link has a malformed %-escape' };
    }
    pairs.push([key, value]);
  }
  return { pairs };
}

export function parseRoute(hash: string, lessons: readonly LessonIndexEntry[]): Route {
  if (hash === '' || hash === '#' || hash === '#/') return { lessonIndex: 0, stepIndex: 0, query: [], start: true };
  if (hash.length > MAX_HASH_LENGTH) return firstStep('That link is too long to be a step address.');
  const body = hash.startsWith('#') ? hash.slice(1) : hash;
  const qIndex = body.indexOf('?');
  const path = qIndex < 0 ? body : body.slice(0, qIndex);
  const queryText = qIndex < 0 ? '' : body.slice(qIndex + 1);

  const segments = path.split('/');
  // Expect ["", slug] or ["", slug, step] (a trailing slash is forgiven).
  if (segments[0] !== '' || segments.length < 2 || segments.length > 4) {
    return firstStep(`"${hash.slice(0, 80)}" is not a step address; showing the first step.`);
  }
  const slug = safeDecode(segments[1] ?? '') ?? '';
  const lessonIndex = SLUG_PATTERN.test(slug) ? lessons.findIndex((l) => l.slug === slug) : -1;
  if (lessonIndex < 0) {
    return firstStep(`There is no lesson called "${slug.slice(0, 60)}"; showing the first step.`);
  }
  const lesson = lessons[lessonIndex] as LessonIndexEntry;

  const stepText = segments[2] ?? '';
  let stepIndex = 0;
  let notice: string | undefined;
  if (stepText !== '') {
    if (!/^\d{1,4}$/.test(stepText)) {
      return {
        lessonIndex,
        stepIndex: 0,
        query: [],
        notice: `"${stepText.slice(0, 20)}" is not a step number; showing step 1.`,
      };
    }
    const stepNumber = Number(stepText);
    if (stepNumber < 1 || stepNumber > lesson.stepCount) {
      return {
        lessonIndex,
        stepIndex: 0,
        query: [],
        notice: `This lesson has steps 1 to ${lesson.stepCount}, not ${stepNumber}; showing step 1.`,
      };
    }
    stepIndex = stepNumber - 1;
  }

  const { pairs, problem } = parseQuery(queryText);
  if (problem) notice = `Figure settings ignored: ${problem}.`;
  return notice === undefined
    ? { lessonIndex, stepIndex, query: pairs }
    : { lessonIndex, stepIndex, query: pairs, notice };
}

export function formatRoute(
  slug: string,
  stepIndex: number,
  query: readonly (readonly [string, string])[] = [],
): string {
  const base = `#/${slug}/${stepIndex + 1}`;
  if (query.length === 0) return base;
  // Commas are legal in a fragment: lists of numbers (control points, the camera) stay readable.
  const text = query
    .map(([k, v]) => `${encodeURIComponent(k)}=${encodeURIComponent(v).replaceAll('%2C', ',')}`)
    .join('&');
  return `${base}?${text}`;
}

/** Seven numbers: the eye (x, y, z), the point it looks at (x, y, z), and the zoom. */
export const CAMERA_NUMBERS = 7;
const CAMERA_LIMIT = 1e6;

/** The camera of a link's `cam=`, or why it was ignored (the figure then keeps its own framing). */
export function parseCamera(text: string): { values: number[] } | { problem: string } {
  const shown = text.length > 60 ? `${text.slice(0, 60)}…` : text;
  const problem = (why: string): { problem: string } => ({
    problem: `The camera in the link was ignored: ${why}, got “${shown}”.`,
  });
  const parts = text.split(',');
  if (parts.length !== CAMERA_NUMBERS || text.length > 200) {
    return problem(`cam= takes ${CAMERA_NUMBERS} numbers (eye x,y,z, target x,y,z, zoom)`);
  }
  const values = parts.map((part) => (/^\s*-?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?\s*$/i.test(part) ? Number(part) : NaN));
  if (!values.every((v) => Number.isFinite(v) && Math.abs(v) <= CAMERA_LIMIT)) {
    return problem(`every number must be a plain number within ±${CAMERA_LIMIT.toExponential(0)}`);
  }
  const [ex, ey, ez, tx, ty, tz, zoom] = values as [number, number, number, number, number, number, number];
  if (!(zoom >= 0.01 && zoom <= 100)) return problem('the zoom must be from 0.01 to 100');
  if (Math.hypot(ex - tx, ey - ty, ez - tz) < 1e-6) return problem('the eye must not sit on the point it looks at');
  return { values };
}

/** The link's form of a camera: short, and parsed back to the same view (6 significant digits). */
export function formatCamera(values: readonly number[]): string {
  return values.map((v) => String(Number(v.toPrecision(6)))).join(',');
}
