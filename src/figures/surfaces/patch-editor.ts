/**
 * An editable bicubic patch for the surface lessons: which patch a step names (a preset, or 16
 * control points given as 48 numbers in a link), its control net drawn as thick lines and dots,
 * and one handle per control point that follows the mouse or a finger (pointer events) and moves
 * with the arrow keys. The handles are buttons in the overlay, so each is focusable, named and
 * owns its keys (data-owns-keys: arrows do not turn the page while a point is focused).
 */
import { Group, Mesh, MeshBasicMaterial, Plane, Raycaster, SphereGeometry, Vector2, Vector3, type Camera } from 'three';
import type { FigureContext, FigureInstance } from '../figure.ts';
import type { PatchStage } from './patch-stage.ts';
import { bicubicPatch, type BezierPatch } from '../../tess/patches/bezier-patch.ts';
import { PRESET_MODEL_NAMES } from '../../tess/patches/models/index.ts';
import { createThickSegments, setThickSegments } from '../../view/thick-lines.ts';
import { createIndexedLabel } from '../../view/labels.ts';
import { PALETTE, ROLE } from '../../view/palette.ts';
import type { ViewRect } from '../../view/viewports.ts';

export const PATCH_PRESETS = PRESET_MODEL_NAMES;
export type { PatchPreset } from './patch-params.ts';
export { PRESET_POINTS, patchFromParams } from './patch-params.ts';
import { PRESET_POINTS, patchFromParams, type PatchPreset } from './patch-params.ts';

export const PRESET_TITLES: Record<PatchPreset, string> = {
  saddle: 'saddle',
  wave: 'wave along s',
  bump: 'bump',
  flat: 'flat square',
  'collapsed-edge': 'dome corner (one edge collapsed)',
  'four-outcomes': 'wave and bend',
};

/** A copy of the patch with control point k (teaset order) moved to xyz. */
export function withControlPoint(patch: BezierPatch, k: number, xyz: readonly number[]): BezierPatch {
  const pts: [number, number, number][] = [];
  for (let q = 0; q < 16; q++) {
    const o = q * 3;
    pts.push(q === k ? [xyz[0]!, xyz[1]!, xyz[2]!] : [patch.points[o]!, patch.points[o + 1]!, patch.points[o + 2]!]);
  }
  return bicubicPatch(pts);
}

const SUBSCRIPT_DIGITS = '₀₁₂₃';

/**
 * Control point k (teaset order, k = 4j + i) as p_ij: i is its place along s within its row, j
 * its row, along t. Two indices, not the lecture's single p0…p15, because the lessons talk in rows
 * and columns and write the patch as the double sum over B_i(s) B_j(t) p_ij; the lesson on the
 * control mesh says how the two numberings match.
 */
export function controlPointName(k: number): string {
  return `p${SUBSCRIPT_DIGITS[k % 4]}${SUBSCRIPT_DIGITS[Math.floor(k / 4)]}`;
}

/** The same name in plain digits, for screen readers ("p 1 1"). */
function spokenPointName(k: number): string {
  return `p ${k % 4} ${Math.floor(k / 4)}`;
}

/** Rounded to what a link keeps (params.ts keeps 6 significant digits). */
export function pointsForLink(patch: BezierPatch): number[] {
  return Array.from(patch.points, (v) => Number(v.toPrecision(6)));
}

// ---- the net --------------------------------------------------------------------------------

export interface ControlNet {
  readonly group: Group;
  update(patch: BezierPatch, selected: number | null): void;
}

/**
 * Rows (s-curves' control polygons) solid, columns (t-curves') dashed; dots at the points, and
 * with `labels` each point's name beside it.
 */
