/**
 * How a figure moves to the next step's state instead of jumping, so the student sees what changed:
 * - glideToward: continuous numbers (control points, a distance) approach their targets
 *   exponentially, frame-rate independent, settling exactly on the target;
 * - createFrameGlide: an animated figure shown further along (a later trace event or construction
 *   step) runs through the whole frames in between; each frame is drawn from scratch, so a glide
 *   ends on exactly the picture a jump would give.
 */
export interface FrameGlide {
  /** Glides from `from` to `to`; returns false (nothing to do) when they are equal. */
  start(from: number, to: number): boolean;
  /** Advances; calls `show` with each new frame; true while gliding. */
  tick(dtMs: number, show: (frame: number) => void): boolean;
  stop(): void;
}

/** At most `durationMs` for any distance; short distances go at `framesPerSecond`. */
export function createFrameGlide(durationMs = 1500, framesPerSecond = 4): FrameGlide {
  let from = 0;
  let to = 0;
  let elapsed = 0;
  let duration = 0;
  let shown = 0;
  let active = false;
  return {
    start(a, b) {
      active = a !== b;
      from = a;
      to = b;
      shown = a;
      elapsed = 0;
      duration = Math.min(durationMs, (Math.abs(b - a) / framesPerSecond) * 1000);
      return active;
    },
    tick(dtMs, show) {
      if (!active) return false;
      elapsed += dtMs;
      const k = duration === 0 ? 1 : Math.min(1, elapsed / duration);
      const frame = Math.round(from + (to - from) * k);
      if (frame !== shown) {
        shown = frame;
        show(frame);
      }
      if (k >= 1) active = false;
      return active;
    },
    stop() {
      active = false;
    },
  };
}

/** Moves `current` toward `target` in place; returns true while it has not arrived. */
export function glideToward(
  current: number[],
  target: readonly number[],
  dtMs: number,
  // 80 ms: a unit move arrives (within 1e-3) in about 0.55 s, so a step settles within a second.
  timeConstantMs = 80,
  epsilon = 1e-3,
): boolean {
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
