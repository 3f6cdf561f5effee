import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { meshToObj } from '../../../src/tess/core/mesh-obj.ts';
import { runTess } from '../../../src/cli/tess.ts';
import { problems, runCli, spawnCli } from './cli-runner.ts';
import { getModel } from '../../../src/tess/patches/models/index.ts';
import { tessellateUniform } from '../../../src/tess/surfaces/uniform-tessellate.ts';

const dir = mkdtempSync(join(tmpdir(), 'tess-surface-'));

interface Stats {
  triangles: number;
  vertices: number;
  maxError: number;
  meanError: number;
  ms: number;
}

/** A small OBJ reader: counts, groups, and checks every face corner refers to existing v/vt/vn. */
function parseObj(text: string): { v: number; vt: number; vn: number; f: number; groups: string[]; st: number[][] } {
  let v = 0,
    vt = 0,
    vn = 0,
    f = 0;
  const groups: string[] = [];
  const st: number[][] = [];
  const corners: number[][] = [];
  for (const line of text.split('\n')) {
    const [tag, ...rest] = line.trim().split(/\s+/);
    if (tag === 'v') v++;
    else if (tag === 'vt') {
      vt++;
      st.push(rest.map(Number));
    } else if (tag === 'vn') vn++;
    else if (tag === 'g') groups.push(rest.join(' '));
    else if (tag === 'f') {
      f++;
      expect(rest.length).toBe(3);
      for (const c of rest) corners.push(c.split('/').map(Number));
    }
  }
  for (const [a, b, c] of corners) {
    expect(a! >= 1 && a! <= v && b! >= 1 && b! <= vt && c! >= 1 && c! <= vn).toBe(true);
  }
  return { v, vt, vn, f, groups, st };
}

describe('npm run tess -- surface', () => {
  it('adaptive teapot: the OBJ parses, has 32 patch groups, and its counts match the printed stats', async () => {
    const out = join(dir, 'teapot.obj');
    const r = await runCli('surface', '--model', 'teapot', '--mode', 'adaptive', '--tolerance', '0.02', '--out', out);
    expect(problems(r.stderr)).toEqual([]);
    expect(r.status).toBe(0);
    const stats = JSON.parse(r.stdout) as Stats;
    const obj = parseObj(readFileSync(out, 'utf8'));
    expect(obj.v).toBe(stats.vertices);
    expect(obj.vt).toBe(stats.vertices);
    expect(obj.vn).toBe(stats.vertices);
    expect(obj.f).toBe(stats.triangles);
    expect(obj.groups).toEqual(Array.from({ length: 32 }, (_, k) => `patch-${k}`));
    expect(obj.st.every(([s, t]) => s! >= 0 && s! <= 1 && t! >= 0 && t! <= 1)).toBe(true);
    expect(stats.maxError).toBeLessThanOrEqual(0.02 * 1.05);
    expect(stats.ms).toBeGreaterThan(0);
  }, 30_000);

  it('uniform and mixed modes, a .bpt file and --repeat', async () => {
    const bpt = join(dir, 'one.bpt');
    writeFileSync(bpt, '1\n1 1\n0 0 0\n1 0 0\n0 1 0\n1 1 1\n');
    const u = await runCli('surface', '--model', bpt, '--mode', 'uniform', '--segments', '4', '--repeat', '3');
    expect(u.status).toBe(0);
    expect(JSON.parse(u.stdout)).toMatchObject({ triangles: 32, vertices: 25 });
    const m = await runCli(
      'surface',
      '--model',
      'teacup',
      '--mode',
      'mixed',
      '--subpatch-pixels',
      '40',
      '--dice',
      '4',
      '--camera',
      'eye=0,4,8 target=0,1,0 fov=45 height=480',
    );
    expect(problems(m.stderr)).toEqual([]);
    const ms = JSON.parse(m.stdout) as Stats & { subpatches: number };
    expect(ms.triangles).toBeGreaterThan(0);
    expect(ms.subpatches).toBeGreaterThanOrEqual(26);
  }, 30_000);

  it('bad input exits 2 with one line', async () => {
    for (const args of [
      ['surface', '--model', 'teapot', '--mode', 'adaptive', '--tolerance', '0'],
      ['surface', '--model', 'kettle.txt', '--mode', 'uniform'],
      ['surface', '--model', 'teapot', '--mode', 'sideways'],
      ['surface', '--model', 'teapot', '--mode', 'uniform', '--segments', '0'],
      ['surface', '--model', 'teapot', '--mode', 'mixed', '--subpatch-pixels', '10'],
      ['surface', '--model', 'teapot', '--mode', 'adaptive', '--tolerance', '0.1', '--rules', 'curvature'],
    ]) {
      const r = await runCli(...args);
      expect(r.status, args.join(' ')).toBe(2);
      expect(r.stderr.trim().split('\n').length).toBe(1);
      expect(r.stdout).toBe('');
    }
  }, 60_000);

  it('a file with an error reports its line number (the real process)', () => {
    const bad = join(dir, 'bad.bpt');
    writeFileSync(bad, '1\n1 1\n0 0 0\n1 0\n0 1 0\n1 1 1\n');
    const r = spawnCli('surface', '--model', bad, '--mode', 'uniform');
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/line 4: expected 3 numbers x y z, got 2/);
  }, 30_000);
});

describe('surface command in process', () => {
  it('--no-stitch and stitching differ (in-process runTess)', async () => {
    const outputs: string[] = [];
    const io = { stdout: (t: string) => outputs.push(t) };
    expect(
      await runTess(
        ['surface', '--model', 'teapot', '--mode', 'adaptive', '--tolerance', '0.05', '--no-stitch'],
        io,
        () => {},
      ),
    ).toBe(0);
    expect(
      await runTess(['surface', '--model', 'teapot', '--mode', 'adaptive', '--tolerance', '0.05'], io, () => {}),
    ).toBe(0);
    const [a, b] = outputs.map((t) => JSON.parse(t) as Stats);
    expect(a!.triangles).toBeLessThan(b!.triangles);
  });

  it('meshToObj writes groups in patch order with 1-based v/vt/vn corners', async () => {
    const mesh = tessellateUniform(getModel('teapot').patches.slice(0, 2), 1);
    const obj = meshToObj(mesh, 2);
    expect(obj).toContain('g patch-0\nf 1/1/1 2/2/2 4/4/4\nf 1/1/1 4/4/4 3/3/3\ng patch-1\n');
    expect(obj).toContain('v 1.4 0 2.4\n');
  });
});
