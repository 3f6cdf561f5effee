import { describe, expect, it } from 'vitest';
import { CliUsageError, parseFlags, subdivisionOptionsFromFlags } from '../../../src/cli/args.ts';
import { runTess } from '../../../src/cli/tess.ts';
import { problems, runCli, spawnCli } from './cli-runner.ts';
import { bezierCurveFromPoints } from '../../../src/tess/curves/bezier-curve.ts';
import { tessellateCurve } from '../../../src/tess/curves/curve-tessellate.ts';

interface CurveJson {
  params: number[];
  points: number[][];
  segments: number;
  maxError: number | null;
  maxDepthReached: boolean;
  capped: boolean;
  errorUnit: string;
}

describe('npm run tess -- curve', () => {
  it('prints the polyline as JSON, the same as tessellateCurve (the real process)', () => {
    const r = spawnCli(
      'curve',
      '--control',
      '0,0 0.3,0.6 0.7,-0.6 1,0',
      '--tolerance',
      '0.05',
      '--rules',
      'midpoint,quarter',
    );
    expect(problems(r.stderr)).toEqual([]);
    expect(r.status).toBe(0);
    const out = JSON.parse(r.stdout) as CurveJson;
    const curve = bezierCurveFromPoints([
      [0, 0],
      [0.3, 0.6],
      [0.7, -0.6],
      [1, 0],
    ]);
    const expected = tessellateCurve(curve, { tolerance: 0.05, rules: ['midpoint', 'quarter'] });
    expect(out.params).toEqual(Array.from(expected.params));
    expect(out.segments).toBe(expected.segments);
    expect(out.points).toHaveLength(expected.segments + 1);
    expect(out.points[0]).toEqual([0, 0]);
    expect(out.points.at(-1)).toEqual([1, 0]);
    expect(out.maxError).toBeGreaterThan(0);
    expect(out.maxError).toBeLessThanOrEqual(0.05);
    expect(out.maxDepthReached).toBe(false);
    expect(out.errorUnit).toBe('world');
  });

  it('tessellates in pixels through a camera; 3D points stay 3D', async () => {
    const r = await runCli(
      'curve',
      '--control=0,0,0 1,2,-1 2,0,-2',
      '--pixels',
      '0.5',
      '--camera',
      'eye=1,0,5 target=1,0,0 fov=60 height=600',
      '--rules',
      'bound',
      '--max-depth',
      '12',
    );
    expect(r.status).toBe(0);
    const out = JSON.parse(r.stdout) as CurveJson;
    expect(out.errorUnit).toBe('pixels');
    expect(out.points[1]).toHaveLength(3);
    expect(out.maxError).toBeLessThanOrEqual(0.5);
  });

  it('reports the depth cap', async () => {
    const r = await runCli('curve', '--control', '0,0 1,2 2,0', '--tolerance', '1e-9', '--max-depth', '3');
    const out = JSON.parse(r.stdout) as CurveJson;
    expect(out.maxDepthReached).toBe(true);
    expect(out.segments).toBe(8);
  });

  it.each<[string, string[], RegExp]>([
    [
      'tolerance 0',
      ['curve', '--control', '0,0 1,1', '--tolerance', '0'],
      /^tess curve: tolerance must be > 0, got 0$/,
    ],
    [
      'tolerance text',
      ['curve', '--control', '0,0 1,1', '--tolerance', 'small'],
      /--tolerance must be a number, got "small"/,
    ],
    ['no tolerance', ['curve', '--control', '0,0 1,1'], /give --tolerance T/],
    ['both tolerances', ['curve', '--control', '0,0 1,1', '--tolerance', '1', '--pixels', '1'], /not both/],
    ['pixels without camera', ['curve', '--control', '0,0 1,1', '--pixels', '1'], /--pixels needs --camera/],
    [
      'bad camera',
      ['curve', '--control', '0,0 1,1', '--pixels', '1', '--camera', 'eye=0,0,0 target=0,0,0 fov=60 height=100'],
      /--camera: camera eye and target must differ/,
    ],
    [
      'camera missing height',
      ['curve', '--control', '0,0 1,1', '--pixels', '1', '--camera', 'eye=0,0,1 target=0,0,0 fov=60'],
      /missing height=/,
    ],
    [
      'camera without pixels',
      ['curve', '--control', '0,0 1,1', '--tolerance', '1', '--camera', 'eye=0,0,1 target=0,0,0 fov=60 height=9'],
      /--camera is used only with --pixels/,
    ],
    [
      'unknown rule',
      ['curve', '--control', '0,0 1,1', '--tolerance', '1', '--rules', 'midpoint,wobble'],
      /--rules: rules: unknown rule "wobble"/,
    ],
    ['one point', ['curve', '--control', '0,0', '--tolerance', '1'], /at least 2 points/],
    ['bad point', ['curve', '--control', '0,0 1,nope', '--tolerance', '1'], /point 1 "1,nope" must be x,y or x,y,z/],
    [
      'mixed dimensions',
      ['curve', '--control', '0,0 1,1,1', '--tolerance', '1'],
      /control point 1 has 3 coordinates but control point 0 has 2/,
    ],
    [
      'degree 8',
      ['curve', '--control', '0,0 1,1 2,0 3,1 4,0 5,1 6,0 7,1 8,0', '--tolerance', '1'],
      /at most 8 control points \(degree 7\)/,
    ],
    ['no control', ['curve', '--tolerance', '1'], /give --control/],
    ['unknown flag', ['curve', '--control', '0,0 1,1', '--tolerance', '1', '--colour', 'red'], /unknown flag --colour/],
    [
      'flag twice',
      ['curve', '--control', '0,0 1,1', '--tolerance', '1', '--tolerance', '2'],
      /--tolerance is given twice/,
    ],
    ['missing value', ['curve', '--control', '0,0 1,1', '--tolerance'], /--tolerance needs a value/],
    [
      'max depth too big',
      ['curve', '--control', '0,0 1,1', '--tolerance', '1', '--max-depth', '99'],
      /--max-depth must be a whole number from 0 to 30, got "99"/,
    ],
    [
      'min depth above max',
      ['curve', '--control', '0,0 1,1', '--tolerance', '1', '--max-depth', '4', '--min-depth', '5'],
      /--min-depth must be a whole number from 0 to 4/,
    ],
    ['unknown command', ['spline'], /unknown command "spline"/],
    ['no command', [], /give a command: curve/],
  ])('exits 2 with one line for %s', async (name, args, message) => {
    // One case runs the real process (its exit status and streams); the rest call runTess.
    const { status, stdout, stderr } = name === 'no command' ? spawnCli(...args) : await runCli(...args);
    expect(status).toBe(2);
    expect(stdout).toBe('');
    const lines = stderr.split('\n').filter((l) => l !== '');
    expect(lines).toHaveLength(1);
    expect(lines[0]).toMatch(message);
  });

  it('--help prints usage and exits 0', async () => {
    const r = await runCli('curve', '--help');
    expect(r.status).toBe(0);
    expect(r.stdout).toContain('--control');
    expect((await runCli('--help')).stdout).toContain('curve');
  });
});

