/**
 * Bad input to the tessellation core. The message states the rule that was broken and the value
 * that broke it, so a student (or a course script) can act on it: "tolerance must be > 0, got 0".
 * Invariant violations inside the core are bugs and use plain Error instead.
 */
export class TessInputError extends Error {
  override readonly name = 'TessInputError';
}

/** Throws a TessInputError unless `value` is a finite number > 0. */
export function requirePositive(name: string, value: number): number {
  if (!(Number.isFinite(value) && value > 0)) {
    throw new TessInputError(`${name} must be a finite number > 0, got ${String(value)}`);
  }
  return value;
}

/** Throws a TessInputError unless `value` is an integer in [min, max]. */
export function requireIntegerIn(name: string, value: number, min: number, max: number): number {
  if (!(Number.isInteger(value) && value >= min && value <= max)) {
    throw new TessInputError(`${name} must be a whole number from ${min} to ${max}, got ${String(value)}`);
  }
  return value;
}
