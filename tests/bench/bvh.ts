/**
 * The pre-tessellation BVH against three-mesh-bvh (printed, never asserted), on the same
 * triangles: the teapot's certified mesh at tolerance 0.01.
 *
 * 1. Build: our buildBvh against `new MeshBVH(geometry)` (its defaults; the geometry gets a fresh
 *    copy of the index each time, since MeshBVH reorders it).
 * 2. Trace: the primary rays of a 128 × 96 image through the lesson's view, nearest hit, both
 *    sides: our PretessellatedTracer.intersect against MeshBVH.raycastFirst(ray, DoubleSide), in
 *    rays per second; and how many pixels the two disagree on (hit or miss).
 */
import { BufferAttribute, BufferGeometry, DoubleSide, Ray, Vector3 } from 'three';
import { MeshBVH } from 'three-mesh-bvh';
import { makeCamera } from '../../src/tess/core/camera.ts';
import { getModel } from '../../src/tess/patches/models/index.ts';
import { cameraRay, createRay, createRayHit } from '../../src/tess/raytrace/ray.ts';
import { PretessellatedTracer } from '../../src/tess/raytrace/ray-pretessellated.ts';
import { buildBvh } from '../../src/tess/raytrace/ray-bvh.ts';
import { TEAPOT_RAY_VIEW } from '../../src/figures/raytrace/ray-protocol.ts';
import { formatRatio, timePair } from './pairs.ts';

const TOLERANCE = 0.01;
const WIDTH = 128,
  HEIGHT = 96;

export default async function benchBvh(): Promise<void> {
  const tracer = new PretessellatedTracer(getModel('teapot').patches, { kind: 'adaptive', tolerance: TOLERANCE });
  const { mesh } = tracer;
  const triangles = mesh.indices.length / 3;
  const geometryWithFreshIndex = (): BufferGeometry => {
    const g = new BufferGeometry();
    g.setAttribute('position', new BufferAttribute(mesh.positions, 3));
    g.setIndex(new BufferAttribute(mesh.indices.slice(), 1));
    return g;
  };
  console.log(
    `\nBVH of the teapot's certified mesh (tolerance ${TOLERANCE}, ${triangles} triangles) vs three-mesh-bvh; ratio = its time / ours, per round`,
  );

  const build = timePair(
    () => buildBvh(mesh),
    () => new MeshBVH(geometryWithFreshIndex()),
    // A build takes a few ms: longer samples and more rounds, or the neighbours' load decides the median.
    { rounds: 15, minSampleMs: 100 },
  );
  console.log(
    `  build: ours ${build.subjectMs.toFixed(2)} ms, MeshBVH ${build.referenceMs.toFixed(2)} ms: ${formatRatio(build)}  (target ≥ 1)`,
  );

  // The same rays for both.
  const camera = makeCamera({ ...TEAPOT_RAY_VIEW, heightPx: HEIGHT });
  const rays = new Float64Array(WIDTH * HEIGHT * 6);
  const ray = createRay();
  for (let k = 0; k < WIDTH * HEIGHT; k++) {
    cameraRay(camera, WIDTH, HEIGHT, k % WIDTH, Math.floor(k / WIDTH), ray);
    rays.set([ray.ox, ray.oy, ray.oz, ray.dx, ray.dy, ray.dz], k * 6);
  }
  const theirs = new MeshBVH(geometryWithFreshIndex());
  const threeRay = new Ray(new Vector3(), new Vector3());
  const hit = createRayHit();
  const ourHits = new Uint8Array(WIDTH * HEIGHT),
    theirHits = new Uint8Array(WIDTH * HEIGHT);
  const traceOurs = (): void => {
    for (let k = 0; k < WIDTH * HEIGHT; k++) {
      const o = k * 6;
      ray.ox = rays[o]!;
      ray.oy = rays[o + 1]!;
      ray.oz = rays[o + 2]!;
      ray.dx = rays[o + 3]!;
      ray.dy = rays[o + 4]!;
      ray.dz = rays[o + 5]!;
      ray.ix = 1 / ray.dx;
      ray.iy = 1 / ray.dy;
      ray.iz = 1 / ray.dz;
      ourHits[k] = tracer.intersect(ray, hit) ? 1 : 0;
    }
  };
  const traceTheirs = (): void => {
    for (let k = 0; k < WIDTH * HEIGHT; k++) {
      const o = k * 6;
      threeRay.origin.set(rays[o]!, rays[o + 1]!, rays[o + 2]!);
      threeRay.direction.set(rays[o + 3]!, rays[o + 4]!, rays[o + 5]!);
      theirHits[k] = theirs.raycastFirst(threeRay, DoubleSide) ? 1 : 0;
    }
  };
  const trace = timePair(traceOurs, traceTheirs);
  let disagree = 0;
  for (let k = 0; k < WIDTH * HEIGHT; k++) if (ourHits[k] !== theirHits[k]) disagree++;
  const raysPerSecond = (ms: number): string => `${((WIDTH * HEIGHT) / ms / 1000).toFixed(2)} M rays/s`;
  console.log(
    `  trace ${WIDTH}×${HEIGHT}: ours ${raysPerSecond(trace.subjectMs)}, raycastFirst ${raysPerSecond(trace.referenceMs)}: ` +
      `${formatRatio(trace)}  (target ≥ 1.3); pixels that disagree on hit or miss: ${disagree}`,
  );
}
