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
  Sphere,
  Vector3,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { shareOrbit } from '../shared/orbit-share.ts';
import type { FigureContext } from '../figure.ts';
import type { Mesh as CoreMesh } from '../../tess/core/mesh.ts';
import { createLabelLayer, type LabelLayer } from '../../view/labels.ts';
import { meshToGeometry } from '../../view/mesh-geometry.ts';
import { renderView, type ViewRect } from '../../view/viewports.ts';
import { disposeObject } from '../../view/dispose.ts';
import { ROLE } from '../../view/palette.ts';

export interface PatchStage {
  readonly scene: Scene;
  readonly camera: PerspectiveCamera;
  readonly orbit: OrbitControls;
  readonly labels: LabelLayer;
  /** Frames the camera on these points (x, y, z triples), keeping the viewing direction unless one is given. */
  frame(points: ArrayLike<number>, margin?: number, direction?: readonly [number, number, number]): void;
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
  const sphere = new Sphere();
  const point = new Vector3();

  return {
    scene,
    camera,
    orbit,
    labels,
    frame(points, margin = 1.15, viewFrom) {
      box.makeEmpty();
      for (let k = 0; k + 2 < points.length; k += 3) box.expandByPoint(point.set(points[k]!, points[k + 1]!, points[k + 2]!));
      box.getBoundingSphere(sphere);
      const fov = (camera.fov * Math.PI) / 180;
      const fit = Math.min(fov, 2 * Math.atan(Math.tan(fov / 2) * camera.aspect));
      const distance = (Math.max(sphere.radius, 1e-3) * margin) / Math.sin(fit / 2);
      const direction = viewFrom ? new Vector3(...viewFrom).normalize() : camera.position.clone().sub(orbit.target).normalize();
      if (!Number.isFinite(direction.x) || direction.lengthSq() === 0) direction.copy(VIEW_DIRECTION);
      orbit.target.copy(sphere.center);
      camera.position.copy(sphere.center).addScaledVector(direction, distance);
      camera.near = distance / 100;
      camera.far = distance * 10;
      camera.updateProjectionMatrix();
      orbit.update();
    },
    setAspect(width, height) {
      camera.aspect = width / Math.max(1, height);
      camera.updateProjectionMatrix();
    },
    render(rect, canvasHeight) {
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
