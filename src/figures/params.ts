/**
 * Figure parameters: what a lesson step or a deep link may set on a figure.
 *
 * One schema per figure serves three readers: the lesson build (a step may only name parameters its
 * figure declares), the URL (`#/lesson/2?resolution=8` is parsed, validated and clamped), and the
 * figure itself (it gets typed values, never raw strings). Pure: no DOM, so it is unit-tested in Node.
 */

export type ParamSpec =
  | { type: 'number'; default: number; min: number; max: number; label: string }
  | { type: 'int'; default: number; min: number; max: number; label: string }
  | { type: 'bool'; default: boolean; label: string }
  | { type: 'enum'; default: string; values: readonly string[]; label: string }
  /** A comma-separated list of numbers, e.g. control point coordinates. */
  | {
      type: 'numbers';
      default: readonly number[];
      minLength: number;
      maxLength: number;
      min: number;
      max: number;
      label: string;
    };

export type ParamSchema = Readonly<Record<string, ParamSpec>>;

/** What the catalog says of one figure: its title and the parameters it accepts. */
export interface FigureCatalogEntry {
  /** Shown in messages, e.g. when WebGL is missing. */
  title: string;
  params: ParamSchema;
}

export type ParamValue = number | boolean | string | readonly number[];
export type ParamValues = Readonly<Record<string, ParamValue>>;

/**
 * The value a spec gives a figure: a number, a boolean, one of an enum's own names (its literal
 * union when the catalog declares the schema `as const`), or a list of numbers.
 */
export type ValueOf<S extends ParamSpec> = S extends { type: 'number' | 'int' }
  ? number
  : S extends { type: 'bool' }
    ? boolean
    : S extends { type: 'enum'; values: readonly (infer V extends string)[] }
      ? V
      : S extends { type: 'numbers' }
        ? readonly number[]
        : never;

/** A figure's parameters, typed from its schema: the catalog is the one source of names and kinds. */
export type ValuesOf<S extends ParamSchema> = { readonly [K in keyof S]: ValueOf<S[K]> };

function fitsSpec(spec: ParamSpec, value: ParamValue | undefined): boolean {
  switch (spec.type) {
    case 'number':
    case 'int':
      return typeof value === 'number' && Number.isFinite(value);
    case 'bool':
      return typeof value === 'boolean';
    case 'enum':
      return typeof value === 'string' && spec.values.includes(value);
    case 'numbers':
      return Array.isArray(value) && value.every((x) => typeof x === 'number' && Number.isFinite(x));
  }
}

/**
 * A figure's parameters typed from its schema. The shell has already parsed and clamped them
 * against the same schema, so a value of the wrong kind here is a bug in the shell: it throws.
 */
export function valuesOf<S extends ParamSchema>(schema: S, params: ParamValues): ValuesOf<S> {
  for (const [key, spec] of Object.entries(schema)) {
    if (!fitsSpec(spec, params[key]))
      throw new Error(`figure parameter ${key} = ${String(params[key])} does not fit its ${spec.type} schema`);
  }
  return params as ValuesOf<S>;
}

/** A slider's range from a number spec, so a control repeats no limit of the catalog. */
export function rangeOf(spec: ParamSpec, step?: number): { min: number; max: number; step: number } {
  if (spec.type !== 'number' && spec.type !== 'int') throw new Error(`rangeOf needs a number spec, got ${spec.type}`);
  return { min: spec.min, max: spec.max, step: step ?? (spec.type === 'int' ? 1 : (spec.max - spec.min) / 100) };
}

/** Longest raw value we look at; anything longer is hostile or a mistake. */
export const MAX_RAW_PARAM_LENGTH = 600;

export interface ParsedParams {
  values: Record<string, ParamValue>;
  /** One human-readable line per value that was rejected or clamped. */
  problems: string[];
}

export function defaultParams(schema: ParamSchema): Record<string, ParamValue> {
  const values: Record<string, ParamValue> = {};
  for (const [key, spec] of Object.entries(schema)) values[key] = spec.default;
  return values;
}

const NUMBER_PATTERN = /^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$/;

function parseFiniteNumber(raw: string): number | undefined {
  const trimmed = raw.trim();
  if (!NUMBER_PATTERN.test(trimmed)) return undefined;
  const value = Number(trimmed);
  return Number.isFinite(value) ? value : undefined;
}

function clamp(value: number, min: number, max: number): number {
  return Math.min(max, Math.max(min, value));
}

/**
 * Parses one raw string against its spec. Returns the value, or a problem message. Out-of-range
 * numbers are clamped (and reported), so a link made for a bigger screen still opens.
 */
