/**
 * Surface tessellation benchmark (printed side by side, never asserted: machines are noisy).
 *
 * 1. Uniform dicing of the teapot at 32 and 64 segments per patch, side by side (pairs.ts) with
 *    the tight-loop limit (uniform-reference.ts, bit-identical output; target ≥ 0.8×) and with
 *    three.js TeapotGeometry (vertices per second); then mixed against uniform at a similar
 *    triangle count (triangles per second; target ≥ 0.5×).
 * 2. Adaptive against uniform at equal measured maximum error on the teapot (1e-2, 1e-3, 1e-4 of
 *    the bounding-box diagonal): the triangles each needs so that the measured maximum error is
 *    within the target (target: adaptive ≤ half of uniform). Uniform's segment count is the
 *    smallest that meets the target; adaptive's tolerance is the largest (to 2%) that meets it
 *    (the target itself for the certified rule).
 * 3. Interactive figures: one dragged patch adaptively, and the whole teapot in pixel mode at 1 px
 *    and 1280×720, in milliseconds.
 */
import { TeapotGeometry } from 'three/addons/geometries/TeapotGeometry.js';
import { tessellateAdaptive } from '../../src/tess/surfaces/adaptive-tessellate.ts';
import type { BezierPatch } from '../../src/tess/patches/bezier-patch.ts';
import { makeCamera } from '../../src/tess/core/camera.ts';
import type { Mesh } from '../../src/tess/core/mesh.ts';
import { DEFAULT_DICE, tessellateMixed } from '../../src/tess/surfaces/mixed-tessellate.ts';
import { getModel } from '../../src/tess/patches/models/index.ts';
import type { SubdivisionRule } from '../../src/tess/core/subdivision-rules.ts';
import { measureSurfaceError } from '../../src/tess/surfaces/surface-error.ts';
import { tessellateUniform } from '../../src/tess/surfaces/uniform-tessellate.ts';
import { formatRatio, pad, timePair } from './pairs.ts';
import { uniformReference } from './uniform-reference.ts';

/**
 * Median CPU time (user + system, ms) of fn over repeated runs, after a warm-up so the JIT has
 * compiled the hot loops. CPU time rather than wall time: this machine is shared, and wall time
 * under load measures the neighbours.
 */
export function timeMedian(fn: () => void, minRuns = 7, minMs = 300, warmUps = 5): number {
  // At least warmUps runs and 150 ms of them (none at all for warmUps = 0: runs too big to repeat).
  const warmUntil = performance.now() + (warmUps > 0 ? 150 : 0);
  for (let k = 0; k < warmUps || performance.now() < warmUntil; k++) fn();
  const times: number[] = [];
  const start = performance.now();
  while (times.length < minRuns || performance.now() - start < minMs) {
    const c = process.cpuUsage();
    fn();
    const d = process.cpuUsage(c);
    times.push((d.user + d.system) / 1000);
    if (times.length >= 200) break;
  }
  const sorted = times.toSorted((a, b) => a - b);
  return sorted[sorted.length >> 1]!;
}

function bboxDiagonal(patches: readonly BezierPatch[]): number {
  const lo = [Infinity, Infinity, Infinity],
    hi = [-Infinity, -Infinity, -Infinity];
  for (const p of patches) {
    for (let k = 0; k < p.points.length; k++) {
      lo[k % 3] = Math.min(lo[k % 3]!, p.points[k]!);
      hi[k % 3] = Math.max(hi[k % 3]!, p.points[k]!);
    }
  }
  return Math.hypot(hi[0]! - lo[0]!, hi[1]! - lo[1]!, hi[2]! - lo[2]!);
}

function triangles(mesh: Mesh): number {
  return mesh.indices.length / 3;
}

