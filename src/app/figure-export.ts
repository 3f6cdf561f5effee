/**
 * Export for slides and other tools: the figure as a PNG at twice its size with the step title
 * as a caption; the mesh it shows as OBJ (the CLI's writer) or glTF (three.js's GLTFExporter);
 * the link to the exact state.
 */
import { MeshStandardMaterial, Mesh as ThreeMesh } from 'three';
import type { ExportedMesh } from '../figures/figure.ts';
import { objChunks } from '../tess/core/mesh-obj.ts';
import { meshToGeometry } from '../view/mesh-geometry.ts';
import { element, textButton } from './dom.ts';

export const IMAGE_SCALE = 2;
const CAPTION_CSS_PX = 22;

export function download(name: string, data: Blob): void {
  const url = URL.createObjectURL(data);
  const link = document.createElement('a');
  link.href = url;
  link.download = name;
  link.hidden = true;
  document.body.append(link);
  link.click();
  link.remove();
  // The download has its own copy once click() returns; the URL can go after this task.
  setTimeout(() => URL.revokeObjectURL(url), 0);
}

/** A file name from a title: lowercase words joined by -, nothing a file system minds. */
export function fileStem(title: string): string {
  const stem = title
    .toLowerCase()
    .normalize('NFKD')
    .replace(/\p{M}/gu, '') // é -> e, not e-
    .replace(/[^a-z0-9]+/g, '-')
    .replace(/^-+|-+$/g, '');
  return stem.slice(0, 60) || 'figure';
}

/**
 * The figure's HTML labels (axis names, point names, verdicts) painted over its pixels: they live
 * in the overlay, not in the WebGL canvas, and a figure without them would not say what it shows.
 */
function paintOverlayText(g: CanvasRenderingContext2D, overlay: HTMLElement, origin: DOMRect, scale: number): void {
  for (const node of overlay.querySelectorAll<HTMLElement>('*')) {
    if (node.children.length > 0 || !node.textContent?.trim()) continue;
    const box = node.getBoundingClientRect();
    if (box.width === 0 || box.height === 0) continue;
    const style = getComputedStyle(node);
    if (style.visibility === 'hidden' || style.display === 'none') continue;
    const x = (box.left - origin.left) * scale;
    const y = (box.top - origin.top) * scale;
    g.fillStyle = style.backgroundColor;
    g.fillRect(x, y, box.width * scale, box.height * scale);
    g.fillStyle = style.color;
    g.font = `${style.fontWeight} ${Number.parseFloat(style.fontSize) * scale}px ${style.fontFamily}`;
    g.textBaseline = 'middle';
    g.textAlign = style.textAlign === 'center' ? 'center' : 'left';
    const padding = Number.parseFloat(style.paddingLeft) * scale;
    const tx = g.textAlign === 'center' ? x + (box.width * scale) / 2 : x + padding;
    g.fillText(node.textContent.trim(), tx, y + (box.height * scale) / 2, box.width * scale);
  }
  g.textAlign = 'left';
}

export interface FigureOverlay {
  element: HTMLElement;
  /** Where the canvas sits on the page: the overlay's labels are placed relative to it. */
  origin: DOMRect;
}

/** The figure's pixels with its overlay's labels painted on, on white. */
export function composeFigure(
  figure: HTMLCanvasElement,
  overlay: FigureOverlay | null,
  scale: number,
): HTMLCanvasElement {
  const out = document.createElement('canvas');
  out.width = figure.width;
  out.height = figure.height;
  const g = out.getContext('2d');
  if (!g) throw new Error('this browser cannot compose the image (no 2D canvas)');
  g.fillStyle = '#ffffff';
  g.fillRect(0, 0, out.width, out.height);
  g.drawImage(figure, 0, 0);
  if (overlay) paintOverlayText(g, overlay.element, overlay.origin, scale);
  return out;
}

