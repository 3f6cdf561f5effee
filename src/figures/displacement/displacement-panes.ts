/**
 * The displacement lesson's panes (displacement-mapping.ts decides what they show):
 *   left   the min/max mipmap pyramid (displacement-pyramid.ts), or in the normals view the mesh lit
 *          with the base patch's normals carried over;
 *   right  the displaced mesh with its wireframe, the bar of the largest miss and the outline of the
 *          rectangle under test on the displaced surface;
 *   over   the progress badge with its Cancel button, a failure line, the normals views' captions.
 */
import { AmbientLight, DirectionalLight, LineBasicMaterial, LineSegments, type Mesh, Scene } from 'three';
import type { FigureContext } from '../figure.ts';
import type { Mesh as CoreMesh } from '../../tess/core/mesh.ts';
import type { DisplacedSurface } from '../../tess/displacement/displaced-surface.ts';
import { createPatchStage, createSurfaceMesh, setSurfaceGeometry, type PatchStage } from '../surfaces/patch-stage.ts';
import { createPyramidView, type PyramidView } from './displacement-pyramid.ts';
import { createThickSegments, setThickSegments } from '../../view/thick-lines.ts';
import { createLabel, setLabelText } from '../../view/labels.ts';
import { meshToGeometry, wireframeGeometryOf } from '../../view/mesh-geometry.ts';
import { renderView, splitSideBySide, type ViewRect } from '../../view/viewports.ts';
import { disposeObject } from '../../view/dispose.ts';
import { PALETTE, ROLE } from '../../view/palette.ts';

export type DisplacementView = 'mesh' | 'trace' | 'normals';

const RELIEF_AMBIENT = 0.65;
const RELIEF_SUN = 2.9;
/** Low over the patch from the front left: about 25° above the horizon. */
const RELIEF_SUN_FROM = [-3, -2.2, 1.7] as const;

export interface DisplacementPanes {
  readonly pyramid: PyramidView;
  readonly stage: PatchStage;
  /** The displaced mesh in the 3D view (what that view frames). */
  readonly surface: Mesh;
  /**
   * A new result: the displaced mesh on the right, the same positions with the carried-over normals
   * on the left; only the stand-in's triangles when `drawnCorners` is given.
   */
  setMesh(mesh: CoreMesh, carriedOverNormals: Float32Array, drawnCorners: Uint32Array | null): void;
  setWireVisible(visible: boolean): void;
  /** The largest miss: a bar from the mesh up to the surface at (s, t), or none (null). */
  setMiss(miss: { surface: DisplacedSurface; s: number; t: number; error: number } | null): void;
  /** The border of an (s0, s1, t0, t1) rectangle drawn on the displaced surface, or none (null). */
  setRectOnSurface(surface: DisplacedSurface | null, rect?: readonly [number, number, number, number]): void;
  /** The badge over the 3D view: shown while busy. */
  setBusy(busy: boolean): void;
  setProgressText(text: string): void;
  /** A failure said over the last result, or none (null). */
  setFailure(text: string | null): void;
  resize(width: number, height: number, view: DisplacementView): void;
  render(view: DisplacementView): void;
  dispose(): void;
}

