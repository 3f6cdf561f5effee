/**
 * The shading of a traced image, shared by the ray tracing lesson (its worker) and
 * `tess render`: Lambert with one light near the eye, both sides lit (the teapot is open), a miss
 * is white so the picture reads on a projector. Pure: PixelHits in, RGBA bytes out.
 */
import type { Camera } from '../core/camera.ts';
import type { PixelHits } from './ray.ts';

const SURFACE_RGB = [0x9c, 0xc3, 0xe4] as const;

/** Lambert shading of rows [row0, row1) into RGBA (top row first): a light near the eye, both sides lit. */
export function shadeRows(hits: PixelHits, camera: Camera, row0: number, row1: number, out: Uint8Array): void {
  const f = camera.forward,
    u = camera.screenUp,
    r = camera.right;
  // From the eye, a little above and to the left.
  let lx = -f[0] + 0.45 * u[0] - 0.3 * r[0],
    ly = -f[1] + 0.45 * u[1] - 0.3 * r[1],
    lz = -f[2] + 0.45 * u[2] - 0.3 * r[2];
  const len = Math.hypot(lx, ly, lz);
  lx /= len;
  ly /= len;
  lz /= len;
  const { width } = hits;
  for (let py = row0; py < row1; py++) {
    for (let px = 0; px < width; px++) {
      const k = py * width + px;
      const o = ((py - row0) * width + px) * 4;
      out[o + 3] = 255;
      if (hits.patch[k]! < 0) {
        out[o] = out[o + 1] = out[o + 2] = 255;
        continue;
      }
      const lambert = Math.abs(hits.normal[k * 3]! * lx + hits.normal[k * 3 + 1]! * ly + hits.normal[k * 3 + 2]! * lz);
      const shade = 0.28 + 0.72 * lambert;
      out[o] = Math.round(SURFACE_RGB[0] * shade);
      out[o + 1] = Math.round(SURFACE_RGB[1] * shade);
      out[o + 2] = Math.round(SURFACE_RGB[2] * shade);
    }
  }
}