export function createControlNet(options: { labels?: boolean } = {}): ControlNet {
  const group = new Group();
  const rows = createThickSegments([], { color: ROLE.control, width: 2.5 });
  const columns = createThickSegments([], { color: ROLE.control, width: 2.5, dashed: true });
  const dotGeometry = new SphereGeometry(1, 16, 10);
  const dotMaterial = new MeshBasicMaterial({ color: PALETTE.black });
  const selectedMaterial = new MeshBasicMaterial({ color: ROLE.highlight });
  // A faint twin of each dot drawn through the surface: a point behind the patch still shows where
  // it is (and its label has a dot), while a point in front looks the same as without it.
  const ghostOf = (color: number): MeshBasicMaterial =>
    new MeshBasicMaterial({ color, transparent: true, opacity: 0.35, depthTest: false, depthWrite: false });
  const ghostMaterial = ghostOf(PALETTE.black);
  const selectedGhostMaterial = ghostOf(ROLE.highlight);
  const dots: Mesh[] = [];
  const ghosts: Mesh[] = [];
  for (let k = 0; k < 16; k++) {
    const dot = new Mesh(dotGeometry, dotMaterial);
    const ghost = new Mesh(dotGeometry, ghostMaterial);
    ghost.renderOrder = 2;
    dots.push(dot);
    ghosts.push(ghost);
    group.add(dot, ghost);
  }
  const names = options.labels
    ? dots.map((_, k) => {
        const label = createIndexedLabel(controlPointName(k), 'label control-point-label');
        label.center.set(-0.15, 1.15); // above and right of the dot, off the net's lines at the dot
        group.add(label);
        return label;
      })
    : [];
  // The selected dot's material is only sometimes in the scene: keep it reachable for dispose.
  const selectedHolder = new Mesh(dotGeometry, selectedMaterial);
  const selectedGhostHolder = new Mesh(dotGeometry, selectedGhostMaterial);
  selectedHolder.visible = selectedGhostHolder.visible = false;
  group.add(rows, columns, selectedHolder, selectedGhostHolder);
  return {
    group,
    update(patch, selected) {
      const p = patch.points;
      const rowPairs: number[] = [];
      const columnPairs: number[] = [];
      for (let j = 0; j < 4; j++) {
        for (let i = 0; i < 4; i++) {
          const o = (j * 4 + i) * 3;
          if (i < 3) rowPairs.push(p[o]!, p[o + 1]!, p[o + 2]!, p[o + 3]!, p[o + 4]!, p[o + 5]!);
          if (j < 3) columnPairs.push(p[o]!, p[o + 1]!, p[o + 2]!, p[o + 12]!, p[o + 13]!, p[o + 14]!);
        }
      }
      setThickSegments(rows, rowPairs);
      setThickSegments(columns, columnPairs);
      let size = 0;
      for (let k = 0; k < p.length; k++) size = Math.max(size, Math.abs(p[k]!));
      const radius = 0.035 * Math.max(1, size);
      dots.forEach((dot, k) => {
        dot.position.set(p[k * 3]!, p[k * 3 + 1]!, p[k * 3 + 2]!);
        dot.material = k === selected ? selectedMaterial : dotMaterial;
        dot.scale.setScalar(k === selected ? radius * 1.5 : radius);
        ghosts[k]!.position.copy(dot.position);
        ghosts[k]!.scale.copy(dot.scale);
        ghosts[k]!.material = k === selected ? selectedGhostMaterial : ghostMaterial;
        names[k]?.position.copy(dot.position);
      });
    },
  };
}

// ---- handles ----------------------------------------------------------------------------------

export interface PointHandles {
  /** Puts each handle over its point as this camera sees it in this view. */
  place(camera: Camera, rect: ViewRect): void;
  update(patch: BezierPatch): void;
  readonly buttons: readonly HTMLButtonElement[];
  dispose(): void;
}

/** How far one arrow press moves a point (Shift: a fifth of it). */
export const KEY_STEP = 0.1;

