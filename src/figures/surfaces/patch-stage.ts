/**
 * The 3D view the surface lessons share: a lit scene with z up (the presets and the teapot are
 * z-up), a perspective camera framed on the model, OrbitControls, a label layer, and a surface
 * mesh that takes a core Mesh. Each figure adds its own layers to `scene`.
 */
import {
  AmbientLight,
  Box3,
  DirectionalLight,
  DoubleSide,
  Mesh,
  MeshLambertMaterial,
  PerspectiveCamera,
  Scene,
  Vector3,
  type Object3D,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { shareOrbit } from '../shared/orbit-share.ts';
import type { ExportedMesh, FigureContext } from '../figure.ts';
import type { Mesh as CoreMesh } from '../../tess/core/mesh.ts';
import { createLabelLayer, type LabelLayer } from '../../view/labels.ts';
import { meshToGeometry } from '../../view/mesh-geometry.ts';
import { renderView, type ViewBounds, type ViewRect } from '../../view/viewports.ts';
import { boxOfPoints, fitCameraToBox, objectBounds, pointBounds } from '../../view/framing.ts';
import { disposeObject } from '../../view/dispose.ts';
import { ROLE } from '../../view/palette.ts';

export interface PatchStage {
  readonly scene: Scene;
  readonly camera: PerspectiveCamera;
  readonly orbit: OrbitControls;
  readonly labels: LabelLayer;
  /**
   * Frames the camera on these points (x, y, z triples), keeping the viewing direction unless one
   * is given; `margin` > 1 leaves that much more room. Framed again when the view changes shape,
   * until the student turns the view.
   */
  frame(
    points: ArrayLike<number>,
    margin?: number,
    direction?: readonly [number, number, number],
    aimAt?: readonly [number, number, number],
  ): void;
  /** Where an object, or x, y, z triples, land in the view last rendered (for FigureInstance.mainBounds). */
  bounds(name: string, what: Object3D | ArrayLike<number>): ViewBounds;
  setAspect(width: number, height: number): void;
  render(rect: ViewRect, canvasHeight: number): void;
  dispose(): void;
}

/** The default view direction: from the front right, somewhat above (z up). */
export const DEFAULT_VIEW_FROM = [1.1, -1.6, 1.15] as const;
const VIEW_DIRECTION = new Vector3(...DEFAULT_VIEW_FROM).normalize();

export function createPatchStage(ctx: FigureContext): PatchStage {
  const scene = new Scene();
  scene.add(new AmbientLight(0xffffff, 1.15));
  const sun = new DirectionalLight(0xffffff, 2.1);
  sun.position.set(2, -3, 5);
  scene.add(sun);
  const camera = new PerspectiveCamera(38, 1.3, 0.05, 200);
  camera.up.set(0, 0, 1);
  camera.position.copy(VIEW_DIRECTION).multiplyScalar(6);
  const orbit = new OrbitControls(camera, ctx.canvas);
  orbit.enableDamping = false;
  orbit.addEventListener('change', () => ctx.requestRender());
  shareOrbit(ctx, orbit, camera);
  const labels = createLabelLayer(ctx.overlay);
  const box = new Box3();
  let lastRect: ViewRect = { x: 0, y: 0, width: 1, height: 1 };
  // The last framing, redone when the aspect changes, until the student orbits or zooms.
  let framed: { margin: number; direction: Vector3; aimAt?: Vector3 } | null = null;
  orbit.addEventListener('start', () => (framed = null));

  function applyFrame(): void {
    if (!framed || box.isEmpty()) return;
    // margin 1.15 (the figures' habit) keeps about 13 % of the half-view free.
    const free = Math.min(0.6, Math.max(0.04, 1 - 1 / framed.margin));
    const target = fitCameraToBox(camera, box, framed.direction, free, framed.aimAt);
    orbit.target.copy(target);
    orbit.update();
  }

  return {
    scene,
    camera,
    orbit,
    labels,
    frame(points, margin = 1.15, viewFrom, aimAt) {
      boxOfPoints(points, box);
      const direction = viewFrom
        ? new Vector3(...viewFrom).normalize()
        : camera.position.clone().sub(orbit.target).normalize();
      if (!Number.isFinite(direction.x) || direction.lengthSq() === 0) direction.copy(VIEW_DIRECTION);
      framed = aimAt ? { margin, direction, aimAt: new Vector3(...aimAt) } : { margin, direction };
      applyFrame();
    },
    bounds(name, what) {
      if ('isObject3D' in what) return objectBounds(name, what, camera, lastRect);
      const points: Vector3[] = [];
      for (let k = 0; k + 2 < what.length; k += 3) points.push(new Vector3(what[k], what[k + 1], what[k + 2]));
      return pointBounds(name, points, camera, lastRect);
    },
    setAspect(width, height) {
      const aspect = width / Math.max(1, height);
      if (aspect === camera.aspect) return;
      camera.aspect = aspect;
      camera.updateProjectionMatrix();
      applyFrame();
    },
    render(rect, canvasHeight) {
      lastRect = rect;
      renderView(ctx.renderer, scene, camera, rect, canvasHeight);
      labels.render(scene, camera, rect);
    },
    dispose() {
      orbit.dispose();
      labels.dispose();
      disposeObject(scene);
    },
  };
}

/** A double-sided lit surface; its geometry is swapped with setSurfaceGeometry. */
export function createSurfaceMesh(options: { color?: number; opacity?: number; vertexColors?: boolean } = {}): Mesh {
  const opacity = options.opacity ?? 1;
  const material = new MeshLambertMaterial({
    color: options.color ?? ROLE.surface,
    side: DoubleSide,
    transparent: opacity < 1,
    opacity,
    depthWrite: opacity >= 1,
    vertexColors: options.vertexColors ?? false,
    // Lines drawn on the surface stay in front of it.
    polygonOffset: true,
    polygonOffsetFactor: 1,
    polygonOffsetUnits: 1,
  });
  return new Mesh(undefined, material);
}

/** Replaces the mesh's geometry by the core mesh (zero-copy); the old geometry is disposed. */
export function setSurfaceGeometry(target: Mesh, mesh: CoreMesh): void {
  target.geometry.dispose();
  target.geometry = meshToGeometry(mesh);
}

/** "Export mesh" for a figure that draws one patch as a uniform grid: that grid, as drawn. */
export function exportedPatchGrid(mesh: CoreMesh | null, figure: string, segments: number): ExportedMesh | null {
  return mesh ? { mesh, patchCount: 1, name: `${figure}-patch-${segments}x${segments}` } : null;
}
