/**
 * When the next step of a lesson shows the same animated figure further along (a later trace event
 * or construction step), the figure runs through the frames in between instead of jumping, so the
 * student sees how it got there. Frames are whole numbers and each one is drawn from scratch, so a
 * glide ends on exactly the picture a jump would give.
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
