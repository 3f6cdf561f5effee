/**
 * Lesson "Pixel-based error": a 3D cubic in front of a pinhole camera, tessellated with the
 * tolerance in pixels (pixel-curve.ts: tessellateCurve with pixelTolerance and a Camera from
 * src/tess/core/camera.ts). Top: what the camera sees. Below: the view from above (the camera at
 * the left, looking right), with its frustum and the curve. Moving the curve away (the Distance
 * slider, or dragging in the overhead view) shrinks it on screen, so the same pixel tolerance lets
 * fewer segments through; the near half and the far half are counted apart.
 */
import {
  BufferAttribute,
  BufferGeometry,
  OrthographicCamera,
  PerspectiveCamera,
  Points,
  PointsMaterial,
  Scene,
} from 'three';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, rangeOf, valuesOf } from '../params.ts';
import { CURVE_FIGURE_CATALOG } from './curve-catalog.ts';
import { evaluateCurve, type BezierCurve } from '../../tess/curves/bezier-curve.ts';
import { frustumCorners } from '../../tess/core/camera.ts';
import { measurePolylineError } from '../../tess/curves/curve-error.ts';
import { createThickSegments, polylineForDrawing, polylineToPairs, setThickSegments } from '../../view/thick-lines.ts';
import { createLabel, createLabelLayer } from '../../view/labels.ts';
import { containsPoint, renderView, type ViewRect } from '../../view/viewports.ts';
import { objectBounds } from '../../view/framing.ts';
import { disposeObject } from '../../view/dispose.ts';
import { PALETTE, ROLE } from '../../view/palette.ts';
import { addRange, addStat } from '../shared/controls.ts';
import { glideToward } from '../shared/glide.ts';
import { addCurveRow } from './curve-row.ts';
import { NEAR_END_AT_NEAR_PLANE, PIXEL_CAMERA as CAMERA, pixelOutcome } from './pixel-curve.ts';

/** The overhead view shows depths from just behind the camera to beyond the farthest distance. */
const OVERHEAD_NEAR = 3;
const OVERHEAD_FAR = 34;
const CURVE_SAMPLES = 160;
/** The camera view's share of the canvas height; the overhead strip takes the rest. */
const CAMERA_VIEW_SHARE = 0.6;
const SCHEMA = CURVE_FIGURE_CATALOG['curve-pixels'].params;
/** Near the near plane each frame may cost thousands of segments. */
const NEAR_PLANE_TROUBLE = NEAR_END_AT_NEAR_PLANE + 0.5;

function sampleCurve3D(curve: BezierCurve): Float32Array {
  const out = new Float32Array((CURVE_SAMPLES + 1) * 3);
  const p = new Float64Array(3);
  for (let i = 0; i <= CURVE_SAMPLES; i++) {
    evaluateCurve(curve, i / CURVE_SAMPLES, p);
    out.set(p, i * 3);
  }
  return out;
}

function formatDistance(d: number): string {
  return String(Math.round(d * 10) / 10);
}