/** Rows of side-by-side pairs (pairs.ts): per-round ratios, median and spread. */
function uniformPairs(teapot: readonly BezierPatch[]): void {
  console.log(
    '\nUniform dicing of the teapot, side by side (ratio = their time / ours per round, per vertex; median, IQR, range)',
  );
  for (const n of [32, 64]) {
    const ours = tessellateUniform(teapot, n);
    const limit = uniformReference(teapot, n);
    let same = ours.indices.length === limit.indices.length;
    for (const key of ['positions', 'normals', 'params', 'patchIds', 'indices'] as const) {
      const x = ours[key],
        y = limit[key];
      for (let k = 0; k < x.length && same; k++) same = Object.is(x[k], y[k]);
    }
    const vsLimit = timePair(
      () => tessellateUniform(teapot, n),
      () => uniformReference(teapot, n),
      { rounds: 9 },
    );
    console.log(
      `  ${pad(n, 3)} segments vs the tight-loop limit:  ours ${vsLimit.subjectMs.toFixed(2)} ms, limit ${vsLimit.referenceMs.toFixed(2)} ms: ${formatRatio(vsLimit)}  (target ≥ 0.8; bit-identical: ${same ? 'yes' : 'NO'})`,
    );
    const ourVertices = ours.positions.length / 3;
    const probe = new TeapotGeometry(1, n);
    const threeVertices = probe.getAttribute('position').count;
    probe.dispose();
    const vsThree = timePair(
      () => tessellateUniform(teapot, n),
      () => new TeapotGeometry(1, n).dispose(),
      { rounds: 5 },
    );
    console.log(
      `  ${pad(n, 3)} segments vs three.js TeapotGeometry: ours ${vsThree.subjectMs.toFixed(2)} ms, three ${vsThree.referenceMs.toFixed(2)} ms: ${formatRatio(vsThree, ourVertices / threeVertices)} the vertices per second`,
    );
  }
}

/** Mixed (REYES) dicing against uniform at a similar triangle count, in triangles per second. */
function mixedVersusUniform(teapot: readonly BezierPatch[]): void {
  const camera = makeCamera({ eye: [6, -6, 4], target: [0, 0, 1.5], up: [0, 0, 1], fovYDeg: 45, heightPx: 720 });
  const mixed = () => tessellateMixed(teapot, { camera, subpatchPixels: 20, dice: DEFAULT_DICE }).mesh;
  const mixedTriangles = triangles(mixed());
  const n = Math.max(1, Math.round(Math.sqrt(mixedTriangles / (2 * teapot.length))));
  const uniformTriangles = triangles(tessellateUniform(teapot, n));
  // A call takes tens of ms: samples of several calls, and enough rounds for a spread.
  const pair = timePair(mixed, () => tessellateUniform(teapot, n), { rounds: 11, minSampleMs: 150 });
  const rate = (tris: number, ms: number): string => `${(tris / ms / 1000).toFixed(1)} M tri/s`;
  console.log(
    `\nMixed (20 px subpatches, dice ${DEFAULT_DICE}, 1280×720) vs uniform ${n}×${n}: ${mixedTriangles} vs ${uniformTriangles} triangles`,
  );
  console.log(
    `  mixed ${pair.subjectMs.toFixed(1)} ms (${rate(mixedTriangles, pair.subjectMs)}), uniform ${pair.referenceMs.toFixed(1)} ms (${rate(uniformTriangles, pair.referenceMs)}): mixed makes ${formatRatio(pair, mixedTriangles / uniformTriangles)} uniform's triangles per second  (target ≥ 0.5)`,
  );
}

function maxErrorOf(patches: readonly BezierPatch[], mesh: Mesh): number {
  return measureSurfaceError(patches, mesh, { samplesPerEdge: 4 }).maxError;
}

/** Smallest uniform segment count whose measured max error is ≤ target (binary search). */
function uniformForError(patches: readonly BezierPatch[], target: number): { n: number; mesh: Mesh; error: number } {
  let lo = 1,
    hi = 2;
  while (maxErrorOf(patches, tessellateUniform(patches, hi)) > target && hi < 1024) {
    lo = hi;
    hi = Math.min(1024, hi * 2);
  }
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (maxErrorOf(patches, tessellateUniform(patches, mid)) > target) lo = mid;
    else hi = mid;
  }
  const mesh = tessellateUniform(patches, hi);
  return { n: hi, mesh, error: maxErrorOf(patches, mesh) };
}