/** The composed figure with a caption strip under it, as a PNG. */
export async function captionedPng(
  figure: HTMLCanvasElement,
  overlay: FigureOverlay | null,
  caption: string,
  scale: number,
): Promise<Blob> {
  const strip = Math.round(CAPTION_CSS_PX * 2 * scale);
  const out = document.createElement('canvas');
  out.width = figure.width;
  out.height = figure.height + strip;
  const g = out.getContext('2d');
  if (!g) throw new Error('this browser cannot draw the caption (no 2D canvas)');
  g.fillStyle = '#ffffff';
  g.fillRect(0, 0, out.width, out.height);
  g.drawImage(composeFigure(figure, overlay, scale), 0, 0);
  g.fillStyle = '#000000';
  g.font = `600 ${Math.round(CAPTION_CSS_PX * scale)}px system-ui, sans-serif`;
  g.textBaseline = 'middle';
  g.fillText(caption, Math.round(12 * scale), figure.height + strip / 2, out.width - 24 * scale);
  return new Promise((resolve, reject) => {
    out.toBlob((blob) => (blob ? resolve(blob) : reject(new Error('the image could not be encoded'))), 'image/png');
  });
}

export function objBlob(exported: ExportedMesh): Blob {
  return new Blob([...objChunks(exported.mesh, exported.patchCount, `Tessellation Lab: ${exported.name}`)], {
    type: 'model/obj',
  });
}

/** glTF 2.0 (JSON with embedded buffers): positions, normals, (s, t) as TEXCOORD_0, the same indices. */
export async function gltfBlob(exported: ExportedMesh): Promise<Blob> {
  const { GLTFExporter } = await import('three/addons/exporters/GLTFExporter.js');
  const geometry = meshToGeometry(exported.mesh);
  const material = new MeshStandardMaterial({ color: 0x9cc3e4, roughness: 0.7 });
  const mesh = new ThreeMesh(geometry, material);
  mesh.name = exported.name;
  try {
    const result = await new GLTFExporter().parseAsync(mesh, { binary: false });
    return new Blob([JSON.stringify(result)], { type: 'model/gltf+json' });
  } finally {
    geometry.dispose();
    material.dispose();
  }
}

export interface ExportSource {
  stepTitle(): string;
  /** Null when there is no figure to draw (no WebGL, or it failed to start). */
  capture(scale: number): HTMLCanvasElement | null;
  /** The figure's HTML overlay and the canvas's place on the page. */
  overlay(): FigureOverlay | null;
  mesh(): ExportedMesh | null;
  /** The full address of what is on screen. */
  url(): string;
  say(message: string): void;
}

/** The Export menu: Save image, OBJ, glTF, Copy link, Print handout. */
export function installExportMenu(toolbar: HTMLElement, source: ExportSource, printHandout: () => void): void {
  const menu = element('details', 'export-menu');
  const items = element('div', 'export-items');
  const summary = element('summary', '', 'Export');
  menu.append(summary, items);
  toolbar.append(menu);

  function item(label: string, run: () => Promise<void> | void): HTMLButtonElement {
    const button = textButton('', label, () => {
      menu.open = false;
      Promise.resolve()
        .then(run)
        .catch((error: unknown) =>
          source.say(`${label} failed: ${error instanceof Error ? error.message : String(error)}`),
        );
    });
    items.append(button);
    return button;
  }

  item('Save image (PNG)', async () => {
    const shot = source.capture(IMAGE_SCALE);
    if (!shot) throw new Error('this step has no figure drawn');
    const png = await captionedPng(shot, source.overlay(), source.stepTitle(), IMAGE_SCALE);
    download(`${fileStem(source.stepTitle())}.png`, png);
  });
  const obj = item('Export mesh (OBJ)', () => {
    const mesh = source.mesh();
    if (mesh) download(`${fileStem(mesh.name)}.obj`, objBlob(mesh));
  });
  const gltf = item('Export mesh (glTF)', async () => {
    const mesh = source.mesh();
    if (mesh) download(`${fileStem(mesh.name)}.gltf`, await gltfBlob(mesh));
  });
  item('Copy link', async () => {
    const url = source.url();
    try {
      await navigator.clipboard.writeText(url);
      source.say(`Link copied: ${url}`);
    } catch {
      source.say(`Copy this link (the browser did not allow copying): ${url}`);
    }
  });
  item('Print handout', printHandout);

  // Only figures that show a mesh offer it; checked on opening because a worker may just have
  // delivered one. The click comes before the menu opens ('toggle' fires a task later, after the
  // first paint of the open menu, which would show the last step's items for a moment).
  const offerMeshIfShown = (): void => {
    const hasMesh = source.mesh() !== null;
    obj.hidden = !hasMesh;
    gltf.hidden = !hasMesh;
  };
  summary.addEventListener('click', offerMeshIfShown);
  menu.addEventListener('toggle', () => {
    if (menu.open) offerMeshIfShown();
  });
}
