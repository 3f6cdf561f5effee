/** `tess render`, in process: the PNG, the counts, the budget, the workers, and bad arguments that write nothing. */
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { describe, expect, it, vi } from 'vitest';
import { runTess } from '../../../src/cli/tess.ts';

vi.setConfig({ testTimeout: 120_000 });

const dir = mkdtempSync(join(tmpdir(), 'tess-render-'));

async function render(...args: string[]): Promise<{ status: number; stdout: string; stderr: string }> {
  let stdout = '',
    stderr = '';
  const status = await runTess(
    ['render', ...args],
    {
      stdout: (t) => {
        stdout += t;
      },
    },
    (t) => {
      stderr += t;
    },
  );
  return { status, stdout, stderr };
}

type Stats = Record<string, number | string>;

describe('tess render', () => {
  it('pre-tessellation: a PNG of the size asked, shaded surface on white, and the counts', async () => {
    const out = join(dir, 'pre.png');
    const r = await render('--model', 'teapot', '--strategy', 'pre', '--size', '32x24', '--out', out);
    expect(r.stderr).toBe('');
    expect(r.status).toBe(0);
    const stats = JSON.parse(r.stdout) as Stats;
    expect(stats.rays).toBe(32 * 24);
    expect(stats.hits).toBeGreaterThan(0.2 * 32 * 24);
    for (const key of ['boxTests', 'triangleTests', 'nodes', 'bytes', 'setupMs', 'bvhMs', 'traceMs', 'ms'])
      expect(stats[key]).toBeGreaterThan(0);
    expect(stats.newtonSteps).toBeUndefined();
    const png = PNG.sync.read(readFileSync(out));
    expect([png.width, png.height]).toEqual([32, 24]);
    let white = 0;
    for (let k = 0; k < png.data.length; k += 4)
      if (png.data[k] === 255 && png.data[k + 1] === 255 && png.data[k + 2] === 255) white++;
    // The default camera frames the model: it fills a good part of the picture and misses the corners.
    expect(32 * 24 - white).toBe(stats.hits);
    expect(png.data[0]).toBe(255);
  });

  it('direct reports Newton steps; lazy with a budget holds at most the budget and reports its evictions', async () => {
    const direct = JSON.parse(
      (await render('--model', 'teacup', '--strategy', 'direct', '--size', '24x18', '--out', join(dir, 'd.png')))
        .stdout,
    ) as Stats;
    expect(direct.newtonSteps).toBeGreaterThan(0);
    const r = await render(
      '--model',
      'teapot',
      '--strategy',
      'lazy',
      '--size',
      '32x24',
      '--budget',
      '200',
      '--out',
      join(dir, 'l.png'),
    );
    expect(r.status).toBe(0);
    const lazy = JSON.parse(r.stdout) as Stats;
    expect(lazy.budget).toBe(200);
    expect(lazy.nodes).toBeLessThanOrEqual(200);
    expect(lazy.bytes).toBeGreaterThan(0);
    expect(lazy.evictions).toBeGreaterThan(0);
    expect(lazy.budgetOverruns).toBe(0);
  });

  it('--repeat and --workers change the times, never the picture', async () => {
    const one = join(dir, 'one.png'),
      split = join(dir, 'split.png');
    const a = await render('--model', 'teapot', '--strategy', 'pre', '--size', '20x15', '--repeat', '3', '--out', one);
    const b = await render(
      '--model',
      'teapot',
      '--strategy',
      'pre',
      '--size',
      '20x15',
      '--workers',
      '2',
      '--out',
      split,
    );
    expect([a.status, b.status, a.stderr, b.stderr]).toEqual([0, 0, '', '']);
    expect(readFileSync(split).equals(readFileSync(one))).toBe(true);
    const sa = JSON.parse(a.stdout) as Stats,
      sb = JSON.parse(b.stdout) as Stats;
    expect([sa.repeat, sb.workers]).toEqual([3, 2]);
    expect(sb.rays).toBe(sa.rays);
    expect(sb.hits).toBe(sa.hits);
  });

  for (const [what, args] of [
    ['a zero size', ['--size', '0x10']],
    ['a size that is not WxH', ['--size', '64']],
    ['a size over the cap', ['--size', '4096x10']],
    ['a budget under 64', ['--strategy', 'lazy', '--budget', '63']],
    ['a budget without lazy', ['--budget', '500']],
    ['an unknown strategy', ['--strategy', 'fast']],
    ['a camera with its own height', ['--camera', 'eye=5,-5,3 target=0,0,1 fov=40 height=10']],
    ['a bad camera', ['--camera', 'eye=5,-5 target=0,0,1 fov=40']],
    ['no .png', ['--out', join(dir, 'x.jpg')]],
    ['a folder that does not exist', ['--out', join(dir, 'missing', 'x.png')]],
    ['a folder as the file', ['--out', dir]],
  ] as const) {
    it(`${what}: exit 2, one line, nothing written`, async () => {
      const flags = new Map<string, string>([
        ['--model', 'teapot'],
        ['--strategy', 'pre'],
        ['--size', '16x12'],
        ['--out', join(dir, `bad-${what.replace(/\W+/g, '-')}.png`)],
      ]);
      for (let k = 0; k < args.length; k += 2) flags.set(args[k]!, args[k + 1]!);
      const r = await render(...[...flags].flat());
      expect(r.status).toBe(2);
      expect(r.stdout).toBe('');
      expect(r.stderr.trim().split('\n')).toHaveLength(1);
      expect(r.stderr).toMatch(/^tess render: /);
      expect(existsSync(flags.get('--out')!) && !flags.get('--out')!.endsWith(dir)).toBe(false);
    });
  }
});
