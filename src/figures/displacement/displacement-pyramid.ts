/**
 * The min/max mipmap drawn as a pyramid, for the displacement lesson: level 0 (the map, which is
 * also the (s, t) square) large, the coarser levels as two rows of tiles under it (beside it in a
 * wide, short pane, as on a phone), each texel cut
 * along its diagonal into its minimum (lower left) and its maximum (upper right), light = low,
 * dark = high. On top: outlines of rectangles on
 * level 0 (accepted leaves, the rectangle under test) and the texels a query read, on its level.
 * Coordinates: level 0 covers [0, 1]²; the tiles sit below y = 0.
 */
import {
  DataTexture,
  DoubleSide,
  Mesh,
  MeshBasicMaterial,
  NearestFilter,
  OrthographicCamera,
  PlaneGeometry,
  RGBAFormat,
  SRGBColorSpace,
  Scene,
  type WebGLRenderer,
} from 'three';
import type { MinMaxMipmap, MipLevel } from '../../tess/displacement/minmax-mipmap.ts';
import { createLabel, createLabelLayer, setLabelText } from '../../view/labels.ts';
import { createThickSegments, setThickSegments } from '../../view/thick-lines.ts';
import { disposeObject } from '../../view/dispose.ts';
import { PALETTE, ROLE } from '../../view/palette.ts';
import { renderView, type ViewRect } from '../../view/viewports.ts';

/** Tiles under (or beside) level 0: levels 1 … 8 in two rows of four. */
const TILE_LEVELS = 8;
const TILE = 0.22;
const TILE_GAP = (1 - 4 * TILE) / 3;

export interface PyramidView {
  readonly scene: Scene;
  /** A new map (or the same): rebuilds the level textures. */
  setMipmap(mipmap: MinMaxMipmap): void;
  /** Outlines on level 0, as (s0, s1, t0, t1) quadruples. */
  setLeaves(rects: ArrayLike<number>): void;
  /** The rectangle under test on level 0, or null. */
  setCurrent(rect: readonly [number, number, number, number] | null): void;
  /** The texels a query read: its level and inclusive texel ranges, or null. */
  setQuery(query: { level: number; i0: number; i1: number; j0: number; j1: number } | null): void;
  resize(rect: ViewRect): void;
  render(rect: ViewRect, canvasHeight: number): void;
  /** Not drawn this frame (another view has the space): hides its labels. */
  hide(rect: ViewRect): void;
  dispose(): void;
}

/**
 * Where the tiles go: under level 0 in a tall pane (side by side with the 3D view), or beside it
 * in a wide, short one (a phone stacks the views), where under it they would shrink it to a stamp.
 */
type TileLayout = 'under' | 'beside';
/** A pane at least this much wider than tall puts the tiles beside level 0. */
const BESIDE_ASPECT = 1.4;
/** Beside level 0: where the first column of tiles starts, and the room under a row for its numbers. */
const BESIDE_X = 1.12;
const BESIDE_ROW_GAP = 0.2;

/** Where level k's tile lies: [x, y, size] (level 0 is the big square). */
function tileOf(level: number, layout: TileLayout = 'under'): [number, number, number] {
  if (level === 0) return [0, 0, 1];
  const k = level - 1;
  const row = Math.floor(k / 4),
    col = k % 4;
  if (layout === 'beside')
    return [BESIDE_X + col * (TILE + TILE_GAP), 1 - (row + 1) * TILE - row * BESIDE_ROW_GAP, TILE];
  return [col * (TILE + TILE_GAP), -0.12 - (row + 1) * TILE - row * 0.1, TILE];
}

/** Ramp from the palette's light end (low) to dark (high), 8-bit sRGB. */
function rampBytes(): Uint8Array {
  const ramp = new Uint8Array(256 * 3);
  // White (low) to the palette's blue (high): light enough that the outlines show on every height.
  const stops = [PALETTE.background, PALETTE.skyBlue, PALETTE.blue];
  for (let k = 0; k < 256; k++) {
    const x = (k / 255) * (stops.length - 1);
    const a = Math.min(stops.length - 2, Math.floor(x)),
      f = x - a;
    for (let c = 0; c < 3; c++) {
      const shift = 16 - 8 * c;
      const from = (stops[a]! >> shift) & 255,
        to = (stops[a + 1]! >> shift) & 255;
      ramp[k * 3 + c] = Math.round(from + (to - from) * f);
    }
  }
  return ramp;
}
const RAMP = rampBytes();

/** The ramp's sRGB bytes for a height in [0, 1], written at out[o..o+2]. */
function shade(height: number, out: Uint8Array, o: number): void {
  const r = Math.round(Math.min(1, Math.max(0, height)) * 255) * 3;
  out[o] = RAMP[r]!;
  out[o + 1] = RAMP[r + 1]!;
  out[o + 2] = RAMP[r + 2]!;
  out[o + 3] = 255;
}

