/** Per-triangle errors that may hold Infinity: in pixels, at the camera's near plane. Pure. */

/**
 * The largest finite entry, and how many are not finite: in pixels, a triangle that reaches the
 * camera's near plane has no size on screen (worldToPixels gives Infinity), so it is counted apart.
 */
export function finiteMaximum(values: Float32Array): { maxError: number; nonFinite: number } {
  let maxError = 0;
  let nonFinite = 0;
  for (let k = 0; k < values.length; k++) {
    const v = values[k]!;
    if (!Number.isFinite(v)) nonFinite++;
    else if (v > maxError) maxError = v;
  }
  return { maxError, nonFinite };
}