export function createPointHandles(
  ctx: FigureContext,
  options: {
    onMove(index: number, xyz: [number, number, number], done: boolean): void;
    onSelect?(index: number): void;
  },
): PointHandles {
  let patch: BezierPatch | null = null;
  let camera: Camera | null = null;
  let view: ViewRect = { x: 0, y: 0, width: 1, height: 1 };
  const projected = new Vector3();
  const raycaster = new Raycaster();
  const ndc = new Vector2();
  const plane = new Plane();
  const hit = new Vector3();
  const normal = new Vector3();

  const container = document.createElement('div');
  container.className = 'patch-handles';
  container.setAttribute('role', 'group');
  container.setAttribute('aria-label', 'Control points: drag one, or focus it and use the arrow keys');
  ctx.overlay.append(container);

  const point = (k: number): [number, number, number] => {
    const p = patch!.points;
    return [p[k * 3]!, p[k * 3 + 1]!, p[k * 3 + 2]!];
  };

  const buttons = Array.from({ length: 16 }, (_, k) => {
    const button = document.createElement('button');
    button.type = 'button';
    button.className = 'patch-handle';
    button.dataset.ownsKeys = '';
    button.dataset.point = String(k);
    container.append(button);

    button.addEventListener(
      'keydown',
      (event) => {
        if (!patch) return;
        const step = event.shiftKey ? KEY_STEP / 5 : KEY_STEP;
        const moves: Record<string, [number, number, number]> = {
          ArrowLeft: [-step, 0, 0],
          ArrowRight: [step, 0, 0],
          ArrowUp: [0, 0, step],
          ArrowDown: [0, 0, -step],
          PageUp: [0, step, 0],
          PageDown: [0, -step, 0],
        };
        const move = moves[event.key];
        if (!move) return;
        event.preventDefault();
        const [x, y, z] = point(k);
        options.onMove(k, [round(x + move[0]), round(y + move[1]), round(z + move[2])], true);
      },
      { signal: ctx.signal },
    );
    button.addEventListener('focus', () => options.onSelect?.(k), { signal: ctx.signal });

    // Drag in the plane through the point that faces the camera.
    let dragging = false;
    button.addEventListener(
      'pointerdown',
      (event) => {
        if (!patch || !camera) return;
        event.preventDefault();
        button.focus();
        dragging = true;
        button.setPointerCapture(event.pointerId);
        camera.getWorldDirection(normal);
        const [x, y, z] = point(k);
        plane.setFromNormalAndCoplanarPoint(normal, hit.set(x, y, z));
      },
      { signal: ctx.signal },
    );
    const follow = (event: PointerEvent, done: boolean): void => {
      if (!dragging || !camera) return;
      const rect = ctx.canvas.getBoundingClientRect();
      ndc.set(
        ((event.clientX - rect.left - view.x) / view.width) * 2 - 1,
        -(((event.clientY - rect.top - view.y) / view.height) * 2 - 1),
      );
      raycaster.setFromCamera(ndc, camera);
      if (raycaster.ray.intersectPlane(plane, hit)) options.onMove(k, [round(hit.x), round(hit.y), round(hit.z)], done);
    };
    button.addEventListener('pointermove', (event) => follow(event, false), { signal: ctx.signal });
    button.addEventListener(
      'pointerup',
      (event) => {
        follow(event, true);
        dragging = false;
      },
      { signal: ctx.signal },
    );
    button.addEventListener('pointercancel', () => (dragging = false), { signal: ctx.signal });
    return button;
  });

  function label(k: number): void {
    const [x, y, z] = point(k);
    buttons[k]!.setAttribute(
      'aria-label',
      `Control point ${spokenPointName(k)} at x ${x.toFixed(2)}, y ${y.toFixed(2)}, z ${z.toFixed(2)}. ` +
        'Left and right arrows move it in x, up and down in z, Page Up and Page Down in y; Shift for small steps.',
    );
  }

  return {
    buttons,
    update(next) {
      patch = next;
      for (let k = 0; k < 16; k++) label(k);
    },
    place(nextCamera, rect) {
      camera = nextCamera;
      view = rect;
      if (!patch) return;
      for (let k = 0; k < 16; k++) {
        const [x, y, z] = point(k);
        projected.set(x, y, z).project(nextCamera);
        const button = buttons[k]!;
        const visible = projected.z < 1 && Math.abs(projected.x) <= 1 && Math.abs(projected.y) <= 1;
        button.style.visibility = visible ? 'visible' : 'hidden';
        button.style.left = `${rect.x + ((projected.x + 1) / 2) * rect.width}px`;
        button.style.top = `${rect.y + ((1 - projected.y) / 2) * rect.height}px`;
      }
    },
    dispose() {
      container.remove();
    },
  };
}

/** Coordinates a student moves stay short in links and labels. */
function round(value: number): number {
  return Math.round(value * 1000) / 1000;
}

// ---- the editable patch, as one layer -------------------------------------------------------

export interface EditablePatch {
  readonly patch: BezierPatch;
  readonly selected: number;
  /** A new step: its preset / points / selection (re-frames the camera when the patch changes). */
  update(preset: string, points: readonly number[], selected: number): void;
  /** Call from the figure's render(): keeps the handles over their points. */
  place(): void;
  dispose(): void;
}

/**
 * The control net, the handles, a preset picker and a "selected point" readout on a patch stage.
 * `onChange` runs after every change (drag, key, preset) with the new patch, so the figure can
 * redraw what it derives from it (surface, hull, ...). Changes are mirrored into the link.
 */