describe('runTess in-process', () => {
  it('reads 2D points as z = 0 with --pixels', async () => {
    let out = '';
    const camera = 'eye=0,0,10 target=0,0,0 fov=60 height=600';
    const status = await runTess(
      ['curve', '--control', '-2,0 -1,3 1,3 2,0', '--pixels', '1', '--camera', camera],
      { stdout: (t) => (out += t) },
      () => {},
    );
    expect(status).toBe(0);
    const flat = JSON.parse(out) as CurveJson;
    out = '';
    await runTess(
      ['curve', '--control', '-2,0,0 -1,3,0 1,3,0 2,0,0', '--pixels', '1', '--camera', camera],
      { stdout: (t) => (out += t) },
      () => {},
    );
    const spatial = JSON.parse(out) as CurveJson;
    expect(flat.params).toEqual(spatial.params);
    expect(flat.maxError).toBeCloseTo(spatial.maxError ?? NaN, 12);
    expect(flat.points[0]).toEqual([-2, 0]);
  });

  it('exits 1 with a stack (not 2) for an unexpected failure', async () => {
    // an io that fails stands in for a bug: a plain Error, not a usage error
    const err: string[] = [];
    const status = await runTess(
      ['curve', '--control', '0,0 1,1', '--tolerance', '1'],
      {
        stdout: () => {
          throw new Error('disk full');
        },
      },
      (t) => err.push(t),
    );
    expect(status).toBe(1);
    expect(err.join('')).toMatch(/unexpected failure[\s\S]*disk full/);
  });
});

describe('args', () => {
  it('maps the shared flags to SubdivisionOptions', () => {
    const args = parseFlags(
      [
        '--tolerance',
        '0.1',
        '--rules',
        'bound, quarter',
        '--min-depth=2',
        '--max-depth',
        '9',
        '--max-angle',
        '5',
        '--max-ratio',
        '0.1',
        '--max-segments',
        '500',
      ],
      {
        tolerance: 'value',
        rules: 'value',
        'min-depth': 'value',
        'max-depth': 'value',
        'max-angle': 'value',
        'max-ratio': 'value',
        'max-segments': 'value',
      },
    );
    expect(subdivisionOptionsFromFlags(args)).toEqual({
      tolerance: 0.1,
      rules: ['bound', 'quarter'],
      minDepth: 2,
      maxDepth: 9,
      maxAngleDeg: 5,
      maxRatio: 0.1,
      maxSegments: 500,
    });
  });

  it('keeps positionals and boolean flags apart', () => {
    const args = parseFlags(['a', '--verbose', 'b'], { verbose: 'boolean' });
    expect(args.positionals).toEqual(['a', 'b']);
    expect(args.flags.get('verbose')).toBe('');
    expect(() => parseFlags(['--verbose=1'], { verbose: 'boolean' })).toThrow(CliUsageError);
  });
});
