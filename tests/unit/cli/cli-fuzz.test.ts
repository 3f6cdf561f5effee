/**
 * Hostile input for `npm run tess`, in-process: random argument vectors (Object member names as
 * commands and flags, huge, tiny and non-numbers as values, repeated flags) and random bytes or
 * random patch-file-like text as --model and --displace files. Whatever comes in:
 *   - the exit status is 0 or 2 (never 1, a crash);
 *   - with 2, stderr is exactly one line and no output file (nor a temporary one) is left;
 *   - with 0, every number in the JSON and in every OBJ v/vt/vn line is finite.
 * Runs stay small: every generated command line ends with caps (depth, leaves) that bound its work,
 * and the models are single patches or the generated files.
 */
import { mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import fc from 'fast-check';
import { afterAll, describe, expect, it } from 'vitest';
import { runTess } from '../../../src/cli/tess.ts';
import { parsePatchFile } from '../../../src/tess/patches/models/patch-formats.ts';
import { TessInputError } from '../../../src/tess/core/errors.ts';
import { encodeHeightMapPng } from '../../../src/cli/height-map-file.ts';
import { createHeightMap } from '../../../src/tess/displacement/height-map.ts';

const root = mkdtempSync(join(tmpdir(), 'tess-fuzz-'));
afterAll(() => rmSync(root, { recursive: true, force: true }));
/** An 8×8 height map: its error is measured at 1/16 spacing, so displaced runs stay quick. */
const SMALL_MAP = join(root, 'small-map.png');
writeFileSync(
  SMALL_MAP,
  encodeHeightMapPng(
    createHeightMap(
      8,
      8,
      Float32Array.from({ length: 64 }, (_, k) => ((k * 37) % 64) / 63),
    ),
  ),
);

const OBJECT_MEMBERS = [
  'constructor',
  '__proto__',
  'toString',
  'hasOwnProperty',
  'valueOf',
  'isPrototypeOf',
  'prototype',
  'length',
];
const HOSTILE_NUMBERS = [
  '1e308',
  '-1e308',
  '1e39',
  '1e31',
  '1e30',
  '-1e30',
  '1e-300',
  '5e-324',
  '1e-320',
  '0',
  '-0',
  'NaN',
  'Infinity',
  '-Infinity',
  '',
  ' ',
  '0x10',
  '1e',
  '--1',
  '2',
  '0.05',
  '0.5',
  '3',
  '1',
];
const CAMERAS = [
  'eye=2,1,8 target=2,1,0 fov=45 height=720',
  'eye=0,0,1e30 target=0,0,0 fov=1 height=100000',
  'eye=0,0,0.1 target=0,0,0 fov=179 height=1',
  'eye=0,0,1e308 target=0,0,0 fov=1 height=720',
  'eye=0,0,1 target=0,0,0 fov=1e-320 height=720',
  'eye=0,0,1 target=0,0,0 fov=45 height=1e308',
  'eye=0,0,0 target=0,0,0 fov=45 height=720',
  'eye=0.5,0.5,0.01 target=0.5,0.5,0 fov=45 height=64 up=0,1,0 near=1e-300',
  'eye=1,2,3 constructor=1',
];

const number = fc.oneof(
  fc.constantFrom(...HOSTILE_NUMBERS),
  fc.double().map(String),
  fc.integer({ min: -3, max: 40 }).map(String),
);
const point = fc.array(number, { minLength: 1, maxLength: 4 }).map((p) => p.join(','));

/** A file on disk: random bytes, or lines of random numbers shaped like the two patch formats. */
function fileArbitrary(name: string): fc.Arbitrary<string> {
  const bytes = fc.uint8Array({ maxLength: 300 }).map((data) => ({ data: Buffer.from(data) }));
  const tokens = fc.array(
    fc.array(number, { minLength: 1, maxLength: 16 }).map((l) => l.join(' ')),
    { maxLength: 24 },
  );
  const bpt = fc
    .tuple(
      fc.constantFrom('1', '2', '0', '100000', '1e9'),
      fc.constantFrom('1 1', '3 3', '0 1', '16 1', '1 1 1'),
      fc.array(fc.array(number, { minLength: 3, maxLength: 3 }), { maxLength: 20 }),
    )
    .map(([count, degrees, points]) => ({
      data: Buffer.from([count, degrees, ...points.map((p) => p.join(' '))].join('\n')),
    }));
  const text = tokens.map((lines) => ({ data: Buffer.from(lines.join('\n')) }));
  return fc.tuple(fc.oneof(bytes, text, bpt), fc.nat()).map(([file, k]) => {
    const path = join(root, `${name}-${k}`);
    writeFileSync(path, file.data);
    return path;
  });
}

const FLAG_VALUES: Record<string, fc.Arbitrary<string>> = {
  control: fc.array(point, { minLength: 0, maxLength: 9 }).map((p) => p.join(' ')),
  tolerance: number,
  pixels: number,
  camera: fc.oneof(fc.constantFrom(...CAMERAS), fc.string({ maxLength: 40 })),
  rules: fc.oneof(
    fc.constantFrom('midpoint', 'quarter,angle', 'curvature', 'ratio,bound', 'constructor', ''),
    fc.string({ maxLength: 12 }),
  ),
  'min-depth': number,
  'max-depth': number,
  'max-angle': number,
  'max-ratio': number,
  'max-segments': number,
  model: fc.oneof(
    fc.constantFrom('flat', 'saddle', 'bump', 'four-outcomes', 'constructor', '__proto__', '/nonexistent', root),
    fileArbitrary('model'),
  ),
  mode: fc.constantFrom('uniform', 'adaptive', 'mixed', 'constructor', 'toString', ''),
  segments: fc.oneof(fc.constantFrom('1', '4', '0', '1025', '1e308', 'NaN', '-1', '2.5'), number),
  'subpatch-pixels': number,
  'subpatch-size': number,
  dice: number,
  'centre-only': fc.constantFrom('both', 'larger-edge', 'constructor', ''),
  repeat: fc.constantFrom('1', '2', '0', '1e308'),
  'error-samples': fc.constantFrom('1', '4', '0', '65', 'NaN'),
  displace: fc.oneof(
    fc.constantFrom(
      'procedural:spike',
      'procedural:noise:7',
      'procedural:constructor',
      'procedural:',
      '/nonexistent.png',
    ),
    fileArbitrary('map'),
  ),
  amplitude: number,
  'displace-offset': number,
  'displace-tangents': fc.tuple(number, number).map(([a, b]) => `${a},${b}`),
  'displace-rule': fc.constantFrom('midpoint', 'mipmap', 'subpixel', 'constructor'),
  out: fc.constantFrom('out.obj', 'sub/none/out.obj', '.'),
};

const flagName = fc.oneof(
  fc.constantFrom(...Object.keys(FLAG_VALUES)),
  fc.constantFrom(...OBJECT_MEMBERS),
  fc.string({ maxLength: 8 }),
);
const flagArgs = flagName.chain((name) => {
  const value = Object.hasOwn(FLAG_VALUES, name) ? FLAG_VALUES[name]! : fc.oneof(number, fc.string({ maxLength: 8 }));
  return fc.oneof(
    { weight: 6, arbitrary: value.map((v) => [`--${name}`, v]) },
    { weight: 1, arbitrary: value.map((v) => [`--${name}=${v}`]) },
    { weight: 1, arbitrary: fc.constant([`--${name}`]) },
  );
});
/** Small legal numbers mostly, hostile ones one time in four. */
const mostlyLegal = fc.oneof(
  { weight: 12, arbitrary: fc.double({ min: -4, max: 4, noNaN: true }).map((v) => String(Number(v.toPrecision(4)))) },
  { weight: 1, arbitrary: number },
);
/**
 * Displacement sizes: legal ones must stay within the model's size (the CLI refuses a reach beyond
 * it), and the small models here are about 1.4 to 2.8 across, so mostly within ±1, hostile one time in 13.
 */
const mostlyLegalReach = fc.oneof(
  { weight: 12, arbitrary: fc.double({ min: -1, max: 1, noNaN: true }).map((v) => String(Number(v.toPrecision(4)))) },
  { weight: 1, arbitrary: number },
);
/** Zero to two extra flags: Object member names, repeats of real flags, unknown ones. */
const mutations = fc.oneof({ weight: 3, arbitrary: fc.constant([]) }, { weight: 1, arbitrary: flagArgs });
/** A positive tolerance mostly (a tiny one is fine: the caps bound the work), hostile one time in four. */
const tolerance = fc.oneof(
  { weight: 3, arbitrary: fc.double({ min: 1e-6, max: 2, noNaN: true }).map((v) => String(Number(v.toPrecision(3)))) },
  { weight: 1, arbitrary: number },
);

/**
 * Runs a property and checks that a fair share of its runs were accepted (not all refused at a first
 * bad flag). About a fifth are accepted; the runs are random, so the floor sits well below that (at
 * 100 runs, 5 or fewer accepted happens about once in a thousand when the rate is 15 %).
 */
async function expectSomeAccepted(property: () => Promise<void>): Promise<void> {
  const before = { ...statuses };
  await property();
  const ok = statuses.ok - before.ok,
    refused = statuses.refused - before.refused;
  expect(ok / (ok + refused), `${ok} accepted, ${refused} refused`).toBeGreaterThan(0.05);
}

const argvOf = (command: fc.Arbitrary<string>, maxFlags: number): fc.Arbitrary<string[]> =>
  fc
    .tuple(command, fc.array(flagArgs, { maxLength: maxFlags }), fc.option(fc.string({ maxLength: 6 }), { freq: 8 }))
    .map(([c, flags, stray]) => [c, ...flags.flat(), ...(stray === null ? [] : [stray])]);

/** Every number in a parsed JSON value (null where the format allows it is checked by the caller). */
function numbersIn(value: unknown, out: { numbers: number[]; nulls: string[] }, key = ''): void {
  if (typeof value === 'number') out.numbers.push(value);
  else if (value === null) out.nulls.push(key);
  else if (Array.isArray(value)) for (const v of value) numbersIn(v, out, key);
  else if (typeof value === 'object') for (const [k, v] of Object.entries(value)) numbersIn(v, out, k);
}

let runIndex = 0;
/** Exit statuses seen per test, so a test whose every run is refused at its first flag fails. */
const statuses = { ok: 0, refused: 0 };
async function check(argv: string[]): Promise<void> {
  // Each run in its own folder, so "nothing left behind" is a listing.
  const dir = join(root, `run-${runIndex++}`);
  mkdirSync(dir);
  const args = argv.map((a) =>
    a === 'out.obj' || a === 'sub/none/out.obj'
      ? join(dir, a)
      : a === '.'
        ? dir
        : a.replace(/^--out=(out\.obj|sub\/none\/out\.obj)$/, (_, p: string) => `--out=${join(dir, p)}`),
  );
  let stdout = '';
  let stderr = '';
  const status = await runTess(args, { stdout: (t) => (stdout += t) }, (t) => (stderr += t));
  const context = `argv: ${JSON.stringify(argv)}\nstderr: ${stderr}`;
  expect([0, 2], context).toContain(status);
  const left = readdirSync(dir);
  if (status === 0) statuses.ok++;
  else statuses.refused++;
  if (status === 2) {
    expect(stderr.endsWith('\n') && stderr.indexOf('\n') === stderr.length - 1, context).toBe(true);
    expect(left, context).toEqual([]);
  } else if (!args.includes('--help') && !args.includes('-h') && stdout.startsWith('{')) {
    const found = { numbers: [] as number[], nulls: [] as string[] };
    numbersIn(JSON.parse(stdout), found);
    expect(found.numbers.every(Number.isFinite), context).toBe(true);
    // null is documented for a curve partly behind the camera's near plane, for the displaced
    // meanError, and for the displaced maxErrorBound in pixels when the mesh nears the near plane.
    for (const key of found.nulls)
      expect(['maxError', 'meanError', 'maxErrorBound'], `${context}\nnull ${key}`).toContain(key);
    for (const name of left) {
      expect(name.endsWith('.tmp'), context).toBe(false);
      for (const line of readFileSync(join(dir, name), 'utf8').split('\n')) {
        if (/^(v|vt|vn) /.test(line))
          expect(
            line
              .split(' ')
              .slice(1)
              .every((x) => Number.isFinite(Number(x))),
            `${context}\n${line}`,
          ).toBe(true);
      }
    }
  }
  rmSync(dir, { recursive: true, force: true });
}

describe('npm run tess with hostile input (fast-check, in-process)', () => {
  it('any command word: exit 2 and one line unless it is a command', async () => {
    await fc.assert(
      fc.asyncProperty(fc.oneof(fc.constantFrom(...OBJECT_MEMBERS), fc.string({ maxLength: 10 })), async (word) => {
        await check([word]);
      }),
      { numRuns: 60 },
    );
  });

  it('curve: random flags and values', async () => {
    // --max-depth 8 last: a legal run stays at most 256 segments (a repeated --max-depth is refused).
    await fc.assert(
      fc.asyncProperty(argvOf(fc.constant('curve'), 6), async (argv) => check([...argv, '--max-depth', '8'])),
      { numRuns: 100 },
    );
  });

  it('curve: mostly valid command lines with hostile numbers, cameras and extra flags', async () => {
    const control = fc
      .integer({ min: 2, max: 3 })
      .chain((d) =>
        fc.array(
          fc.array(mostlyLegal, { minLength: d, maxLength: d }).map((p) => p.join(',')),
          { minLength: 2, maxLength: 6 },
        ),
      )
      .map((p) => p.join(' '));
    const error = fc.oneof(
      fc.tuple(fc.constant('--tolerance'), tolerance),
      fc.tuple(fc.constant('--pixels'), tolerance, fc.constant('--camera'), fc.constantFrom(...CAMERAS)),
    );
    const rules = fc.option(fc.tuple(fc.constant('--rules'), FLAG_VALUES.rules!), { freq: 2 });
    const argv = fc
      .tuple(control, error, rules, mutations)
      .map(([c, e, r, m]) => ['curve', '--control', c, ...e, ...(r ?? []), ...m, '--max-depth', '8']);
    await expectSomeAccepted(() => fc.assert(fc.asyncProperty(argv, check), { numRuns: 150 }));
  });

  it('surface: mostly valid command lines with hostile numbers, files and extra flags, one small patch at a time', async () => {
    // Each mode with the cap that bounds a legal run (a repeated cap flag is refused).
    const mode = fc.oneof(
      fc
        .tuple(fc.constant('uniform'), fc.constantFrom('1', '2', '8', '0', '1025', 'NaN'))
        .map(([m, n]) => ['--mode', m, '--segments', n]),
      fc
        .tuple(
          fc.constant('adaptive'),
          fc.oneof(
            fc.tuple(fc.constant('--tolerance'), tolerance),
            fc.tuple(fc.constant('--pixels'), tolerance, fc.constant('--camera'), fc.constantFrom(...CAMERAS)),
          ),
        )
        .map(([m, e]) => ['--mode', m, ...e, '--max-leaves', '256']),
      fc
        .tuple(fc.constant('mixed'), tolerance, fc.constantFrom('1', '2', '4', '0', '65'))
        .map(([m, size, dice]) => ['--mode', m, '--subpatch-size', size, '--dice', dice, '--max-depth', '3']),
    );
    const displacement = fc.option(
      fc
        .tuple(
          fc.oneof(
            { weight: 8, arbitrary: fc.constant(SMALL_MAP) },
            { weight: 1, arbitrary: fc.constantFrom('procedural:spike', 'procedural:waves') },
            { weight: 2, arbitrary: FLAG_VALUES.displace! },
          ),
          mostlyLegalReach,
          fc.option(mostlyLegalReach),
          fc.option(fc.tuple(mostlyLegalReach, mostlyLegalReach)),
        )
        .map(([source, amplitude, offset, tangents]) => [
          '--displace',
          source,
          '--amplitude',
          amplitude,
          ...(offset === null ? [] : ['--displace-offset', offset]),
          ...(tangents === null ? [] : ['--displace-tangents', tangents.join(',')]),
        ]),
      { freq: 3 },
    );
    const out = fc.option(
      fc.oneof(
        { weight: 6, arbitrary: fc.constant(['--out', 'out.obj']) },
        { weight: 1, arbitrary: fc.constantFrom(['--out', 'sub/none/out.obj'], ['--out', '.']) },
      ),
      { freq: 3 },
    );
    const model = fc.oneof(
      { weight: 6, arbitrary: fc.constantFrom('flat', 'saddle', 'bump', 'four-outcomes') },
      { weight: 1, arbitrary: FLAG_VALUES.model! },
    );
    const argv = fc
      .tuple(model, mode, displacement, out, mutations)
      .map(([model, m, d, o, extra]) => ['surface', '--model', model, ...m, ...(d ?? []), ...(o ?? []), ...extra]);
    await expectSomeAccepted(() => fc.assert(fc.asyncProperty(argv, check), { numRuns: 100 }));
  }, 120_000);

  it('surface: random flags and values', async () => {
    await fc.assert(
      fc.asyncProperty(argvOf(fc.constant('surface'), 7), async (argv) => check([...argv, '--max-leaves', '64'])),
      { numRuns: 60 },
    );
  });
});

describe('patch file parser with random bytes (fast-check)', () => {
  it('returns patches or throws a one-line TessInputError with a line number', () => {
    const text = fc.oneof(
      fc.uint8Array({ maxLength: 400 }).map((b) => Buffer.from(b).toString('utf8')),
      fc
        .array(
          fc
            .tuple(fc.array(number, { minLength: 1, maxLength: 17 }), fc.constantFrom(' ', ',', ', ', '\t'))
            .map(([l, separator]) => l.join(separator)),
          { maxLength: 30 },
        )
        .map((l) => l.join('\n')),
    );
    fc.assert(
      fc.property(text, (t) => {
        try {
          for (const patch of parsePatchFile(t))
            expect(patch.points.every((v) => Number.isFinite(v) && Math.abs(v) <= 1e30)).toBe(true);
        } catch (error) {
          expect(error).toBeInstanceOf(TessInputError);
          expect((error as Error).message).toMatch(/^(line \d+: |the file has )[^\n]+$/);
        }
      }),
      { numRuns: 400 },
    );
  });
});