export function createEditablePatch(
  ctx: FigureContext,
  stage: PatchStage,
  initial: { preset: string; points: readonly number[]; selected: number; labelPoints?: boolean },
  onChange: (patch: BezierPatch) => void,
  view: () => ViewRect,
): EditablePatch {
  let preset = initial.preset;
  let points = initial.points;
  let selected = initial.selected;
  let patch = patchFromParams(preset, points);
  const net = createControlNet({ labels: initial.labelPoints === true });
  stage.scene.add(net.group);
  const handles = createPointHandles(ctx, {
    onMove(k, xyz) {
      patch = withControlPoint(patch, k, xyz);
      selected = k;
      points = pointsForLink(patch);
      ctx.setParams({ points, selected: k });
      changed();
    },
    onSelect(k) {
      if (selected === k) return;
      selected = k;
      ctx.setParams({ selected: k });
      changed();
    },
  });
  const presetSelect = document.createElement('select');
  for (const name of PRESET_MODEL_NAMES) presetSelect.add(new Option(PRESET_TITLES[name], name));
  const presetLabel = document.createElement('label');
  presetLabel.append('Patch ', presetSelect);
  ctx.controls.append(presetLabel);
  presetSelect.addEventListener(
    'change',
    () => {
      preset = presetSelect.value;
      points = PRESET_POINTS;
      patch = patchFromParams(preset, points);
      ctx.setParams({ preset, points });
      stage.frame(patch.points, 1.08);
      changed();
    },
    { signal: ctx.signal },
  );
  const readout = document.createElement('span');
  const name = document.createElement('span');
  name.className = 'stat-label';
  name.textContent = 'Selected point: ';
  const value = document.createElement('span');
  value.className = 'stat';
  value.dataset.stat = 'point';
  readout.append(name, value);
  ctx.controls.append(readout);

  function changed(): void {
    net.update(patch, selected);
    handles.update(patch);
    presetSelect.value = preset;
    const p = patch.points;
    const k = selected;
    value.textContent = `${controlPointName(k)} = (${p[k * 3]!.toFixed(2)}, ${p[k * 3 + 1]!.toFixed(2)}, ${p[k * 3 + 2]!.toFixed(2)})`;
    onChange(patch);
    ctx.requestRender();
  }
  stage.frame(patch.points, 1.08);
  changed();

  return {
    get patch() {
      return patch;
    },
    get selected() {
      return selected;
    },
    update(nextPreset, nextPoints, nextSelected) {
      const newPatch = nextPreset !== preset || nextPoints.join() !== points.join();
      preset = nextPreset;
      points = nextPoints;
      selected = nextSelected;
      if (newPatch) {
        patch = patchFromParams(preset, points);
        stage.frame(patch.points, 1.08);
      }
      changed();
    },
    place() {
      handles.place(stage.camera, view());
    },
    dispose() {
      handles.dispose();
    },
  };
}

/**
 * An editable patch that fills the whole figure (one view): the stage follows the figure's size.
 * Returns the editor and the figure instance's resize(), render() and dispose() for both.
 */
export function createFullViewPatchEditor(
  ctx: FigureContext,
  stage: PatchStage,
  params: { readonly preset: string; readonly points: readonly number[]; readonly selected: number },
  onChange: (patch: BezierPatch) => void,
  options: { labelPoints?: boolean } = {},
): { editor: EditablePatch } & Required<Pick<FigureInstance, 'resize' | 'render' | 'dispose' | 'mainBounds'>> {
  let view: ViewRect = { x: 0, y: 0, width: 1, height: 1 };
  const resize = (width: number, height: number): void => {
    view = { x: 0, y: 0, width, height };
    stage.setAspect(width, height);
  };
  const size = ctx.size();
  resize(size.width, size.height);
  const editor = createEditablePatch(
    ctx,
    stage,
    {
      preset: params.preset,
      points: params.points,
      selected: params.selected,
      labelPoints: options.labelPoints,
    },
    onChange,
    () => view,
  );
  return {
    editor,
    resize,
    render() {
      stage.render(view, ctx.size().height);
      editor.place();
    },
    mainBounds: () => [stage.bounds('patch', editor.patch.points)],
    dispose() {
      editor.dispose();
      stage.dispose();
    },
  };
}
