/**
 * The CLI's limits: Object member names are no commands or flags, numbers whose results would not
 * be finite are refused up front, outputs and files beyond the largest legal job are refused with
 * the limit named, an OBJ is whole or absent (also after SIGINT), and long jobs say how far they are.
 */
import { existsSync, mkdtempSync, readdirSync, truncateSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { formatFloat32 } from '../../../src/tess/core/mesh-obj.ts';
import { createProgress } from '../../../src/cli/progress.ts';
import { MAX_PATCH_FILE_BYTES, parsePatchFile } from '../../../src/tess/patches/models/patch-formats.ts';
import { modelSize, requireDisplacementReach } from '../../../src/cli/height-map-file.ts';
import { FIGURE_CATALOG } from '../../../src/figures/catalog.ts';
import { type ModelName, getModel } from '../../../src/tess/patches/models/index.ts';
import { runCli, startCli } from './cli-runner.ts';

const dir = mkdtempSync(join(tmpdir(), 'tess-limits-'));
const CONTROL = '0,0 1,2 3,2 4,0';

async function expectRefused(args: string[], message: RegExp): Promise<void> {
  const r = await runCli(...args);
  expect(r.status, args.join(' ')).toBe(2);
  expect(r.stdout).toBe('');
  const lines = r.stderr.split('\n').filter((l) => l !== '');
  expect(lines, args.join(' ')).toHaveLength(1);
  expect(lines[0]).toMatch(message);
}

describe('Object member names', () => {
  it.each(['constructor', '__proto__', 'toString', 'hasOwnProperty', 'valueOf'])(
    '%s is no command and no flag of either command',
    async (name) => {
      await expectRefused([name], new RegExp(`unknown command "${name}"`));
      await expectRefused(
        ['curve', '--control', CONTROL, '--tolerance', '1', `--${name}`, 'x'],
        new RegExp(`unknown flag --${name}`),
      );
      await expectRefused(['surface', '--model', 'flat', `--${name}`, 'x'], new RegExp(`unknown flag --${name}`));
    },
  );
});

describe('numbers whose results would not be finite', () => {
  it.each([
    [
      'curve control points beyond ±1e30',
      ['curve', '--control', '0,0 1e160,1e160 -1e160,1e160 0,0', '--tolerance', '1'],
      /--control coordinates \(point 1\) must be within ±1e30/,
    ],
    [
      '--amplitude 1e39',
      ['surface', '--model', 'flat', '--displace', 'procedural:spike', '--amplitude', '1e39'],
      /--amplitude must be within ±1e30/,
    ],
    [
      '--amplitude 1e308 adaptive',
      [
        'surface',
        '--model',
        'flat',
        '--mode',
        'adaptive',
        '--tolerance',
        '0.01',
        '--displace',
        'procedural:spike',
        '--amplitude',
        '1e308',
      ],
      /--amplitude must be within ±1e30/,
    ],
    [
      '--displace-offset 1e308',
      [
        'surface',
        '--model',
        'flat',
        '--displace',
        'procedural:spike',
        '--amplitude',
        '1',
        '--displace-offset',
        '1e308',
      ],
      /--displace-offset must be within ±1e30/,
    ],
    [
      '--displace-tangents 1e308,1e308',
      [
        'surface',
        '--model',
        'flat',
        '--displace',
        'procedural:spike',
        '--amplitude',
        '1',
        '--displace-tangents',
        '1e308,1e308',
      ],
      /--displace-tangents must be within ±1e30/,
    ],
    [
      'a displacement reaching beyond ±1e30',
      [
        'surface',
        '--model',
        'flat',
        '--displace',
        'procedural:spike',
        '--amplitude',
        '1e30',
        '--displace-offset',
        '1e29',
      ],
      /the displacement can move points by up to 1\.00e\+59.*within ±1e30/,
    ],
    [
      'camera height 1e308',
      ['curve', '--control', CONTROL, '--pixels', '1', '--camera', 'eye=2,1,8 target=2,1,0 fov=1 height=1e308'],
      /--camera: camera height must be a whole number|--camera height must be at most 100000/,
    ],
    [
      'camera fov 1e-320',
      ['curve', '--control', CONTROL, '--pixels', '1', '--camera', 'eye=2,1,8 target=2,1,0 fov=1e-320 height=720'],
      /--camera fov must be from 0\.01 to 179 degrees/,
    ],
    [
      'camera eye 1e308',
      ['curve', '--control', CONTROL, '--pixels', '1', '--camera', 'eye=1e308,1,8 target=2,1,0 fov=45 height=720'],
      /--camera eye coordinates must be within ±1e30/,
    ],
    [
      'camera near 1e-300',
      [
        'curve',
        '--control',
        CONTROL,
        '--pixels',
        '1',
        '--camera',
        'eye=2,1,8 target=2,1,0 fov=45 height=720 near=1e-300',
      ],
      /--camera near must be from 1e-9/,
    ],
  ])('%s: exit 2, one line naming the limit', async (_, args, message) => {
    await expectRefused(args, message);
  });

  it("a displacement beyond the model's size is refused up front (adaptive teapot at --amplitude 1e30 took 31 s)", async () => {
    const adaptive = ['--mode', 'adaptive', '--tolerance', '0.01', '--displace', 'procedural:noise'];
    await expectRefused(
      ['surface', '--model', 'teapot', ...adaptive, '--amplitude', '1e30'],
      /the displacement can move points by up to 1\.00e\+30 .*more than the model's size 8\.28 .*give at most that/,
    );
    await expectRefused(
      ['surface', '--model', 'teaspoon', ...adaptive, '--amplitude', '0.7', '--displace-offset', '1'],
      /up to 1\.40 .*more than the model's size 1\.27/,
    );
    const atSize = await runCli('surface', '--model', 'flat', ...adaptive, '--amplitude', '2.8', '--max-leaves', '64');
    expect(atSize.status, atSize.stderr).toBe(0);
  });

  it("every amplitude the browser figures offer is within the CLI's limit on every model they offer", () => {
    for (const name of ['surface-workbench', 'displacement-mapping']) {
      const { params } = FIGURE_CATALOG[name]!;
      const amplitude = params.amplitude as { max: number };
      const models = (params.model ?? params.patch) as { values: readonly string[] };
      for (const model of models.values) {
        const patches = getModel(model as ModelName).patches;
        expect(() => requireDisplacementReach(patches, { amplitude: amplitude.max }), `${name} ${model}`).not.toThrow();
        expect(amplitude.max).toBeLessThanOrEqual(modelSize(patches));
      }
    }
  });

  it('a patch file coordinate beyond ±1e30 is refused with its line (the workbench upload uses the same parser)', async () => {
    const file = join(dir, 'huge.bpt');
    writeFileSync(file, '1\n1 1\n0 0 0\n1 0 0\n0 1e39 0\n1 1 0\n');
    await expectRefused(['surface', '--model', file], /line 5: coordinates must be within ±1e\+30, got 1e\+39/);
    expect(() => parsePatchFile('1\n1 1\n0 0 0\n1 0 0\n0 1 1e300\n1 1 0\n')).toThrow(
      /line 5: coordinates must be within/,
    );
  });

  it('the largest legal camera and coordinates give finite errors', async () => {
    const r = await runCli(
      'curve',
      '--control',
      '0,0,0 1e30,1e30,0 -1e30,1e30,0 0,0,0',
      '--pixels',
      '1',
      '--camera',
      'eye=0,0,1e30 target=0,0,0 fov=0.01 height=100000',
      '--max-depth',
      '6',
    );
    expect(r.status).toBe(0);
    const out = JSON.parse(r.stdout) as { maxError: number; points: number[][] };
    expect(Number.isFinite(out.maxError)).toBe(true);
    expect(out.maxError).toBeGreaterThan(0);
    expect(out.points.flat().every(Number.isFinite)).toBe(true);
  });
});

describe('outputs and files beyond the largest legal job', () => {
  it('uniform: more than 4194304 triangles is refused, naming the largest --segments', async () => {
    await expectRefused(
      ['surface', '--model', 'teapot', '--segments', '1023'],
      /66977856 triangles, more than the 4194304 .*--segments 256 or less/,
    );
    await expectRefused(
      ['surface', '--model', 'flat', '--segments', '1025'],
      /--segments must be a whole number from 1 to 1024/,
    );
  });

  it('adaptive: --max-leaves at most 1048576 (524288 under displacement)', async () => {
    await expectRefused(
      ['surface', '--model', 'teapot', '--mode', 'adaptive', '--tolerance', '0.01', '--max-leaves', '2097152'],
      /--max-leaves must be a whole number from 1 to 1048576/,
    );
    await expectRefused(
      [
        'surface',
        '--model',
        'flat',
        '--mode',
        'adaptive',
        '--tolerance',
        '0.01',
        '--displace',
        'procedural:spike',
        '--amplitude',
        '1',
        '--max-leaves',
        '1048576',
      ],
      /--max-leaves must be a whole number from 1 to 524288/,
    );
  });

  it('a patch file larger than the largest legal model is refused before it is read', async () => {
    const file = join(dir, 'enormous.bpt');
    writeFileSync(file, '');
    truncateSync(file, MAX_PATCH_FILE_BYTES + 1); // sparse: nothing is written, nothing need be read
    await expectRefused(
      ['surface', '--model', file],
      new RegExp(`is ${MAX_PATCH_FILE_BYTES + 1} bytes, more than the ${MAX_PATCH_FILE_BYTES}`),
    );
  });

  it('a big file with a bad first line is refused at line 1, and a line of 5000 characters at its line', () => {
    const text = `patches\n${'0 0 0\n'.repeat(2_000_000)}`;
    expect(() => parsePatchFile(text)).toThrow(/^line 1: "patches" is not a number/);
    expect(() => parsePatchFile(`1\n${'1 '.repeat(2500)}\n`)).toThrow(/^line 2: longer than 4096 characters/);
  });

  it('at most 65536 patches and 1048576 vertices', () => {
    expect(() => parsePatchFile('65537\n1 1\n')).toThrow(
      /^line 1: the patch count must be a whole number from 1 to 65536, got 65537/,
    );
    const indices = Array.from({ length: 16 }, () => '1').join(',');
    expect(() => parsePatchFile(`1\n${indices}\n1048577\n`)).toThrow(
      /^line 3: the vertex count must be a whole number from 1 to 1048576/,
    );
  });
});

describe('OBJ files are whole or absent', () => {
  it('a folder that does not exist is refused before any work, and nothing is left', async () => {
    await expectRefused(
      ['surface', '--model', 'teapot', '--out', join(dir, 'missing', 'teapot.obj')],
      /--out ".*teapot\.obj" cannot be written \(ENOENT on its folder\)/,
    );
    await expectRefused(['surface', '--model', 'teapot', '--out', dir], /is a folder; give a file name/);
  });

  it('an interrupted run (SIGINT while writing, the real process) leaves neither the OBJ nor its temporary file', async () => {
    const out = mkdtempSync(join(tmpdir(), 'tess-interrupt-'));
    const target = join(out, 'flat.obj');
    const child = startCli('surface', '--model', 'flat', '--segments', '1024', '--error-samples', '1', '--out', target);
    const exited = new Promise<NodeJS.Signals | null>((done) => child.on('exit', (_, signal) => done(signal)));
    // Wait for the temporary file: the writing has begun.
    while (readdirSync(out).length === 0) {
      if (child.exitCode !== null) break;
      await new Promise((done) => setTimeout(done, 20));
    }
    child.kill('SIGINT');
    expect(await exited).toBe('SIGINT');
    expect(readdirSync(out)).toEqual([]);
    expect(existsSync(target)).toBe(false);
  }, 120_000);
});

describe('the OBJ number format', () => {
  it('is the shortest of 6 to 9 significant digits that reads back as the same float32', () => {
    const shortest = (x: number): string => {
      for (let digits = 6; digits <= 9; digits++) {
        const short = Number(x.toPrecision(digits));
        if (Math.fround(short) === x || digits === 9) return String(short);
      }
      return '';
    };
    fc.assert(
      fc.property(fc.float({ noNaN: true, noDefaultInfinity: true }), (value) => {
        const x = Math.fround(value);
        const text = formatFloat32(x);
        expect(Math.fround(Number(text))).toBe(x === 0 ? 0 : x);
        expect(text).toBe(shortest(x));
      }),
      { numRuns: 2000 },
    );
    expect(formatFloat32(Math.fround(1.4))).toBe('1.4');
  });
});

describe('progress on stderr', () => {
  it('says nothing for the first 2 s, then a line per stage and at most one a second', () => {
    let now = 0;
    const lines: string[] = [];
    const progress = createProgress(
      'tess surface',
      (t) => lines.push(t),
      () => now,
    );
    progress.report('tessellating');
    now = 1900;
    progress.report('measuring');
    expect(lines).toEqual([]);
    now = 2100;
    progress.report('writing out.obj', 0.1);
    now = 2500;
    progress.report('writing out.obj', 0.2);
    now = 3200;
    progress.report('writing out.obj', 0.55);
    expect(lines).toEqual([
      'tess surface: writing out.obj 10 % (2.1 s)\n',
      'tess surface: writing out.obj 55 % (3.2 s)\n',
    ]);
  });
});
