/**
 * The three ways of ray tracing curved surfaces side by side (lecture, "Ray Tracing Curved
 * Surfaces"), behind one constructor: pre-tessellation (ray-pretessellated.ts), lazy evaluation
 * (ray-lazy.ts) and direct intersection (ray-direct.ts). Each answers rays through the RayTracer
 * interface of ray.ts, with the same hit record and the same counters.
 */
import type { BezierPatch } from '../patches/bezier-patch.ts';
import { TessInputError } from '../core/errors.ts';
import { type RayStrategy, type RayTracer, RAY_STRATEGIES } from './ray.ts';
import { DirectTracer } from './ray-direct.ts';
import { LazyTracer } from './ray-lazy.ts';
import { PretessellatedTracer, type Pretessellation } from './ray-pretessellated.ts';

export interface RayTracerOptions {
  /** World-unit tolerance: of the pre-tessellation (certified), of lazy's leaves, of direct's Newton start. */
  tolerance: number;
  /** Pre-tessellation only: a uniform N × N grid per patch instead of the adaptive one at `tolerance`. */
  uniformSegments?: number;
  /** Lazy only: most live nodes (least recently used subtrees are evicted beyond it). */
  nodeBudget?: number;
}

export function createRayTracer(
  strategy: RayStrategy,
  patches: readonly BezierPatch[],
  options: RayTracerOptions,
): RayTracer {
  switch (strategy) {
    case 'pretessellate': {
      const tess: Pretessellation =
        options.uniformSegments === undefined
          ? { kind: 'adaptive', tolerance: options.tolerance }
          : { kind: 'uniform', segments: options.uniformSegments };
      return new PretessellatedTracer(patches, tess);
    }
    case 'lazy':
      return new LazyTracer(patches, {
        tolerance: options.tolerance,
        ...(options.nodeBudget === undefined ? {} : { nodeBudget: options.nodeBudget }),
      });
    case 'direct':
      return new DirectTracer(patches, { tolerance: options.tolerance });
    default:
      throw new TessInputError(
        `ray tracing strategy must be one of ${RAY_STRATEGIES.join(', ')}, got "${String(strategy)}"`,
      );
  }
}
