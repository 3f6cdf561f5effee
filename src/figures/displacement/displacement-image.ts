/**
 * A height map from an image the student picks: createImageBitmap decodes it (any format the
 * browser reads), a canvas gives its RGBA pixels, and heightMapFromRgba turns them into heights by
 * the same rule as the CLI's PNG loader (luminance × alpha, top row = t = 1).
 *
 * Every failure is a HeightImageError with a sentence a student can act on; nothing is changed by a
 * failed load (the caller swaps its map only after this resolves).
 */
import {
  type HeightMap,
  MAX_HEIGHT_MAP_SIDE,
  MAX_HEIGHT_MAP_TEXELS,
  heightMapFromRgba,
} from '../../tess/displacement/height-map.ts';

/** Largest file read (bytes): far above any 2048² PNG, so only absurd files are refused unread. */
export const MAX_HEIGHT_IMAGE_BYTES = 32 * 1024 * 1024;

export class HeightImageError extends Error {
  override name = 'HeightImageError';
}

/** Decodes `file` into a height map, or throws HeightImageError saying why not. */
export async function heightMapFromImageFile(file: Blob & { name?: string }): Promise<HeightMap> {
  const label = file.name ? `“${file.name}”` : 'The file';
  if (file.size === 0) throw new HeightImageError(`${label} is empty; choose a PNG or JPEG image.`);
  if (file.size > MAX_HEIGHT_IMAGE_BYTES) {
    throw new HeightImageError(
      `${label} is too large (${(file.size / 1048576).toFixed(1)} MB; at most ${MAX_HEIGHT_IMAGE_BYTES / 1048576} MB). Scale the image down.`,
    );
  }
  let bitmap: ImageBitmap;
  try {
    bitmap = await createImageBitmap(file);
  } catch {
    throw new HeightImageError(`${label} is not an image the browser can read; choose a PNG or JPEG image.`);
  }
  try {
    const { width, height } = bitmap;
    if (width > MAX_HEIGHT_MAP_SIDE || height > MAX_HEIGHT_MAP_SIDE || width * height > MAX_HEIGHT_MAP_TEXELS) {
      throw new HeightImageError(
        `${label} is too large (${width} × ${height} pixels; at most ${MAX_HEIGHT_MAP_SIDE} a side and ${MAX_HEIGHT_MAP_TEXELS.toLocaleString('en')} = 2048 × 2048 in all). Scale the image down.`,
      );
    }
    const canvas = document.createElement('canvas');
    canvas.width = width;
    canvas.height = height;
    const context = canvas.getContext('2d', { willReadFrequently: true });
    if (!context) throw new HeightImageError('This browser cannot read image pixels (no 2D canvas).');
    context.drawImage(bitmap, 0, 0);
    const pixels = context.getImageData(0, 0, width, height).data;
    return heightMapFromRgba(pixels, width, height);
  } finally {
    bitmap.close();
  }
}
