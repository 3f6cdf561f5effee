/**
 * Flag parsing shared by every `npm run tess -- <command>`: `--name value` or `--name=value`, each
 * flag at most once, and the tessellation flags with one meaning in every command:
 *
 *   --tolerance T      largest allowed curve-to-approximation distance, in world units
 *   --pixels P         the same, in pixels through --camera
 *   --camera "eye=x,y,z target=x,y,z fov=DEG height=PX [up=x,y,z] [near=N]"
 *   --rules midpoint,quarter,angle,curvature,ratio,bound   (OR-combined; default midpoint)
 *   --min-depth N      split at least N times deep (guards against a lucky midpoint)
 *   --max-depth N      never split deeper than N (at most MAX_DEPTH_HARD_CAP); reaching it is reported
 *   --max-angle DEG    threshold of the angle rule      --max-ratio R   threshold of the ratio rule
 *   --max-segments N   output size cap
 *
 * Bad arguments throw CliUsageError; the entry point prints its one-line message and exits 2.
 */
import { type Camera, parseCameraSpec } from '../tess/core/camera.ts';
import { TessInputError } from '../tess/core/errors.ts';
import {
  MAX_DEPTH_HARD_CAP,
  MAX_SEGMENTS_HARD_CAP,
  type SubdivisionOptions,
  parseRuleList,
} from '../tess/core/subdivision-rules.ts';

/** A command line the user got wrong. The message is one line that says what and how to fix it. */
export class CliUsageError extends Error {
  override readonly name = 'CliUsageError';
}

/** Exit status for bad arguments (as in getopt tools). */
export const EXIT_USAGE = 2;

export type FlagKind = 'value' | 'boolean';
export type FlagSpec = Readonly<Record<string, FlagKind>>;

export interface ParsedArgs {
  /** Flag name (without --) to its value ('' for boolean flags). */
  flags: Map<string, string>;
  positionals: string[];
}

/** Parses argv against the allowed flags. Unknown, repeated or value-less flags are CliUsageErrors. */
export function parseFlags(argv: readonly string[], spec: FlagSpec): ParsedArgs {
  const flags = new Map<string, string>();
  const positionals: string[] = [];
  const known = Object.keys(spec)
    .map((k) => `--${k}`)
    .join(', ');
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i] ?? '';
    if (!arg.startsWith('--')) {
      positionals.push(arg);
      continue;
    }
    const eq = arg.indexOf('=');
    const name = eq >= 0 ? arg.slice(2, eq) : arg.slice(2);
    // Own keys only: "--constructor" or "--__proto__" must not find Object.prototype's members.
    const kind = Object.hasOwn(spec, name) ? spec[name] : undefined;
    if (kind === undefined) throw new CliUsageError(`unknown flag --${name} (known: ${known})`);
    if (flags.has(name)) throw new CliUsageError(`--${name} is given twice`);
    if (kind === 'boolean') {
      if (eq >= 0) throw new CliUsageError(`--${name} takes no value`);
      flags.set(name, '');
      continue;
    }
    let value: string | undefined;
    if (eq >= 0) value = arg.slice(eq + 1);
    else {
      value = argv[i + 1];
      if (value === undefined || value.startsWith('--')) throw new CliUsageError(`--${name} needs a value`);
      i++;
    }
    flags.set(name, value);
  }
  return { flags, positionals };
}

/**
 * Largest magnitude of a coordinate or displacement factor the CLI accepts. Squares, cross products
 * and pixel projections of such numbers stay far from overflow (1.8e308), and float32 meshes
 * (up to 3.4e38) hold every output point; so no NaN or Infinity reaches JSON or OBJ.
 */
export const COORDINATE_LIMIT = 1e30;

/** "±1e30" */
export function limitText(limit: number): string {
  return `±${limit.toExponential().replace('e+', 'e')}`;
}

/** Throws a one-line usage error unless |value| ≤ limit. `what` names the value ("--amplitude"). */
export function requireWithin(what: string, value: number, limit = COORDINATE_LIMIT): number {
  if (!(Math.abs(value) <= limit)) throw new CliUsageError(`${what} must be within ${limitText(limit)}, got ${value}`);
  return value;
}

/** parseFlags for a command that takes no positional arguments: a stray one names the usage. */
export function parseCommandFlags(argv: readonly string[], spec: FlagSpec, usage: string): ParsedArgs {
  const args = parseFlags(argv, spec);
  if (args.positionals.length > 0)
    throw new CliUsageError(`unexpected argument "${args.positionals[0] ?? ''}" (usage: ${usage})`);
  return args;
}

/** A finite number from a flag's text; with `within`, also |value| ≤ within. */
export function parseNumberFlag(name: string, text: string, within?: number): number {
  const value = text.trim() === '' ? NaN : Number(text);
  if (!Number.isFinite(value)) throw new CliUsageError(`--${name} must be a number, got "${text}"`);
  return within === undefined ? value : requireWithin(`--${name}`, value, within);
}

/** A whole number in [min, max] from a flag's text. */
export function parseIntegerFlag(name: string, text: string, min: number, max: number): number {
  const value = parseNumberFlag(name, text);
  if (!(Number.isInteger(value) && value >= min && value <= max)) {
    throw new CliUsageError(`--${name} must be a whole number from ${min} to ${max}, got "${text}"`);
  }
  return value;
}

