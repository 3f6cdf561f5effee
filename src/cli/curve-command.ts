/**
 * `npm run tess -- curve --control "x,y[,z] x,y[,z] ..." (--tolerance T | --pixels P --camera "...")
 *  [--rules ...] [--min-depth N] [--max-depth N]`
 *
 * Prints JSON: { "params": [...], "points": [[...], ...], "segments": n, "maxError": e,
 * "maxDepthReached": bool, "capped": bool, "errorUnit": "world" | "pixels" }.
 * maxError is the measured error (curve-error.ts) in the tolerance's unit; it is null when part of
 * the curve lies at or behind the camera's near plane (an infinite pixel error).
 */
import { type BezierCurve, MAX_BEZIER_DEGREE, bezierCurveFromPoints } from '../tess/curves/bezier-curve.ts';
import {
  DEFAULT_ERROR_SAMPLES_PER_SEGMENT,
  MAX_ERROR_SAMPLES,
  measurePolylineError,
} from '../tess/curves/curve-error.ts';
import { tessellateCurve } from '../tess/curves/curve-tessellate.ts';
import { TessInputError } from '../tess/core/errors.ts';
import {
  type CliCommand,
  CliUsageError,
  SUBDIVISION_FLAGS,
  SUBDIVISION_USAGE,
  parseFlags,
  requireWithin,
  subdivisionOptionsFromFlags,
} from './args.ts';

const USAGE = `curve --control "x,y[,z] x,y[,z] ..." ${SUBDIVISION_USAGE}`;

/** Parses "x,y x,y ..." or "x,y,z x,y,z ..." (points separated by spaces or semicolons). */
export function parseControlPoints(text: string): BezierCurve {
  const tokens = text
    .trim()
    .split(/[\s;]+/)
    .filter((s) => s !== '');
  if (tokens.length < 2) {
    throw new CliUsageError(
      `--control needs at least 2 points "x,y x,y ..." (at most ${MAX_BEZIER_DEGREE + 1}), got ${tokens.length}`,
    );
  }
  const points = tokens.map((token, i) => {
    const parts = token.split(',');
    const coords = parts.map((s) => (s.trim() === '' ? NaN : Number(s)));
    if ((parts.length !== 2 && parts.length !== 3) || coords.some((c) => !Number.isFinite(c))) {
      throw new CliUsageError(`--control: point ${i} "${token}" must be x,y or x,y,z with finite numbers`);
    }
    // Squared distances of larger coordinates overflow (an error of 0 for a chord 1e150 off).
    for (const c of coords) requireWithin(`--control coordinates (point ${i})`, c);
    return coords;
  });
  try {
    return bezierCurveFromPoints(points);
  } catch (error) {
    if (error instanceof TessInputError) throw new CliUsageError(`--control: ${error.message}`);
    throw error;
  }
}

export const curveCommand: CliCommand = {
  summary: 'tessellate a Bezier curve (degree 1-7, 2D or 3D) and print the polyline as JSON',
  usage: USAGE,
  run(argv, io) {
    const args = parseFlags(argv, { control: 'value', ...SUBDIVISION_FLAGS });
    if (args.positionals.length > 0) {
      throw new CliUsageError(`unexpected argument "${args.positionals[0] ?? ''}" (usage: ${USAGE})`);
    }
    const controlText = args.flags.get('control');
    if (controlText === undefined) throw new CliUsageError(`give --control "x,y x,y ..." (usage: ${USAGE})`);
    const curve = parseControlPoints(controlText);
    const options = subdivisionOptionsFromFlags(args);
    if (args.flags.has('camera') && options.camera === undefined) {
      throw new CliUsageError('--camera is used only with --pixels (a --tolerance is in world units)');
    }

    const result = tessellateCurve(curve, options);
    // 64 samples per segment, fewer for huge outputs so the measurement stays within its cap
    const samplesPerSegment = Math.max(
      2,
      Math.min(DEFAULT_ERROR_SAMPLES_PER_SEGMENT, Math.floor(MAX_ERROR_SAMPLES / result.segments)),
    );
    const error = measurePolylineError(curve, result.params, result.points, {
      samplesPerSegment,
      ...(options.camera ? { camera: options.camera } : {}),
    });

    const rest = {
      segments: result.segments,
      maxError: Number.isFinite(error.maxError) ? error.maxError : null,
      maxDepthReached: result.maxDepthReached,
      capped: result.capped,
      errorUnit: error.unit,
    };
    // The same JSON as JSON.stringify of the whole, written in chunks: 4 million points as one
    // string (and its arrays of arrays) took over a gigabyte.
    const d = result.dimension;
    const count = result.params.length;
    const CHUNK = 65_536;
    io.stdout('{"params":[');
    for (let i = 0; i < count; i += CHUNK) {
      io.stdout(
        `${i > 0 ? ',' : ''}${Array.from(result.params.subarray(i, Math.min(count, i + CHUNK)), String).join(',')}`,
      );
    }
    io.stdout('],"points":[');
    for (let i = 0; i < count; i += CHUNK) {
      const part: string[] = [];
      for (let k = i; k < Math.min(count, i + CHUNK); k++)
        part.push(`[${Array.from(result.points.subarray(k * d, (k + 1) * d), String).join(',')}]`);
      io.stdout(`${i > 0 ? ',' : ''}${part.join(',')}`);
    }
    io.stdout(`],${JSON.stringify(rest).slice(1)}\n`);
  },
};
