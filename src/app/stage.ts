/**
 * The one WebGLRenderer of the app, and the loop that drives whichever figure is mounted.
 *
 * Browsers keep only ~16 live WebGL contexts, so figures never make their own renderer: they draw
 * through this one. Frames are drawn on demand (requestRender) or while a figure animates; when
 * nothing moves, nothing is drawn, which laptops on battery notice.
 */
import { WebGLRenderer } from 'three';
import { viewsStack } from '../view/viewports.ts';

/** Sharper than 2x costs fill rate on projectors and hi-dpi laptops for no visible gain. */
export const MAX_PIXEL_RATIO = 2;

export interface StageClient {
  render(): void;
  tick?(dtMs: number): boolean;
  resize?(width: number, height: number): void;
}

export interface Stage {
  readonly renderer: WebGLRenderer;
  readonly canvas: HTMLCanvasElement;
  size(): { width: number; height: number };
  setClient(client: StageClient | null): void;
  requestRender(): void;
  animate(): void;
  onContextChange(listener: (lost: boolean) => void): void;
  /** Told when the figure starts or stops animating (its tick loop), so the shell can mark it busy. */
  onAnimatingChange(listener: (animating: boolean) => void): void;
  /** The figure drawn once at `scale` device pixels per CSS pixel, copied out (Save image, the handout). */
  capture(scale: number): HTMLCanvasElement;
}

function canvasSize(canvas: HTMLCanvasElement): { width: number; height: number } {
  return { width: Math.max(1, canvas.clientWidth), height: Math.max(1, canvas.clientHeight) };
}

/** Returns null when the browser has no WebGL2 (turned off, blocked, or unsupported). */
export function createStage(canvas: HTMLCanvasElement): Stage | null {
  let renderer: WebGLRenderer;
  try {
    // Probe first: three.js logs an error of its own when context creation fails.
    const probe = document.createElement('canvas').getContext('webgl2');
    if (!probe) return null;
    probe.getExtension('WEBGL_lose_context')?.loseContext();
    renderer = new WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: false });
  } catch {
    return null;
  }
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, MAX_PIXEL_RATIO));
  renderer.setClearColor(0xffffff, 1);
  renderer.autoClear = false;

  let client: StageClient | null = null;
  let dirty = false;
  let animating = false;
  let looping = false;
  let lost = false;
  let lastTime = 0;
  let width = 0;
  let height = 0;
  const contextListeners: ((lost: boolean) => void)[] = [];
  const animatingListeners: ((animating: boolean) => void)[] = [];
  let reportedAnimating = false;
  function reportAnimating(): void {
    if (animating === reportedAnimating) return;
    reportedAnimating = animating;
    animatingListeners.forEach((l) => l(animating));
  }

  function resizeIfNeeded(): void {
    const size = canvasSize(canvas);
    const ratio = Math.min(window.devicePixelRatio || 1, MAX_PIXEL_RATIO);
    if (size.width === width && size.height === height && renderer.getPixelRatio() === ratio) return;
    width = size.width;
    height = size.height;
    renderer.setPixelRatio(ratio);
    renderer.setSize(width, height, false);
    document.body.classList.toggle('figure-stacked', viewsStack(width, height));
    client?.resize?.(width, height);
    dirty = true;
  }

  function frame(time: number): void {
    if (lost) return;
    const dt = lastTime === 0 ? 16 : Math.min(100, time - lastTime);
    lastTime = time;
    resizeIfNeeded();
    if (animating && client?.tick) {
      animating = client.tick(dt);
      dirty = true;
    } else {
      animating = false;
    }
    if (dirty) {
      dirty = false;
      renderer.setScissorTest(false);
      renderer.clear();
      client?.render();
    }
    reportAnimating();
    if (!animating && !dirty) {
      renderer.setAnimationLoop(null);
      looping = false;
      lastTime = 0;
    }
  }

  function ensureLoop(): void {
    if (looping || lost) return;
    looping = true;
    renderer.setAnimationLoop(frame);
  }

  new ResizeObserver(() => {
    dirty = true;
    ensureLoop();
  }).observe(canvas);

  canvas.addEventListener('webglcontextlost', (event) => {
    event.preventDefault(); // tells the browser we want the context back
    lost = true;
    looping = false;
    renderer.setAnimationLoop(null);
    contextListeners.forEach((l) => l(true));
  });
  canvas.addEventListener('webglcontextrestored', () => {
    lost = false;
    width = 0; // force a resize pass
    contextListeners.forEach((l) => l(false));
    dirty = true;
    ensureLoop();
  });

  return {
    renderer,
    canvas,
    size: () => canvasSize(canvas),
    setClient(next) {
      client = next;
      animating = false;
      reportAnimating();
      width = 0;
      dirty = true;
      ensureLoop();
    },
    requestRender() {
      dirty = true;
      ensureLoop();
    },
    animate() {
      animating = true;
      reportAnimating();
      ensureLoop();
    },
    onContextChange(listener) {
      contextListeners.push(listener);
    },
    onAnimatingChange(listener) {
      animatingListeners.push(listener);
    },
    capture(scale) {
      const size = canvasSize(canvas);
      const ratio = renderer.getPixelRatio();
      renderer.setPixelRatio(scale);
      renderer.setSize(size.width, size.height, false);
      renderer.setScissorTest(false);
      renderer.clear();
      client?.render();
      // Copied in the same task as the draw: the drawing buffer is not preserved past it.
      const copy = document.createElement('canvas');
      copy.width = canvas.width;
      copy.height = canvas.height;
      copy.getContext('2d')?.drawImage(canvas, 0, 0);
      renderer.setPixelRatio(ratio);
      renderer.setSize(size.width, size.height, false);
      dirty = true;
      ensureLoop();
      return copy;
    },
  };
}
