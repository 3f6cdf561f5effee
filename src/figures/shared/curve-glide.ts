/**
 * When the next step of a lesson changes a curve figure's numbers (control points, a distance),
 * the figure glides to them instead of jumping, so the student sees what changed. Exponential
 * approach: frame-rate independent, and it settles exactly on the target.
 */

/** Moves `current` toward `target` in place; returns true while it has not arrived. */
export function glideToward(current: number[], target: readonly number[], dtMs: number, timeConstantMs = 110, epsilon = 1e-3): boolean {
  const k = 1 - Math.exp(-dtMs / timeConstantMs);
  let moving = false;
  for (let i = 0; i < current.length; i++) {
    const goal = target[i] ?? current[i]!;
    const next = current[i]! + (goal - current[i]!) * k;
    if (Math.abs(goal - next) < epsilon) {
      current[i] = goal;
    } else {
      current[i] = next;
      moving = true;
    }
  }
  return moving;
}
