/**
 * The lazy box tree seen in parameter space: the teapot's 32 (s, t) squares side by side (8 × 4,
 * in file order), with the tree's frontier drawn in them. Leaves (split down to the
 * tolerance) are filled darker the deeper they are and outlined; nodes no ray has split yet stay
 * pale and unframed, so the words "leaf" and "never split" match a shape, not only a colour.
 * Drawn with the 2D canvas into a texture the figure shows like the traced image.
 */
import { CanvasTexture, LinearFilter, SRGBColorSpace } from 'three';
import { cssColor, PALETTE } from '../../view/palette.ts';
import { sequentialCss } from '../../view/colour-ramps.ts';

const COLUMNS = 8;
const ROWS = 4;
/** Canvas pixels: 4:3 like the image panels. */
const CANVAS_W = 960;
const CANVAS_H = 720;
const MARGIN = 14;
const GAP = 10;
/** Depth (binary splits) at which the fill stops getting darker. */
const DEEPEST_SHADE = 16;

export interface ParameterAtlas {
  readonly texture: CanvasTexture;
  /** Draws the frontier (LazyFrontier.rects: patch, s0, s1, t0, t1, kind per node) over `patchCount` squares. */
  draw(frontier: Float32Array | null, patchCount: number): void;
  dispose(): void;
}

export function createParameterAtlas(): ParameterAtlas {
  const canvas = document.createElement('canvas');
  canvas.width = CANVAS_W;
  canvas.height = CANVAS_H;
  const g = canvas.getContext('2d');
  const texture = new CanvasTexture(canvas);
  texture.colorSpace = SRGBColorSpace;
  texture.minFilter = LinearFilter;
  texture.generateMipmaps = false;
  const side = Math.min(
    (CANVAS_W - 2 * MARGIN - (COLUMNS - 1) * GAP) / COLUMNS,
    (CANVAS_H - 2 * MARGIN - (ROWS - 1) * GAP) / ROWS,
  );
  const left = (CANVAS_W - (COLUMNS * side + (COLUMNS - 1) * GAP)) / 2;
  const top = (CANVAS_H - (ROWS * side + (ROWS - 1) * GAP)) / 2;
  const shades = Array.from({ length: DEEPEST_SHADE + 1 }, (_, d) => sequentialCss(0.15 + (0.85 * d) / DEEPEST_SHADE));
  const origin = (p: number): [number, number] => [
    left + (p % COLUMNS) * (side + GAP),
    top + Math.floor(p / COLUMNS) * (side + GAP),
  ];

  return {
    texture,
    draw(frontier, patchCount) {
      if (!g) return;
      g.fillStyle = '#ffffff';
      g.fillRect(0, 0, CANVAS_W, CANVAS_H);
      for (let p = 0; p < patchCount; p++) {
        const [x, y] = origin(p);
        g.fillStyle = '#f2f4f7';
        g.fillRect(x, y, side, side);
      }
      if (frontier) {
        g.lineWidth = 1;
        g.strokeStyle = cssColor(PALETTE.black);
        for (let k = 0; k + 5 < frontier.length; k += 6) {
          if (frontier[k + 5] !== 1) continue;
          const [x, y] = origin(frontier[k]!);
          const s0 = frontier[k + 1]!,
            s1 = frontier[k + 2]!,
            t0 = frontier[k + 3]!,
            t1 = frontier[k + 4]!;
          // Depth from the area: each binary split halves it.
          const depth = Math.min(DEEPEST_SHADE, Math.round(-Math.log2(Math.max(1e-12, (s1 - s0) * (t1 - t0)))));
          // s to the right, t upwards.
          const rx = x + s0 * side,
            ry = y + (1 - t1) * side,
            rw = (s1 - s0) * side,
            rh = (t1 - t0) * side;
          g.fillStyle = shades[depth]!;
          g.fillRect(rx, ry, rw, rh);
          if (rw >= 3 && rh >= 3) g.strokeRect(rx + 0.5, ry + 0.5, rw - 1, rh - 1);
        }
      }
      g.lineWidth = 3;
      g.strokeStyle = cssColor(PALETTE.grey);
      for (let p = 0; p < patchCount; p++) {
        const [x, y] = origin(p);
        g.strokeRect(x, y, side, side);
      }
      texture.needsUpdate = true;
    },
    dispose() {
      texture.dispose();
    },
  };
}
