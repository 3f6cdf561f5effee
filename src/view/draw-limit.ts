/**
 * How many triangles a figure may hand this renderer. A GPU draws every mesh the workers make; the
 * software renderer (no GPU driver: a lab PC, a virtual machine, the browser tests) blocks the page
 * for seconds uploading and drawing more than about SOFTWARE_DRAW_LIMIT.
 */
import type { WebGLRenderer } from 'three';

const SOFTWARE_DRAW_LIMIT = 12_000;
const GPU_DRAW_LIMIT = 1 << 23;

export function drawLimitFor(renderer: WebGLRenderer): number {
  const gl = renderer.getContext();
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  return /swiftshader|llvmpipe|softpipe|software/i.test(name) ? SOFTWARE_DRAW_LIMIT : GPU_DRAW_LIMIT;
}