export function parseParam(key: string, spec: ParamSpec, raw: string): { value: ParamValue; problem?: string } {
  if (raw.length > MAX_RAW_PARAM_LENGTH) {
    return { value: spec.default, problem: `${key}: value is too long, using the default` };
  }
  switch (spec.type) {
    case 'number':
    case 'int': {
      const parsed = parseFiniteNumber(raw);
      if (parsed === undefined) {
        return { value: spec.default, problem: `${key}: "${raw}" is not a number, using ${spec.default}` };
      }
      let value = spec.type === 'int' ? Math.round(parsed) : parsed;
      if (spec.type === 'int' && value !== parsed) {
        return {
          value: clamp(value, spec.min, spec.max),
          problem: `${key}: must be a whole number, rounded to ${value}`,
        };
      }
      const clamped = clamp(value, spec.min, spec.max);
      if (clamped !== value) {
        value = clamped;
        return { value, problem: `${key}: must be from ${spec.min} to ${spec.max}, clamped to ${value}` };
      }
      return { value };
    }
    case 'bool': {
      if (raw === '1' || raw === 'true' || raw === 'on') return { value: true };
      if (raw === '0' || raw === 'false' || raw === 'off') return { value: false };
      return { value: spec.default, problem: `${key}: "${raw}" is not on/off, using ${spec.default ? 'on' : 'off'}` };
    }
    case 'enum': {
      if (spec.values.includes(raw)) return { value: raw };
      return {
        value: spec.default,
        problem: `${key}: "${raw}" is not one of ${spec.values.join(', ')}; using ${spec.default}`,
      };
    }
    case 'numbers': {
      // An empty list formats as "" and must read back as [] (not as one empty number).
      const parts = raw.trim() === '' ? [] : raw.split(',');
      if (parts.length < spec.minLength || parts.length > spec.maxLength) {
        return {
          value: spec.default,
          problem: `${key}: needs ${spec.minLength === spec.maxLength ? spec.minLength : `${spec.minLength} to ${spec.maxLength}`} numbers, got ${parts.length}; using the default`,
        };
      }
      const numbers: number[] = [];
      let clamped = false;
      for (const part of parts) {
        const parsed = parseFiniteNumber(part);
        if (parsed === undefined) {
          return { value: spec.default, problem: `${key}: "${part}" is not a number; using the default` };
        }
        const c = clamp(parsed, spec.min, spec.max);
        if (c !== parsed) clamped = true;
        numbers.push(c);
      }
      return clamped
        ? { value: numbers, problem: `${key}: numbers must be from ${spec.min} to ${spec.max}, clamped` }
        : { value: numbers };
    }
  }
}

/**
 * Parses raw key/value pairs (from a URL query or a lesson's figure block) over the defaults.
 * Unknown keys are reported and ignored; nothing the caller passes can reach the prototype.
 */
export function parseParams(
  schema: ParamSchema,
  raw: Iterable<readonly [string, string]>,
  base: Readonly<Record<string, ParamValue>> = defaultParams(schema),
): ParsedParams {
  const values: Record<string, ParamValue> = { ...base };
  const problems: string[] = [];
  for (const [key, rawValue] of raw) {
    if (!Object.prototype.hasOwnProperty.call(schema, key)) {
      problems.push(`unknown parameter "${key.slice(0, 40)}"`);
      continue;
    }
    const spec = schema[key] as ParamSpec;
    const { value, problem } = parseParam(key, spec, rawValue);
    values[key] = value;
    if (problem) problems.push(problem);
  }
  return { values, problems };
}

function formatNumber(value: number): string {
  // Enough digits to round-trip what a student drags to, without float noise in links.
  return String(Number(value.toPrecision(6)));
}

export function formatParam(spec: ParamSpec, value: ParamValue): string {
  switch (spec.type) {
    case 'number':
    case 'int':
      return formatNumber(value as number);
    case 'bool':
      return value ? '1' : '0';
    case 'enum':
      return String(value);
    case 'numbers':
      return (value as readonly number[]).map(formatNumber).join(',');
  }
}

function sameValue(a: ParamValue, b: ParamValue): boolean {
  if (Array.isArray(a) && Array.isArray(b)) return a.length === b.length && a.every((x, i) => x === b[i]);
  return a === b;
}

/** The pairs that differ from `base`, in schema order, ready for a URL query. */
export function formatParams(
  schema: ParamSchema,
  values: Readonly<Record<string, ParamValue>>,
  base: Readonly<Record<string, ParamValue>> = defaultParams(schema),
): [string, string][] {
  const pairs: [string, string][] = [];
  for (const [key, spec] of Object.entries(schema)) {
    const value = values[key];
    if (value === undefined) continue;
    const baseValue = base[key] ?? spec.default;
    if (!sameValue(value, baseValue)) pairs.push([key, formatParam(spec, value)]);
  }
  return pairs;
}
