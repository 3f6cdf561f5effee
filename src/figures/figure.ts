/**
 * The contract between the app shell and a figure module.
 *
 * A figure module exports `mount(ctx, params)`; the shell calls it when a step shows the figure,
 * `update(params)` when the next step of the lesson shows the same figure with other parameters
 * (so the figure can animate to the new state instead of starting over), and `dispose()` when the
 * step is left. The shell owns the one WebGLRenderer; figures own scenes, cameras and DOM inside
 * `ctx.overlay` and `ctx.controls`.
 */
import type { WebGLRenderer } from 'three';
import type { ParamValues } from './params.ts';
import type { FigureReport } from './check-types.ts';
import type { ViewBounds } from '../view/viewports.ts';
import type { Mesh } from '../tess/core/mesh.ts';

export interface FigureContext {
  readonly renderer: WebGLRenderer;
  readonly canvas: HTMLCanvasElement;
  /** Positioned exactly over the canvas; pointer-events are off unless a child turns them on. */
  readonly overlay: HTMLElement;
  /** Below the canvas: buttons, sliders and live numbers. */
  readonly controls: HTMLElement;
  /** Aborted on dispose: pass it to addEventListener so listeners go with the figure. */
  readonly signal: AbortSignal;
  /** prefers-reduced-motion: animations jump to their end state. */
  readonly reducedMotion: boolean;
  /** The canvas size in CSS pixels. */
  size(): { width: number; height: number };
  /** Draw once on the next frame (figures render on demand, not every frame). */
  requestRender(): void;
  /** Call `tick` every frame until it returns false. */
  animate(): void;
  /**
   * Say that the figure is computing (a worker job, a long measurement) or settled again. The shell
   * sets aria-busy on the figure's region while the figure is loading, computing or animating
   * (ctx.animate() with tick returning true), so tests, screenshots and a second window can wait
   * for the settled state. Call setBusy(false) when the last result is drawn.
   */
  setBusy(busy: boolean): void;
  /**
   * Publish the figure's live measurements (plain named numbers, e.g. { triangles, maxError }) to
   * the shell, where the lesson's challenges read them. Call it whenever a new result is measured.
   */
  report?(measurements: FigureReport): void;
  /** Mirror figure state into the link (history.replaceState), so a copied URL reproduces it. */
  setParams(values: Readonly<Record<string, ParamValues[string]>>): void;
  /**
   * Share live state that is not in the link (a camera's orbit and zoom, whether a replay is
   * playing) with the other window of a presenter and audience pair, as often as it changes.
   * `key` tells a figure's shared views apart. Call `changed()` after every change the user makes;
   * `apply` receives the other window's numbers from `read`.
   */
  shareView(key: string, view: SharedView): { changed(): void };
}

export interface SharedView {
  read(): number[];
  apply(values: readonly number[]): void;
}

/** A view of a figure and where its main object lands in it (CSS pixels, canvas origin). */
export type FigureBounds = ViewBounds;

export interface FigureInstance {
  /** The same figure, new step parameters. */
  update(params: ParamValues): void;
  /** Draw every view of the figure with ctx.renderer. */
  render(): void;
  /** Advance an animation by dtMs; return true while more frames are wanted. */
  tick?(dtMs: number): boolean;
  resize?(width: number, height: number): void;
  /**
   * Where the main object of each view (the surface, the curve, the teapot) projects, so tests can
   * check that every view frames its content. Reported by the figures that draw with a camera.
   */
  mainBounds?(): FigureBounds[];
  /** The triangle mesh on screen, whose count the figure shows; figures without one leave this out. */
  exportMesh?(): ExportedMesh | null;
  /** Free geometries, materials, textures, render targets, workers and timers. */
  dispose(): void;
}

/** A mesh as the figure shows it, for "Export mesh" (OBJ with the CLI's writer, glTF). */
export interface ExportedMesh {
  mesh: Mesh;
  /** How many patches the mesh's patchIds count: one OBJ group each. */
  patchCount: number;
  /** Names the downloaded file, e.g. "teapot-uniform-8". */
  name: string;
}

export type MountFigure = (ctx: FigureContext, params: ParamValues) => FigureInstance;

export interface FigureModule {
  mount: MountFigure;
}
