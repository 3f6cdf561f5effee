import { describe, expect, it } from 'vitest';
import * as fc from 'fast-check';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import { sampleHeight } from '../../../../src/tess/displacement/height-map.ts';
import { buildMinMaxMipmap, heightRangeOver } from '../../../../src/tess/displacement/minmax-mipmap.ts';
import {
  PROCEDURAL_HEIGHT_DESCRIPTIONS,
  PROCEDURAL_HEIGHT_NAMES,
  SPIKE_CENTER_S,
  SPIKE_CENTER_T,
  SPIKE_RADIUS,
  createProceduralField,
  embossedTextMap,
  parseHeightSourceSpec,
  proceduralHeightMap,
} from '../../../../src/tess/displacement/procedural-maps.ts';

const SEED = 77;
const unit = fc.double({ min: 0, max: 1, noNaN: true });
const arbRect = fc
  .record({
    s: unit,
    t: unit,
    ds: fc.oneof(fc.double({ min: 0, max: 0.01, noNaN: true }), unit),
    dt: fc.oneof(fc.double({ min: 0, max: 0.01, noNaN: true }), unit),
  })
  .map(({ s, t, ds, dt }) => ({ s0: s, s1: Math.min(1, s + ds), t0: t, t1: Math.min(1, t + dt) }));

/** Fields and rectangles aimed at the spike now and then, so its tiny support is actually hit. */
const arbSpikeRect = fc
  .record({
    a: fc.double({ min: -3, max: 3, noNaN: true }),
    b: fc.double({ min: -3, max: 3, noNaN: true }),
    w: fc.double({ min: 0, max: 3, noNaN: true }),
    h: fc.double({ min: 0, max: 3, noNaN: true }),
  })
  .map(({ a, b, w, h }) => {
    const s0 = SPIKE_CENTER_S + a * SPIKE_RADIUS,
      t0 = SPIKE_CENTER_T + b * SPIKE_RADIUS;
    return { s0, s1: s0 + w * SPIKE_RADIUS, t0, t1: t0 + h * SPIKE_RADIUS };
  });