/**
 * A level as a texture. Level 0 (the map, min = max) one pixel per texel. A coarser level shows
 * both of its numbers: each texel is cut along its diagonal, the lower-left half shaded by the
 * minimum and the upper-right half by the maximum, drawn `scale` pixels a side so the cut shows.
 */
function levelTexture(level: MipLevel, isMap: boolean): DataTexture {
  const { width, height, min, max } = level;
  const scale = isMap ? 1 : Math.max(4, Math.min(16, Math.floor(512 / Math.max(width, height))));
  const w = width * scale,
    h = height * scale;
  const rgba = new Uint8Array(w * h * 4);
  for (let y = 0; y < h; y++) {
    const j = Math.floor(y / scale),
      fy = y % scale;
    for (let x = 0; x < w; x++) {
      const i = Math.floor(x / scale),
        fx = x % scale;
      const k = j * width + i;
      shade(fx + fy < scale - 1 ? min[k]! : max[k]!, rgba, (y * w + x) * 4);
    }
  }
  // Row 0 is t = 0, and a DataTexture's first row is its bottom (flipY off): upright as is.
  const texture = new DataTexture(rgba, w, h, RGBAFormat);
  texture.magFilter = NearestFilter;
  texture.minFilter = NearestFilter;
  texture.colorSpace = SRGBColorSpace;
  texture.needsUpdate = true;
  return texture;
}

function outline(pairs: number[], x0: number, x1: number, y0: number, y1: number, z: number): void {
  pairs.push(x0, y0, z, x1, y0, z, x1, y0, z, x1, y1, z, x1, y1, z, x0, y1, z, x0, y1, z, x0, y0, z);
}