/** The flags of subdivisionOptionsFromFlags, to merge into a command's FlagSpec. */
export const SUBDIVISION_FLAGS: FlagSpec = {
  tolerance: 'value',
  pixels: 'value',
  camera: 'value',
  rules: 'value',
  'min-depth': 'value',
  'max-depth': 'value',
  'max-angle': 'value',
  'max-ratio': 'value',
  'max-segments': 'value',
};

export const SUBDIVISION_USAGE =
  '(--tolerance T | --pixels P --camera "eye=x,y,z target=x,y,z fov=DEG height=PX") ' +
  '[--rules midpoint,quarter,angle,curvature,ratio,bound] [--min-depth N] [--max-depth N] ' +
  '[--max-angle DEG] [--max-ratio R] [--max-segments N]';

/** Re-throws the core's TessInputError as a usage error naming the flag. */
function asFlagError<T>(name: string, parse: () => T): T {
  try {
    return parse();
  } catch (error) {
    if (error instanceof TessInputError) throw new CliUsageError(`--${name}: ${error.message}`);
    throw error;
  }
}

/** Camera limits: with them, a pixel error (distance / depth × focal length) is always finite. */
export const CAMERA_LIMITS = { minFovDeg: 0.01, maxFovDeg: 179, maxHeightPx: 100_000, minNear: 1e-9 } as const;

/** The camera of --camera, or null when the flag is absent. Limits: CAMERA_LIMITS and COORDINATE_LIMIT. */
export function cameraFromFlags(args: ParsedArgs): Camera | null {
  const text = args.flags.get('camera');
  if (text === undefined) return null;
  const camera = asFlagError('camera', () => parseCameraSpec(text));
  for (const key of ['eye', 'target', 'up'] as const) {
    for (const v of camera[key]) requireWithin(`--camera ${key} coordinates`, v);
  }
  const { minFovDeg, maxFovDeg, maxHeightPx, minNear } = CAMERA_LIMITS;
  if (!(camera.fovYDeg >= minFovDeg && camera.fovYDeg <= maxFovDeg)) {
    throw new CliUsageError(`--camera fov must be from ${minFovDeg} to ${maxFovDeg} degrees, got ${camera.fovYDeg}`);
  }
  if (camera.heightPx > maxHeightPx)
    throw new CliUsageError(`--camera height must be at most ${maxHeightPx} pixels, got ${camera.heightPx}`);
  if (!(camera.near >= minNear && camera.near <= COORDINATE_LIMIT)) {
    throw new CliUsageError(`--camera near must be from ${minNear} to ${COORDINATE_LIMIT}, got ${camera.near}`);
  }
  return camera;
}

/**
 * SubdivisionOptions from the shared flags. Exactly one of --tolerance and --pixels; --pixels
 * needs --camera. Value checks the core also makes (tolerance > 0) are left to it, so the message
 * is the same everywhere.
 */
export function subdivisionOptionsFromFlags(args: ParsedArgs): SubdivisionOptions {
  const f = args.flags;
  const tolerance = f.get('tolerance');
  const pixels = f.get('pixels');
  if (tolerance !== undefined && pixels !== undefined) {
    throw new CliUsageError('give --tolerance (world units) or --pixels (with --camera), not both');
  }
  if (tolerance === undefined && pixels === undefined) {
    throw new CliUsageError(
      'give --tolerance T (world units) or --pixels P with --camera "eye=x,y,z target=x,y,z fov=DEG height=PX"',
    );
  }
  const options: SubdivisionOptions = {};
  if (tolerance !== undefined) options.tolerance = parseNumberFlag('tolerance', tolerance);
  if (pixels !== undefined) {
    options.pixelTolerance = parseNumberFlag('pixels', pixels);
    const camera = cameraFromFlags(args);
    if (camera === null) {
      throw new CliUsageError(
        '--pixels needs --camera "eye=x,y,z target=x,y,z fov=DEG height=PX" to convert pixels to distances',
      );
    }
    options.camera = camera;
  }
  const rules = f.get('rules');
  if (rules !== undefined) options.rules = asFlagError('rules', () => parseRuleList(rules));
  const maxDepthText = f.get('max-depth');
  if (maxDepthText !== undefined) options.maxDepth = parseIntegerFlag('max-depth', maxDepthText, 0, MAX_DEPTH_HARD_CAP);
  const minDepthText = f.get('min-depth');
  if (minDepthText !== undefined) {
    options.minDepth = parseIntegerFlag('min-depth', minDepthText, 0, options.maxDepth ?? MAX_DEPTH_HARD_CAP);
  }
  const maxAngle = f.get('max-angle');
  if (maxAngle !== undefined) options.maxAngleDeg = parseNumberFlag('max-angle', maxAngle);
  const maxRatio = f.get('max-ratio');
  if (maxRatio !== undefined) options.maxRatio = parseNumberFlag('max-ratio', maxRatio);
  const maxSegments = f.get('max-segments');
  if (maxSegments !== undefined)
    options.maxSegments = parseIntegerFlag('max-segments', maxSegments, 1, MAX_SEGMENTS_HARD_CAP);
  return options;
}

/** Where a command writes. Tests pass their own. */
export interface CliIo {
  stdout(text: string): void;
  /** Progress lines of long jobs (progress.ts); absent: none. */
  stderr?(text: string): void;
}

/** One `npm run tess -- <name> ...` command. */
export interface CliCommand {
  /** One line for the command list. */
  summary: string;
  /** The flags, for `--help` and error messages. */
  usage: string;
  run(argv: readonly string[], io: CliIo): void | Promise<void>;
}
