/** The ray tracing figure's worker jobs, in Node: every row arrives once, the counts are the tracer's, the gap picture measures. */
import { describe, expect, it, vi } from 'vitest';
import { hitDisagreements, runRayJob } from '../../../../src/figures/raytrace/ray-jobs.ts';
import { createPixelHits } from '../../../../src/tess/raytrace/ray.ts';
import type { RayResponse, RowsResponse } from '../../../../src/figures/raytrace/ray-protocol.ts';
import { TEAPOT_RAY_VIEW } from '../../../../src/figures/raytrace/ray-protocol.ts';

vi.setConfig({ testTimeout: 120_000 });

const camera = { ...TEAPOT_RAY_VIEW, heightPx: 36 };

function run(request: Parameters<typeof runRayJob>[0]): RayResponse[] {
  const messages: RayResponse[] = [];
  runRayJob(request, (m) => messages.push(m));
  return messages;
}

describe('ray tracing jobs', () => {
  it('a trace delivers every row exactly once, in order, then done; the last counts cover all rays', () => {
    // Regression: the chunk size changed inside the loop and rows were skipped between chunks.
    for (const strategy of ['pretessellate', 'lazy', 'direct'] as const) {
      const messages = run({
        kind: 'trace',
        id: 7,
        strategy,
        width: 48,
        height: 36,
        tolerance: 0.02,
        nodeBudget: 0,
        rowStart: 0,
        rowStep: 1,
        camera,
      });
      const rows = messages.filter((m): m is RowsResponse => m.kind === 'rows');
      let next = 0;
      for (const r of rows) {
        expect(r.rowStart).toBe(next);
        expect(r.rowStep).toBe(1);
        expect(r.image.length).toBe((r.rowEnd - r.rowStart) * 48 * 4);
        next = r.rowEnd;
      }
      expect(next).toBe(36);
      expect(messages.at(-1)).toEqual({ kind: 'done', id: 7, final: true });
      const last = rows.at(-1)!.stats!;
      expect(last.strategy).toBe(strategy);
      expect(last.rays).toBe(48 * 36);
      expect(last.hits).toBeGreaterThan(0.25 * 48 * 36);
      // Lazy sends its tree, the others a per-ray work map.
      expect(rows.at(-1)!.frontier !== null).toBe(strategy === 'lazy');
      expect(rows.at(-1)!.side !== null).toBe(strategy !== 'lazy');
    }
  });

  it('a pool of workers, each tracing every third row, makes the picture and the counts of one worker', () => {
    for (const strategy of ['pretessellate', 'lazy', 'direct'] as const) {
      const request = {
        kind: 'trace' as const,
        strategy,
        width: 48,
        height: 36,
        tolerance: 0.02,
        nodeBudget: 0,
        camera,
      };
      const picture = (messages: RayResponse[]): Uint8Array => {
        const image = new Uint8Array(48 * 36 * 4);
        for (const r of messages.filter((m): m is RowsResponse => m.kind === 'rows')) {
          for (let y = r.rowStart, k = 0; y < r.rowEnd; y += r.rowStep, k++)
            image.set(r.image.subarray(k * 48 * 4, (k + 1) * 48 * 4), y * 48 * 4);
        }
        return image;
      };
      const one = run({ ...request, id: 1, rowStart: 0, rowStep: 1 });
      const shares = [0, 1, 2].map((k) => run({ ...request, id: 1, rowStart: k, rowStep: 3 }));
      const pooled = new Uint8Array(48 * 36 * 4);
      for (const share of shares) {
        const image = picture(share);
        // Each share covers only its own rows, every one of them.
        for (let y = 0; y < 36; y++) {
          const row = image.subarray(y * 48 * 4, (y + 1) * 48 * 4);
          expect(row.some((v) => v !== 0)).toBe(y % 3 === shares.indexOf(share));
          if (y % 3 === shares.indexOf(share)) pooled.set(row, y * 48 * 4);
        }
      }
      expect(Buffer.from(pooled).equals(Buffer.from(picture(one)))).toBe(true);
      const last = (messages: RayResponse[]) =>
        messages.filter((m): m is RowsResponse => m.kind === 'rows').at(-1)!.stats!;
      expect(shares.map((s) => last(s).rays).reduce((a, b) => a + b)).toBe(last(one).rays);
      expect(shares.map((s) => last(s).hits).reduce((a, b) => a + b)).toBe(last(one).hits);
      expect(shares.map((s) => last(s).rowsDone)).toEqual([12, 12, 12]);
    }
  });

  it('a comparison sends the three strategies and the gap picture; a finer coarse mesh has a smaller gap', () => {
    const gapOf = (coarseSegments: number) => {
      const messages = run({ kind: 'compare', id: 1, width: 48, height: 36, tolerance: 0.02, coarseSegments, camera });
      const panels = new Set(messages.filter((m): m is RowsResponse => m.kind === 'rows').map((m) => m.panel));
      expect([...panels].toSorted()).toEqual([0, 1, 2, 3]);
      return messages.find((m): m is RowsResponse => m.kind === 'rows' && m.panel === 3)!.error!;
    };
    const coarse = gapOf(2),
      fine = gapOf(12);
    // The tolerance-bound strategies agree with direct but for a few silhouette pixels of 48 × 36.
    expect(fine.preVsDirect).toBeLessThanOrEqual(10);
    expect(fine.lazyVsDirect).toBeLessThanOrEqual(10);
    // Rays through a gap (the pot's openings, a crack between lazy leaves) to a surface behind: rare.
    expect(fine.preBehindDirect).toBeLessThanOrEqual(5);
    expect(fine.lazyBehindDirect).toBeLessThanOrEqual(5);
    expect(coarse.maxGapPx).toBeGreaterThan(fine.maxGapPx);
    expect(coarse.coverageDifferences).toBeGreaterThan(fine.coverageDifferences);
    expect(fine.meanGapPx).toBeLessThan(0.2);
  });

  it('bad settings come back as a failure that states the rule, not a crash', () => {
    const messages = run({
      kind: 'trace',
      id: 3,
      strategy: 'lazy',
      width: 16,
      height: 12,
      tolerance: 0.01,
      nodeBudget: 10,
      rowStart: 0,
      rowStep: 1,
      camera,
    });
    expect(messages).toEqual([
      {
        kind: 'failed',
        id: 3,
        final: true,
        message: expect.stringMatching(/node budget must be a whole number from 64/),
      },
    ]);
  });
});

describe('hitDisagreements', () => {
  it('counts pixels one image hits and the other misses, and pixels both hit at distances further apart than the jump', () => {
    const a = createPixelHits(5, 1),
      b = createPixelHits(5, 1);
    a.distance.set([1, 2, 3, Infinity, Infinity]);
    b.distance.set([1.05, 2.5, Infinity, 4, Infinity]);
    expect(hitDisagreements(a, b, 0.1)).toEqual([2, 1]);
    expect(hitDisagreements(a, b, 0.01)).toEqual([2, 2]);
    expect(hitDisagreements(a, a, 0)).toEqual([0, 0]);
  });
});