describe('procedural fields', () => {
  it('has a description for every name, and each field is named after its entry', () => {
    for (const name of PROCEDURAL_HEIGHT_NAMES) {
      expect(PROCEDURAL_HEIGHT_DESCRIPTIONS[name].length).toBeGreaterThan(5);
      expect(createProceduralField(name).name).toBe(name);
    }
    expect(() => createProceduralField('bumpz')).toThrow(
      /unknown procedural height "bumpz"; choose one of spike, spikes, bumps/,
    );
  });

  for (const name of PROCEDURAL_HEIGHT_NAMES) {
    it(`${name}: heightRangeOver contains every sample of a dense grid over random rectangles, inside [0, 1]`, () => {
      const field = createProceduralField(name, { seed: 5 });
      const out = new Float64Array(2);
      const rects = name === 'spike' ? fc.oneof(arbRect, arbSpikeRect) : arbRect;
      fc.assert(
        fc.property(rects, (r) => {
          field.heightRangeOver(r.s0, r.s1, r.t0, r.t1, out);
          let lo = Infinity,
            hi = -Infinity;
          const n = 20;
          for (let b = 0; b <= n; b++) {
            for (let a = 0; a <= n; a++) {
              const h = field.heightAt(r.s0 + ((r.s1 - r.s0) * a) / n, r.t0 + ((r.t1 - r.t0) * b) / n);
              lo = Math.min(lo, h);
              hi = Math.max(hi, h);
            }
          }
          expect(out[0]).toBeGreaterThanOrEqual(0);
          expect(out[1]).toBeLessThanOrEqual(1 + 1e-12);
          expect(lo).toBeGreaterThanOrEqual(out[0]! - 1e-9);
          expect(hi).toBeLessThanOrEqual(out[1]! + 1e-9);
        }),
        { seed: SEED, numRuns: 150 },
      );
    });

    it(`${name}: the range shrinks to the point value as the rectangle shrinks (so a splitter driven by it terminates)`, () => {
      const field = createProceduralField(name, { seed: 5 });
      const out = new Float64Array(2);
      fc.assert(
        fc.property(
          fc.oneof(fc.tuple(unit, unit), fc.constant([SPIKE_CENTER_S + 1e-4, SPIKE_CENTER_T] as [number, number])),
          ([s, t]) => {
            const half = 1e-7;
            field.heightRangeOver(s - half, s + half, t - half, t + half, out);
            expect(out[1]! - out[0]!).toBeLessThan(1e-3);
            const h = field.heightAt(s, t);
            expect(h).toBeGreaterThanOrEqual(out[0]! - 1e-12);
            expect(h).toBeLessThanOrEqual(out[1]! + 1e-12);
          },
        ),
        { seed: SEED, numRuns: 100 },
      );
    });

    it(`${name}: the gradient agrees with central differences`, () => {
      const field = createProceduralField(name, { seed: 5 });
      const g = new Float64Array(3);
      const d = name === 'spike' ? 1e-8 : 1e-6;
      const points =
        name === 'spike'
          ? fc
              .record({
                a: fc.double({ min: -1.2, max: 1.2, noNaN: true }),
                b: fc.double({ min: -1.2, max: 1.2, noNaN: true }),
              })
              .map(({ a, b }) => [SPIKE_CENTER_S + a * SPIKE_RADIUS, SPIKE_CENTER_T + b * SPIKE_RADIUS] as const)
          : fc.tuple(
              fc.double({ min: 0.01, max: 0.99, noNaN: true }),
              fc.double({ min: 0.01, max: 0.99, noNaN: true }),
            );
      fc.assert(
        fc.property(points, ([s, t]) => {
          field.heightAndGradientAt(s, t, g);
          expect(g[0]).toBeCloseTo(field.heightAt(s, t), 12);
          if (name === 'text') {
            // bilinear: skip points near the kinks at texel centres
            const u = s * 256 - 0.5,
              v = t * 256 - 0.5;
            if (Math.abs(u - Math.round(u)) < 1e-3 || Math.abs(v - Math.round(v)) < 1e-3) return;
          }
          const fs = (field.heightAt(s + d, t) - field.heightAt(s - d, t)) / (2 * d);
          const ft = (field.heightAt(s, t + d) - field.heightAt(s, t - d)) / (2 * d);
          const scale = 1 + Math.hypot(g[1]!, g[2]!);
          expect(Math.abs(g[1]! - fs) / scale).toBeLessThan(1e-4);
          expect(Math.abs(g[2]! - ft) / scale).toBeLessThan(1e-4);
        }),
        { seed: SEED, numRuns: 150 },
      );
    });
  }

  it('noise is deterministic per seed and differs between seeds', () => {
    const a = proceduralHeightMap('noise', 32, 32, { seed: 3 });
    const b = proceduralHeightMap('noise', 32, 32, { seed: 3 });
    const c = proceduralHeightMap('noise', 32, 32, { seed: 4 });
    expect(a.data).toEqual(b.data);
    expect(a.data).not.toEqual(c.data);
    // it actually varies (not a constant): spread over most of [0, 1]
    expect(Math.max(...a.data) - Math.min(...a.data)).toBeGreaterThan(0.4);
    expect(() => createProceduralField('noise', { seed: 1.5 })).toThrow(/seed must be a whole number/);
  });
});