export function createPyramidView(renderer: WebGLRenderer, overlay: HTMLElement): PyramidView {
  const scene = new Scene();
  const camera = new OrthographicCamera(-0.1, 1.1, 1.1, -0.8, -10, 10);
  camera.position.z = 5;
  const labels = createLabelLayer(overlay);
  let layout: TileLayout = 'under';
  /** Each tile with its level, so a change of layout can move it. */
  const tiles: { level: number; mesh: Mesh }[] = [];
  const tileLabels = Array.from({ length: TILE_LEVELS + 1 }, () => {
    const label = createLabel('', 'label');
    scene.add(label);
    return label;
  });
  // What a coarse texel's two halves mean, under the tiles.
  const key = createLabel('◣ min  ◥ max', 'label');
  scene.add(key);
  /** Puts the tiles, their frames and numbers where the layout says (numbers one line under each tile). */
  function placeTiles(worldPerPx: number, textPx: number): void {
    const framePairs: number[] = [];
    for (const { level, mesh } of tiles) {
      const [x, y, size] = tileOf(level, layout);
      mesh.position.set(x + size / 2, y + size / 2, 0);
      outline(framePairs, x, x + size, y, y + size, 0.01);
    }
    setThickSegments(frames, framePairs);
    tileLabels.forEach((label, level) => {
      const [x, y, size] = tileOf(level, layout);
      label.position.set(x + size / 2, level === 0 ? 1.05 : y - 0.7 * textPx * worldPerPx, 0.1);
    });
  }
  const frames = createThickSegments([], { color: PALETTE.grey, width: 1 });
  const leaves = createThickSegments([], { color: PALETTE.black, width: 1, opacity: 0.6 });
  const current = createThickSegments([], { color: ROLE.highlight, width: 4 });
  const texels = createThickSegments([], { color: PALETTE.vermillion, width: 3.5 });
  scene.add(frames, leaves, current, texels);
  let mipmap: MinMaxMipmap | null = null;

  let lastQuery: Parameters<PyramidView['setQuery']>[0] = null;
  let scale = { worldPerPx: 0.005, textPx: 20 };

  function clearTiles(): void {
    for (const { mesh } of tiles) {
      scene.remove(mesh);
      disposeObject(mesh);
    }
    tiles.length = 0;
  }

  return {
    scene,
    setMipmap(next) {
      if (next === mipmap) return;
      mipmap = next;
      clearTiles();
      for (let level = 0; level <= TILE_LEVELS; level++) {
        const lv = next.levels[level];
        const label = tileLabels[level]!;
        label.visible = lv !== undefined;
        if (!lv) continue;
        const size = tileOf(level)[2];
        const material = new MeshBasicMaterial({ map: levelTexture(lv, level === 0), side: DoubleSide });
        const mesh = new Mesh(new PlaneGeometry(size, size), material);
        scene.add(mesh);
        tiles.push({ level, mesh });
        // Short, so that no label runs past the narrow pane: the sizes halve from level to level.
        setLabelText(label, level === 0 ? `the map: level 0, ${lv.width} × ${lv.height}` : String(level));
      }
      placeTiles(scale.worldPerPx, scale.textPx);
    },
    setLeaves(rects) {
      const pairs: number[] = [];
      for (let k = 0; k + 3 < rects.length; k += 4)
        outline(pairs, rects[k]!, rects[k + 1]!, rects[k + 2]!, rects[k + 3]!, 0.02);
      setThickSegments(leaves, pairs);
    },
    setCurrent(rect) {
      const pairs: number[] = [];
      if (rect) outline(pairs, rect[0], rect[1], rect[2], rect[3], 0.03);
      setThickSegments(current, pairs);
    },
    setQuery(query) {
      lastQuery = query;
      const pairs: number[] = [];
      const lv = query && mipmap ? mipmap.levels[query.level] : undefined;
      if (query && lv && query.level <= TILE_LEVELS) {
        const [x, y, size] = tileOf(query.level, layout);
        const dx = size / lv.width,
          dy = size / lv.height;
        outline(pairs, x + query.i0 * dx, x + (query.i1 + 1) * dx, y + query.j0 * dy, y + (query.j1 + 1) * dy, 0.04);
      }
      setThickSegments(texels, pairs);
    },
    resize(rect) {
      const aspect = rect.width / Math.max(1, rect.height);
      const height = Math.max(1, rect.height);
      const textPx = Math.max(14, key.element.getBoundingClientRect().height || 20);
      const nextLayout: TileLayout = aspect >= BESIDE_ASPECT ? 'beside' : 'under';
      if (nextLayout === 'beside') {
        // Level 0 and the two rows of tiles side by side, the key under the tiles, all within
        // [−0.05, the last column + 0.05] × [−0.03, 1.12].
        const x0 = -0.05,
          x1 = tileOf(4, 'beside')[0] + TILE + 0.05,
          y0 = -0.03,
          y1 = 1.12;
        const w = Math.max(x1 - x0, (y1 - y0) * aspect);
        const h = w / aspect;
        camera.left = (x0 + x1) / 2 - w / 2;
        camera.right = (x0 + x1) / 2 + w / 2;
        camera.top = (y0 + y1) / 2 + h / 2;
        camera.bottom = (y0 + y1) / 2 - h / 2;
        camera.updateProjectionMatrix();
        layout = nextLayout;
        scale = { worldPerPx: h / height, textPx };
        placeTiles(scale.worldPerPx, textPx);
        // Over level 0, moved right as far as its text needs to stay inside the pane.
        const titleHalf = (tileLabels[0]!.element.getBoundingClientRect().width / 2 + 6) * scale.worldPerPx;
        tileLabels[0]!.position.x = Math.max(0.5, camera.left + titleHalf);
        const [, bottomRow] = tileOf(TILE_LEVELS, 'beside');
        key.position.set(BESIDE_X + (x1 - 0.05 - BESIDE_X) / 2, bottomRow - 2 * textPx * scale.worldPerPx, 0.1);
        this.setQuery(lastQuery);
        return;
      }
      // Fit [−0.05, 1.05] × [the key under the tiles, 1.12] into the view, keeping squares square.
      // The tile numbers and the key are text of a fixed size in pixels: their room below the tiles
      // is reserved in pixels too, or in a short view the key lands on the numbers and the tiles.
      const [, bottom] = tileOf(TILE_LEVELS);
      const x0 = -0.05,
        x1 = 1.05,
        y1 = 1.12;
      // Below the tiles: their numbers (about 0.045 + one line), then the key, then half a line.
      const textBelow = (3 * textPx) / height; // as a fraction of the view's height
      const fixedBelow = 0.03;
      const tall = (y1 - bottom + fixedBelow) / Math.max(0.2, 1 - textBelow);
      const w = Math.max(x1 - x0, tall * aspect);
      const h = w / aspect;
      const worldPerPx = h / height;
      const y0 = bottom - fixedBelow - 3 * textPx * worldPerPx;
      layout = nextLayout;
      scale = { worldPerPx, textPx };
      placeTiles(worldPerPx, textPx);
      key.position.set(0.5, bottom - 0.045 - 1.9 * textPx * worldPerPx, 0.1);
      this.setQuery(lastQuery);
      camera.left = (x0 + x1) / 2 - w / 2;
      camera.right = (x0 + x1) / 2 + w / 2;
      camera.top = (y0 + y1) / 2 + h / 2;
      camera.bottom = (y0 + y1) / 2 - h / 2;
      camera.updateProjectionMatrix();
    },
    render(rect, canvasHeight) {
      tileLabels.forEach((label, level) => (label.visible = mipmap?.levels[level] !== undefined));
      key.visible = true;
      renderView(renderer, scene, camera, rect, canvasHeight);
      labels.render(scene, camera, rect);
    },
    hide(rect) {
      for (const label of tileLabels) label.visible = false;
      key.visible = false;
      labels.render(scene, camera, rect);
    },
    dispose() {
      clearTiles();
      labels.dispose();
      disposeObject(scene);
    },
  };
}
