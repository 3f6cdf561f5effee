/**
 * Lesson "What tessellation is": a square of the plane tiled by polygons, with the uncovered
 * (gap) and doubly covered (overlap) area measured by sampling, so "no gaps, no overlaps" is a
 * number the student can read, not a claim.
 */
import {
  BufferAttribute,
  BufferGeometry,
  Color,
  Mesh,
  MeshBasicMaterial,
  OrthographicCamera,
  PlaneGeometry,
  Scene,
  Vector3,
} from 'three';
import { pointBounds } from '../../view/framing.ts';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, valuesOf } from '../params.ts';
import { INTRO_FIGURE_CATALOG } from './intro-catalog.ts';
import { makeTiling, measureCoverage } from '../../tess/core/plane-tilings.ts';
import { createThickSegments, setThickSegments } from '../../view/thick-lines.ts';
import { disposeObject } from '../../view/dispose.ts';
import { PALETTE } from '../../view/palette.ts';
import { addSelect, addStat } from '../shared/controls.ts';

const TILE_COLOURS = [0xbfd9ee, 0xf5d9a6, 0xb8e0d2];
const GAP_COLOUR = 0xf4b6a0;
const SCHEMA = INTRO_FIGURE_CATALOG.tiling.params;
type TilingKind = (typeof SCHEMA.pattern.values)[number];

const PATTERN_NAMES: Record<TilingKind, string> = {
  triangles: 'Equilateral triangles',
  squares: 'Squares',
  hexagons: 'Hexagons',
  gaps: 'Octagons alone (gaps)',
  overlaps: 'Hexagons too large (overlaps)',
};

function tileFill(tiles: Float64Array[], overlapping: boolean): BufferGeometry {
  let triangles = 0;
  for (const t of tiles) triangles += t.length / 2 - 2;
  const positions = new Float32Array(triangles * 9);
  const colours = new Float32Array(triangles * 9);
  const colour = new Color();
  let o = 0;
  tiles.forEach((tile, index) => {
    colour.setHex(TILE_COLOURS[index % TILE_COLOURS.length]!);
    const n = tile.length / 2;
    for (let i = 1; i + 1 < n; i++) {
      for (const v of [0, i, i + 1]) {
        positions[o] = tile[v * 2]!;
        positions[o + 1] = tile[v * 2 + 1]!;
        positions[o + 2] = overlapping ? index * 1e-4 : 0;
        colours[o] = colour.r;
        colours[o + 1] = colour.g;
        colours[o + 2] = colour.b;
        o += 3;
      }
    }
  });
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(positions, 3));
  geometry.setAttribute('color', new BufferAttribute(colours, 3));
  return geometry;
}

function tileOutlines(tiles: Float64Array[]): Float32Array {
  const pairs: number[] = [];
  for (const tile of tiles) {
    const n = tile.length / 2;
    for (let i = 0; i < n; i++) {
      const j = (i + 1) % n;
      pairs.push(tile[i * 2]!, tile[i * 2 + 1]!, 0.01, tile[j * 2]!, tile[j * 2 + 1]!, 0.01);
    }
  }
  return Float32Array.from(pairs);
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  const scene = new Scene();
  const camera = new OrthographicCamera(-1, 1, 1, -1, -10, 10);
  camera.position.z = 5;

  // What shows through between tiles is a gap: give it a colour and a name in the legend.
  const gapBackground = new Mesh(new PlaneGeometry(8, 8), new MeshBasicMaterial({ color: GAP_COLOUR }));
  gapBackground.position.z = -1;
  scene.add(gapBackground);
  const fillMaterial = new MeshBasicMaterial({ vertexColors: true, transparent: true, opacity: 1, depthWrite: false });
  const fill = new Mesh(new BufferGeometry(), fillMaterial);
  scene.add(fill);
  const outlines = createThickSegments([], { color: PALETTE.black, width: 2 });
  scene.add(outlines);

  const setGaps = addStat(ctx.controls, 'Gaps', 'gaps');
  const setOverlaps = addStat(ctx.controls, 'Overlaps', 'overlaps');
  const select = addSelect(
    ctx.controls,
    'Tiling',
    SCHEMA.pattern.values.map((value) => ({ value, text: PATTERN_NAMES[value] })),
    valuesOf(SCHEMA, initial).pattern,
    (value) => ctx.setParams({ pattern: apply(valuesOf(SCHEMA, { pattern: value }).pattern) }),
    ctx.signal,
  );

  /** The square the tiling is meant to cover and is measured on (the tiles run past it, to the edges). */
  let coveredSquare: Vector3[] = [];
  function apply(kind: TilingKind): TilingKind {
    const tiling = makeTiling(kind);
    coveredSquare = [-1, 1].flatMap((x) => [-1, 1].map((y) => new Vector3(x * tiling.half, y * tiling.half, 0)));
    const overlapping = kind === 'overlaps';
    fill.geometry.dispose();
    fill.geometry = tileFill(tiling.tiles, overlapping);
    // Half-transparent tiles make doubly covered area visibly darker.
    fillMaterial.opacity = overlapping ? 0.55 : 1;
    setThickSegments(outlines, tileOutlines(tiling.tiles));
    const coverage = measureCoverage(tiling);
    setGaps(`${(coverage.gapFraction * 100).toFixed(1)} % of the area (salmon)`);
    setOverlaps(`${(coverage.overlapFraction * 100).toFixed(1)} % (darker where tiles stack)`);
    select.value = kind;
    ctx.requestRender();
    return kind;
  }

  function fitCamera(width: number, height: number): void {
    const aspect = width / height;
    const half = 1.02;
    camera.left = -half * Math.max(1, aspect);
    camera.right = half * Math.max(1, aspect);
    camera.top = half * Math.max(1, 1 / aspect);
    camera.bottom = -half * Math.max(1, 1 / aspect);
    camera.updateProjectionMatrix();
  }

  apply(valuesOf(SCHEMA, initial).pattern);
  const size = ctx.size();
  fitCamera(size.width, size.height);

  return {
    update(params) {
      apply(valuesOf(SCHEMA, params).pattern);
    },
    resize(width, height) {
      fitCamera(width, height);
    },
    render() {
      ctx.renderer.render(scene, camera);
    },
    mainBounds: () => [pointBounds('measured square', coveredSquare, camera, { x: 0, y: 0, ...ctx.size() })],
    dispose() {
      disposeObject(scene);
    },
  };
}
