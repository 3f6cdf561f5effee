/**
 * Playback controls over a recorded trace: step back, play / pause, step forward, a scrubber and
 * a speed. The player only moves an index; the figure draws whatever state that index means, so
 * stepping forward then back lands on exactly the same picture.
 *
 * With prefers-reduced-motion, Play jumps straight to the last event instead of animating.
 *
 * Playback is shared with the other window of a presenter pair (ctx.shareView): the window
 * that pressed Play drives, and its events arrive through the link's parameters; the other one
 * only shows that it plays (its own clock would race the driver's), and its Pause stops both.
 */
import type { FigureContext } from '../figure.ts';
import { addRange } from './controls.ts';

export interface TracePlayerOptions {
  count: number;
  index: number;
  /** Events per second. */
  speed: number;
  /** The speed slider's range: the figure's `speed` parameter (rangeOf), where it has one. */
  speedRange?: { min: number; max: number; step: number };
  /** The index changed (by a button, the scrubber or playback). */
  onIndex(index: number): void;
  onSpeed(speed: number): void;
}

export interface TracePlayer {
  /** A new trace (the curve or tolerance changed); keeps the index where it can. */
  setCount(count: number): void;
  /** Moves to `index` (clamped) without calling onIndex. */
  setIndex(index: number): void;
  setSpeed(speed: number): void;
  play(): void;
  pause(): void;
  readonly playing: boolean;
  /** The second row of the player (speed), where a figure may add its own settings. */
  readonly settingsRow: HTMLElement;
  /** Advances playback; true while playing. */
  tick(dtMs: number): boolean;
}

function button(
  parent: HTMLElement,
  text: string,
  name: string,
  onClick: () => void,
  signal: AbortSignal,
): HTMLButtonElement {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = text;
  b.setAttribute('aria-label', name);
  b.addEventListener('click', onClick, { signal });
  parent.append(b);
  return b;
}

export function createTracePlayer(ctx: FigureContext, options: TracePlayerOptions): TracePlayer {
  let count = Math.max(1, options.count);
  let index = clampIndex(options.index);
  let speed = options.speed;
  let playing = false;
  /** The other window is playing this replay; its events arrive through update(). */
  let playingElsewhere = false;
  let elapsed = 0;

  const row = document.createElement('div');
  row.className = 'trace-player';
  const settingsRow = document.createElement('div');
  settingsRow.className = 'trace-player-settings';
  ctx.controls.append(row, settingsRow);
  const back = button(row, '◀ Back', 'Step back', () => go(index - 1), ctx.signal);
  const playButton = button(
    row,
    '▶ Play',
    'Play',
    () => {
      if (playingElsewhere) {
        playingElsewhere = false;
        sync();
        shared.changed();
      } else if (playing) player.pause();
      else player.play();
    },
    ctx.signal,
  );
  const forward = button(row, 'Step ▶', 'Step forward', () => go(index + 1), ctx.signal);
  const scrub = addRange(
    row,
    'Event',
    { min: 0, max: count - 1, step: 1 },
    index,
    (value) => {
      player.pause();
      go(value);
    },
    ctx.signal,
  );
  scrub.input.dataset.ownsKeys = '';
  const speedRange = addRange(
    settingsRow,
    'Speed',
    options.speedRange ?? { min: 0.5, max: 12, step: 0.5 },
    speed,
    (value) => {
      speed = value;
      speedRange.output.textContent = `${value}/s`;
      options.onSpeed(value);
    },
    ctx.signal,
  );
  speedRange.output.textContent = `${speed}/s`;

  function clampIndex(i: number): number {
    return Math.min(count - 1, Math.max(0, Math.round(i)));
  }
  function sync(): void {
    scrub.input.max = String(count - 1);
    scrub.input.value = String(index);
    scrub.output.textContent = `${index + 1} / ${count}`;
    back.disabled = index === 0;
    forward.disabled = index === count - 1;
    const shownPlaying = playing || playingElsewhere;
    playButton.textContent = shownPlaying ? '❚❚ Pause' : '▶ Play';
    playButton.setAttribute('aria-label', shownPlaying ? 'Pause' : 'Play');
  }
  const shared = ctx.shareView('trace-player', {
    read: () => [playing || playingElsewhere ? 1 : 0],
    apply([on]) {
      playingElsewhere = on === 1;
      if (playingElsewhere) playing = false; // one clock: the window that pressed Play
      sync();
    },
  });
  function go(i: number): void {
    const next = clampIndex(i);
    if (next === index) return;
    index = next;
    sync();
    options.onIndex(index);
  }

  const player: TracePlayer = {
    setCount(n) {
      count = Math.max(1, n);
      index = clampIndex(index);
      sync();
    },
    setIndex(i) {
      index = clampIndex(i);
      sync();
    },
    setSpeed(s) {
      speed = s;
      speedRange.input.value = String(s);
      speedRange.output.textContent = `${s}/s`;
    },
    play() {
      if (ctx.reducedMotion) {
        go(count - 1);
        return;
      }
      if (index === count - 1) go(0);
      playing = true;
      playingElsewhere = false;
      elapsed = 0;
      sync();
      shared.changed();
      ctx.animate();
    },
    pause() {
      if (!playing) return;
      playing = false;
      sync();
      shared.changed();
    },
    settingsRow,
    get playing() {
      return playing;
    },
    tick(dtMs) {
      if (!playing) return false;
      elapsed += dtMs;
      const period = 1000 / speed;
      while (elapsed >= period && playing) {
        elapsed -= period;
        go(index + 1);
        if (index === count - 1) {
          playing = false;
          sync();
          shared.changed();
        }
      }
      return playing;
    },
  };
  sync();
  return player;
}