function pointsGeometry(points: ArrayLike<number>): BufferGeometry {
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(Float32Array.from(points), 3));
  return geometry;
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let { distance, pixels } = valuesOf(SCHEMA, initial);

  // ---- the camera's view ------------------------------------------------------------------------
  const cameraScene = new Scene();
  const viewCamera = new PerspectiveCamera(CAMERA.fovYDeg, 1, CAMERA.near, 200);
  viewCamera.position.set(0, 0, 0);
  viewCamera.lookAt(0, 0, -1);
  const curveLine = createThickSegments([], { color: ROLE.curve, width: 2 });
  const polyline = createThickSegments([], { color: ROLE.approximation, width: 4 });
  polyline.renderOrder = 2;
  const vertices = new Points(
    pointsGeometry([]),
    new PointsMaterial({ color: PALETTE.black, size: 5, sizeAttenuation: false }),
  );
  vertices.renderOrder = 3;
  cameraScene.add(curveLine, polyline, vertices);

  // ---- the overhead view ------------------------------------------------------------------------
  const overheadScene = new Scene();
  const overheadCamera = new OrthographicCamera(-1, 1, 1, -1, 0.1, 200);
  overheadCamera.position.set(0, 100, 0);
  // Looking down, with screen-right = -z (the pinhole camera's view direction) and screen-up = -x.
  overheadCamera.up.set(-1, 0, 0);
  overheadCamera.lookAt(0, 0, 0);
  const frustumLines = createThickSegments([], { color: PALETTE.grey, width: 2 });
  const overheadCurve = createThickSegments([], { color: ROLE.curve, width: 2 });
  const overheadPolyline = createThickSegments([], { color: ROLE.approximation, width: 3.5 });
  const distanceLine = createThickSegments([], { color: PALETTE.grey, width: 1.5 });
  const eyeMarker = createThickSegments([], { color: PALETTE.black, width: 3 });
  // The vertices seen from above show the segments' lengths in the world: short near, long far.
  const overheadVertices = new Points(
    pointsGeometry([]),
    new PointsMaterial({ color: PALETTE.black, size: 3.5, sizeAttenuation: false }),
  );
  overheadVertices.renderOrder = 3;
  overheadScene.add(frustumLines, distanceLine, overheadCurve, overheadPolyline, overheadVertices, eyeMarker);
  const eyeLabel = createLabel('camera');
  const frustumLabel = createLabel('frustum');
  const distanceLabel = createLabel('');
  overheadScene.add(eyeLabel, frustumLabel, distanceLabel);

  const cameraLabels = createLabelLayer(ctx.overlay);
  /** Part of the curve is at or behind the camera (its error is infinite). */
  let reachesCamera = false;
  const overheadLabels = createLabelLayer(ctx.overlay);
  const captions = ['What the camera sees', 'Seen from above: the camera (left) looks right'].map((text) => {
    const caption = document.createElement('p');
    caption.className = 'curve-view-caption';
    caption.textContent = text;
    caption.setAttribute('aria-hidden', 'true');
    ctx.overlay.append(caption);
    return caption;
  });

  const divider = document.createElement('div');
  divider.className = 'curve-view-divider';
  ctx.overlay.append(divider);

  // ---- controls ------------------------------------------------------------------------------------
  const settings = addCurveRow(ctx.controls);
  const distanceRange = addRange(
    settings,
    'Distance',
    rangeOf(SCHEMA.distance, 0.5),
    distance,
    (value) => {
      setDistance(value);
    },
    ctx.signal,
  );
  const pixelRange = addRange(
    settings,
    'Tolerance (pixels)',
    rangeOf(SCHEMA.pixels, 0.25),
    pixels,
    (value) => {
      pixels = value;
      redraw();
      ctx.setParams({ pixels });
    },
    ctx.signal,
  );
  const stats = addCurveRow(ctx.controls);
  const setSegments = addStat(stats, 'Segments', 'segments');
  const setError = addStat(stats, 'Max error (measured)', 'pixel-error');
  const setHalves = addStat(stats, 'Near half / far half', 'halves');
  const setWorld = addStat(stats, 'One pixel at the near end / far end', 'pixel-size');

  /** Where a lesson step wants the curve; `distance` glides to it. */
  const target = [distance];
  function setDistance(value: number): void {
    distance = Math.min(SCHEMA.distance.max, Math.max(SCHEMA.distance.min, Math.round(value * 2) / 2));
    target[0] = distance;
    redraw();
    ctx.setParams({ distance });
  }

  // Dragging in the overhead view moves the curve along the camera's view direction.
  let views: [ViewRect, ViewRect] = [
    { x: 0, y: 0, width: 1, height: 1 },
    { x: 0, y: 0, width: 1, height: 1 },
  ];
  let dragging = false;
  function depthAt(event: PointerEvent): number {
    const rect = ctx.canvas.getBoundingClientRect();
    const view = views[1];
    const u = (event.clientX - rect.left - view.x) / view.width;
    // Screen right is -z: the left edge is at depth -OVERHEAD_NEAR, the right edge at OVERHEAD_FAR.
    return -OVERHEAD_NEAR + u * (OVERHEAD_FAR + OVERHEAD_NEAR);
  }
  ctx.canvas.addEventListener(
    'pointerdown',
    (event) => {
      const rect = ctx.canvas.getBoundingClientRect();
      if (!containsPoint(views[1], event.clientX - rect.left, event.clientY - rect.top)) return;
      dragging = true;
      ctx.canvas.setPointerCapture(event.pointerId);
      setDistance(depthAt(event));
    },
    { signal: ctx.signal },
  );
  ctx.canvas.addEventListener(
    'pointermove',
    (event) => {
      if (dragging) setDistance(depthAt(event));
    },
    { signal: ctx.signal },
  );
  ctx.canvas.addEventListener('pointerup', () => (dragging = false), { signal: ctx.signal });
  ctx.canvas.addEventListener('pointercancel', () => (dragging = false), { signal: ctx.signal });

  // ---- state -> scene --------------------------------------------------------------------------------
  function redraw(): void {
    const outcome = pixelOutcome(distance, pixels);
    const { curve, result, near, far } = outcome;
    const samples = sampleCurve3D(curve);
    setThickSegments(curveLine, polylineToPairs(samples));
    setThickSegments(polyline, polylineToPairs(polylineForDrawing(result.points)));
    vertices.geometry.dispose();
    vertices.geometry = pointsGeometry(result.points);
    // Above the ground plane y = 0 the overhead view sees everything projected, so draw it at y = 1.
    const flat = (pts: ArrayLike<number>): Float32Array => {
      const out = Float32Array.from(pts);
      for (let i = 1; i < out.length; i += 3) out[i] = 1;
      return out;
    };
    setThickSegments(overheadCurve, polylineToPairs(flat(samples)));
    setThickSegments(overheadPolyline, polylineToPairs(polylineForDrawing(flat(result.points))));
    overheadVertices.geometry.dispose();
    overheadVertices.geometry = pointsGeometry(flat(result.points));
    setThickSegments(distanceLine, [0, 0, 0, 0, 0, -distance]);
    // Above the curve (screen-up is -x), clear of the camera's label below the eye.
    distanceLabel.position.set(-2.6, 1, -distance);
    distanceLabel.center.set(0.5, 1);
    distanceLabel.element.textContent = `distance ${formatDistance(distance)}`;

    const error = measurePolylineError(curve, result.params, result.points, { camera: CAMERA, samplesPerSegment: 64 });
    reachesCamera = !Number.isFinite(error.maxError);
    setSegments(String(result.segments) + (result.maxDepthReached ? ' (depth cap reached)' : ''));
    setError(
      Number.isFinite(error.maxError)
        ? `${error.maxError.toFixed(2)} px, tolerance ${pixels} px`
        : 'infinite: part of the curve is at or behind the camera',
    );
    setHalves(
      near.segments + far.segments === result.segments
        ? `${near.segments} / ${far.segments} segments, ${near.meanLength.toFixed(2)} / ${far.meanLength.toFixed(2)} long on average`
        : 'one segment for the whole curve',
    );
    const { near: nearPixel, far: farPixel } = outcome.pixelAt;
    setWorld(
      nearPixel > 0
        ? `${nearPixel.toPrecision(2)} / ${farPixel.toPrecision(2)} world units (image 720 px tall)`
        : `none: the near end is behind the near plane / ${farPixel.toPrecision(2)} world units`,
    );
    distanceRange.input.value = String(distance);
    distanceRange.output.textContent = formatDistance(distance);
    pixelRange.input.value = String(pixels);
    pixelRange.output.textContent = String(pixels);
    ctx.requestRender();
  }

  function layout(width: number, height: number): void {
    const split = Math.round(height * CAMERA_VIEW_SHARE);
    views = [
      { x: 0, y: 0, width, height: split - 3 },
      { x: 0, y: split + 3, width, height: height - split - 3 },
    ];
    const [top, bottom] = views;
    viewCamera.aspect = top.width / top.height;
    viewCamera.updateProjectionMatrix();
    // Overhead: the depth range fills the width; the sideways range follows the view's shape.
    const halfDepth = (OVERHEAD_FAR + OVERHEAD_NEAR) / 2;
    const halfSide = (halfDepth * bottom.height) / bottom.width;
    const centreZ = -(OVERHEAD_FAR - OVERHEAD_NEAR) / 2;
    overheadCamera.left = -halfDepth;
    overheadCamera.right = halfDepth;
    overheadCamera.top = halfSide;
    overheadCamera.bottom = -halfSide;
    overheadCamera.position.set(0, 100, centreZ);
    overheadCamera.lookAt(0, 0, centreZ);
    overheadCamera.updateProjectionMatrix();
    // The frustum's left and right edges, from the eye to the far end of the overhead view.
    const far = frustumCorners(CAMERA, viewCamera.aspect, OVERHEAD_FAR);
    const near = frustumCorners(CAMERA, viewCamera.aspect, CAMERA.near);
    const edges: number[] = [];
    for (const k of [0, 1]) edges.push(near[k]![0], 0.5, near[k]![2], far[k]![0], 0.5, far[k]![2]);
    setThickSegments(frustumLines, edges);
    setThickSegments(eyeMarker, [-0.8, 1, 1.2, 0, 1, 0, 0, 1, 0, 0.8, 1, 1.2, 0.8, 1, 1.2, -0.8, 1, 1.2]);
    eyeLabel.position.set(0, 1, 0);
    eyeLabel.center.set(0.5, -0.6); // below the eye marker
    // Inside the wedge near its far end: the strip is too short to show the edges far out.
    frustumLabel.position.set(-0.6, 1, -(OVERHEAD_FAR - 1));
    frustumLabel.center.set(1, 1);
    frustumLabel.element.textContent = 'frustum: what the camera can see';
    divider.style.top = `${split}px`;
    captions.forEach((caption, i) => {
      caption.style.left = `${views[i]!.x + 8}px`;
      caption.style.top = `${views[i]!.y + 6}px`;
    });
  }

  const size = ctx.size();
  layout(size.width, size.height);
  redraw();

  return {
    update(params) {
      const next = valuesOf(SCHEMA, params);
      pixels = next.pixels;
      target[0] = next.distance;
      // Near the camera each frame may cost thousands of segments: jump there instead of gliding.
      if (ctx.reducedMotion || Math.min(target[0], distance) < NEAR_PLANE_TROUBLE) {
        distance = target[0];
        redraw();
      } else {
        ctx.animate();
      }
    },
    tick(dt) {
      // A new step moved the curve: slide it there, re-tessellating on the way.
      const shown = [distance];
      const moving = glideToward(shown, target, dt, 80, 0.02);
      distance = shown[0]!;
      redraw();
      return moving;
    },
    resize(width, height) {
      layout(width, height);
    },
    render() {
      const { height } = ctx.size();
      renderView(ctx.renderer, cameraScene, viewCamera, views[0], height);
      renderView(ctx.renderer, overheadScene, overheadCamera, views[1], height);
      cameraLabels.render(cameraScene, viewCamera, views[0]);
      overheadLabels.render(overheadScene, overheadCamera, views[1]);
    },
    mainBounds: () => [
      // A curve that reaches the camera's plane cannot fit any picture: then only the overhead view frames it.
      ...(reachesCamera ? [] : [objectBounds('camera view', curveLine, viewCamera, views[0])]),
      objectBounds('overhead', overheadCurve, overheadCamera, views[1]),
      objectBounds('overhead camera', eyeMarker, overheadCamera, views[1]),
    ],
    dispose() {
      cameraLabels.dispose();
      overheadLabels.dispose();
      captions.forEach((c) => c.remove());
      divider.remove();
      disposeObject(cameraScene);
      disposeObject(overheadScene);
    },
  };
}