function adaptiveForError(
  patches: readonly BezierPatch[],
  target: number,
  rules: readonly SubdivisionRule[],
  centreOnly: 'both' | 'larger-edge' = 'both',
): { tolerance: number; mesh: Mesh; error: number } {
  const run = (tolerance: number): { tolerance: number; mesh: Mesh; error: number } => {
    const mesh = tessellateAdaptive(patches, { tolerance, rules, centreOnly }).mesh;
    return { tolerance, mesh, error: maxErrorOf(patches, mesh) };
  };
  // The largest tolerance that meets the target, to within 2%: step down by 0.9, then bisect
  // between the last failing and the first passing tolerance (as uniform gets its smallest n).
  let pass = run(target);
  if (pass.error <= target) return pass;
  let fail = target;
  for (let k = 0; pass.error > target; k++) {
    if (k === 40) throw new Error('no tolerance met the target');
    fail = pass.tolerance;
    pass = run(pass.tolerance * 0.9);
  }
  while (fail / pass.tolerance > 1.02) {
    const mid = run(Math.sqrt(fail * pass.tolerance));
    if (mid.error <= target) pass = mid;
    else fail = mid.tolerance;
  }
  return pass;
}

function adaptiveVersusUniform(teapot: readonly BezierPatch[]): void {
  const diagonal = bboxDiagonal(teapot);
  console.log(`\nAdaptive vs uniform at equal measured max error on the teapot (bbox diagonal ${diagonal.toFixed(3)})`);
  console.log(
    '  (midpoint: the lecture\'s rule and table; larger-edge: centreOnly "larger-edge", one split when only the centre fails)',
  );
  console.log(
    `${pad('target', 10)} ${pad('uniform n', 10)} ${pad('uniform tris', 13)} ${pad('bound tris', 11)} ${pad('ratio', 6)} ${pad('midpoint tris', 14)} ${pad('ratio', 6)} ${pad('larger-edge tris', 17)} ${pad('ratio', 6)}`,
  );
  for (const relative of [1e-2, 1e-3, 1e-4]) {
    const target = relative * diagonal;
    const u = uniformForError(teapot, target);
    const b = adaptiveForError(teapot, target, ['bound']);
    const m = adaptiveForError(teapot, target, ['midpoint']);
    const e = adaptiveForError(teapot, target, ['midpoint'], 'larger-edge');
    const ut = triangles(u.mesh);
    const cell = (mesh: Mesh, width: number): string =>
      `${pad(triangles(mesh), width)} ${pad((triangles(mesh) / ut).toFixed(2), 6)}`;
    console.log(
      `${pad(target.toExponential(2), 10)} ${pad(u.n, 10)} ${pad(ut, 13)} ${cell(b.mesh, 11)} ${cell(m.mesh, 14)} ${cell(e.mesh, 17)}`,
    );
  }
}

function interactive(teapot: readonly BezierPatch[]): void {
  console.log('\nInteractive figures (median CPU ms)');
  const patch = [teapot[0]!];
  const single = timeMedian(() => tessellateAdaptive(patch, { tolerance: 0.005 }));
  console.log(`  one teapot patch, adaptive at 0.005:          ${single.toFixed(3)} ms  (target ≤ 1 ms)`);
  const camera = makeCamera({ eye: [6, -6, 4], target: [0, 0, 1.5], up: [0, 0, 1], fovYDeg: 45, heightPx: 720 });
  let tris = 0;
  const pixel = timeMedian(
    () => {
      tris = triangles(tessellateAdaptive(teapot, { pixelTolerance: 1, camera }).mesh);
    },
    3,
    200,
  );
  console.log(
    `  whole teapot, adaptive at 1 px, 1280×720:     ${pixel.toFixed(1)} ms, ${tris} triangles  (target ≤ 16 ms)`,
  );
  const mixed = timeMedian(
    () => {
      tris = triangles(tessellateMixed(teapot, { camera, subpatchPixels: 10, dice: 4 }).mesh);
    },
    3,
    200,
  );
  console.log(`  whole teapot, mixed 10 px subpatches, dice 4: ${mixed.toFixed(1)} ms, ${tris} triangles`);
}

export default async function runSurfaceBenchmarks(): Promise<void> {
  const teapot = getModel('teapot').patches;
  uniformPairs(teapot);
  mixedVersusUniform(teapot);
  adaptiveVersusUniform(teapot);
  interactive(teapot);
}
