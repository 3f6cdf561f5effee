/**
 * `tess surface --displace`: the displacement flags in every mode, the rule choice, the exit code
 * and message for a file that is not an image, and stats measured against the displaced surface.
 */
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { runTess } from '../../../src/cli/tess.ts';

const dir = mkdtempSync(join(tmpdir(), 'tess-displace-'));
const CAMERA = 'eye=0,0,4 target=0,0,0 fov=30 height=80';

interface Stats {
  triangles: number;
  maxError: number;
  maxErrorBound?: number;
  errorUnit: string;
  displacement?: { source: string; amplitude: number; rule: string };
}

async function run(...args: string[]): Promise<{ code: number; stats: Stats | null; error: string }> {
  const out: string[] = [];
  const err: string[] = [];
  const code = await runTess(['surface', ...args], { stdout: (t) => out.push(t) }, (t) => err.push(t));
  return { code, stats: out.length > 0 ? (JSON.parse(out.join('')) as Stats) : null, error: err.join('') };
}

describe('tess surface --displace', () => {
  const spike = ['--model', 'flat', '--displace', 'public/heightmaps/spike.png', '--amplitude', '0.2'];

  it('on the spike map: midpoint misses (error ≈ the amplitude), mipmap stays within the tolerance, subpixel needs many triangles', async () => {
    const midpoint = await run(...spike, '--mode', 'adaptive', '--tolerance', '0.01', '--displace-rule', 'midpoint');
    const mipmap = await run(...spike, '--mode', 'adaptive', '--tolerance', '0.01', '--displace-rule', 'mipmap');
    const subpixel = await run(
      ...spike,
      '--mode',
      'adaptive',
      '--tolerance',
      '0.01',
      '--displace-rule',
      'subpixel',
      '--camera',
      CAMERA,
    );
    expect([midpoint.code, mipmap.code, subpixel.code]).toEqual([0, 0, 0]);
    expect(midpoint.stats!.triangles).toBe(2);
    expect(midpoint.stats!.maxError).toBeGreaterThan(0.1);
    expect(mipmap.stats!.maxError).toBeLessThanOrEqual(0.01);
    // The certified bound on the error anywhere: at least the sampled max, and close to it on a PNG map.
    for (const { stats } of [midpoint, mipmap, subpixel]) {
      expect(stats!.maxErrorBound).toBeGreaterThanOrEqual(stats!.maxError);
      expect(stats!.maxErrorBound).toBeLessThan(3 * stats!.maxError);
    }
    expect(mipmap.stats!.displacement).toEqual({
      source: 'public/heightmaps/spike.png',
      amplitude: 0.2,
      rule: 'mipmap',
    });
    expect(subpixel.stats!.triangles).toBeGreaterThan(10 * mipmap.stats!.triangles);
  }, 60_000);

  it('uniform and mixed accept it; the displaced error differs from the plain one', async () => {
    const plain = await run('--model', 'flat', '--mode', 'uniform', '--segments', '8');
    const uniform = await run(
      '--model',
      'flat',
      '--mode',
      'uniform',
      '--segments',
      '8',
      '--displace',
      'procedural:waves',
      '--amplitude',
      '0.1',
    );
    expect(plain.stats!.maxError).toBeLessThan(1e-12);
    expect(uniform.stats!.maxError).toBeGreaterThan(0.001);
    const mixed = await run(...spike, '--mode', 'mixed', '--subpatch-size', '4', '--dice', '4', '--tolerance', '0.01');
    expect(mixed.code).toBe(0);
    expect(mixed.stats!.maxError).toBeLessThanOrEqual(0.01);
  }, 60_000);

  it('writes displaced vertices to the OBJ', async () => {
    const out = join(dir, 'waves.obj');
    expect(
      (
        await run(
          '--model',
          'flat',
          '--mode',
          'uniform',
          '--segments',
          '4',
          '--displace',
          'procedural:waves',
          '--amplitude',
          '0.5',
          '--out',
          out,
        )
      ).code,
    ).toBe(0);
    const zs = readFileSync(out, 'utf8')
      .split('\n')
      .filter((l) => l.startsWith('v '))
      .map((l) => Number(l.split(' ')[3]));
    expect(Math.max(...zs)).toBeGreaterThan(0.2);
  });

  it('usage errors: subpixel without --camera, flags without --displace, --displace without --amplitude, a rule in uniform mode', async () => {
    const cases: Array<[string[], RegExp]> = [
      [
        [...spike, '--mode', 'adaptive', '--tolerance', '0.01', '--displace-rule', 'subpixel'],
        /subpixel needs --camera/,
      ],
      [['--model', 'flat', '--mode', 'uniform', '--amplitude', '1'], /--amplitude needs --displace/],
      [['--model', 'flat', '--mode', 'uniform', '--displace', 'procedural:spike'], /--displace needs --amplitude/],
      [
        [
          '--model',
          'flat',
          '--mode',
          'uniform',
          '--displace',
          'procedural:spike',
          '--amplitude',
          '1',
          '--displace-rule',
          'mipmap',
        ],
        /--displace-rule is used only with --mode adaptive or mixed/,
      ],
      [
        [...spike, '--mode', 'adaptive', '--tolerance', '0.01', '--displace-rule', 'wobbly'],
        /choose one of midpoint, mipmap, subpixel/,
      ],
      [['--model', 'flat', '--mode', 'uniform', '--displace', 'procedural:volcano', '--amplitude', '1'], /volcano/],
    ];
    for (const [args, message] of cases) {
      const r = await run(...args);
      expect(r.code).toBe(2);
      expect(r.error).toMatch(message);
    }
  });

  it('a file that is not an image exits 2 with one line that says so', async () => {
    const fake = join(dir, 'notes.png');
    writeFileSync(fake, 'these are my notes, not a picture\n');
    const r = await run('--model', 'flat', '--displace', fake, '--amplitude', '1');
    expect(r.code).toBe(2);
    expect(r.error).toMatch(/is not a PNG image/);
    expect(r.error.trim().split('\n').length).toBe(1);
    expect(r.stats).toBe(null);
  });
});