describe('the spike: a midpoint test misses it, the min/max mipmap does not (the lecture, in core form)', () => {
  it('is zero at every point of the dyadic grid of spacing 1/64 (all midpoint tests down to depth 5), in field and map', () => {
    const field = createProceduralField('spike');
    const map = proceduralHeightMap('spike', 256);
    let maxField = 0,
      maxMap = 0;
    for (let b = 0; b <= 64; b++) {
      for (let a = 0; a <= 64; a++) {
        maxField = Math.max(maxField, field.heightAt(a / 64, b / 64));
        maxMap = Math.max(maxMap, sampleHeight(map, a / 64, b / 64));
      }
    }
    expect(maxField).toBe(0);
    expect(maxMap).toBe(0);
    expect(field.heightAt(SPIKE_CENTER_S, SPIKE_CENTER_T)).toBe(1);
    expect(sampleHeight(map, SPIKE_CENTER_S, SPIKE_CENTER_T)).toBe(1);
  });

  it('heightRangeOver reports the peak for every dyadic cell containing it, down to cells far below one texel', () => {
    const mip = buildMinMaxMipmap(proceduralHeightMap('spike', 256));
    const field = createProceduralField('spike');
    const out = new Float64Array(2);
    for (let depth = 0; depth <= 14; depth++) {
      const n = 2 ** depth;
      const i = Math.floor(SPIKE_CENTER_S * n),
        j = Math.floor(SPIKE_CENTER_T * n);
      heightRangeOver(mip, i / n, (i + 1) / n, j / n, (j + 1) / n, out);
      expect(out[1]).toBe(1);
      field.heightRangeOver(i / n, (i + 1) / n, j / n, (j + 1) / n, out);
      expect(out[1]).toBe(1);
      // and a neighbouring cell three cells over (at depths where that is clear of the spike) is flat
      if (depth >= 3 && depth <= 8) {
        heightRangeOver(mip, (i + 3) / n, (i + 4) / n, j / n, (j + 1) / n, out);
        expect([...out]).toEqual([0, 0]);
      }
    }
  });

  it('spikes: all seven are missed by the 1/64 grid too, and each is found by the range of its texel', () => {
    const field = createProceduralField('spikes');
    const map = proceduralHeightMap('spikes', 256);
    let missed = 0;
    for (let b = 0; b <= 64; b++)
      for (let a = 0; a <= 64; a++)
        missed = Math.max(missed, field.heightAt(a / 64, b / 64), sampleHeight(map, a / 64, b / 64));
    expect(missed).toBe(0);
    const mip = buildMinMaxMipmap(map);
    const out = new Float64Array(2);
    const peaks: number[] = [];
    map.data.forEach((v, k) => {
      if (v === 0) return;
      peaks.push(v);
      const i = k % 256,
        j = Math.floor(k / 256);
      expect(sampleHeight(map, (i + 0.5) / 256, (j + 0.5) / 256)).toBe(v);
      expect(field.heightAt((i + 0.5) / 256, (j + 0.5) / 256)).toBeCloseTo(v, 6);
      heightRangeOver(mip, i / 256, (i + 1) / 256, j / 256, (j + 1) / 256, out);
      expect(out[1]).toBe(v);
    });
    expect(peaks.length).toBe(7);
  });

  it('the raster puts the whole peak in one texel at any size', () => {
    for (const size of [16, 64, 100, 256]) {
      const map = proceduralHeightMap('spike', size);
      expect(map.data.filter((v) => v > 0)).toEqual(Float32Array.from([1]));
      expect(sampleHeight(map, SPIKE_CENTER_S, SPIKE_CENTER_T)).toBeGreaterThan(0);
    }
  });
});

describe('embossed text', () => {
  it('has full-height letters, bevelled edges and an empty border; rejects letters the font lacks', () => {
    const map = embossedTextMap('TESS', 128);
    const values = [...map.data];
    expect(Math.max(...values)).toBeCloseTo(1, 5);
    expect(values.some((v) => v > 0.2 && v < 0.8)).toBe(true);
    expect(map.data[0]).toBe(0);
    expect(map.data[128 * 128 - 1]).toBe(0);
    // Upright: row 0 is t = 0 (the bottom), so the T's bar is the inked row with the largest t.
    const t = embossedTextMap('T', 64);
    const ink = (row: number) => t.data.slice(row * 64, row * 64 + 64).reduce((a, b) => a + b, 0);
    const rows = Array.from({ length: 64 }, (_, r) => r).filter((r) => ink(r) > 0);
    const busiest = rows.reduce((a, b) => (ink(b) > ink(a) ? b : a));
    expect(busiest).toBeGreaterThan(40);
    expect(rows[rows.length - 1]! - busiest).toBeLessThan(8);
    expect(() => embossedTextMap('TESZ', 64)).toThrow(/only the letters .*got "Z"/);
  });
});

describe('parseHeightSourceSpec', () => {
  it('parses procedural names, a noise seed, and treats the rest as a file path', () => {
    expect(parseHeightSourceSpec('procedural:spike')).toEqual({ kind: 'procedural', name: 'spike', seed: 1 });
    expect(parseHeightSourceSpec('procedural:noise:42')).toEqual({ kind: 'procedural', name: 'noise', seed: 42 });
    expect(parseHeightSourceSpec('maps/hill.png')).toEqual({ kind: 'file', path: 'maps/hill.png' });
    expect(() => parseHeightSourceSpec('procedural:spiky')).toThrow(
      /choose one of spike, spikes, bumps, ridges, noise, text, waves/,
    );
    expect(() => parseHeightSourceSpec('procedural:noise:x')).toThrow(/seed must be a whole number, got "x"/);
    expect(() => parseHeightSourceSpec('procedural:spike:3')).toThrow(/too many parts/);
    expect(() => parseHeightSourceSpec('  ')).toThrow(TessInputError);
  });
});