export function createDisplacementPanes(ctx: FigureContext, onCancel: () => void): DisplacementPanes {
  const pyramid = createPyramidView(ctx.renderer, ctx.overlay);
  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh();
  // The wireframe's geometry shares the surface's positions; it is replaced and disposed with the
  // surface's (a figure left before its first result used to keep an empty geometry behind).
  const wire = new LineSegments(
    wireframeGeometryOf(surface.geometry),
    new LineBasicMaterial({ color: ROLE.wire, transparent: true, opacity: 0.4 }),
  );
  const missBar = createThickSegments([], { color: PALETTE.vermillion, width: 4 });
  const missLabel = createLabel('', 'label');
  const currentOnSurface = createThickSegments([], { color: ROLE.highlight, width: 4 });
  stage.scene.add(surface, wire, missBar, missLabel, currentOnSurface);
  // Captions of the two normals views: plain overlay text at the top of each view.
  const normalCaptions = ['Base normals, carried over', 'Recomputed normals'].map((text) => {
    const div = document.createElement('div');
    div.className = 'label';
    div.style.position = 'absolute';
    div.textContent = text;
    ctx.overlay.append(div);
    return div;
  });
  // Relief lighting for both 3D views: little ambient light and a low sun from the side, so
  // that bumps and the slopes of letters a few hundredths high shade clearly on a projector (the
  // surface lessons' light from high above flattens them).
  for (const light of stage.scene.children) {
    if (light instanceof AmbientLight) light.intensity = RELIEF_AMBIENT;
    if (light instanceof DirectionalLight) {
      light.intensity = RELIEF_SUN;
      light.position.set(...RELIEF_SUN_FROM);
    }
  }
  // The left twin of the normals view: same mesh positions, the base patch's normals, same light.
  const oldScene = new Scene();
  oldScene.add(new AmbientLight(0xffffff, RELIEF_AMBIENT));
  const oldSun = new DirectionalLight(0xffffff, RELIEF_SUN);
  oldSun.position.set(...RELIEF_SUN_FROM);
  oldScene.add(oldSun);
  const oldSurface = createSurfaceMesh();
  oldScene.add(oldSurface);

  // Progress over the 3D view: the stage, a percentage while measuring, and a Cancel button.
  const badge = document.createElement('div');
  badge.className = 'displacement-badge';
  badge.hidden = true;
  const badgeText = document.createElement('span');
  badgeText.dataset.stat = 'progress';
  const cancelButton = document.createElement('button');
  cancelButton.type = 'button';
  cancelButton.textContent = 'Cancel (Esc)';
  cancelButton.addEventListener('click', () => onCancel(), { signal: ctx.signal });
  badge.append(badgeText, cancelButton);
  // A failed job: said where the eyes are, over the last result (which stays).
  const failure = document.createElement('p');
  failure.className = 'displacement-failure';
  failure.setAttribute('role', 'alert');
  failure.hidden = true;
  ctx.overlay.append(badge, failure);

  const worstPoint = new Float64Array(3);
  const edgePoint = new Float64Array(3);
  let views: [ViewRect, ViewRect] = splitSideBySide(1, 1, 0.4, 8);

  return {
    pyramid,
    stage,
    surface,
    setMesh(mesh, carriedOverNormals, drawnCorners) {
      const drawn = drawnCorners ? { ...mesh, indices: drawnCorners } : mesh;
      wire.geometry.dispose();
      setSurfaceGeometry(surface, drawn); // disposes the old geometry
      wire.geometry = wireframeGeometryOf(surface.geometry);
      oldSurface.geometry.dispose();
      oldSurface.geometry = meshToGeometry({ ...drawn, normals: carriedOverNormals });
    },
    setWireVisible(visible) {
      wire.visible = visible;
    },
    setMiss(miss) {
      const missPairs: number[] = [];
      missLabel.visible = false;
      if (miss) {
        miss.surface.pointAt(miss.s, miss.t, worstPoint);
        const [x, y, z] = worstPoint;
        const flatZ = z! - miss.error; // the mesh lies below the peak it missed (heights push outwards)
        missPairs.push(x!, y!, flatZ, x!, y!, z!);
        missLabel.position.set(x!, y!, z!);
        setLabelText(missLabel, `missed by ${miss.error.toFixed(3)}`);
        missLabel.visible = true;
      }
      setThickSegments(missBar, missPairs);
    },
    setRectOnSurface(surfaceNow, rect) {
      const pairs: number[] = [];
      if (surfaceNow && rect) {
        // 16 samples per edge, lifted a little so the border stays in front of the surface.
        const edge = (sa: number, ta: number, sb: number, tb: number): void => {
          for (let k = 0; k < 16; k++) {
            surfaceNow.pointAt(sa + ((sb - sa) * k) / 16, ta + ((tb - ta) * k) / 16, edgePoint);
            pairs.push(edgePoint[0]!, edgePoint[1]!, edgePoint[2]! + 0.004);
            surfaceNow.pointAt(sa + ((sb - sa) * (k + 1)) / 16, ta + ((tb - ta) * (k + 1)) / 16, edgePoint);
            pairs.push(edgePoint[0]!, edgePoint[1]!, edgePoint[2]! + 0.004);
          }
        };
        const [s0, s1, t0, t1] = rect;
        edge(s0, t0, s1, t0);
        edge(s1, t0, s1, t1);
        edge(s1, t1, s0, t1);
        edge(s0, t1, s0, t0);
      }
      setThickSegments(currentOnSurface, pairs);
    },
    setBusy(busy) {
      badge.hidden = !busy;
    },
    setProgressText(text) {
      badgeText.textContent = text;
    },
    setFailure(text) {
      failure.hidden = text === null;
      if (text !== null) failure.textContent = text;
    },
    resize(width, height, view) {
      views = splitSideBySide(width, height, view === 'normals' ? 0.5 : 0.4, 8);
      pyramid.resize(views[0]);
      stage.setAspect(views[1].width, views[1].height);
      normalCaptions.forEach((div, k) => {
        div.style.left = `${views[k]!.x + 12}px`;
        div.style.top = `${views[k]!.y + 10}px`;
      });
      // Progress and failures sit over the 3D view, whose result they are about.
      for (const box of [badge, failure]) {
        box.style.left = `${views[1].x + 12}px`;
        box.style.maxWidth = `${Math.max(160, views[1].width - 24)}px`;
        // A phone stacks the views: the badge follows the 3D view down.
        box.style.marginTop = `${views[1].y}px`;
      }
    },
    render(view) {
      const height = ctx.size().height;
      const normals = view === 'normals';
      for (const div of normalCaptions) div.hidden = !normals;
      if (normals) {
        pyramid.hide(views[0]);
        renderView(ctx.renderer, oldScene, stage.camera, views[0], height);
        stage.render(views[1], height);
        return;
      }
      pyramid.render(views[0], height);
      stage.render(views[1], height);
    },
    dispose() {
      pyramid.dispose();
      for (const div of [...normalCaptions, badge, failure]) div.remove();
      disposeObject(oldScene);
      stage.dispose();
    },
  };
}
